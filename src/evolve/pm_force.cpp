#include "bispec/evolve/pm_force.hpp"

#include <fftw3.h>
#include <omp.h>

#include <algorithm>
#include <cmath>
#include <complex>
#include <cstring>

#include "bispec/assign/ghost_slab.hpp"
#include "bispec/assign/mas_kernel.hpp"
#include "bispec/assign/mass_assignment.hpp"
#include "bispec/core/error.hpp"

namespace bispec {

namespace {


// One axis's CIC weights at u = x/H: nodes base and base + 1 (wrapped), as the deposit computes them.
struct CicAxis {
  std::ptrdiff_t lo = 0, hi = 0;
  double w_lo = 1, w_hi = 0;
};

// `shift` (cells, in [0, 1)) moves the stencil up; lo is then base + step, unwrapped in x (the caller
// finds it among the ghost planes), wrapped in y and z.
inline CicAxis cic_axis(double u, double shift, std::ptrdiff_t n, bool wrap) {
  CicAxis a;
  double t = 0;
  split_grid_coordinate(u, n, a.lo, t);
  t += shift;
  if (t >= 1) {
    t -= 1;
    a.lo += 1;
  }
  if (wrap && a.lo >= n) a.lo -= n;
  a.hi = wrap && a.lo + 1 == n ? 0 : a.lo + 1;
  a.w_lo = 1 - t;
  a.w_hi = t;
  return a;
}

// Two neighbouring mesh values (z and z + 1) as one pair of SSE2 lanes; each lane's arithmetic is
// the scalar code's, operation for operation.
typedef double Pair __attribute__((vector_size(16)));
inline Pair load_pair(const double* at) {
  Pair v;
  std::memcpy(&v, at, sizeof v);
  return v;
}

// i in [−n, 2n) wrapped into [0, n).
inline std::ptrdiff_t wrap_index(std::ptrdiff_t i, std::ptrdiff_t n) {
  return i < 0 ? i + n : (i >= n ? i - n : i);
}

}  // namespace

PmForce::PmForce(int mesh, double box, double omega_m, MPI_Comm comm, const PmKernel& kernel)
    : comm_(comm),
      box_(box),
      omega_m_(omega_m),
      kernel_(kernel),
      influence_(mesh, kernel),
      layout_(make_transposed_slab_layout(mesh, comm)),
      owners_(plane_owners(layout_, comm)),
      delta_(layout_),
      fft_(delta_, comm, FFTW_ESTIMATE) {
  if (mesh < 4) throw Error("PM force", "the finite-difference gradient needs a mesh of at least 4 per side");
  if (!(kernel.mesh_shift >= 0 && kernel.mesh_shift < 1)) throw Error("PM force", "the mesh shift must be in [0, 1)");
  if (kernel.follow_lattice && (kernel.potential == PmPotential::Optimal || kernel.gradient == PmGradient::Spectral))
    throw Error("PM force", "a kernel that follows the lattice needs a finite-difference gradient and a closed-form G");
  if (kernel.potential == PmPotential::Optimal) {
    // The H&E sum costs 125 terms a mode: once, for this rank's modes.
    const TransposedModesLayout& t = fft_.modes_layout();
    influence_table_.resize(static_cast<std::size_t>(t.local_n1 * t.n * t.nz_complex()));
    for (std::ptrdiff_t yl = 0; yl < t.local_n1; ++yl)
      for (std::ptrdiff_t x = 0; x < t.n; ++x)
        for (std::ptrdiff_t kz = 0; kz < t.nz_complex(); ++kz)
          influence_table_[t.complex_index(yl, x, kz)] =
              influence_(signed_mode(x, t.n), signed_mode(t.local_1_start + yl, t.n), kz);
  }
}

double PmForce::mesh_bytes(const SlabLayout& widest) {
  const double plane = 8.0 * static_cast<double>(widest.n * widest.nz_padded());
  return 8.0 * static_cast<double>(widest.real_alloc()) + 6 * plane;
}

void PmForce::potential_modes() {
  // ψ_k = G(k) (3/2) Ωm δ_k = −φ_k in place (evolve/influence_function.hpp; docs/conventions.md:
  // Evolution); G is 0 at k = 0, which carries no force.
  const std::ptrdiff_t n = layout_.n;
  const double h = box_ / static_cast<double>(n);
  const double source = 1.5 * omega_m_ * h * h / std::pow(static_cast<double>(n), 3);  // G is in units of H²
  std::complex<double>* modes = delta_.modes();
  const TransposedModesLayout& t = fft_.modes_layout();  // ky slabs, [ky][kx][kz]
  const bool tabulated = !influence_table_.empty();
#pragma omp parallel for schedule(static)
  for (std::ptrdiff_t yl = 0; yl < t.local_n1; ++yl) {
    const std::ptrdiff_t ny = signed_mode(t.local_1_start + yl, n);
    for (std::ptrdiff_t x = 0; x < n; ++x) {
      const std::ptrdiff_t nx = signed_mode(x, n);
      for (std::ptrdiff_t kz = 0; kz < t.nz_complex(); ++kz) {
        const std::size_t at = t.complex_index(yl, x, kz);
        modes[at] *= source * (tabulated ? influence_table_[at] : influence_(nx, ny, kz));
      }
    }
  }
}

void PmForce::compute(const ParticleSet& particles, std::vector<double>& acc) {
  double t = MPI_Wtime();
  const auto lap = [&t](double& into) {
    const double now = MPI_Wtime();
    into += now - t;
    t = now;
  };
  if (kernel_.follow_lattice) {
    lattice_weight_ = std::pow(lattice_coherence(particles, box_, comm_), 3);
    influence_.set_lattice_weight(lattice_weight_);
  }
  // δ_k (docs/conventions.md: Units and Fourier convention) of the CIC deposit, the mesh shifted
  // against the particles' frame (docs/conventions.md: Evolution).
  const double total =
      assign_mass(particles, box_, MassAssignment::CIC, kernel_.mesh_shift, delta_, owners_, comm_);
  to_density_contrast(delta_, total);
  lap(times_.deposit);
  fft_.forward(delta_);
  lap(times_.forward_fft);
  potential_modes();
  lap(times_.potential);
  acc.resize(3 * particles.size());
  if (kernel_.gradient != PmGradient::Spectral) {
    fft_.inverse(delta_);  // ψ(x) = Σ_k ψ_k e^{ik·x}
    lap(times_.inverse_fft);
    interpolate(particles, acc, 0, 3);
    return;
  }
  // The spectral gradient: F_d,k = i k_d ψ_k (zero on the Nyquist plane of axis d), one inverse
  // transform per axis.
  const TransposedModesLayout& tl = fft_.modes_layout();
  const std::size_t count = static_cast<std::size_t>(tl.local_n1 * tl.n * tl.nz_complex());
  std::complex<double>* modes = delta_.modes();
  const std::vector<std::complex<double>> psi(modes, modes + count);
  const std::ptrdiff_t n = layout_.n;
  const double inv_h = static_cast<double>(n) / box_;
  for (int d = 0; d < 3; ++d) {
#pragma omp parallel for schedule(static)
    for (std::ptrdiff_t yl = 0; yl < tl.local_n1; ++yl)
      for (std::ptrdiff_t x = 0; x < n; ++x)
        for (std::ptrdiff_t kz = 0; kz < tl.nz_complex(); ++kz) {
          const std::ptrdiff_t axis_mode = d == 0 ? x : d == 1 ? tl.local_1_start + yl : kz;
          const std::size_t at = tl.complex_index(yl, x, kz);
          modes[at] = psi[at] * std::complex<double>(0, inv_h * gradient_kernel(PmGradient::Spectral, axis_mode, n));
        }
    fft_.inverse(delta_);
    lap(times_.inverse_fft);
    interpolate(particles, acc, d, d + 1);
  }
}

void PmForce::interpolate(const ParticleSet& particles, std::vector<double>& acc, int first, int last) {
  double t = MPI_Wtime();
  const auto lap = [&t](double& into) {
    const double now = MPI_Wtime();
    into += now - t;
    t = now;
  };
  const SlabLayout& l = layout_;
  const std::ptrdiff_t n = l.n;
  const double h = box_ / static_cast<double>(n);
  // A finite-difference gradient is taken in real space: the stencil
  // [8 (ψ(x+H) − ψ(x−H)) − (ψ(x+2H) − ψ(x−2H))] / (12 H) along an axis multiplies ψ_k by exactly
  // i [8 sin(kH) − sin(2kH)] / (6H), and [ψ(x+H) − ψ(x−H)] / (2H) by i sin(kH) / H, a blend of the
  // two by the blend (gradient_kernel, gradient_stencil), so one inverse transform of ψ gives the same force as three of i D ψ_k, to
  // rounding. The force is taken at the eight CIC nodes of each particle (the owned planes and the one
  // above), so ψ is needed on two planes below and four above.
  const bool spectral = kernel_.gradient == PmGradient::Spectral;
  const GradientStencil stencil = gradient_stencil(kernel_, lattice_weight_);
  const double near = stencil.near / h, far = stencil.far / h;
  const Pair near2 = {near, near}, far2 = {far, far};
  GhostSlab potential(delta_, 2, 4, owners_, comm_);
  potential.fill_ghosts();
  lap(times_.ghosts);

  const std::size_t count = particles.size();
  const double inv_h = 1.0 / h;
  const double shift = kernel_.mesh_shift;
  const std::ptrdiff_t stride = potential.row_stride();
  const std::ptrdiff_t planes = potential.extended_planes();
  const std::ptrdiff_t first_extended = potential.left() - l.local_0_start;
  const double* pos = particles.pos.data();
  long long misplaced = 0;
#pragma omp parallel for schedule(static) reduction(+ : misplaced)
  for (std::size_t i = 0; i < count; ++i) {
    const CicAxis ax = cic_axis(pos[3 * i] * inv_h, shift, n, false),
                  ay = cic_axis(pos[3 * i + 1] * inv_h, shift, n, true),
                  az = cic_axis(pos[3 * i + 2] * inv_h, shift, n, true);
    const std::ptrdiff_t ex = ax.lo + first_extended;  // the lower node's plane among ψ's planes
    if (ex < 2 || ex + 3 >= planes) {
      ++misplaced;
      continue;
    }
    // Planes, rows and columns lo − 2 … lo + 3 (rows and columns wrapped by a compare, not an
    // integer division): the nodes lo, lo + 1 and the stencil's reach.
    const double* plane[6];
    std::ptrdiff_t row[6], col[6];
    for (int k = 0; k < 6; ++k) {
      plane[k] = potential.plane(ex + k - 2);
      row[k] = wrap_index(ay.lo + k - 2, n) * stride;
      col[k] = wrap_index(az.lo + k - 2, n);
    }
    if (!spectral && az.lo >= 2 && az.lo + 3 < n) {
      // Columns lo − 2 … lo + 3 unwrapped (all but 5 of every n): the nodes c = 0 and 1 are
      // neighbours in memory and are taken as the two lanes of a pair, with the same operations, in
      // the same order, as the general path below, so the force is the same to the bit (in the default
      // build; one with -march=native may fuse multiplies and adds differently in the two paths).
      const std::ptrdiff_t z = az.lo;
      Pair g[2][2][3];
      for (int a = 0; a < 2; ++a)
        for (int b = 0; b < 2; ++b) {
          const double* at = plane[2 + a];
          const std::ptrdiff_t r = row[2 + b] + z;
          g[a][b][0] = near2 * (load_pair(plane[3 + a] + r) - load_pair(plane[1 + a] + r)) -
                       far2 * (load_pair(plane[4 + a] + r) - load_pair(plane[a] + r));
          g[a][b][1] = near2 * (load_pair(at + row[3 + b] + z) - load_pair(at + row[1 + b] + z)) -
                       far2 * (load_pair(at + row[4 + b] + z) - load_pair(at + row[b] + z));
          g[a][b][2] = near2 * (load_pair(at + r + 1) - load_pair(at + r - 1)) -
                       far2 * (load_pair(at + r + 2) - load_pair(at + r - 2));
        }
      const Pair wz = {az.w_lo, az.w_hi};
      for (int d = 0; d < 3; ++d) {
        const auto along_z = [&](int a, int b) {
          const Pair p = wz * g[a][b][d];
          return p[0] + p[1];
        };
        const auto bilinear = [&](int a) { return ay.w_lo * along_z(a, 0) + ay.w_hi * along_z(a, 1); };
        acc[3 * i + static_cast<std::size_t>(d)] = ax.w_lo * bilinear(0) + ax.w_hi * bilinear(1);
      }
      continue;
    }
    // The force at node (lo_x + a, lo_y + b, lo_z + c): the stencil on ψ, or the mesh's F_first.
    const auto node_force = [&](int a, int b, int c, double out[3]) {
      const double* at = plane[2 + a];
      const std::ptrdiff_t r = row[2 + b], z = col[2 + c];
      if (spectral) {
        out[first] = at[r + z];
        return;
      }
      out[0] =
          near * (plane[3 + a][r + z] - plane[1 + a][r + z]) - far * (plane[4 + a][r + z] - plane[a][r + z]);
      out[1] = near * (at[row[3 + b] + z] - at[row[1 + b] + z]) - far * (at[row[4 + b] + z] - at[row[b] + z]);
      out[2] = near * (at[r + col[3 + c]] - at[r + col[1 + c]]) - far * (at[r + col[4 + c]] - at[r + col[c]]);
    };
    double f[2][2][2][3] = {};
    for (int a = 0; a < 2; ++a)
      for (int b = 0; b < 2; ++b)
        for (int c = 0; c < 2; ++c) node_force(a, b, c, f[a][b][c]);
    // CIC interpolation, the deposit's own kernel (momentum is conserved: no self-force).
    for (int d = first; d < last; ++d) {
      const auto bilinear = [&](int a) {
        return ay.w_lo * (az.w_lo * f[a][0][0][d] + az.w_hi * f[a][0][1][d]) +
               ay.w_hi * (az.w_lo * f[a][1][0][d] + az.w_hi * f[a][1][1][d]);
      };
      acc[3 * i + static_cast<std::size_t>(d)] = ax.w_lo * bilinear(0) + ax.w_hi * bilinear(1);
    }
  }
  long long any = misplaced;
  MPI_Allreduce(MPI_IN_PLACE, &any, 1, MPI_LONG_LONG, MPI_SUM, comm_);
  if (any > 0)
    throw Error("PM force", std::to_string(any) + " particle(s) are not on the rank owning their mesh plane");
  lap(times_.interpolation);
}

double lattice_coherence(const ParticleSet& particles, double box, MPI_Comm comm) {
  unsigned long long local = particles.size(), total = 0;
  MPI_Allreduce(&local, &total, 1, MPI_UNSIGNED_LONG_LONG, MPI_SUM, comm);
  const auto side = static_cast<unsigned long long>(std::llround(std::cbrt(static_cast<double>(total))));
  if (total == 0 || side * side * side != total) return 0;
  const double q = 2 * M_PI * static_cast<double>(side) / box;  // the first reciprocal vector, 2π/ℓ
  const std::size_t stride = std::max<std::size_t>(1, particles.size() >> 16);
  // [0, 3): Σ cos, [3, 6): Σ sin, [6]: particles summed.
  double sums[7] = {};
  const double* pos = particles.pos.data();
  for (std::size_t i = 0; i < particles.size(); i += stride) {
    for (int d = 0; d < 3; ++d) {
      const double phase = q * pos[3 * i + static_cast<std::size_t>(d)];
      sums[d] += std::cos(phase);
      sums[3 + d] += std::sin(phase);
    }
    sums[6] += 1;
  }
  MPI_Allreduce(MPI_IN_PLACE, sums, 7, MPI_DOUBLE, MPI_SUM, comm);
  double f = 0;
  for (int d = 0; d < 3; ++d) f += std::hypot(sums[d], sums[3 + d]) / sums[6];
  return std::min(1.0, f / 3);
}

}  // namespace bispec
