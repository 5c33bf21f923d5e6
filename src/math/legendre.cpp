#include "bispec/math/legendre.hpp"

#include <string>

#include "bispec/core/error.hpp"

namespace bispec {

double legendre(int ell, double mu) {
  if (ell < 0) throw Error("multipole", "ell = " + std::to_string(ell) + " is not a Legendre order (ell >= 0)");
  // Bonnet's recursion, (n + 1) L_{n+1} = (2n + 1) μ L_n − n L_{n−1}, from L_0 = 1 and L_1 = μ.
  double previous = 1, current = mu;
  if (ell == 0) return previous;
  for (int n = 1; n < ell; ++n) {
    const double next = ((2 * n + 1) * mu * current - n * previous) / (n + 1);
    previous = current;
    current = next;
  }
  return current;
}

void legendre_up_to(int ell_max, double mu, double* out) {
  if (ell_max < 0)
    throw Error("multipole", "ell = " + std::to_string(ell_max) + " is not a Legendre order (ell >= 0)");
  // legendre()'s recursion, every step kept.
  double previous = 1, current = mu;
  out[0] = previous;
  if (ell_max == 0) return;
  out[1] = current;
  for (int n = 1; n < ell_max; ++n) {
    const double next = ((2 * n + 1) * mu * current - n * previous) / (n + 1);
    previous = current;
    current = next;
    out[n + 1] = current;
  }
}

}  // namespace bispec
