#pragma once
// The mean over lines of sight of `measure --rsd-axis all` (docs/conventions.md: Redshift space).
#include <vector>

#include "bispec/estimate/measurement.hpp"

namespace bispec {

// `runs` are one input measured in redshift space along x, y and z in turn (that axis the line of
// sight), on one grid and binning. Returns the first run with los = "all", the largest
// shot_noise_exceeds_power with its warning, and as spectra: first the mean over the runs (key "A";
// every value column averaged, all but the row columns: P, P0 ... B, B_shot, Q, P_k1 ... var_gauss,
// B2_1 ...), then each run's own (keys "A" along "x", "y", "z"). Throws Error for runs whose rows
// differ.
Measurement mean_over_lines_of_sight(const std::vector<Measurement>& runs);

}  // namespace bispec
