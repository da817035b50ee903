#pragma once
// Viscous damping for a linear spring: eta_n = beta sqrt(m_eff kn) with
//   beta = -2 ln(e) / sqrt(pi^2 + ln(e)^2),
// which gives exactly restitution e for a linear spring-dashpot (e.g. Schwager & Poeschel,
// "Coefficient of restitution and linear-dashpot model revisited", Granular Matter 2007).
#include <cmath>

#include <granular/core/types.hpp>

namespace granular {

struct linear_damping {
  struct params {
    real beta;
    static params from_restitution(real e) {
      const real l = std::log(e);
      return {-2.0 * l / std::sqrt(pi * pi + l * l)};
    }
  };
  static real coefficient(const params& p, real m_eff, real stiffness) {
    return p.beta * std::sqrt(m_eff * stiffness);
  }
};

} // namespace granular
