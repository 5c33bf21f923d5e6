#include <array>
#include <string>
#include <utility>

#include "bispec/estimate/multipole_variance.hpp"
#include "measure_stages.hpp"

namespace bispec {

void record_first_input(Measurement& m, const MeasureSource& first, const MeasureParams& params) {
  m.n_particles = first.n_particles;
  m.redshift = first.redshift;
  m.fnl = first.fnl;
  m.fnl_template = first.fnl_template;
  m.seed = first.seed;
  m.provenance = first.provenance;
  if (params.fnl) m.fnl = params.fnl;
  if (params.seed) m.seed = params.seed;
  if (params.fnl_template) m.fnl_template = *params.fnl_template;
  if (params.fields_made_by) m.provenance.made_by = *params.fields_made_by;
}

namespace {

// Every input's summary; the root attributes describe input A.
std::vector<InputSummary> summarise_inputs(Measurement& m, const std::vector<MeasureSource>& sources,
                                           const InputSpectra& spectra) {
  std::vector<InputSummary> inputs;
  for (std::size_t k = 0; k < sources.size(); ++k) {
    const MeasureSource& s = sources[k];
    InputSummary in;
    in.letter = std::string(1, input_letter(k));
    in.input = s.params.input;
    // A mesh records the window it was deconvolved by (it was painted with it), else none.
    in.mas = !s.is_mesh || s.params.deconvolve.value_or(false) ? to_string(s.params.mas) : "none";
    in.interlacing = s.params.interlace && !s.is_mesh;
    in.n_particles = s.n_particles;
    in.shot_noise = spectra.shot[k].p_shot;
    in.shot_noise_mode = spectra.shot[k].poisson ? "poisson" : "none";
    inputs.push_back(in);
  }
  const InputSummary& a = inputs.front();
  m.mas = a.mas;
  m.interlacing = a.interlacing;
  m.shot_noise = a.shot_noise;
  m.shot_noise_mode = a.shot_noise_mode;
  return inputs;
}

// The multipoles B_ell of combination c beside its B, and their variances (docs/conventions.md:
// Redshift space).
void add_multipoles(BispectrumTable& bispectrum, std::size_t c, const MeasurePlan& plan, const InputSpectra& spectra,
                    const TriangleGeometry& geometry, const BispectrumSums& sums) {
  const std::array<int, 3> legs = legs_of(plan.combinations[c]);
  add_bispectrum_multipoles(bispectrum, plan.triangles, plan.binning, geometry, plan.multipoles, sums.multipoles,
                            sums.multipole_sums[c], spectra, legs);
  add_bispectrum_multipole_variances(bispectrum, plan.multipoles, spectra, legs, plan.box * plan.box * plan.box);
}

}  // namespace

void assemble_measurement(Measurement& m, const std::vector<MeasureSource>& sources, const MeasurePlan& plan,
                          const InputSpectra& spectra, const TriangleGeometry& geometry, const BispectrumSums& sums) {
  m.box_size = plan.box;
  m.ngrid = plan.ngrid;
  m.shell_grid = plan.shell_n;
  m.dk = plan.binning.dk_f;
  m.kmin = plan.binning.lo(0) * plan.binning.kf();
  m.kmax = plan.binning.kmax();
  std::vector<InputSummary> inputs = summarise_inputs(m, sources, spectra);

  // Every spectrum by its letters (docs/conventions.md: Output file): P of each pair x <= y, B of each
  // combination (none without the bispectrum). One input's are "A"; several inputs' are written beside
  // the inputs.
  const auto letters_of_pair = [&](std::size_t x, std::size_t y) {
    return plan.several() ? inputs[x].letter + inputs[y].letter : inputs[x].letter;
  };
  for (std::size_t x = 0; x < plan.n_inputs; ++x)
    for (std::size_t y = x; y < plan.n_inputs; ++y)
      m.power_spectra.push_back({letters_of_pair(x, y), spectra.power[x][y]});
  for (std::size_t c = 0; c < plan.combinations.size(); ++c) {
    const std::string& letters = plan.combinations[c];
    m.bispectra.push_back({plan.several() ? letters : inputs.front().letter,
                           assemble_bispectrum(plan.triangles, plan.binning, geometry, sums.combinations[c], spectra,
                                               legs_of(letters))});
    if (!plan.multipoles.empty()) add_multipoles(m.bispectra.back().table, c, plan, spectra, geometry, sums);
  }
  if (!plan.multipoles.empty()) m.los = axis_name(plan.los_axis);
  m.bispectrum_measured = plan.bispectrum;
  if (plan.several()) m.inputs = std::move(inputs);
}

}  // namespace bispec
