#pragma once
// The multipole orders ℓ about the line of sight that `bispec measure --multipoles` takes
// (docs/conventions.md: Redshift space), and the names of their columns. This list is the one place
// an order is added: the option's check, the column descriptions (writer, reader, text and
// shape-set tables, combine, the Python module) and the estimators all walk it.
#include <array>
#include <string>

namespace bispec {

// The orders, in the order of the columns. Odd ℓ vanish for the sums over every mode and its
// negative (docs/conventions.md: Redshift space).
inline constexpr std::array<int, 4> kMultipoleOrders = {0, 2, 4, 6};

// Whether `ell` is one of kMultipoleOrders.
bool is_multipole_order(int ell);
// "0, 2, 4, 6", for messages and help.
std::string multipole_orders_text();

// The legs a bispectrum multipole of order ell is measured with L_ell on (0, 1, 2 for sorted legs
// 1, 2, 3): all three for ell > 0, leg 0 alone for ell = 0 (L_0 = 1 on any leg: B0_1 = B).
int multipole_legs(int ell);

// What a multipole column holds: the multipole, its shot noise or its Gaussian variance.
enum class MultipolePart { value, shot, var_gauss };

// "P{ell}", "P{ell}_var_gauss" (no shot column: the power multipoles are written subtracted).
std::string power_multipole_name(int ell, MultipolePart part = MultipolePart::value);
// "B{ell}_{leg + 1}", with "_shot" or "_var_gauss"; ell = 0 names B0_1 on any leg.
std::string bispectrum_multipole_name(int ell, int leg, MultipolePart part = MultipolePart::value);

}  // namespace bispec
