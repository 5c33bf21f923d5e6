// The PM force on a displaced lattice against the fluid limit (docs/evolve.md: "The PM force"):
// an Np³ lattice on an M³ mesh (M = r Np, r = 1, 2, 3), every particle displaced by a small plane
// wave ψ = A ê sin(k·q) with ê = k/|k|, k along an axis (1,0,0), a face diagonal (1,1,0), a body
// diagonal (1,1,1) or (2,1,0); the measured force is fitted as F·ψ / (ψ·ψ) over all particles and
// divided by the fluid limit's (3/2) Ωm (δ = −∇·ψ, ∇²φ = (3/2) Ωm δ, F = −∇φ = (3/2) Ωm ψ). The ratio
// depends only on kH, r, the direction and the kernel, so each kH is made on the smallest mesh
// (M a multiple of 6) that puts an integer number of waves in the box near it.
//
// Usage: mpirun -np R bispec_pm_force_error [--kernel NAME]... [--ratios 1,2,3] [--kh 0.05,0.1,...]
//   NAME: chosen (`bispec evolve`'s kernel), fastpm (FastPM's), previous (the kernel before this
//   comparison: 4-pt gradient, 1/k², one window, shift 0.5), or a spec "grad:pot:windows:tau:shift" with grad 2pt|4pt|spectral and
//   pot exact|7pt|optimal, e.g. "4pt:exact:0:0:0". Prints one Markdown table per kernel.
#include <mpi.h>

#include <cmath>
#include <cstdio>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "bispec/distribute/slab_exchange.hpp"
#include "bispec/evolve/pm_force.hpp"

namespace {

using bispec::PmGradient;
using bispec::PmKernel;
using bispec::PmPotential;

std::vector<std::string> split(const std::string& text, char by) {
  std::vector<std::string> out;
  std::stringstream in(text);
  std::string item;
  while (std::getline(in, item, by)) out.push_back(item);
  return out;
}


// The force ratio for one wave: n waves along `dir` in a box of M cells, lattice spacing r cells.
double force_ratio(const PmKernel& kernel, int mesh, int r, const int dir[3], int n, MPI_Comm comm) {
  int rank = 0, size = 1;
  MPI_Comm_rank(comm, &rank);
  MPI_Comm_size(comm, &size);
  const int np = mesh / r;
  const double box = mesh, omega_m = 0.3;  // H = 1
  const double norm = std::sqrt(double(dir[0] * dir[0] + dir[1] * dir[1] + dir[2] * dir[2]));
  const double e[3] = {dir[0] / norm, dir[1] / norm, dir[2] / norm};
  const double k[3] = {2 * M_PI * n * dir[0] / box, 2 * M_PI * n * dir[1] / box, 2 * M_PI * n * dir[2] / box};
  const double amplitude = 1e-3 * r;
  bispec::ParticleSet p;
  for (int ix = rank; ix < np; ix += size)
    for (int iy = 0; iy < np; ++iy)
      for (int iz = 0; iz < np; ++iz) {
        const double q[3] = {double(ix * r), double(iy * r), double(iz * r)};
        const double s = amplitude * std::sin(k[0] * q[0] + k[1] * q[1] + k[2] * q[2]);
        for (int d = 0; d < 3; ++d) p.pos.push_back(std::fmod(q[d] + s * e[d] + box, box));
        p.vel.insert(p.vel.end(), {0.0, 0.0, 0.0});
        p.id.push_back(static_cast<std::uint64_t>((ix * np + iy) * np + iz));
      }
  bispec::PmForce force(mesh, box, omega_m, comm, kernel);
  p = bispec::exchange_to_slab_owners(std::move(p), force.owners(), box, comm);
  std::vector<double> acc;
  force.compute(p, acc);
  double sums[2] = {0, 0};
  for (std::size_t i = 0; i < p.size(); ++i) {
    const std::uint64_t site = p.id[i];
    const double q[3] = {double(site / (std::uint64_t(np) * np) * r), double((site / np) % np * r),
                         double(site % np * r)};
    const double s = amplitude * std::sin(k[0] * q[0] + k[1] * q[1] + k[2] * q[2]);
    for (int d = 0; d < 3; ++d) {
      sums[0] += acc[3 * i + d] * s * e[d];
      sums[1] += s * s * e[d] * e[d];
    }
  }
  MPI_Allreduce(MPI_IN_PLACE, sums, 2, MPI_DOUBLE, MPI_SUM, comm);
  return sums[0] / sums[1] / (1.5 * omega_m);
}

}  // namespace

