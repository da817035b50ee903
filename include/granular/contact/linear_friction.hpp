#pragma once
// Linear tangential spring with Coulomb limit, the companion of `hooke`
// (Cundall & Strack 1979): F_t = -kt xi - eta_t v_t, |F_t| <= mu |F_n|.
#include <granular/contact/tangential_spring.hpp>

namespace granular {

struct linear_friction {
  static constexpr bool has_history = true;
  using history_type = vec3;
  struct params {
    real kt;                  ///< tangential spring constant [N/m]
    real mu;                  ///< Coulomb coefficient
    real damping_ratio = 1.0; ///< eta_t / eta_n
    empty_spring_slip empty_slip = empty_spring_slip::capped; ///< tangential_spring.hpp
  };
  static vec3 force(const params& p, const contact_kinematics& c, const normal_response&,
                    real eta_n, real normal_force, history_type& xi, real dt) {
    return detail::tangential_spring_force(xi, c, p.kt, p.damping_ratio * eta_n, p.mu, normal_force, dt,
                                           p.empty_slip);
  }
};

} // namespace granular
