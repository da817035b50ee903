#pragma once
// Velocity Verlet for translation and rotation (LAMMPS fix nve/sphere): half kick, drift,
// force evaluation, half kick. Forces are evaluated with the half-step velocities, as LAMMPS
// does; this makes velocity-dependent (damping, friction) forces first order in dt while the
// conservative part stays second order (tests/integrate/odeint_reference.test.cpp measures it).
#include <cstddef>

#include <granular/core/types.hpp>

namespace granular {

struct velocity_verlet {
  /// v += h F/m and, with rotation, w += h T/I.
  template <class Particles>
  static void kick(Particles& p, real h) {
    const std::size_t n = p.size();
    for (std::size_t i = 0; i < n; ++i) p.velocity[i] += (h * p.inv_mass[i]) * p.force[i];
    if constexpr (Particles::has_rotation)
      for (std::size_t i = 0; i < n; ++i)
        p.rotation.omega[i] += (h * p.rotation.inv_inertia[i]) * p.rotation.torque[i];
  }
  /// x += dt v.
  template <class Particles>
  static void drift(Particles& p, real dt) {
    const std::size_t n = p.size();
    for (std::size_t i = 0; i < n; ++i) p.position[i] += dt * p.velocity[i];
  }
};

} // namespace granular
