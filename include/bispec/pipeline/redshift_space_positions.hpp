#pragma once
// Redshift-space positions for a line of sight fixed along one axis of the box (the distant-observer
// limit; docs/conventions.md: Redshift space): s = x + v_pec,los / (a H(a)) in comoving Mpc/h,
// applied to each object after reading and before distribution, assignment and periodic wrapping.
#include <cstddef>

namespace bispec {

// The comoving shift in Mpc/h per km/s of Gadget's velocity variable u = a^{1/2} dx/dt (so that the
// peculiar velocity is v_pec = a^{1/2} u): Δs = a^{1/2} u / (a · 100 E(a)) = u / (a^{1/2} 100 E(a)),
// H = 100 E(a) h km/s/Mpc. `hubble_rate` is E(a) = H(a)/H0.
double redshift_space_shift_per_velocity(double a, double hubble_rate);

// In place: positions[3i + axis] += shift_per_velocity · velocities[3i + axis] (axis 0, 1, 2 = x, y,
// z), then taken back into [0, box) (docs/conventions.md: Mass assignment). Returns how many objects
// crossed the box's edge. Float positions (a chunk of a streamed snapshot) are moved and wrapped in
// double and kept in float; one that rounds up to the box side becomes 0, its periodic image.
template <class Real>
std::size_t shift_to_redshift_space(Real* positions, const Real* velocities, std::size_t count, int axis,
                                    double shift_per_velocity, double box);

// What moves particles into redshift space along one axis: the axis and the shift in Mpc/h per
// km/s of u (redshift_space_shift_per_velocity).
struct RedshiftSpaceShift {
  int axis = 2;
  double per_velocity = 0;
};

}  // namespace bispec
