#include "bispec/shells/shell_fields.hpp"

#include "bispec/core/error.hpp"

namespace bispec {

template <class T>
void zero_padding(SlabField<T>& field) {
  const SlabLayout& l = field.layout();
  T* data = field.real();
  for (std::ptrdiff_t row = 0; row < l.local_n0 * l.n; ++row)
    for (std::ptrdiff_t z = l.n; z < l.nz_padded(); ++z) data[row * l.nz_padded() + z] = T(0);
}

template <class T>
void make_shell_field(SlabField<T>& out, const PrunedShellFft<T>& fft, const ShellModes& shells, int bin,
                      ShellWeight weight, const SlabField<double>* delta) {
  std::complex<T>* modes = out.modes();
  const auto& index = shells.index[static_cast<std::size_t>(bin)];
  const auto& knorm = shells.knorm[static_cast<std::size_t>(bin)];
  if (weight == ShellWeight::Delta && delta == nullptr) throw Error("make_shell_field needs the density modes");
  const std::complex<double>* d = delta ? delta->modes() : nullptr;
  for (std::size_t m = 0; m < index.size(); ++m) {
    const std::size_t at = index[m];
    switch (weight) {
      case ShellWeight::Delta: modes[at] = std::complex<T>(static_cast<T>(d[at].real()), static_cast<T>(d[at].imag())); break;
      case ShellWeight::Unit: modes[at] = T(1); break;
      case ShellWeight::K: modes[at] = static_cast<T>(knorm[m]); break;
      case ShellWeight::InverseK: modes[at] = static_cast<T>(1.0 / knorm[m]); break;
      case ShellWeight::KSquared: modes[at] = static_cast<T>(knorm[m] * knorm[m]); break;
    }
  }
  fft.inverse(out, shells.band[static_cast<std::size_t>(bin)]);
  zero_padding(out);
}

template void make_shell_field<float>(SlabField<float>&, const PrunedShellFft<float>&, const ShellModes&, int,
                                      ShellWeight, const SlabField<double>*);
template void make_shell_field<double>(SlabField<double>&, const PrunedShellFft<double>&, const ShellModes&, int,
                                       ShellWeight, const SlabField<double>*);
template void zero_padding<float>(SlabField<float>&);
template void zero_padding<double>(SlabField<double>&);

}  // namespace bispec
