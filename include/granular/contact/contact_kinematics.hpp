#pragma once
// What a contact law sees of one contact, and what it returns.
#include <granular/core/types.hpp>

namespace granular {

/// Geometry and relative motion at a contact between i and j (j may be a wall).
/// n points from j to i; vn = (v_i - v_j).n (negative while approaching);
/// vt = relative tangential velocity at the contact point, rotation included:
///   v_t = v_ij - (v_ij.n) n - (R_i w_i + R_j w_j) x n          (docs/model.md section 2)
/// (vt is left zero by the force loop when the law has no friction).
struct contact_kinematics {
  real delta;  ///< overlap R_i + R_j - |r_ij| > 0
  vec3 n;      ///< unit normal, j -> i
  real vn;     ///< normal relative velocity
  vec3 vt;     ///< tangential relative velocity
  real R_eff;  ///< R_i R_j / (R_i + R_j); R_i for a wall
  real m_eff;  ///< m_i m_j / (m_i + m_j); m_i for a wall
  // Filled only for laws with a contact torque (has_contact_torque), which see the spins:
  vec3 w_rel;   ///< relative angular velocity w_i - w_j (w_i for a wall)
  real I_roll;  ///< rolling inertia (1/(I_i + m_i R_i^2) + 1/(I_j + m_j R_j^2))^-1, Ai et al. (2011)
  real inv_I_i; ///< 1/I_i, I_i the moment of inertia of i about its centre (the particle store's
                ///< inv_inertia: 1/(2/5 m R^2) for a solid sphere) [1/(kg m^2)]
  real inv_I_j; ///< 1/I_j; 0 for a wall (infinite inertia)

  /// Twisting inertia (1/I_i + 1/I_j)^-1 (I_i at a wall): a torque M on i and -M on j about n
  /// changes the relative spin (w_i - w_j).n at M/I_twist, the rotational analogue of m_eff.
  /// Computed when asked, from the inverse inertias the kernel has already loaded.
  real twist_inertia() const { return 1.0 / (inv_I_i + inv_I_j); }
};

/// Result of a law: force on i is normal * n + tangential (on j the opposite).
struct contact_force {
  real normal;     ///< total normal force, damping included (may be < 0 near separation)
  vec3 tangential; ///< tangential force on i
};

/// Elastic normal response: force, the stiffness that damping uses, and the contact radius.
struct normal_response {
  real force;          ///< elastic normal force F_ne
  real stiffness;      ///< k_nd = dF_ne/d(delta)-like stiffness used by damping [N/m]
  real contact_radius; ///< a = sqrt(R_eff delta) for Hertz; 1 for linear laws
};

} // namespace granular
