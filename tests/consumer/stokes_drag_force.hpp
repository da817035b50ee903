#pragma once
// A body force of one's own, listed in the scene: Stokes drag of a fluid at rest,
// F_i = -6 pi mu_f R_i v_i (Stokes 1851; small particle Reynolds number). It acts on a sphere
// that touches nothing, so it declares changes_free_motion: such a scene runs on the step
// engine only. Each step adds it after the contacts, with the half-step velocity, as damping.
#include <cstddef>

#include <granular/core/types.hpp>

struct stokes_drag_force {
  static constexpr bool changes_free_motion = true;
  granular::real mu_f = 1.8e-5; // the fluid's dynamic viscosity [Pa s] (air)

  template <class Particles>
  void add(Particles& p, std::size_t i, granular::real /*t*/) const {
    p.force[i] += (-6 * granular::pi * mu_f * p.radius[i]) * p.velocity[i];
  }
};
