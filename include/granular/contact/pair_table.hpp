#pragma once
// Per species-pair law parameters, precomputed once (symmetric table, species count small).
#include <cstddef>
#include <functional>
#include <stdexcept>
#include <vector>

#include <granular/contact/material.hpp>
#include <granular/contact/mixing.hpp>
#include <granular/core/types.hpp>

namespace granular {

template <class Params>
class pair_table {
public:
  pair_table() = default;
  /// Fill with make(a, b) for every species pair a <= b (mirrored).
  pair_table(std::size_t n_species, const std::function<Params(std::size_t, std::size_t)>& make)
      : n_(n_species), data_(n_species * n_species) {
    for (std::size_t a = 0; a < n_; ++a)
      for (std::size_t b = a; b < n_; ++b) data_[a * n_ + b] = data_[b * n_ + a] = make(a, b);
  }
  const Params& operator()(std::size_t a, std::size_t b) const { return data_[a * n_ + b]; }
  std::size_t species() const { return n_; }

private:
  std::size_t n_ = 0;
  std::vector<Params> data_;
};

/// Particle-particle table of a material-based law for the given species materials.
template <class Law>
pair_table<typename Law::params> material_pair_table(const std::vector<material>& species, convention c) {
  if (species.empty()) throw std::invalid_argument("material_pair_table: no species");
  return pair_table<typename Law::params>(species.size(), [&](std::size_t a, std::size_t b) {
    return Law::params::from(pair_coefficients(species[a], species[b], c));
  });
}

/// Particle-wall parameters of a material-based law: one entry per particle species.
template <class Law>
std::vector<typename Law::params> material_wall_table(const std::vector<material>& species,
                                                      const material& wall, convention c) {
  std::vector<typename Law::params> out;
  for (const auto& m : species) out.push_back(Law::params::from(wall_coefficients(m, wall, c)));
  return out;
}

} // namespace granular
