#pragma once
// Interlacing (docs/conventions.md: Mass assignment, Sefusatti et al. 2016): averaging the modes of a deposit with those of a
// deposit shifted by H/2 along every axis cancels the odd aliased images of the window.
#include "bispec/grid/slab_field.hpp"

namespace bispec {

// Given the modes of the normal deposit `a` and of the deposit with every particle shifted by +H/2
// along each axis `b` (same layout and normalisation), sets a ← (a + b e^{+iπ(nx+ny+nz)/N}) / 2,
// the phase undoing the shift. n_d are the signed mode indices of docs/conventions.md: Shells, n_d ∈ [−N/2, N/2), for
// all three axes (so the stored kz = N/2 plane is taken as n_z = −N/2).
void combine_interlaced(SlabField<double>& a, const SlabField<double>& b);

}  // namespace bispec
