#include "bispec/shells/shell_fields.hpp"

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
void fill_shell_modes(SlabField<T>& out, const ShellModes& shells, int bin, const Leg& leg) {
  std::complex<T>* modes = out.modes();
  const auto& index = shells.index[static_cast<std::size_t>(bin)];
  const auto& knorm = shells.knorm[static_cast<std::size_t>(bin)];
  const std::complex<double>* d = leg.field ? leg.field->modes() : nullptr;
  const ModeWeight& w = leg.weight;
  const SlabLayout& l = out.layout();
  for (std::size_t m = 0; m < index.size(); ++m) {
    const std::size_t at = index[m];
    const std::complex<double> f = d ? d[at] : std::complex<double>(1.0);
    // w = 1 copies δ untouched (the auto-bispectrum's fields, as before legs had weights).
    const std::complex<double> value = w.is_unit() ? f : f * w(mode_at(l, at, knorm[m]));
    modes[at] = std::complex<T>(static_cast<T>(value.real()), static_cast<T>(value.imag()));
  }
}

template <class T>
void make_shell_field(SlabField<T>& out, const PrunedShellFft<T>& fft, const ShellModes& shells, int bin,
                      const Leg& leg) {
  fill_shell_modes(out, shells, bin, leg);
  fft.inverse(out, shells.band[static_cast<std::size_t>(bin)]);
  zero_padding(out);
}

template void make_shell_field<float>(SlabField<float>&, const PrunedShellFft<float>&, const ShellModes&, int,
                                      const Leg&);
template void make_shell_field<double>(SlabField<double>&, const PrunedShellFft<double>&, const ShellModes&, int,
                                       const Leg&);
template void fill_shell_modes<float>(SlabField<float>&, const ShellModes&, int, const Leg&);
template void fill_shell_modes<double>(SlabField<double>&, const ShellModes&, int, const Leg&);
template void zero_padding<float>(SlabField<float>&);
template void zero_padding<double>(SlabField<double>&);

}  // namespace bispec
