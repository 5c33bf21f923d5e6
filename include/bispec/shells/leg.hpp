#pragma once
// A leg of a triangle sum: the field that fills a shell's modes and a weight on each mode, so that
// a shell field is F_b(x) = Σ_{n∈b} w(n) f_n e^{ik·x} (docs/conventions.md: Estimators). The field
// is an input's δ_n, or none (f_n = 1: the unit shells of the triangle counts); the weight is 1, a
// power of |n| (the effective triangle), or any function of the mode vector, such as a Legendre
// polynomial of the angle to a line of sight. The estimator sums Σ_x A_i(x) B_j(x) C_l(x) for three
// legs A, B, C, so the same kernel serves auto- and cross-spectra and weighted legs.
#include <cstdint>
#include <functional>
#include <string>

#include "bispec/grid/slab_field.hpp"

namespace bispec {

// A Fourier mode: its signed integer components and |n| (units of k_f).
struct ModeVector {
  std::int64_t nx = 0, ny = 0, nz = 0;
  double norm = 0;
};

// w(n), with a name that identifies it (two weights with one name are the same weight). A weight
// must be even, w(−n) = w(n), so that the shell fields stay real (the half-spectrum storage holds
// one of n and −n).
class ModeWeight {
 public:
  using Function = std::function<double(const ModeVector&)>;

  // w = 1.
  ModeWeight() = default;
  // A weight of |n| only: cell folding (triangles/cell_folding.hpp) may be used on its unit shells.
  static ModeWeight isotropic(std::string name, std::function<double(double)> of_norm);
  // A weight of the mode vector: never folded.
  static ModeWeight anisotropic(std::string name, Function of_mode);
  // The weights of the effective triangle: |n|, 1/|n|, |n|^2.
  static ModeWeight k();
  static ModeWeight inverse_k();
  static ModeWeight k_squared();
  // w1(n) w2(n), isotropic when both are.
  friend ModeWeight operator*(const ModeWeight& a, const ModeWeight& b);

  bool is_unit() const { return !of_mode_; }
  bool is_isotropic() const { return isotropic_; }
  const std::string& name() const { return name_; }
  double operator()(const ModeVector& n) const { return of_mode_ ? of_mode_(n) : 1.0; }
  friend bool operator==(const ModeWeight& a, const ModeWeight& b) { return a.name_ == b.name_; }
  friend bool operator!=(const ModeWeight& a, const ModeWeight& b) { return !(a == b); }

 private:
  ModeWeight(std::string name, Function of_mode, bool isotropic)
      : name_(std::move(name)), of_mode_(std::move(of_mode)), isotropic_(isotropic) {}
  std::string name_ = "1";
  Function of_mode_;  // empty for w = 1
  bool isotropic_ = true;
};

struct Leg {
  const SlabField<double>* field = nullptr;  // δ_n of an input (Fourier space); nullptr: f_n = 1
  ModeWeight weight;

  // Its shell fields depend on the modes through |n| only, so they are unchanged by x -> -x,
  // z -> -z and x <-> z and may be folded (triangles/cell_folding.hpp). A density never is.
  bool isotropic() const { return field == nullptr && weight.is_isotropic(); }
  friend bool operator==(const Leg& a, const Leg& b) { return a.field == b.field && a.weight == b.weight; }
  friend bool operator!=(const Leg& a, const Leg& b) { return !(a == b); }
};

// The legs of one product, for the sorted bins i1 <= i2 <= i3 of a triangle.
struct LegTriple {
  Leg a, b, c;
  bool isotropic() const { return a.isotropic() && b.isotropic() && c.isotropic(); }
  friend bool operator==(const LegTriple& x, const LegTriple& y) {
    return x.a == y.a && x.b == y.b && x.c == y.c;
  }
};

}  // namespace bispec
