#include "bispec/estimate/multipole_orders.hpp"

#include <algorithm>

namespace bispec {

namespace {

const char* suffix(MultipolePart part) {
  switch (part) {
    case MultipolePart::shot:
      return "_shot";
    case MultipolePart::var_gauss:
      return "_var_gauss";
    default:
      return "";
  }
}

}  // namespace

bool is_multipole_order(int ell) {
  return std::find(kMultipoleOrders.begin(), kMultipoleOrders.end(), ell) != kMultipoleOrders.end();
}

std::string multipole_orders_text() {
  std::string text;
  for (const int ell : kMultipoleOrders) text += (text.empty() ? "" : ", ") + std::to_string(ell);
  return text;
}

int multipole_legs(int ell) { return ell == 0 ? 1 : 3; }

std::string power_multipole_name(int ell, MultipolePart part) {
  return "P" + std::to_string(ell) + suffix(part);
}

std::string bispectrum_multipole_name(int ell, int leg, MultipolePart part) {
  return "B" + std::to_string(ell) + "_" + std::to_string(ell == 0 ? 1 : leg + 1) + suffix(part);
}

}  // namespace bispec
