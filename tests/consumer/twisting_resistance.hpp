#pragma once
// A twisting-resistance model of one's own, composed with rolling resistance: a spring-dashpot
// on the relative spin about the normal with a Coulomb-like cap (Luding 2008, Granular Matter
// 10, 235, torsion resistance). With w_t = ((w_i - w_j).n) n and the stored spring torque M_k:
//   k_t = kappa k_n a^2            (k_n: the normal model's stiffness, a: its contact radius)
//   M_k <- (M_k.n) n, then M_k -= k_t w_t dt, capped at |M_k| <= mu_t a F_n
//   M_t = M_k - eta_t 2 sqrt(I_t k_t) w_t below the cap, M_k at it (sliding: the spin slows at
//   mu_t a F_n / I_t),   I_t = (1/I_i + 1/I_j)^-1 (the twist inertia; I_i at a wall)
// kappa, mu_t and eta_t are no material data: set them in the tables.
#include <algorithm>
#include <cmath>

#include <granular/contact/contact_law.hpp>
#include <granular/contact/hertz.hpp>
#include <granular/contact/mindlin.hpp>
#include <granular/contact/spring_dashpot_rolling.hpp>
#include <granular/contact/torques.hpp>
#include <granular/contact/tsuji_damping.hpp>

struct twisting_resistance {
  static constexpr bool has_torque = true;
  using history_type = granular::vec3; // the spring torque M_k [N m], odd under i <-> j
  struct params {
    granular::real kappa = 0;           // k_t / (k_n a^2)
    granular::real mu_t = 0;            // twisting friction coefficient
    granular::real damping_ratio = 0.3; // eta_t
    static params from(const granular::contact_coefficients&) { return {}; }
  };
  static granular::vec3 torque(const params& p, const granular::contact_kinematics& c,
                               const granular::normal_response& nr, const granular::contact_force& f,
                               history_type& mk, granular::real dt) {
    const granular::vec3 w_t = c.w_rel.dot(c.n) * c.n;
    const granular::real a = nr.contact_radius, k_t = p.kappa * nr.stiffness * a * a;
    mk = mk.dot(c.n) * c.n; // keep the spring about the current normal
    mk -= (k_t * dt) * w_t;
    const granular::real m_max = p.mu_t * a * std::max<granular::real>(f.normal, 0), m2 = mk.squaredNorm();
    const bool sliding = m2 > m_max * m_max;
    if (sliding) mk *= m_max / std::sqrt(m2);
    return sliding ? mk : mk - (p.damping_ratio * 2 * std::sqrt(c.twist_inertia() * k_t)) * w_t;
  }
};

/// The paper's law with rolling (Ai et al. 2011, type C) and twisting resistance together: the
/// torque on i is the sum of the two, each with its own spring torque in the contact's history.
using hertz_mindlin_rolling_twisting =
    granular::contact_law<granular::hertz, granular::tsuji_damping, granular::mindlin,
                          granular::torques<granular::spring_dashpot_rolling, twisting_resistance>>;
static_assert(granular::RollingModel<twisting_resistance>);
static_assert(granular::ContactLaw<hertz_mindlin_rolling_twisting>);
