#pragma once
// Random initial velocities: every component drawn from a normal distribution of standard
// deviation `rms` (a Maxwell-Boltzmann velocity distribution at granular temperature rms^2 per
// component), then the mean velocity of all spheres subtracted so that the start carries no net
// drift. Spins are left as they are. Why: a slab whose spheres start at rest and without
// projected overlap never moves horizontally (Nakai & Yoshii, Sec. 2: "the configuration on the
// xy-plane remains permanently unchanged"); a horizontal kick is what tells a horizontal absorbing
// state (the motion dies out) from a sustained one.
#include <cmath>
#include <cstdint>
#include <random>
#include <string>

#include <granular/core/errors.hpp>
#include <granular/core/types.hpp>

namespace granular {

/// Draws the velocities of all spheres of `p` (docs above). The draws come from their own
/// generator seeded with `seed`, so the positions drawn from the same seed do not change.
/// Throws invalid_parameter for rms < 0 or not finite; rms = 0 sets every velocity to zero.
template <class Particles>
void draw_initial_velocities(Particles& p, real rms, std::uint64_t seed) {
  if (!(rms >= 0) || !std::isfinite(rms))
    throw invalid_parameter("initial speed (rms per component) = " + std::to_string(rms) + " must be finite and >= 0");
  if (rms == 0) { // exactly at rest (0 times a negative draw would be -0)
    for (auto& v : p.velocity) v.setZero();
    return;
  }
  std::mt19937_64 rng(seed ^ 0x9d2c5680a3b1f4e7ULL);
  std::normal_distribution<real> normal(0.0, 1.0);
  vec3 mean = vec3::Zero();
  for (auto& v : p.velocity) {
    for (int k = 0; k < 3; ++k) v[k] = rms * normal(rng);
    mean += v;
  }
  if (p.velocity.empty()) return;
  mean /= static_cast<real>(p.velocity.size());
  for (auto& v : p.velocity) v -= mean;
}

} // namespace granular