int main(int argc, char** argv) {
  MPI_Init(&argc, &argv);
  int rank = 0;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  std::vector<std::string> kernels;
  std::vector<int> ratios = {1, 2, 3};
  std::vector<double> targets = {0.05, 0.1, 0.15, 0.2, 0.25, 0.3, 0.4, 0.5, 0.6, 0.7, 0.8, 1.0};
  int max_mesh = 240;
  try {
    for (int i = 1; i < argc; ++i) {
      const std::string a = argv[i];
      const auto next = [&]() -> std::string {
        if (i + 1 >= argc) throw std::runtime_error(a + " needs a value");
        return argv[++i];
      };
      if (a == "--kernel")
        kernels.push_back(next());
      else if (a == "--ratios") {
        ratios.clear();
        for (const auto& s : split(next(), ',')) ratios.push_back(std::stoi(s));
      } else if (a == "--kh") {
        targets.clear();
        for (const auto& s : split(next(), ',')) targets.push_back(std::stod(s));
      } else if (a == "--max-mesh")
        max_mesh = std::stoi(next());
      else
        throw std::runtime_error("unknown option " + a);
    }
    if (kernels.empty()) kernels = {"chosen"};
    const int dirs[4][3] = {{1, 0, 0}, {1, 1, 0}, {1, 1, 1}, {2, 1, 0}};
    for (const std::string& name : kernels) {
      const PmKernel kernel = bispec::pm_kernel_from_spec(name);
      if (rank == 0) {
        std::printf("\n%s (%s): F / F_fluid\n\n| r = M/Np | direction |", name.c_str(), kernel.label().c_str());
        for (const double t : targets) std::printf(" %g |", t);
        std::printf("\n|---|---|");
        for (std::size_t j = 0; j < targets.size(); ++j) std::printf("---|");
        std::printf("\n");
      }
      for (const int r : ratios)
        for (const auto& dir : dirs) {
          const double len = std::sqrt(double(dir[0] * dir[0] + dir[1] * dir[1] + dir[2] * dir[2]));
          std::string row;
          for (const double target : targets) {
            // The mesh (a multiple of 6, at most max_mesh) and wave count whose kH is nearest the target.
            int best_m = 0, best_n = 0;
            double best = 1e9;
            for (int m = 24; m <= max_mesh; m += 6) {
              const int n = std::max(1, int(std::lround(target * m / (2 * M_PI * len))));
              const double kh = 2 * M_PI * n * len / m;
              if (std::abs(kh / target - 1) < best - 0.005) {  // prefer the smaller mesh within 0.5%
                best = std::abs(kh / target - 1);
                best_m = m;
                best_n = n;
              }
            }
            const double kh = 2 * M_PI * best_n * len / best_m;
            const double ratio = force_ratio(kernel, best_m, r, dir, best_n, MPI_COMM_WORLD);
            char cell[64];
            std::snprintf(cell, sizeof cell, " %.4f%s |", ratio, std::abs(kh / target - 1) > 0.01 ? "*" : "");
            row += cell;
          }
          if (rank == 0)
            std::printf("| %d | (%d,%d,%d) |%s\n", r, dir[0], dir[1], dir[2], row.c_str()), std::fflush(stdout);
        }
    }
  } catch (const std::exception& e) {
    if (rank == 0) std::fprintf(stderr, "bispec_pm_force_error: %s\n", e.what());
    MPI_Abort(MPI_COMM_WORLD, 2);
  }
  MPI_Finalize();
  return 0;
}
