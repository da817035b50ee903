#pragma once
// A contact law composed of sub-models (LIGGGHTS/MercuryDPM split, HOOMD evaluator idea):
//   contact_law<Normal, Damping, Tangential = no_friction>
// Total normal force F_n = F_ne - eta_n v_n (paper eq. 8), tangential from the tangential
// model with its own history. The per-contact history type comes from the tangential part.
#include <granular/contact/contact_kinematics.hpp>
#include <granular/contact/mixing.hpp>
#include <granular/contact/no_friction.hpp>
#include <granular/core/concepts.hpp>

namespace granular {

template <NormalModel Normal, DampingModel Damping, TangentialModel Tangential = no_friction>
struct contact_law {
  using normal_model = Normal;
  using damping_model = Damping;
  using tangential_model = Tangential;
  using history_type = typename Tangential::history_type;
  /// Friction needs per-contact history and rotational degrees of freedom.
  static constexpr bool has_friction = Tangential::has_history;

  struct params {
    typename Normal::params normal;
    typename Damping::params damping;
    [[no_unique_address]] typename Tangential::params tangential;

    /// Coefficients from material data (Hertz/Tsuji/Mindlin-style sub-models only).
    static params from(const contact_coefficients& c) {
      return {Normal::params::from(c), Damping::params::from(c), Tangential::params::from(c)};
    }
  };

  static contact_force force(const params& p, const contact_kinematics& c, history_type& h, real dt) {
    const normal_response nr = Normal::evaluate(p.normal, c.delta, c.R_eff);
    const real eta_n = Damping::coefficient(p.damping, c.m_eff, nr.stiffness);
    const real fn = nr.force - eta_n * c.vn;
    if constexpr (has_friction)
      return {fn, Tangential::force(p.tangential, c, nr, eta_n, fn, h, dt)};
    else
      return {fn, vec3::Zero()};
  }
};

} // namespace granular
