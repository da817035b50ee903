#pragma once
// The shared mechanics of a history-dependent tangential spring with a Coulomb limit
// (Cundall & Strack 1979; LAMMPS pair granular). The spring stiffness k is given by the model:
// Mindlin uses kt a (no-slip Mindlin 1949 with a = sqrt(R_eff delta)), a linear spring kt.
//
// Per step, for an existing contact with stored elastic displacement xi:
//  1. rotate xi into the current tangent plane, keeping its length (the contact frame turns);
//     skipped when the normal component is negligible, |xi.n| k <= 1e-10 mu |F_n| (as LAMMPS);
//  2. xi += v_t dt;
//  3. trial force F_t = -k xi - eta_t v_t;
//  4. if |F_t| > mu |F_n|: scale F_t to mu |F_n| and store only the elastic part,
//     xi = -(F_t + eta_t v_t)/k; if xi is exactly zero, what `empty_spring_slip` says.
#include <cmath>

#include <granular/contact/contact_kinematics.hpp>

namespace granular {

/// What the Coulomb limit does to a trial force above mu |F_n| when the stored displacement is
/// exactly zero. In a step xi can be zero only when v_t = 0, where F_t = 0 anyway; it is zero in
/// the set-up evaluation (dt = 0: contact/force_call.hpp) of a contact that is already closed,
/// whose trial force is then the dashpot alone, -eta_t v_t. The convention chooses (mixing.hpp).
enum class empty_spring_slip : unsigned char {
  capped, ///< scaled to mu |F_n| like any force above the limit (physical, as-printed)
  zero,   ///< F_t = 0, nothing stored: LAMMPS 2021, pair granular and fix wall/gran
          ///< (docs/lammps-reference.md, tangential history item 4)
};

} // namespace granular

namespace granular::detail {

inline vec3 tangential_spring_force(vec3& xi, const contact_kinematics& c, real k, real eta_t, real mu,
                                    real normal_force, real dt, empty_spring_slip empty) {
  const real limit = mu * std::abs(normal_force);
  const real xn = xi.dot(c.n);
  if (std::abs(xn) * k > 1e-10 * limit) {
    const real before = xi.squaredNorm();
    xi -= xn * c.n;
    const real after = xi.squaredNorm();
    xi *= after > 0.0 ? std::sqrt(before / after) : 0.0;
  }
  xi += c.vt * dt;
  vec3 ft = -k * xi - eta_t * c.vt;
  const real f2 = ft.squaredNorm();
  if (f2 > limit * limit) {
    if (empty == empty_spring_slip::zero && xi.isZero(0.0)) return vec3::Zero();
    ft *= limit / std::sqrt(f2);
    xi = -(ft + eta_t * c.vt) / k;
  }
  return ft;
}

} // namespace granular::detail
