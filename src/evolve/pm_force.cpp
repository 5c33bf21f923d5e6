#include "bispec/evolve/pm_force.hpp"

#include <fftw3.h>
#include <omp.h>

#include <cmath>
#include <complex>

#include "bispec/assign/ghost_slab.hpp"
#include "bispec/assign/mas_kernel.hpp"
#include "bispec/assign/mass_assignment.hpp"
#include "bispec/core/error.hpp"

namespace bispec {

namespace {

constexpr double kTwoPi = 6.283185307179586476925;
constexpr double kMeshShift = 0.5;  // cells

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

// i in [−n, 2n) wrapped into [0, n).
inline std::ptrdiff_t wrap_index(std::ptrdiff_t i, std::ptrdiff_t n) {
  return i < 0 ? i + n : (i >= n ? i - n : i);
}

}  // namespace

double fd_gradient_kernel(std::ptrdiff_t n, std::ptrdiff_t m) {
  const double w = kTwoPi * static_cast<double>(n) / static_cast<double>(m);
  return (8 * std::sin(w) - std::sin(2 * w)) / 6;
}

PmForce::PmForce(int mesh, double box, double omega_m, MPI_Comm comm)
    : comm_(comm),
      box_(box),
      omega_m_(omega_m),
      layout_(make_transposed_slab_layout(mesh, comm)),
      owners_(plane_owners(layout_, comm)),
      delta_(layout_),
      fft_(delta_, comm, FFTW_ESTIMATE) {
  if (mesh < 4) throw Error("PM force", "the four-point gradient needs a mesh of at least 4 per side");
}

double PmForce::mesh_bytes(const SlabLayout& widest) {
  const double plane = 8.0 * static_cast<double>(widest.n * widest.nz_padded());
  return 8.0 * static_cast<double>(widest.real_alloc()) + 6 * plane;
}

void PmForce::compute(const ParticleSet& particles, std::vector<double>& acc) {
  const SlabLayout& l = layout_;
  const std::ptrdiff_t n = l.n;
  double t = MPI_Wtime();
  const auto lap = [&t](double& into) {
    const double now = MPI_Wtime();
    into += now - t;
    t = now;
  };
  // δ_k (docs/conventions.md: Units and Fourier convention) of the CIC deposit.
  // The mesh sits half a cell off the particles' frame (docs/conventions.md: Evolution): a lattice
  // whose nodes coincide with the mesh's would put its reciprocal vectors on the Nyquist planes.
  const double shift = kMeshShift;
  const double total = assign_mass(particles, box_, MassAssignment::CIC, shift, delta_, owners_, comm_);
  to_density_contrast(delta_, total);
  lap(times_.deposit);
  fft_.forward(delta_);
  lap(times_.forward_fft);

  // ψ_k = (3/2) Ωm δ_k / (W k²) = −φ_k, in place: the exact Laplacian and one of the two CIC windows
  // (assignment, interpolation), W = Π_d sinc²(k_d H/2), divided out (docs/conventions.md: Evolution).
  // k = 0 carries no force.
  const double norm = 1.0 / std::pow(static_cast<double>(n), 3);
  const double kf = kTwoPi / box_, h = box_ / static_cast<double>(n);
  std::vector<double> window(static_cast<std::size_t>(n));
  for (std::ptrdiff_t i = 0; i < n; ++i) {
    const double x = M_PI * static_cast<double>(signed_mode(i, n)) / static_cast<double>(n);
    const double sinc = x == 0 ? 1.0 : std::sin(x) / x;
    window[static_cast<std::size_t>(i)] = sinc * sinc;
  }
  std::complex<double>* modes = delta_.modes();
  const double source = 1.5 * omega_m_ * norm;
  const TransposedModesLayout& t_layout = fft_.modes_layout();  // ky slabs, [ky][kx][kz]
#pragma omp parallel for schedule(static)
  for (std::ptrdiff_t yl = 0; yl < t_layout.local_n1; ++yl) {
    const std::ptrdiff_t iy = t_layout.local_1_start + yl;
    const double ky = kf * static_cast<double>(signed_mode(iy, n));
    for (std::ptrdiff_t x = 0; x < n; ++x) {
      const double kx = kf * static_cast<double>(signed_mode(x, n));
      const double wxy = window[static_cast<std::size_t>(x)] * window[static_cast<std::size_t>(iy)];
      for (std::ptrdiff_t kz = 0; kz < t_layout.nz_complex(); ++kz) {
        const std::size_t at = t_layout.complex_index(yl, x, kz);
        const double kzv = kf * static_cast<double>(kz);
        const double k2 = kx * kx + ky * ky + kzv * kzv;
        modes[at] = k2 == 0 ? 0.0 : modes[at] * (source / (wxy * window[static_cast<std::size_t>(kz)] * k2));
      }
    }
  }
  lap(times_.potential);
  fft_.inverse(delta_);  // ψ(x) = Σ_k ψ_k e^{ik·x}
  lap(times_.inverse_fft);

  // F = ∇ψ with FastPM's four-point gradient taken in real space: the stencil
  // [8 (ψ(x+H) − ψ(x−H)) − (ψ(x+2H) − ψ(x−2H))] / (12 H) along an axis multiplies ψ_k by exactly
  // i k_eff = i [8 sin(kH) − sin(2kH)] / (6H) (fd_gradient_kernel), so one inverse transform of ψ
  // gives the same force as three of i k_eff ψ_k, to rounding. The force is taken at the eight CIC
  // nodes of each particle (the owned planes and the one above), so ψ is needed on two planes below
  // and four above.
  GhostSlab potential(delta_, 2, 4, owners_, comm_);
  potential.fill_ghosts();
  lap(times_.ghosts);

  const std::size_t count = particles.size();
  acc.resize(3 * count);
  const double inv_h = 1.0 / h;
  const double near = 8.0 / (12.0 * h), far = 1.0 / (12.0 * h);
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
    // The force at node (lo_x + a, lo_y + b, lo_z + c).
    const auto node_force = [&](int a, int b, int c, double out[3]) {
      const double* at = plane[2 + a];
      const std::ptrdiff_t r = row[2 + b], z = col[2 + c];
      out[0] =
          near * (plane[3 + a][r + z] - plane[1 + a][r + z]) - far * (plane[4 + a][r + z] - plane[a][r + z]);
      out[1] = near * (at[row[3 + b] + z] - at[row[1 + b] + z]) - far * (at[row[4 + b] + z] - at[row[b] + z]);
      out[2] = near * (at[r + col[3 + c]] - at[r + col[1 + c]]) - far * (at[r + col[4 + c]] - at[r + col[c]]);
    };
    double f[2][2][2][3];
    for (int a = 0; a < 2; ++a)
      for (int b = 0; b < 2; ++b)
        for (int c = 0; c < 2; ++c) node_force(a, b, c, f[a][b][c]);
    // CIC interpolation, the deposit's own kernel (momentum is conserved: no self-force).
    for (int d = 0; d < 3; ++d) {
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

}  // namespace bispec
