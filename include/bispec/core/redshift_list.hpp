#pragma once
// A list of output redshifts (`--redshifts` of suite and evolve): each > -1, finite, none twice (by
// its file-name label, core/format.hpp's redshift_label).
#include <cmath>
#include <string>
#include <vector>

#include "bispec/core/error.hpp"
#include "bispec/core/format.hpp"

namespace bispec {

// Throws Error("--redshifts", ...) for an empty list, a value <= -1 or not finite, or a repeat.
inline void check_redshift_list(const std::vector<double>& redshifts) {
  if (redshifts.empty()) throw Error("--redshifts", "needs at least one redshift");
  for (std::size_t i = 0; i < redshifts.size(); ++i) {
    if (!(redshifts[i] > -1) || !std::isfinite(redshifts[i])) throw Error("--redshifts", "must be > -1");
    for (std::size_t j = 0; j < i; ++j)
      if (redshift_label(redshifts[i]) == redshift_label(redshifts[j]))
        throw Error("--redshifts", "lists z = " + redshift_label(redshifts[i]) + " twice");
  }
}

}  // namespace bispec
