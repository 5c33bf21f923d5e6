#pragma once
// Shell fields: inverse transforms of the modes of one shell, F_b(x) = Σ_{n∈b} w(n) e^{ik·x}
// (docs/conventions.md: Estimators). With w = δ_n they give the bispectrum, with w = 1, |n|, 1/|n|, |n|^2 ("unit" and
// weighted unit shells) the exact triangle counts and the effective triangle.
#include <complex>
#include <vector>

#include "bispec/fft/pruned_shell_fft.hpp"
#include "bispec/grid/slab_field.hpp"
#include "bispec/shells/shell_modes.hpp"

namespace bispec {

enum class ShellWeight { Delta, Unit, K, InverseK, KSquared };

// Fills `out` (all zero: a fresh field) with shell `bin` of `delta` (ignored unless weight ==
// Delta), transforms it to real space with `fft` (planned for shells.band) and zeroes the z padding,
// so triangle sums may run over the padded slab.
template <class T>
void make_shell_field(SlabField<T>& out, const PrunedShellFft<T>& fft, const ShellModes& shells, int bin,
                      ShellWeight weight, const SlabField<double>* delta);

// Sets the z padding of a real-space field to zero.
template <class T>
void zero_padding(SlabField<T>& field);

}  // namespace bispec
