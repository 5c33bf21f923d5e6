#include "bispec/shells/binning.hpp"

#include <cmath>
#include <sstream>

#include "bispec/core/error.hpp"

namespace bispec {

namespace {
// Edges in units of k_f come from user values in h/Mpc; snap them to 1e-9 so that an edge meant to
// be an integer (or the square root of one) compares exactly against |n|^2.
double snap(double x) { return std::round(x * 1e9) / 1e9; }
constexpr double kPi = 3.14159265358979323846;
}  // namespace

double Binning::kf() const { return 2.0 * kPi / box; }

int Binning::bin_of(std::int64_t n2) const {
  if (n2 <= 0) return -1;  // k = 0 is never counted
  const double n2d = static_cast<double>(n2);
  const double lo0 = kmin_f;
  if (n2d < lo0 * lo0) return -1;
  // Estimate from the square root, then correct on squared edges so that ties go upward.
  int b = static_cast<int>(std::floor((std::sqrt(n2d) - kmin_f) / dk_f));
  if (b < 0) b = 0;
  while (b > 0 && n2d < lo(b) * lo(b)) --b;
  while (n2d >= hi(b) * hi(b)) ++b;
  return b < n_power ? b : -1;
}

Binning make_binning(int ngrid, double box, double dk, double kmin, double kmax, bool allow_aliasing) {
  if (ngrid < 4 || ngrid % 2 != 0) throw Error("--ngrid", "must be an even number >= 4, got " + std::to_string(ngrid));
  if (!(box > 0) || !std::isfinite(box)) throw Error("--box", "box size must be positive");
  if (!(dk > 0) || !std::isfinite(dk)) throw Error("--dk", "bin width must be positive");
  Binning b;
  b.ngrid = ngrid;
  b.box = box;
  b.dk_f = snap(dk);
  b.kmin_f = kmin > 0 ? snap(kmin / b.kf()) : snap(dk / 2.0);
  const double nyquist_f = ngrid / 2.0;
  // The Nyquist frequency in the messages, so that a refused value can be corrected at once.
  const auto above_nyquist = [&](const char* name, double asked, const char* relation) {
    std::ostringstream msg;
    msg << name << " = " << asked << " h/Mpc is " << relation
        << " the Nyquist frequency k_Ny = pi N / L = " << nyquist_f * b.kf() << " h/Mpc (N = " << ngrid
        << ", L = " << box << " Mpc/h)";
    return Error(std::string("--") + name, msg.str());
  };
  if (b.kmin_f >= nyquist_f) throw above_nyquist("kmin", b.kmin_f * b.kf(), "at or above");
  // P(k) bins run up to and including the bin that holds k_Ny, with the tie rule of bin_of(): when an
  // edge falls on k_Ny (--dk 1 --kmin k_f, say), that is the bin starting there, so the modes at
  // |n| = N/2 are counted.
  b.n_power = static_cast<int>(std::floor((nyquist_f - b.kmin_f) / b.dk_f + 1e-9)) + 1;
  if (b.n_power < 1) b.n_power = 1;

  const double alias_free_f = ngrid / 3.0;
  double kmax_f = alias_free_f;
  if (kmax > 0) {
    kmax_f = snap(kmax / b.kf());
    if (kmax_f > alias_free_f + 1e-9 && !allow_aliasing) {
      std::ostringstream msg;
      msg << "kmax = " << kmax << " h/Mpc is above N k_f/3 = " << alias_free_f * b.kf()
          << " h/Mpc, where FFT triangle sums include aliased triangles (use --allow-aliasing)";
      throw Error("--kmax", msg.str());
    }
    if (kmax_f > nyquist_f + 1e-9) throw above_nyquist("kmax", kmax, "above");
  }
  b.n_bispec = static_cast<int>(std::floor((kmax_f - b.kmin_f) / b.dk_f + 1e-9));
  if (b.n_bispec > b.n_power) b.n_bispec = b.n_power;
  if (b.n_bispec < 1) {
    std::ostringstream msg;
    msg << "no bispectrum bin fits below kmax = " << kmax_f * b.kf() << " h/Mpc (first bin ends at "
        << b.hi(0) * b.kf() << " h/Mpc); use a larger grid or a smaller --dk";
    throw Error("--kmax", msg.str());
  }
  return b;
}

std::vector<Triangle> make_triangles(const Binning& binning, bool open) {
  std::vector<Triangle> triangles;
  const int nb = binning.n_bispec;
  for (int i = 0; i < nb; ++i)
    for (int j = i; j < nb; ++j)
      for (int l = j; l < nb; ++l) {
        const bool closed = binning.center(l) <= binning.center(i) + binning.center(j) + 1e-12;
        const bool possible = binning.lo(l) < binning.hi(i) + binning.hi(j);
        if (closed || (open && possible)) triangles.push_back({i, j, l, closed});
      }
  return triangles;
}

int symmetry_factor(const Triangle& t) {
  if (t.i == t.j && t.j == t.l) return 6;
  if (t.i == t.j || t.j == t.l) return 2;
  return 1;
}

}  // namespace bispec
