#include "bispec/shells/shell_fields.hpp"

#include <string>

#include "bispec/core/error.hpp"

namespace bispec {

template <class T>
void zero_padding(SlabField<T>& field) {
  const SlabLayout& l = field.layout();
  T* data = field.real();
  for (std::ptrdiff_t row = 0; row < l.local_n0 * l.n; ++row)
    for (std::ptrdiff_t z = l.n; z < l.nz_padded(); ++z) data[row * l.nz_padded() + z] = T(0);
}

namespace {
// The mode at complex storage index `at` of this rank's slab.
ModeVector mode_at(const SlabLayout& l, std::size_t at, double norm) {
  const auto nzc = static_cast<std::size_t>(l.nz_complex()), n = static_cast<std::size_t>(l.n);
  ModeVector m;
  m.nz = static_cast<std::int64_t>(at % nzc);
  m.ny = signed_mode(static_cast<std::ptrdiff_t>((at / nzc) % n), l.n);
  m.nx = signed_mode(l.local_0_start + static_cast<std::ptrdiff_t>(at / (nzc * n)), l.n);
  m.norm = norm;
  return m;
}
}  // namespace

template <class T>
std::vector<std::vector<std::complex<T>>> shell_mode_values(const SlabLayout& layout, const ShellModes& shells,
                                                            int bin, const std::vector<Leg>& legs) {
  const auto& index = shells.index[static_cast<std::size_t>(bin)];
  const auto& knorm = shells.knorm[static_cast<std::size_t>(bin)];
  const std::size_t n_legs = legs.size();
  std::vector<std::vector<std::complex<T>>> values(n_legs, std::vector<std::complex<T>>(index.size()));
  std::vector<const std::complex<double>*> d(n_legs);
  bool weighted = false;
  for (std::size_t k = 0; k < n_legs; ++k) {
    d[k] = legs[k].field ? legs[k].field->modes() : nullptr;
    weighted = weighted || !legs[k].weight.is_unit();
  }
  for (std::size_t m = 0; m < index.size(); ++m) {
    const std::size_t at = index[m];
    const ModeVector n = weighted ? mode_at(layout, at, knorm[m]) : ModeVector();  // once for every leg
    for (std::size_t k = 0; k < n_legs; ++k) {
      const std::complex<double> f = d[k] ? d[k][at] : std::complex<double>(1.0);
      // w = 1 copies δ untouched (the auto-bispectrum's fields, as before legs had weights).
      const ModeWeight& w = legs[k].weight;
      const std::complex<double> value = w.is_unit() ? f : f * w(n);
      values[k][m] = std::complex<T>(static_cast<T>(value.real()), static_cast<T>(value.imag()));
    }
  }
  return values;
}

template <class T>
void scatter_shell_modes(SlabField<T>& out, const ShellModes& shells, int bin,
                         const std::vector<std::complex<T>>& values) {
  const auto& index = shells.index[static_cast<std::size_t>(bin)];
  if (values.size() != index.size())
    throw Error("shell fields", "the values of another shell than bin " + std::to_string(bin));
  std::complex<T>* modes = out.modes();
  for (std::size_t m = 0; m < index.size(); ++m) modes[index[m]] = values[m];
}

template <class T>
void fill_shell_modes(SlabField<T>& out, const ShellModes& shells, int bin, const Leg& leg) {
  scatter_shell_modes(out, shells, bin, shell_mode_values<T>(out.layout(), shells, bin, {leg}).front());
}

template <class T>
void make_shell_field(SlabField<T>& out, const PrunedShellFft<T>& fft, const ShellModes& shells, int bin,
                      const std::vector<std::complex<T>>& values) {
  scatter_shell_modes(out, shells, bin, values);
  fft.inverse(out, shells.band[static_cast<std::size_t>(bin)]);
  zero_padding(out);
}

template <class T>
void make_shell_field(SlabField<T>& out, const PrunedShellFft<T>& fft, const ShellModes& shells, int bin,
                      const Leg& leg) {
  make_shell_field(out, fft, shells, bin, shell_mode_values<T>(out.layout(), shells, bin, {leg}).front());
}

template void make_shell_field<float>(SlabField<float>&, const PrunedShellFft<float>&, const ShellModes&, int,
                                      const Leg&);
template void make_shell_field<double>(SlabField<double>&, const PrunedShellFft<double>&, const ShellModes&, int,
                                       const Leg&);
template void make_shell_field<float>(SlabField<float>&, const PrunedShellFft<float>&, const ShellModes&, int,
                                      const std::vector<std::complex<float>>&);
template void make_shell_field<double>(SlabField<double>&, const PrunedShellFft<double>&, const ShellModes&, int,
                                       const std::vector<std::complex<double>>&);
template std::vector<std::vector<std::complex<float>>> shell_mode_values<float>(const SlabLayout&,
                                                                                const ShellModes&, int,
                                                                                const std::vector<Leg>&);
template std::vector<std::vector<std::complex<double>>> shell_mode_values<double>(const SlabLayout&,
                                                                                  const ShellModes&, int,
                                                                                  const std::vector<Leg>&);
template void scatter_shell_modes<float>(SlabField<float>&, const ShellModes&, int,
                                         const std::vector<std::complex<float>>&);
template void scatter_shell_modes<double>(SlabField<double>&, const ShellModes&, int,
                                          const std::vector<std::complex<double>>&);
template void fill_shell_modes<float>(SlabField<float>&, const ShellModes&, int, const Leg&);
template void fill_shell_modes<double>(SlabField<double>&, const ShellModes&, int, const Leg&);
template void zero_padding<float>(SlabField<float>&);
template void zero_padding<double>(SlabField<double>&);

}  // namespace bispec
