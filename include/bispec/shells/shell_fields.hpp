#pragma once
// Shell fields: inverse transforms of the modes of one shell, F_b(x) = Σ_{n∈b} w(n) f_n e^{ik·x}
// for a leg (field f, weight w: shells/leg.hpp; docs/conventions.md: Estimators). With f = δ they
// give the bispectrum, with f = 1 and w = 1, |n|, 1/|n|, |n|^2 ("unit" and weighted unit shells) the
// exact triangle counts and the effective triangle.
#include <complex>
#include <vector>

#include "bispec/fft/pruned_shell_fft.hpp"
#include "bispec/grid/slab_field.hpp"
#include "bispec/shells/leg.hpp"
#include "bispec/shells/shell_modes.hpp"

namespace bispec {

// Fills `out` (all zero: a fresh field) with shell `bin` of `leg`, transforms it to real space with
// `fft` (planned for shells.band) and zeroes the z padding, so triangle sums may run over the padded
// slab. The rows are then in fft.output_layout().
template <class T>
void make_shell_field(SlabField<T>& out, const PrunedShellFft<T>& fft, const ShellModes& shells, int bin,
                      const Leg& leg);

// The same from the shell's values (shell_mode_values).
template <class T>
void make_shell_field(SlabField<T>& out, const PrunedShellFft<T>& fft, const ShellModes& shells, int bin,
                      const std::vector<std::complex<T>>& values);

// The values w(n) f_n of shell `bin` of every leg of `legs`, values[k][m] for legs[k] and the m-th
// mode of shells.index[bin], in one pass over the modes: a mode's vector is found once for all the
// weighted legs, such as the unweighted and L_ell-weighted legs of one density (docs/conventions.md:
// Redshift space). `layout` is the slab the modes' indices refer to.
template <class T>
std::vector<std::vector<std::complex<T>>> shell_mode_values(const SlabLayout& layout, const ShellModes& shells,
                                                            int bin, const std::vector<Leg>& legs);

// Writes `values` (one leg's shell_mode_values) at the modes of shell `bin` of `out`.
template <class T>
void scatter_shell_modes(SlabField<T>& out, const ShellModes& shells, int bin,
                         const std::vector<std::complex<T>>& values);

// Writes shell `bin` of `leg` into the modes of `out` (only the shell's modes are written).
template <class T>
void fill_shell_modes(SlabField<T>& out, const ShellModes& shells, int bin, const Leg& leg);

// Sets the z padding of a real-space field to zero.
template <class T>
void zero_padding(SlabField<T>& field);

}  // namespace bispec
