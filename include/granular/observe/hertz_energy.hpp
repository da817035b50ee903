#pragma once
// Total mechanical energy of an elastic Hertz gas (conservation checks): translational kinetic
// energy plus the Hertz potential of every overlapping pair. F = kn sqrt(R_eff) delta^(3/2)
// integrates to U = (2/5) kn sqrt(R_eff) delta^(5/2) (hertz.hpp). All pairs, O(N^2): for
// tests and diagnostics of small systems, not for a production observer.
#include <cmath>
#include <cstddef>

#include <granular/core/particles.hpp>

namespace granular {

template <bool Rot, class Boundary>
real hertz_gas_energy(const particle_store<Rot>& p, const Boundary& box, real kn) {
  real e = 0;
  for (std::size_t i = 0; i < p.size(); ++i) e += 0.5 * p.mass[i] * p.velocity[i].squaredNorm();
  for (std::size_t i = 0; i < p.size(); ++i)
    for (std::size_t j = i + 1; j < p.size(); ++j) {
      vec3 d = p.position[i] - p.position[j];
      box.minimum_image(d);
      const real delta = p.radius[i] + p.radius[j] - d.norm();
      if (delta > 0) {
        const real R = p.radius[i] * p.radius[j] / (p.radius[i] + p.radius[j]);
        e += 0.4 * kn * std::sqrt(R) * std::pow(delta, 2.5);
      }
    }
  return e;
}

} // namespace granular
