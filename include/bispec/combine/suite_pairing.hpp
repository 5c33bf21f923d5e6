#pragma once
// The members of a realization suite (docs/conventions.md: Realization suites) paired by seed and
// split by fNL, with every check that makes them comparable row by row. Shared by `bispec combine`
// and `bispec fisher`, so that both accept and refuse the same suites.
#include <string>
#include <utility>
#include <vector>

#include "bispec/estimate/measurement.hpp"

namespace bispec {

using SuiteMemberFile = std::pair<std::string, Measurement>;  // (file name, its measurement)

// The members of one seed, as indices into the caller's vector (−1: absent).
struct PairedRealization {
  long long seed = 0;
  int gaussian = -1, plus = -1, minus = -1;
};

struct PairedSuite {
  double fnl = 0;                               // the +f of the suite
  bool has_minus = false;                       // −f members present (then for every seed)
  std::vector<PairedRealization> realizations;  // sorted by seed
};

// Pairs the members by seed and splits them by fNL: 0 is Gaussian, +f the non-Gaussian partner, −f
// the optional "minus" partner (all seeds or none). The result does not depend on the order of
// `members`. Throws Error naming the offending file for a member without fnl or seed, no member with
// a nonzero fNL, more than one nonzero |fNL|, a duplicate (seed, fnl), a seed lacking a member, and
// members whose binning, triangle rows, grid, box, redshift, mass assignment or interlacing differ.
PairedSuite pair_suite_members(const std::vector<SuiteMemberFile>& members);

// Doubles written by the same binning code agree to round-off (relative 1e-9 of the larger, or of
// `floor` if that is larger); anything else is a different setup.
bool same_setup_value(double a, double b, double floor = 0);

}  // namespace bispec
