#pragma once
// A pair force of one's own, listed in the scene: a linear cohesive attraction, a model of a
// liquid bridge that pulls two spheres together with F_c while they touch and with
// F = F_c (1 - gap / range) while their surface gap is below its rupture distance `range`
// (a capillary bridge's force decays over a distance of the order of its volume^(1/3): Willett
// et al., Langmuir 16, 9396 (2000); here linearly). It acts beyond contact, so it declares
// acts_beyond_contact and its reach, a constant that the neighbour list's skin must exceed;
// such a scene runs on the step engine only.
#include <granular/core/pair_forces.hpp>
#include <granular/core/types.hpp>

struct linear_cohesion {
  static constexpr bool acts_beyond_contact = true;
  static constexpr granular::real reach = 1e-4; // [m]: the largest range it is used with
  granular::real f_c = 1e-4;                    // the force at contact [N]
  granular::real range = 1e-4;                  // the gap where it vanishes [m], at most reach

  /// The force on s.i (s.j takes the opposite): along -d, towards s.j.
  template <class Particles>
  granular::vec3 force(const Particles&, const granular::pair_separation& s, granular::real /*t*/) const {
    const granular::real f = s.gap < 0 ? f_c : f_c * (1 - s.gap / range);
    return f > 0 ? granular::vec3((-f / s.distance) * s.d) : granular::vec3::Zero();
  }
};
