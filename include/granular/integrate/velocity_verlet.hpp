#pragma once
// Velocity Verlet for translation and rotation (LAMMPS fix nve/sphere): half kick, drift,
// force evaluation, half kick, as the two stage hooks of the Stepper concept that the step
// sequencer calls per sphere on a raw particle view. Forces are evaluated with the half-step
// velocities, as LAMMPS does; this makes velocity-dependent (damping, friction) forces first order in dt while the
// conservative part stays second order (tests/integrate/odeint_reference.test.cpp measures it).
#include <cstddef>

#include <granular/core/types.hpp>

namespace granular {

struct velocity_verlet {
  /// Under gravity alone it moves a sphere on the exact parabola (ExactFreeFlightStepper).
  static constexpr bool exact_free_flight = true;
  /// Per sphere, first half of a step: v += h F/m (w += h T/I), then x += dt v.
  template <class View>
  static void begin_step(View& p, std::size_t i, real h, real dt) {
    const real a = h * p.inv_m[i];
    for (int k = 0; k < 3; ++k) {
      const real vk = p.v[3 * i + k] + a * p.f[3 * i + k];
      p.v[3 * i + k] = vk;
      p.x[3 * i + k] += dt * vk;
    }
    if constexpr (View::has_rotation) {
      const real b = h * p.inv_i[i];
      for (int k = 0; k < 3; ++k) p.w[3 * i + k] += b * p.t[3 * i + k];
    }
  }
  /// Per sphere, after the forces: v += h F/m (w += h T/I).
  template <class View>
  static void end_step(View& p, std::size_t i, real h) {
    const real a = h * p.inv_m[i];
    for (int k = 0; k < 3; ++k) p.v[3 * i + k] += a * p.f[3 * i + k];
    if constexpr (View::has_rotation) {
      const real b = h * p.inv_i[i];
      for (int k = 0; k < 3; ++k) p.w[3 * i + k] += b * p.t[3 * i + k];
    }
  }
};

} // namespace granular
