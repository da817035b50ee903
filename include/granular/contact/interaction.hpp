#pragma once
// The contact kernels shared by the simulation's force loop and the odeint adapter: build the
// kinematics of one sphere-sphere or sphere-wall contact and call the law.
#include <algorithm>
#include <cmath>

#include <granular/contact/contact_kinematics.hpp>
#include <granular/core/concepts.hpp>
#include <granular/core/types.hpp>

namespace granular {

/// Forces and torques of one contact (torques only meaningful with friction).
struct contact_result {
  vec3 force_i;  ///< force on i (on j: the opposite)
  vec3 torque_i;
  vec3 torque_j;
  real delta;
};

namespace detail {
/// I + m R^2 of sphere i: its moment of inertia about a contact point on its surface.
template <class Particles>
real inertia_about_contact(const Particles& p, index_t i) {
  return 1.0 / p.rotation.inv_inertia[i] + p.mass[i] * p.radius[i] * p.radius[i];
}
} // namespace detail

/// Sphere-sphere contact. `d` = x_i - x_j after the minimum image, r2 = |d|^2 < (R_i + R_j)^2.
/// Torque on i: -(R_i - delta/2) n x F_t (LAMMPS's lever arm to the contact point), plus the
/// law's own torque M when it has the torque hook (on j: -M, so the pair's torques from the
/// hook are equal and opposite).
template <ContactLaw Law, class Particles>
inline contact_result sphere_contact(const Particles& p, index_t i, index_t j, const vec3& d, real r2,
                                     const typename Law::params& prm,
                                     typename Law::history_type& hist, real dt) {
  const real Ri = p.radius[i], Rj = p.radius[j];
  const real r = std::sqrt(r2);
  contact_kinematics c;
  c.delta = Ri + Rj - r;
  c.n = d / r;
  const vec3 v = p.velocity[i] - p.velocity[j];
  c.vn = v.dot(c.n);
  c.R_eff = Ri * Rj / (Ri + Rj);
  c.m_eff = p.mass[i] * p.mass[j] / (p.mass[i] + p.mass[j]);
  if constexpr (Law::has_friction) {
    const vec3 w = Ri * p.rotation.omega[i] + Rj * p.rotation.omega[j];
    c.vt = v - c.vn * c.n - w.cross(c.n);
  } else {
    c.vt.setZero();
  }
  if constexpr (declares_contact_torque<Law>) {
    c.w_rel = p.rotation.omega[i] - p.rotation.omega[j];
    c.I_roll = 1.0 / (1.0 / detail::inertia_about_contact(p, i) + 1.0 / detail::inertia_about_contact(p, j));
    c.inv_I_i = p.rotation.inv_inertia[i];
    c.inv_I_j = p.rotation.inv_inertia[j];
  }
  const contact_force f = Law::force(prm, c, hist, dt);
  contact_result out;
  out.force_i = f.normal * c.n + f.tangential;
  out.delta = c.delta;
  if constexpr (Law::has_friction) {
    const vec3 nxf = c.n.cross(f.tangential);
    out.torque_i = -(Ri - 0.5 * c.delta) * nxf;
    out.torque_j = -(Rj - 0.5 * c.delta) * nxf;
  }
  if constexpr (declares_contact_torque<Law>) {
    const vec3 m = Law::torque(prm, c, f, hist, dt);
    out.torque_i += m;
    out.torque_j -= m;
  }
  return out;
}

/// Sphere-wall contact with a plane z = z_wall moving at v_wall; side = +1 for a floor
/// (sphere above), -1 for a lid. The wall is a sphere of infinite radius and mass.
/// Precondition: delta = R_i - side (z_i - z_wall) > 0.
/// The torque lever is R_i - delta/2 (to the contact point) or, with `full_radius_lever`,
/// R_i as LAMMPS's fix wall/gran (2021/2022) uses.
template <ContactLaw Law, class Particles>
inline contact_result wall_contact(const Particles& p, index_t i, real delta, int side, real v_wall,
                                   const typename Law::params& prm,
                                   typename Law::history_type& hist, real dt, bool full_radius_lever = false) {
  const real Ri = p.radius[i];
  contact_kinematics c;
  c.delta = delta;
  c.n = vec3(0, 0, side);
  vec3 v = p.velocity[i];
  v.z() -= v_wall;
  c.vn = side * v.z();
  c.R_eff = Ri;
  c.m_eff = p.mass[i];
  if constexpr (Law::has_friction) {
    c.vt = v - c.vn * c.n - (Ri * p.rotation.omega[i]).cross(c.n);
  } else {
    c.vt.setZero();
  }
  if constexpr (declares_contact_torque<Law>) {
    c.w_rel = p.rotation.omega[i];
    c.I_roll = detail::inertia_about_contact(p, i);
    c.inv_I_i = p.rotation.inv_inertia[i];
    c.inv_I_j = 0; // the wall does not turn
  }
  const contact_force f = Law::force(prm, c, hist, dt);
  contact_result out;
  out.force_i = f.normal * c.n + f.tangential;
  out.delta = delta;
  if constexpr (Law::has_friction)
    out.torque_i = -(full_radius_lever ? Ri : Ri - 0.5 * delta) * c.n.cross(f.tangential);
  if constexpr (declares_contact_torque<Law>) out.torque_i += Law::torque(prm, c, f, hist, dt);
  return out;
}

} // namespace granular
