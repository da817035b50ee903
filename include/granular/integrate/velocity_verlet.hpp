#pragma once
// Velocity Verlet for translation and rotation (LAMMPS fix nve/sphere): half kick, drift,
// force evaluation, half kick. Forces are evaluated with the half-step velocities, as LAMMPS
// does; this makes velocity-dependent (damping, friction) forces first order in dt while the
// conservative part stays second order (tests/integrate/odeint_reference.test.cpp measures it).
#include <cstddef>

#include <granular/core/types.hpp>

namespace granular {

struct velocity_verlet {
  /// Per sphere, first half of a step: v += h F/m (w += h T/I), then x += dt v.
  template <class Particles>
  static void begin_step(Particles& p, std::size_t i, real h, real dt) {
    p.velocity[i] += (h * p.inv_mass[i]) * p.force[i];
    p.position[i] += dt * p.velocity[i];
    if constexpr (Particles::has_rotation)
      p.rotation.omega[i] += (h * p.rotation.inv_inertia[i]) * p.rotation.torque[i];
  }
  /// Per sphere, after the forces: v += h F/m (w += h T/I).
  template <class Particles>
  static void end_step(Particles& p, std::size_t i, real h) {
    p.velocity[i] += (h * p.inv_mass[i]) * p.force[i];
    if constexpr (Particles::has_rotation)
      p.rotation.omega[i] += (h * p.rotation.inv_inertia[i]) * p.rotation.torque[i];
  }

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
