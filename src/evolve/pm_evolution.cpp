#include "bispec/evolve/pm_evolution.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>

#include "bispec/core/collective.hpp"
#include "bispec/core/error.hpp"
#include "bispec/core/format.hpp"
#include "bispec/distribute/slab_exchange.hpp"
#include "bispec/evolve/fastpm_steps.hpp"
#include "bispec/evolve/pm_force.hpp"
#include "bispec/ics/lpt.hpp"

namespace bispec {

namespace {

std::string gigabytes(double bytes) {
  char text[32];
  std::snprintf(text, sizeof text, bytes < 1e7 ? "%.3g GB" : "%.2f GB", bytes / 1e9);
  return text;
}

// Velocities as Gadget's u = a^{1/2} dx/dt in km/s from the momenta p = a² dx/dt (docs/conventions.md:
// Evolution).
std::vector<float> gadget_velocities(const std::vector<double>& p, double a) {
  std::vector<float> u(p.size());
  const double scale = kVelocityUnit / std::pow(a, 1.5);
  for (std::size_t i = 0; i < p.size(); ++i) u[i] = static_cast<float>(p[i] * scale);
  return u;
}

}  // namespace

double evolve_memory_bytes(std::size_t local_particles, const SlabLayout& widest) {
  const double per_particle = 80.0 + 56.0;
  const double plane = 8.0 * static_cast<double>(widest.n * widest.nz_padded());
  return per_particle * static_cast<double>(with_exchange_slack(local_particles)) +
         PmForce::mesh_bytes(widest) + 4 * plane;
}

void evolve_particles(ParticleSet& particles, const PmRun& run, const Log& log, MPI_Comm comm,
                      const std::function<void(double z, const ParticleSet& particles,
                                               const std::vector<float>& u)>& on_output) {
  const Log quiet_log(comm, true);
  const Log& step_log = run.progress ? log : quiet_log;
  std::vector<double> a_out;
  for (const double z : run.z_out) {
    if (!(z < run.z_start))
      throw Error("--redshifts", "z = " + redshift_label(z) + " is not below the initial redshift " +
                                     short_number(run.z_start, 6));
    a_out.push_back(1.0 / (1.0 + z));
  }
  const double a_start = 1.0 / (1.0 + run.z_start);
  const std::vector<double> a = step_scale_factors(a_start, a_out, run.steps, run.spacing);
  const FastPmGrowth growth(run.cosmology);

  // Memory, predicted from the busiest rank's share (the exchange keeps shares near-equal for a
  // near-uniform distribution; the largest PM slab) before the PM meshes are allocated.
  {
    const SlabLayout layout = make_slab_layout(run.pm_grid, comm);
    unsigned long long most[2] = {particles.size(), static_cast<unsigned long long>(layout.local_n0)};
    MPI_Allreduce(MPI_IN_PLACE, most, 2, MPI_UNSIGNED_LONG_LONG, MPI_MAX, comm);
    SlabLayout widest = layout;
    widest.local_n0 = static_cast<std::ptrdiff_t>(most[1]);
    widest.alloc_complex = widest.local_n0 * widest.n * widest.nz_complex();
    const double need = evolve_memory_bytes(static_cast<std::size_t>(most[0]), widest);
    log.info("memory estimate per rank: " + gigabytes(need) + " (particles " +
             gigabytes(need - PmForce::mesh_bytes(widest)) + ", PM meshes " + std::to_string(run.pm_grid) +
             "^3 " + gigabytes(PmForce::mesh_bytes(widest)) + ")");
    if (run.memory_budget_gb > 0 && need > run.memory_budget_gb * 1e9)
      throw Error("--memory-budget", gigabytes(run.memory_budget_gb * 1e9) + " per rank is below the " +
                                         gigabytes(need) +
                                         " the PM run needs; use more ranks or a smaller --pm-grid");
  }

  PmForce force(run.pm_grid, run.box, run.cosmology.omega_m, comm, run.kernel);
  // Where the rest of a step's time goes, timed as the force times its parts (rank 0's wall seconds,
  // the initial exchange and force included); `other` is what the parts leave of the whole.
  struct {
    double kick_drift = 0, exchange = 0, kick = 0, output = 0;
  } outside;
  const double t_begin = MPI_Wtime();
  double t = t_begin;
  const auto lap = [&t](double& into) {
    const double now = MPI_Wtime();
    into += now - t;
    t = now;
  };
  double in_force = 0;  // the force's own time, skipped by the laps
  const auto compute_force = [&](std::vector<double>& into) {
    force.compute(particles, into);
    const double now = MPI_Wtime();
    in_force += now - t;
    t = now;
  };
  particles = exchange_to_slab_owners(std::move(particles), force.owners(), run.box, comm);
  lap(outside.exchange);
  // u (km/s) → p = a^{3/2} u / 100 (docs/conventions.md: Evolution).
  {
    const double scale = std::pow(a_start, 1.5) / kVelocityUnit;
    for (double& v : particles.vel) v *= scale;
  }
  std::vector<double> acc;
  t = MPI_Wtime();  // the momentum conversion above is left to `other`
  compute_force(acc);

  const int steps = static_cast<int>(a.size()) - 1;
  const double t0 = MPI_Wtime();
  double writing = 0;  // time spent in on_output, left out of the seconds per step
  std::size_t next_output = 0;
  std::vector<std::pair<double, double>> outputs;  // (a, z as requested), increasing a
  for (std::size_t i = 0; i < a_out.size(); ++i) outputs.emplace_back(a_out[i], run.z_out[i]);
  std::sort(outputs.begin(), outputs.end());
  for (int s = 0; s < steps; ++s) {
    const double a0 = a[static_cast<std::size_t>(s)], a1 = a[static_cast<std::size_t>(s) + 1];
    const double ah = half_step(a0, a1);
    // Kick a0 → ah with F(a0), drift a0 → a1 with p(ah), kick ah → a1 with F(a1) (FastPM §2.3), with
    // ah = √(a0 a1) (docs/conventions.md: Evolution).
    const double kick1 = growth.kick_factor(a0, ah, a0), drift = growth.drift_factor(a0, a1, ah);
    const std::size_t n3 = particles.pos.size();
    double* pos = particles.pos.data();
    double* p = particles.vel.data();
#pragma omp parallel for schedule(static)
    for (std::size_t i = 0; i < n3; ++i) {
      p[i] += kick1 * acc[i];
      pos[i] = wrap_into_box(pos[i] + drift * p[i], run.box);
    }
    lap(outside.kick_drift);
    particles = exchange_to_slab_owners(std::move(particles), force.owners(), run.box, comm);
    lap(outside.exchange);
    compute_force(acc);
    const double kick2 = growth.kick_factor(ah, a1, a1);
    p = particles.vel.data();
#pragma omp parallel for schedule(static)
    for (std::size_t i = 0; i < particles.pos.size(); ++i) p[i] += kick2 * acc[i];
    lap(outside.kick);

    const double elapsed = MPI_Wtime() - t0 - writing;
    const double per_step = elapsed / (s + 1);
    std::ostringstream line;
    line << "step " << s + 1 << "/" << steps << ": a = " << short_number(a1, 4)
         << " (z = " << short_number(1 / a1 - 1, 4) << "), " << short_number(per_step, 3) << " s/step, about "
         << short_number(per_step * (steps - s - 1), 3) << " s left";
    if (force.kernel().follow_lattice) line << ", lattice weight " << short_number(force.lattice_weight(), 3);
    step_log.info(line.str());
    const double t_output = MPI_Wtime();
    while (next_output < outputs.size() && outputs[next_output].first == a1) {
      on_output(outputs[next_output].second, particles, gadget_velocities(particles.vel, a1));
      ++next_output;
    }
    writing += MPI_Wtime() - t_output;
    t = t_output;
    lap(outside.output);
  }
  const double whole = MPI_Wtime() - t_begin;
  // Where the force's time went (rank 0's wall seconds, the initial force included).
  const PmForceTimes& f = force.times();
  std::ostringstream parts;
  parts << "PM force " << short_number(f.total(), 3) << " s in " << steps + 1 << " calls: deposit "
        << short_number(f.deposit, 3) << " s, forward FFT " << short_number(f.forward_fft, 3)
        << " s, potential " << short_number(f.potential, 3) << " s, inverse FFT "
        << short_number(f.inverse_fft, 3) << " s, ghosts " << short_number(f.ghosts, 3)
        << " s, gradient and interpolation " << short_number(f.interpolation, 3) << " s";
  step_log.info(parts.str());
  const double other =
      whole - in_force - outside.kick_drift - outside.exchange - outside.kick - outside.output;
  std::ostringstream step_parts;
  step_parts << "PM steps " << short_number(whole, 3) << " s: force " << short_number(in_force, 3)
             << " s, kick and drift " << short_number(outside.kick_drift, 3) << " s, exchange "
             << short_number(outside.exchange, 3) << " s in " << steps + 1 << " calls, second kick "
             << short_number(outside.kick, 3) << " s, output " << short_number(outside.output, 3)
             << " s, other " << short_number(other, 3) << " s";
  step_log.info(step_parts.str());
}

}  // namespace bispec
