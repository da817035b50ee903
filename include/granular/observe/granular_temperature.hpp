#pragma once
// Granular temperature per species, as velocity variances [m^2/s^2] with the species' mean
// velocity subtracted per frame: T_h = (var(v_x) + var(v_y))/2, T_z = var(v_z).
// Also the kinetic energy (translational + rotational) of the whole system.
#include <cstddef>
#include <vector>

#include <granular/core/particles.hpp>

namespace granular {

struct species_temperature {
  real horizontal = 0;
  real vertical = 0;
};

template <bool Rot>
std::vector<species_temperature> temperatures(const particle_store<Rot>& p, std::size_t n_species) {
  std::vector<vec3> mean(n_species, vec3::Zero());
  std::vector<std::size_t> count(n_species, 0);
  for (std::size_t i = 0; i < p.size(); ++i) {
    mean[p.species[i]] += p.velocity[i];
    ++count[p.species[i]];
  }
  for (std::size_t s = 0; s < n_species; ++s)
    if (count[s]) mean[s] /= static_cast<real>(count[s]);
  std::vector<vec3> var(n_species, vec3::Zero());
  for (std::size_t i = 0; i < p.size(); ++i) var[p.species[i]] += (p.velocity[i] - mean[p.species[i]]).cwiseAbs2();
  std::vector<species_temperature> out(n_species);
  for (std::size_t s = 0; s < n_species; ++s)
    if (count[s]) {
      const vec3 v = var[s] / static_cast<real>(count[s]);
      out[s] = {0.5 * (v.x() + v.y()), v.z()};
    }
  return out;
}

template <bool Rot>
real kinetic_energy(const particle_store<Rot>& p) {
  real e = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    e += 0.5 * p.mass[i] * p.velocity[i].squaredNorm();
    if constexpr (Rot) e += 0.5 / p.rotation.inv_inertia[i] * p.rotation.omega[i].squaredNorm();
  }
  return e;
}

/// Running mean of per-species temperatures over sampled frames.
struct temperature_average {
  std::vector<species_temperature> sum;
  std::size_t frames = 0;

  void add(const std::vector<species_temperature>& t) {
    if (sum.size() < t.size()) sum.resize(t.size());
    for (std::size_t s = 0; s < t.size(); ++s) {
      sum[s].horizontal += t[s].horizontal;
      sum[s].vertical += t[s].vertical;
    }
    ++frames;
  }
  species_temperature mean(std::size_t s) const {
    if (frames == 0 || s >= sum.size()) return {};
    return {sum[s].horizontal / static_cast<real>(frames), sum[s].vertical / static_cast<real>(frames)};
  }
};

} // namespace granular
