#pragma once
// How a measured field was made (docs/conventions.md: Evolution), carried from the particles to the
// measurement and the combined files as root attributes, for the figures' titles: `fields_made_by`
// ("PM N-body, 20 steps from z=49, PM grid 128^3, 128^3 particles in 1600 Mpc/h") and numeric
// `fields_*` attributes (fields_pm_steps, fields_pm_grid, fields_redshift_start, ...).
#include <string>
#include <utility>
#include <vector>

namespace bispec {

struct FieldProvenance {
  std::string made_by;                                  // "" when unknown
  std::vector<std::pair<std::string, double>> numbers;  // names without the "fields_" prefix
  bool empty() const { return made_by.empty() && numbers.empty(); }
};

}  // namespace bispec
