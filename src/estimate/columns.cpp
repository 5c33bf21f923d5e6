#include "bispec/estimate/columns.hpp"

namespace bispec {

const std::vector<double>& named_column(const NamedColumns& columns, const std::string& name) {
  static const std::vector<double> none;
  const auto found = columns.find(name);
  return found == columns.end() ? none : found->second;
}

std::vector<double>& power_multipole(PowerSpectrumTable& table, int ell, MultipolePart part) {
  return table.multipoles[power_multipole_name(ell, part)];
}

std::vector<double>& bispectrum_multipole(BispectrumTable& table, int ell, int leg, MultipolePart part) {
  return table.multipoles[bispectrum_multipole_name(ell, leg, part)];
}

const std::vector<double>& power_multipole(const PowerSpectrumTable& table, int ell, MultipolePart part) {
  return named_column(table.multipoles, power_multipole_name(ell, part));
}

const std::vector<double>& bispectrum_multipole(const BispectrumTable& table, int ell, int leg, MultipolePart part) {
  return named_column(table.multipoles, bispectrum_multipole_name(ell, leg, part));
}

const Columns<TriangleRows>& triangle_row_columns() {
  using T = TriangleRows;
  static const Columns<T> columns = {{"i1", &T::i1},         {"i2", &T::i2},
                                     {"i3", &T::i3},         {"k1", &T::k1},
                                     {"k2", &T::k2},         {"k3", &T::k3},
                                     {"k1_eff", &T::k1_eff}, {"k2_eff", &T::k2_eff},
                                     {"k3_eff", &T::k3_eff}, {"cos12_eff", &T::cos12_eff},
                                     {"ntri", &T::ntri}};
  return columns;
}

const Columns<BispectrumTable>& bispectrum_columns() {
  using T = BispectrumTable;
  static const Columns<T> columns = [] {
    Columns<T> c = columns_of_base<T>(triangle_row_columns());
    c.insert(c.end(), {{"B", &T::B},
                       {"B_shot", &T::B_shot},
                       {"Q", &T::Q},
                       // Named P1 P2 P3 before, when P2 also named the power quadrupole.
                       {"P_k1", &T::P_k1, false, true, "P1"},
                       {"P_k2", &T::P_k2, false, true, "P2"},
                       {"P_k3", &T::P_k3, false, true, "P3"},
                       {"var_gauss", &T::var_gauss}});
    // Each multipole, its shot noise and its Gaussian variance (not combined over realizations).
    for (const int ell : kMultipoleOrders)
      for (int leg = 0; leg < multipole_legs(ell); ++leg) {
        c.push_back({bispectrum_multipole_name(ell, leg), &T::multipoles, true});
        c.push_back({bispectrum_multipole_name(ell, leg, MultipolePart::shot), &T::multipoles, true});
        c.push_back({bispectrum_multipole_name(ell, leg, MultipolePart::var_gauss), &T::multipoles, true, false});
      }
    return c;
  }();
  return columns;
}

const Columns<PowerRows>& power_row_columns() {
  using T = PowerRows;
  static const Columns<T> columns = {{"k_lo", &T::k_lo},
                                     {"k_hi", &T::k_hi},
                                     {"k_center", &T::k_center},
                                     {"k_eff", &T::k_eff},
                                     {"n_modes", &T::n_modes}};
  return columns;
}

const Columns<PowerSpectrumTable>& power_columns() {
  using T = PowerSpectrumTable;
  // P before n_modes, the order of the text table.
  static const Columns<T> columns = [] {
    Columns<T> c = columns_of_base<T>(power_row_columns());
    c.insert(c.end() - 1, {"P", &T::P});
    for (const int ell : kMultipoleOrders) c.push_back({power_multipole_name(ell), &T::multipoles, true});
    for (const int ell : kMultipoleOrders)
      c.push_back({power_multipole_name(ell, MultipolePart::var_gauss), &T::multipoles, true, false});
    return c;
  }();
  return columns;
}

}  // namespace bispec
