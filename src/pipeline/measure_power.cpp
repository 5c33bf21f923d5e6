#include <cmath>
#include <sstream>
#include <string>

#include "bispec/core/error.hpp"
#include "bispec/core/format.hpp"
#include "bispec/estimate/multipole_variance.hpp"
#include "bispec/estimate/multipoles.hpp"
#include "bispec/estimate/power_spectrum.hpp"
#include "measure_stages.hpp"

namespace bispec {

namespace {

// Decides P_shot (docs/conventions.md: Estimators): none for a mesh or for particles still near a lattice under `auto`.
// Weighted particles: P_shot = V Σw²/(Σw)², and the constant of B_shot V² Σw³/(Σw)³.
ShotNoise choose_shot_noise(ShotNoiseMode mode, bool particles, bool lattice, const WeightSums& weights,
                            double volume) {
  ShotNoise shot;
  shot.poisson = mode == ShotNoiseMode::Poisson || (mode == ShotNoiseMode::Auto && particles && !lattice);
  if (shot.poisson) {
    if (!(weights.w > 0 && weights.w2 > 0)) throw Error("--shot-noise", "Poisson shot noise needs particles");
    shot.p_shot = weights.p_shot(volume);
    shot.b_shot_constant = weights.b_shot_constant(volume);
  }
  return shot;
}

// The log line of one input's shot noise (docs/conventions.md: Estimators): what is subtracted, why
// (the choice of --shot-noise, and for auto what decided it), and the formula with its numbers.
std::string shot_noise_line(const MeasureSource& s, const ShotNoise& shot, double volume, const std::string& which) {
  const std::string objects = s.catalog ? "objects" : "particles";
  std::string why;
  switch (s.params.shot_noise) {
    case ShotNoiseMode::Poisson:
      why = "--shot-noise poisson";
      break;
    case ShotNoiseMode::None:
      why = "--shot-noise none";
      break;
    case ShotNoiseMode::Auto:
      if (s.is_mesh)
        why = "auto: a mesh has no particles";
      else if (s.lattice)
        why = std::string("auto: ") +
              (s.particles.info.lattice_evolved ? "a PM run from lattice ICs (Header BispecLatticeEvolved = 1)"
                                                : "particles near a displaced lattice (Header BispecLatticeICs = 1)") +
              ", far less noisy than Poisson";
      else
        why = std::string("auto: ") +
              (s.catalog ? "objects of a catalogue" : "particles whose header has no lattice flag") +
              ", taken as a Poisson sample";
      break;
  }
  std::ostringstream line;
  line << "shot noise" << which << ": ";
  if (!shot.poisson) {
    line << "none subtracted (" << why << "): P_shot = 0, B_shot = 0";
    return line.str();
  }
  const double n = static_cast<double>(s.n_particles);
  const bool equal_weights = std::abs(s.weights.n_effective() - n) <= 1e-9 * n;
  line << "Poisson (" << why << "): ";
  if (equal_weights)
    line << "P_shot = V/N = " << short_number(volume, 6) << " / " << s.n_particles << " " << objects << " = "
         << short_number(shot.p_shot, 6) << " (Mpc/h)^3, B_shot = (P_k1 + P_k2 + P_k3) P_shot + P_shot^2";
  else
    line << "P_shot = V Sum w^2 / (Sum w)^2 = " << short_number(shot.p_shot, 6) << " (Mpc/h)^3 (" << s.n_particles
         << " " << objects << " weighing as " << short_number(s.weights.n_effective(), 6)
         << " equal ones), B_shot = (P_k1 + P_k2 + P_k3) P_shot + V^2 Sum w^3 / (Sum w)^3";
  return line.str();
}

// Each input's auto power against its own P_shot (docs/conventions.md: Estimators): a warning per
// input whose P_shot exceeds the measured power somewhere; the root attributes record input A's.
void warn_shot_noise_excess(const std::vector<MeasureSource>& sources, const InputSpectra& spectra,
                            const MeasurePlan& plan, Measurement& m, const Log& log) {
  for (std::size_t k = 0; k < plan.n_inputs; ++k) {
    const ShotNoise& shot = spectra.shot[k];
    const PowerSpectrumTable& power = spectra.power[k][k];
    const ShotNoiseExcess excess = shot_noise_excess(power, shot.p_shot);
    if (excess.bins > 0) {
      std::ostringstream warning;
      warning << plan.input_label(k, "input ", ": ");
      warning << "P_shot = " << short_number(shot.p_shot, 4) << " (Mpc/h)^3 exceeds the measured power in "
              << excess.bins << " of " << power.size() << " P bins, from k = " << short_number(excess.first_k, 4)
              << " h/Mpc: ";
      if (sources[k].catalog)
        // Haloes are sub-Poisson on small scales for a physical reason; the Poisson term stays right.
        warning << "these objects are less noisy than a Poisson sample there, as haloes are (halo exclusion: "
                   "haloes do not overlap, so pairs closer than their size are missing and the small-scale "
                   "noise falls below 1/n); the Poisson subtraction is kept, as is usual for haloes "
                   "(docs/conventions.md: Estimators)";
      else
        warning << "these particles are less noisy than a Poisson sample (a displaced or evolved lattice?); "
                   "consider --shot-noise"
                << (k > 0 ? std::to_string(k + 1) : std::string()) << " none (docs/conventions.md: Estimators)";
      log.warning(warning.str());
      if (k == 0) m.shot_noise_warning = warning.str();
    }
    if (k == 0) m.shot_noise_exceeds_power = excess.bins;
  }
}

}  // namespace

InputSpectra power_spectra(const std::vector<MeasureSource>& sources, const DensityFields& fields,
                           const MeasurePlan& plan, Measurement& m, const Log& log, MPI_Comm comm) {
  const double volume = plan.box * plan.box * plan.box;
  InputSpectra spectra;
  for (std::size_t k = 0; k < sources.size(); ++k) {
    const MeasureSource& s = sources[k];
    spectra.shot.push_back(choose_shot_noise(s.params.shot_noise, !s.is_mesh, s.lattice, s.weights, volume));
    spectra.tracer.push_back(s.tracer);
    log.info(shot_noise_line(s, spectra.shot.back(), volume, plan.input_label(k, " of input ")));
  }

  // P_xy of every pair of inputs x <= y (P_xx alone for one input).
  StageTimer power_timer(log, comm, plan.several() ? "power spectra" : "power spectrum");
  const std::size_t n_inputs = plan.n_inputs;
  spectra.power.assign(n_inputs, std::vector<PowerSpectrumTable>(n_inputs));
  for (std::size_t x = 0; x < n_inputs; ++x)
    for (std::size_t y = x; y < n_inputs; ++y) {
      spectra.power[x][y] = measure_cross_power(fields.of(x), fields.of(y), plan.binning,
                                                spectra.pair_shot(static_cast<int>(x), static_cast<int>(y)), comm);
      spectra.power[y][x] = spectra.power[x][y];
    }

  // The power multipoles of every pair on the full mesh, up to its own limit, before the modes are
  // reduced to the shell grid (docs/conventions.md: Redshift space); the variances of a pair need
  // the multipoles of both inputs' auto-power.
  if (!plan.multipoles.empty()) {
    for (std::size_t x = 0; x < n_inputs; ++x)
      for (std::size_t y = x; y < n_inputs; ++y)
        add_power_multipoles(spectra.power[x][y], fields.of(x), fields.of(y), plan.binning,
                             spectra.pair_shot(static_cast<int>(x), static_cast<int>(y)), plan.los_axis,
                             plan.multipoles, comm);
    for (std::size_t x = 0; x < n_inputs; ++x)
      for (std::size_t y = x; y < n_inputs; ++y) {
        const int ix = static_cast<int>(x), iy = static_cast<int>(y);
        add_power_multipole_variances(spectra.power[x][y], spectra.power[x][x], spectra.power[y][y], plan.multipoles,
                                      {spectra.pair_shot(ix, ix), spectra.pair_shot(iy, iy), spectra.pair_shot(ix, iy)});
      }
    for (std::size_t x = 0; x < n_inputs; ++x)
      for (std::size_t y = x + 1; y < n_inputs; ++y) spectra.power[y][x] = spectra.power[x][y];
  }
  power_timer.done();
  warn_shot_noise_excess(sources, spectra, plan, m, log);
  return spectra;
}

}  // namespace bispec
