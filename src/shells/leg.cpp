#include "bispec/shells/leg.hpp"

namespace bispec {

ModeWeight ModeWeight::isotropic(std::string name, std::function<double(double)> of_norm) {
  return ModeWeight(
      std::move(name), [f = std::move(of_norm)](const ModeVector& n) { return f(n.norm); }, true);
}

ModeWeight ModeWeight::anisotropic(std::string name, Function of_mode) {
  return ModeWeight(std::move(name), std::move(of_mode), false);
}

ModeWeight ModeWeight::k() {
  return isotropic("|n|", [](double q) { return q; });
}

ModeWeight ModeWeight::inverse_k() {
  return isotropic("1/|n|", [](double q) { return 1.0 / q; });
}

ModeWeight ModeWeight::k_squared() {
  return isotropic("|n|^2", [](double q) { return q * q; });
}

ModeWeight operator*(const ModeWeight& a, const ModeWeight& b) {
  if (a.is_unit()) return b;
  if (b.is_unit()) return a;
  return ModeWeight(
      "(" + a.name_ + ")*(" + b.name_ + ")",
      [fa = a.of_mode_, fb = b.of_mode_](const ModeVector& n) { return fa(n) * fb(n); },
      a.isotropic_ && b.isotropic_);
}

}  // namespace bispec
