#pragma once
// Effective contact coefficients of a pair (or particle-wall) from material data, for each
// convention (docs/model.md section 2). The result is convention-free: every law reads
//   F_ne = kn sqrt(R_eff) delta^(3/2)            (Hertz, kn = 4/3 E_eff in Hertz theory)
//   F_t  = -kt a xi - eta_t v_t,  a = sqrt(R_eff delta)   (Mindlin, kt = 8 G_eff)
//   eta  = alpha sqrt(m_eff kn a)                (Tsuji)
#include <cmath>

#include <granular/contact/material.hpp>
#include <granular/contact/tangential_spring.hpp>
#include <granular/core/types.hpp>

namespace granular {

struct contact_coefficients {
  real kn;          ///< Hertz prefactor [Pa]
  real kt;          ///< Mindlin prefactor [Pa]
  real alpha;       ///< Tsuji damping prefactor (dimensionless)
  real restitution; ///< mixed e that alpha was computed from
  real friction;    ///< mixed mu
  real rolling_friction = 0; ///< mixed mu_r (rolling resistance laws only)
  /// A sliding contact with an empty spring: capped at Coulomb, or F_t = 0 (lammps-2021:
  /// LAMMPS's rule, met in its setup call; docs/conventions.md).
  empty_spring_slip empty_slip = empty_spring_slip::capped;
};

namespace detail {
/// The convention's rule for an empty spring above the Coulomb limit.
inline empty_spring_slip empty_slip_of(convention c) {
  return c == convention::lammps_2021 ? empty_spring_slip::zero : empty_spring_slip::capped;
}
} // namespace detail

/// Marshall (2009) polynomial fit of Tsuji et al. (1992): alpha as a function of e
/// (paper eq. 10).
inline real tsuji_polynomial(real e) {
  return 1.2728 - 4.2783 * e + 11.087 * e * e - 22.348 * e * e * e + 27.467 * std::pow(e, 4) -
         18.022 * std::pow(e, 5) + 4.8218 * std::pow(e, 6);
}

/// Tsuji alpha(e) in a convention: physical multiplies by sqrt(2), which makes a binary
/// collision rebound with the requested e (within 1% for 0.1 <= e <= 0.9; tested).
/// The fit leaves poly(1) = 3e-4; in the physical convention e = 1 is exactly elastic.
inline real tsuji_alpha(real e, convention c) {
  if (c == convention::physical && e >= 1.0) return 0.0;
  const real p = tsuji_polynomial(e);
  return c == convention::physical ? std::sqrt(2.0) * p : p;
}

namespace detail {
// Mixing of e and mu between two species: geometric mean (equal values stay unchanged).
inline real mix_geometric(real a, real b) { return std::sqrt(a * b); }
} // namespace detail

/// Particle-particle coefficients for materials i and j.
inline contact_coefficients pair_coefficients(const material& i, const material& j, convention c) {
  const real Ei = i.youngs_modulus, Ej = j.youngs_modulus, ni = i.poisson_ratio, nj = j.poisson_ratio;
  // Hertz: 1/E_eff = (1-nu_i^2)/E_i + (1-nu_j^2)/E_j, kn = 4/3 E_eff.
  const real E_eff = 1.0 / ((1 - ni * ni) / Ei + (1 - nj * nj) / Ej);
  // Mindlin: 1/G_eff = 2(2-nu_i)(1+nu_i)/E_i + 2(2-nu_j)(1+nu_j)/E_j, kt = 8 G_eff.
  const real G_eff = 1.0 / (2 * (2 - ni) * (1 + ni) / Ei + 2 * (2 - nj) * (1 + nj) / Ej);
  const real e = detail::mix_geometric(i.restitution, j.restitution);
  const real mu = detail::mix_geometric(i.friction, j.friction);
  const real scale = (c == convention::as_printed) ? 2.0 : 1.0; // paper eqs. 7, 8 as printed
  const real mu_r = detail::mix_geometric(i.rolling_friction, j.rolling_friction);
  return {scale * (4.0 / 3.0) * E_eff, scale * 8.0 * G_eff, tsuji_alpha(e, c), e, mu, mu_r, detail::empty_slip_of(c)};
}

/// Particle-wall coefficients for particle material i against a flat wall of material w.
inline contact_coefficients wall_coefficients(const material& i, const material& w, convention c) {
  const real E = i.youngs_modulus, nu = i.poisson_ratio;
  const real e = detail::mix_geometric(i.restitution, w.restitution);
  const real mu = detail::mix_geometric(i.friction, w.friction);
  const real mu_r = detail::mix_geometric(i.rolling_friction, w.rolling_friction);
  switch (c) {
  case convention::physical: {
    // A rigid plane: only the sphere deforms, E_eff = E/(1-nu^2), G_eff = G/(2-nu).
    const real G = E / (2 * (1 + nu));
    return {(4.0 / 3.0) * E / (1 - nu * nu), 8.0 * G / (2 - nu), tsuji_alpha(e, c), e, mu, mu_r, detail::empty_slip_of(c)};
  }
  case convention::lammps_2021:
    // LAMMPS fix wall/gran (2021/2022) mixes the sphere with a wall of the same E, nu with
    // its own formulas: kn = 4/3 E/(2(1-nu)) (sic, 1-nu), kt = E (2-nu)(1+nu)/4 ... see
    // docs/lammps-reference.md for the measurement behind these two lines.
    return {(4.0 / 3.0) * E / (2 * (1 - nu)), E * (2 - nu) * (1 + nu) / 4.0, tsuji_alpha(e, c), e, mu, mu_r,
            detail::empty_slip_of(c)};
  case convention::as_printed:
    // The wall is "an infinitely large and massive particle" with the pair constants.
    return pair_coefficients(i, i, c);
  }
  return {};
}

} // namespace granular
