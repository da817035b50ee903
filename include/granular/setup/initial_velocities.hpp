#pragma once
// Random initial velocities: every component drawn from a normal distribution of standard
// deviation `rms` (a Maxwell-Boltzmann velocity distribution at granular temperature rms^2 per
// component), then the centre-of-mass velocity sum_i m_i v_i / sum_i m_i subtracted from every
// sphere, so that the start carries no net momentum. Spins are left as they are. Why: a slab
// whose spheres start at rest and without projected overlap never moves horizontally (Nakai &
// Yoshii, Sec. 2: "the configuration on the xy-plane remains permanently unchanged"); a kick
// tells a horizontal absorbing state (the motion dies out) from a sustained one.
// The draws are those of std::mt19937_64 and std::normal_distribution: the same seed gives the
// same velocities with the same standard library (as the positions of slab_packing.hpp). A
// single sphere ends at rest (its velocity is the centre of mass's).
#include <cmath>
#include <cstdint>
#include <random>

#include <granular/core/errors.hpp>
#include <granular/core/types.hpp>
#include <granular/setup/state_point.hpp> // detail::num

namespace granular {

/// Draws the velocities of all spheres of `p` (docs above). The draws come from their own
/// generator seeded with `seed`, so the positions drawn from the same seed do not change.
/// Throws invalid_parameter for rms < 0 or not finite; rms = 0 sets every velocity to zero.
template <class Particles>
void draw_initial_velocities(Particles& p, real rms, std::uint64_t seed) {
  if (!(rms >= 0) || !std::isfinite(rms))
    throw invalid_parameter("initial speed (rms per component) = " + detail::num(rms) + " m/s must be finite and >= 0");
  if (rms == 0) { // exactly at rest (0 times a negative draw would be -0)
    for (auto& v : p.velocity) v.setZero();
    return;
  }
  std::mt19937_64 rng(seed ^ 0x9d2c5680a3b1f4e7ULL);
  std::normal_distribution<real> normal(0.0, 1.0);
  vec3 momentum = vec3::Zero();
  real mass = 0;
  for (std::size_t i = 0; i < p.velocity.size(); ++i) {
    for (int k = 0; k < 3; ++k) p.velocity[i][k] = rms * normal(rng);
    momentum += p.mass[i] * p.velocity[i];
    mass += p.mass[i];
  }
  if (!(mass > 0)) return;
  const vec3 centre = momentum / mass;
  for (auto& v : p.velocity) v -= centre;
}

} // namespace granular
