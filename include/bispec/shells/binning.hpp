#pragma once
// Shells in |k| (docs/conventions.md: Shells) and the triangle bins built from them (docs/conventions.md: Triangles).
#include <cstdint>
#include <vector>

namespace bispec {

// Bin edges in units of the fundamental k_f = 2π/L. Bin b holds the modes with
// lo(b) <= |n| < hi(b), decided on the integer |n|^2 against squared edges (a tie on an edge goes
// to the upper bin).
struct Binning {
  int ngrid = 0;
  double box = 0;      // L in Mpc/h
  double kmin_f = 0;   // lower edge of bin 0, in units of k_f
  double dk_f = 0;     // bin width, in units of k_f
  int n_power = 0;     // bins of P(k): up to the one holding k_Ny
  int n_bispec = 0;    // bins of B: those whose upper edge is <= kmax

  double kf() const;
  double lo(int b) const { return kmin_f + b * dk_f; }
  double hi(int b) const { return kmin_f + (b + 1) * dk_f; }
  double center(int b) const { return kmin_f + (b + 0.5) * dk_f; }
  // Bin of an integer mode with |n|^2 = n2, or -1 when it lies outside every power bin.
  int bin_of(std::int64_t n2) const;
  // The upper edge of the last bispectrum bin in h/Mpc.
  double kmax() const { return hi(n_bispec - 1) * kf(); }
};

// Builds the binning of docs/conventions.md: Shells. dk in units of k_f; kmin, kmax in h/Mpc, a value <= 0 meaning the
// default (kmin = Δk/2, kmax = the largest edge <= N k_f / 3). A kmax beyond N k_f/3 throws unless
// allow_aliasing. Throws bispec::Error naming `option_source` for invalid values.
Binning make_binning(int ngrid, double box, double dk, double kmin, double kmax, bool allow_aliasing);

struct Triangle {
  int i = 0, j = 0, l = 0;  // bin indices, i <= j <= l
  bool closed = true;       // c_l <= c_i + c_j
};

// Sorted triples of bispectrum bins (docs/conventions.md: Triangles): the closed ones, and with `open` also every other
// triple that may hold fundamental triangles (lo_l < hi_i + hi_j); open triples whose exact count
// turns out zero are dropped by the caller once counts are known.
std::vector<Triangle> make_triangles(const Binning& binning, bool open);

// s_B = 6, 2, 1 for equilateral, isosceles and scalene bin triples (paper eq. 29).
int symmetry_factor(const Triangle& t);

}  // namespace bispec
