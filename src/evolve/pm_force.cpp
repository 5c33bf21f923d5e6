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

}  // namespace

double fd_gradient_kernel(std::ptrdiff_t n, std::ptrdiff_t m) {
  const double w = kTwoPi * static_cast<double>(n) / static_cast<double>(m);
  return (8 * std::sin(w) - std::sin(2 * w)) / 6;
}

PmForce::PmForce(int mesh, double box, double omega_m, MPI_Comm comm)
    : comm_(comm),
      box_(box),
      omega_m_(omega_m),
      layout_(make_slab_layout(mesh, comm)),
      owners_(plane_owners(layout_, comm)),
      delta_(layout_),
      component_(layout_),
      fft_(component_, comm, FFTW_ESTIMATE) {}

double PmForce::mesh_bytes(const SlabLayout& widest) {
  const double plane = 8.0 * static_cast<double>(widest.n * widest.nz_padded());
  return 2.0 * 8.0 * static_cast<double>(widest.real_alloc()) + 2 * plane;
}

void PmForce::compute(const ParticleSet& particles, std::vector<double>& acc) {
  const SlabLayout& l = layout_;
  const std::ptrdiff_t n = l.n;
  // δ_k (docs/conventions.md: Units and Fourier convention) of the CIC deposit.
  // The mesh sits half a cell off the particles' frame (docs/conventions.md: Evolution): a lattice
  // whose nodes coincide with the mesh's would put its reciprocal vectors on the Nyquist planes.
  const double shift = kMeshShift;
  const double total = assign_mass(particles, box_, MassAssignment::CIC, shift, delta_, owners_, comm_);
  to_density_contrast(delta_, total);
  fft_.forward(delta_);
  const double norm = 1.0 / std::pow(static_cast<double>(n), 3);

  const double kf = kTwoPi / box_, h = box_ / static_cast<double>(n);
  // Gradient kernels per axis index, in h/Mpc: k_eff = fd_gradient_kernel / H.
  std::vector<double> grad(static_cast<std::size_t>(n));
  std::vector<double> window(static_cast<std::size_t>(n));
  for (std::ptrdiff_t i = 0; i < n; ++i) {
    grad[static_cast<std::size_t>(i)] = fd_gradient_kernel(signed_mode(i, n), n) / h;
    const double x = M_PI * static_cast<double>(signed_mode(i, n)) / static_cast<double>(n);
    const double sinc = x == 0 ? 1.0 : std::sin(x) / x;
    window[static_cast<std::size_t>(i)] = sinc * sinc;
  }

  const std::size_t count = particles.size();
  acc.assign(3 * count, 0.0);
  const double inv_h = 1.0 / h;
  for (int d = 0; d < 3; ++d) {
    // F_d,k = i k_eff,d (3/2) Ωm δ_k / (W k²): the exact Laplacian, the finite-difference gradient
    // and one of the two CIC windows (assignment, interpolation) divided out (docs/conventions.md:
    // Evolution). k = 0 carries no force.
    const std::complex<double>* in = delta_.modes();
    std::complex<double>* out = component_.modes();
#pragma omp parallel for schedule(static)
    for (std::ptrdiff_t xl = 0; xl < l.local_n0; ++xl) {
      const std::ptrdiff_t ix = l.local_0_start + xl;
      const double kx = kf * static_cast<double>(signed_mode(ix, n));
      for (std::ptrdiff_t y = 0; y < n; ++y) {
        const double ky = kf * static_cast<double>(signed_mode(y, n));
        for (std::ptrdiff_t kz = 0; kz < l.nz_complex(); ++kz) {
          const std::size_t at = l.complex_index(xl, y, kz);
          const double kzv = kf * static_cast<double>(kz);
          const double k2 = kx * kx + ky * ky + kzv * kzv;
          if (k2 == 0) {
            out[at] = 0;
            continue;
          }
          const std::size_t axis_index = static_cast<std::size_t>(d == 0 ? ix : (d == 1 ? y : kz));
          const double g = grad[axis_index];
          // One CIC window W = Π_d sinc²(k_d H/2) divided out (docs/conventions.md: Evolution).
          const double w = window[static_cast<std::size_t>(ix)] * window[static_cast<std::size_t>(y)] *
                           window[static_cast<std::size_t>(kz)];
          out[at] = std::complex<double>(0, g * 1.5 * omega_m_ * norm / (w * k2)) * in[at];
        }
      }
    }
    fft_.inverse(component_);  // F_d(x) = Σ_k F_d,k e^{ik·x}

    GhostSlab slab(component_, 0, 2, owners_, comm_);
    slab.fill_ghosts();
    // CIC interpolation, the deposit's own kernel (momentum is conserved: no self-force).
    const double* pos = particles.pos.data();
    const std::ptrdiff_t first_extended = slab.left() - l.local_0_start;
    const std::ptrdiff_t stride = slab.row_stride();
    long long misplaced = 0;
#pragma omp parallel for schedule(static) reduction(+ : misplaced)
    for (std::size_t i = 0; i < count; ++i) {
      const CicAxis ax = cic_axis(pos[3 * i] * inv_h, shift, n, false),
                    ay = cic_axis(pos[3 * i + 1] * inv_h, shift, n, true),
                    az = cic_axis(pos[3 * i + 2] * inv_h, shift, n, true);
      const std::ptrdiff_t ex = ax.lo + first_extended;
      if (ex < 0 || ex + 1 >= slab.extended_planes()) {
        ++misplaced;
        continue;
      }
      const double* p0 = slab.plane(ex);
      const double* p1 = slab.plane(ex + 1);
      const auto bilinear = [&](const double* plane) {
        const double* r0 = plane + ay.lo * stride;
        const double* r1 = plane + ay.hi * stride;
        return ay.w_lo * (az.w_lo * r0[az.lo] + az.w_hi * r0[az.hi]) +
               ay.w_hi * (az.w_lo * r1[az.lo] + az.w_hi * r1[az.hi]);
      };
      acc[3 * i + static_cast<std::size_t>(d)] = ax.w_lo * bilinear(p0) + ax.w_hi * bilinear(p1);
    }
    long long any = misplaced;
    MPI_Allreduce(MPI_IN_PLACE, &any, 1, MPI_LONG_LONG, MPI_SUM, comm_);
    if (any > 0)
      throw Error("PM force",
                  std::to_string(any) + " particle(s) are not on the rank owning their mesh plane");
  }
}

}  // namespace bispec
