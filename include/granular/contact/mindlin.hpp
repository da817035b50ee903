#pragma once
// Mindlin tangential force with Coulomb limit (docs/model.md section 2; paper eq. 5):
//   F_t = -kt a xi - eta_t v_t, |F_t| <= mu |F_n|, a = sqrt(R_eff delta), eta_t = ratio * eta_n.
#include <granular/contact/mixing.hpp>
#include <granular/contact/tangential_spring.hpp>

namespace granular {

struct mindlin {
  static constexpr bool has_history = true;
  using history_type = vec3; ///< elastic tangential displacement xi
  struct params {
    real kt;                   ///< 8 G_eff in Mindlin theory [Pa]
    real mu;                   ///< Coulomb coefficient
    real damping_ratio = 1.0;  ///< eta_t / eta_n (LAMMPS: the "1.0" of `mindlin NULL 1.0 mu`)
    empty_spring_slip empty_slip = empty_spring_slip::capped; ///< the convention's (mixing.hpp)
    static params from(const contact_coefficients& c) { return {c.kt, c.friction, 1.0, c.empty_slip}; }
  };
  static vec3 force(const params& p, const contact_kinematics& c, const normal_response& nr,
                    real eta_n, real normal_force, history_type& xi, real dt) {
    return detail::tangential_spring_force(xi, c, p.kt * nr.contact_radius, p.damping_ratio * eta_n,
                                           p.mu, normal_force, dt, p.empty_slip);
  }
};

} // namespace granular
