#pragma once
// Linear spring normal force (Cundall & Strack 1979): F_ne = kn delta, stiffness kn.
#include <granular/contact/contact_kinematics.hpp>

namespace granular {

struct hooke {
  struct params {
    real kn; ///< spring constant [N/m]
  };
  static normal_response evaluate(const params& p, real delta, real /*R_eff*/) {
    return {p.kn * delta, p.kn, 1.0};
  }
};

} // namespace granular
