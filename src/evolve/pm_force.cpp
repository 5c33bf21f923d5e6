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
  return 2.0 * 8.0 * static_cast<double>(widest.real_alloc()) + 8 * plane;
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
#pragma omp parallel for schedule(static)
  for (std::ptrdiff_t xl = 0; xl < l.local_n0; ++xl) {
    const std::ptrdiff_t ix = l.local_0_start + xl;
    const double kx = kf * static_cast<double>(signed_mode(ix, n));
    for (std::ptrdiff_t y = 0; y < n; ++y) {
      const double ky = kf * static_cast<double>(signed_mode(y, n));
      const double wxy = window[static_cast<std::size_t>(ix)] * window[static_cast<std::size_t>(y)];
      for (std::ptrdiff_t kz = 0; kz < l.nz_complex(); ++kz) {
        const std::size_t at = l.complex_index(xl, y, kz);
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
  // gives the same force as three of i k_eff ψ_k, to rounding. The force is needed on the owned planes
  // and the two above them (the interpolation's reach), so ψ on two planes below and four above.
  GhostSlab potential(delta_, 2, 4, owners_, comm_);
  potential.fill_ghosts();
  GhostSlab component(component_, 0, 2, owners_, comm_);
  lap(times_.ghosts);

  const std::size_t count = particles.size();
  acc.resize(3 * count);
  const double inv_h = 1.0 / h;
  const double near = 8.0 / (12.0 * h), far = 1.0 / (12.0 * h);
  const std::ptrdiff_t stride = component.row_stride();
  const std::ptrdiff_t planes = component.extended_planes();
  for (int d = 0; d < 3; ++d) {
#pragma omp parallel for collapse(2) schedule(static)
    for (std::ptrdiff_t e = 0; e < planes; ++e)
      for (std::ptrdiff_t y = 0; y < n; ++y) {
        double* out = component.plane(e) + y * stride;
        // Force plane e is potential plane e + 2 (two ghosts below).
        if (d == 0) {
          const double *m2 = potential.plane(e) + y * stride, *m1 = potential.plane(e + 1) + y * stride,
                       *p1 = potential.plane(e + 3) + y * stride, *p2 = potential.plane(e + 4) + y * stride;
          for (std::ptrdiff_t z = 0; z < n; ++z) out[z] = near * (p1[z] - m1[z]) - far * (p2[z] - m2[z]);
        } else if (d == 1) {
          const double* plane = potential.plane(e + 2);
          const auto row = [&](std::ptrdiff_t dy) { return plane + ((y + dy + n) % n) * stride; };
          const double *m2 = row(-2), *m1 = row(-1), *p1 = row(1), *p2 = row(2);
          for (std::ptrdiff_t z = 0; z < n; ++z) out[z] = near * (p1[z] - m1[z]) - far * (p2[z] - m2[z]);
        } else {
          const double* r = potential.plane(e + 2) + y * stride;
          const auto at = [&](std::ptrdiff_t z) { return r[(z + n) % n]; };
          for (std::ptrdiff_t z = 0; z < 2; ++z)
            out[z] = near * (at(z + 1) - at(z - 1)) - far * (at(z + 2) - at(z - 2));
          for (std::ptrdiff_t z = 2; z < n - 2; ++z)
            out[z] = near * (r[z + 1] - r[z - 1]) - far * (r[z + 2] - r[z - 2]);
          for (std::ptrdiff_t z = n - 2; z < n; ++z)
            out[z] = near * (at(z + 1) - at(z - 1)) - far * (at(z + 2) - at(z - 2));
        }
      }
    lap(times_.gradient);

    // CIC interpolation, the deposit's own kernel (momentum is conserved: no self-force).
    const double* pos = particles.pos.data();
    const std::ptrdiff_t first_extended = component.left() - l.local_0_start;
    long long misplaced = 0;
#pragma omp parallel for schedule(static) reduction(+ : misplaced)
    for (std::size_t i = 0; i < count; ++i) {
      const CicAxis ax = cic_axis(pos[3 * i] * inv_h, shift, n, false),
                    ay = cic_axis(pos[3 * i + 1] * inv_h, shift, n, true),
                    az = cic_axis(pos[3 * i + 2] * inv_h, shift, n, true);
      const std::ptrdiff_t ex = ax.lo + first_extended;
      if (ex < 0 || ex + 1 >= planes) {
        ++misplaced;
        continue;
      }
      const double* p0 = component.plane(ex);
      const double* p1 = component.plane(ex + 1);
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
    lap(times_.interpolation);
  }
}

}  // namespace bispec
