#pragma once
// Random polydisperse configurations for the neighbour-search tests: two size classes (or a
// continuous spread) in a periodic box, with controlled overlaps (many of them placed on
// purpose, some across the periodic boundary), random velocities and spins.
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <random>
#include <stdexcept>
#include <vector>

#include <granular/core/particles.hpp>
#include <granular/core/types.hpp>

namespace granular::test {

struct config_spec {
  std::size_t n_small = 150;
  std::size_t n_large = 6;
  real r_small = 3.75e-4; ///< 0.75 mm diameter
  real r_large = 1.5e-3;  ///< 3 mm diameter: size ratio 4
  bool continuous = false; ///< one species, radii uniform in [r_small, r_large]
  vec3 box = vec3::Constant(9e-3); ///< periodic extents; on open axes the placement range
  real max_overlap = 1e-6;  ///< largest overlap allowed between two spheres [m]
  real touch_fraction = 0.5; ///< share of spheres placed touching an earlier one
  real speed = 0.3;          ///< velocity components uniform in [-speed, speed]
  real spin = 400;           ///< spin components uniform in [-spin, spin] [rad/s]
  std::uint32_t seed = 1;
};

/// Minimum image on the periodic axes of `mask` for a box `L`.
inline vec3 min_image(vec3 d, const vec3& L, unsigned mask) {
  for (int a = 0; a < 3; ++a)
    if ((mask >> a) & 1u) d[a] -= L[a] * std::round(d[a] / L[a]);
  return d;
}

template <bool Rotation>
particle_store<Rotation> random_config(const config_spec& s, unsigned periodic_mask) {
  std::mt19937_64 rng(s.seed);
  std::uniform_real_distribution<real> u(0.0, 1.0);
  auto sym = [&](real a) { return a * (2 * u(rng) - 1); };
  particle_store<Rotation> p;
  const real rho = 1000.0;

  std::vector<real> radii;
  std::vector<species_t> species;
  for (std::size_t k = 0; k < s.n_large; ++k) {
    radii.push_back(s.r_large);
    species.push_back(1);
  }
  for (std::size_t k = 0; k < s.n_small; ++k) {
    radii.push_back(s.r_small);
    species.push_back(0);
  }
  if (s.continuous)
    for (std::size_t k = 0; k < radii.size(); ++k) {
      radii[k] = s.r_small + (s.r_large - s.r_small) * u(rng);
      species[k] = 0;
    }

  auto fits = [&](const vec3& x, real r) {
    for (std::size_t j = 0; j < p.size(); ++j) {
      const vec3 d = min_image(x - p.position[j], s.box, periodic_mask);
      const real delta = r + p.radius[j] - d.norm();
      if (delta > s.max_overlap) return false;
    }
    for (int a = 0; a < 3; ++a) // open axes: keep inside the placement range
      if (!((periodic_mask >> a) & 1u) && (x[a] < r || x[a] > s.box[a] - r)) return false;
    return true;
  };
  auto wrap = [&](vec3 x) {
    for (int a = 0; a < 3; ++a)
      if ((periodic_mask >> a) & 1u) x[a] -= s.box[a] * std::floor(x[a] / s.box[a]);
    return x;
  };

  // Large spheres first (they are the hard ones to place), then the rest in a shuffled order
  // so that indices of both classes are mixed.
  std::vector<std::size_t> place_order(radii.size());
  for (std::size_t k = 0; k < place_order.size(); ++k) place_order[k] = k;
  std::shuffle(place_order.begin() + static_cast<std::ptrdiff_t>(s.n_large), place_order.end(), rng);
  for (std::size_t k : place_order) {
    const real r = radii[k];
    bool placed = false;
    for (int attempt = 0; attempt < 200000 && !placed; ++attempt) {
      vec3 x;
      if (p.size() > 0 && u(rng) < s.touch_fraction) {
        // Touching an earlier sphere with overlap in (0, max_overlap): a contact.
        const std::size_t j = static_cast<std::size_t>(u(rng) * p.size()) % p.size();
        vec3 dir(sym(1), sym(1), sym(1));
        if (dir.norm() < 1e-3) continue;
        dir.normalize();
        const real dist = r + p.radius[j] - s.max_overlap * (0.05 + 0.9 * u(rng));
        x = wrap(p.position[j] + dist * dir);
      } else {
        x = vec3(s.box[0] * u(rng), s.box[1] * u(rng), s.box[2] * u(rng));
      }
      if (fits(x, r)) {
        const vec3 v(sym(s.speed), sym(s.speed), sym(s.speed));
        const vec3 w(sym(s.spin), sym(s.spin), sym(s.spin)); // drawn always: same stream for both stores
        p.add(x, v, r, rho, species[k]);
        if constexpr (Rotation) p.rotation.omega.back() = w;
        placed = true;
      }
    }
    if (!placed) throw std::runtime_error("random_config: could not place a sphere; lower the density");
  }
  return p;
}

/// Touching pairs, and how many of them touch only through a periodic image.
struct contact_census {
  std::size_t contacts = 0, through_image = 0;
};
template <class Particles>
contact_census census(const Particles& p, const vec3& L, unsigned mask) {
  contact_census c;
  for (std::size_t i = 0; i < p.size(); ++i)
    for (std::size_t j = i + 1; j < p.size(); ++j) {
      const vec3 raw = p.position[i] - p.position[j];
      const vec3 d = min_image(raw, L, mask);
      if (d.norm() < p.radius[i] + p.radius[j]) {
        ++c.contacts;
        if ((raw - d).norm() > 0) ++c.through_image;
      }
    }
  return c;
}

} // namespace granular::test
