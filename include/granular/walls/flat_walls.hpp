#pragma once
// Flat frictional walls normal to z, moving together with one motion policy. Each wall is a
// body of infinite radius and mass (LAMMPS fix wall/gran): delta = R_i - distance to the
// plane, R_eff = R_i, m_eff = m_i, and its velocity enters the relative velocity.
#include <array>
#include <cstddef>

#include <granular/core/types.hpp>
#include <granular/walls/motion.hpp>

namespace granular {

/// One plane: rest height z0; side = +1 if the particles are above it (a floor),
/// -1 if below it (a lid).
struct wall_plane {
  real z0;
  int side;
};

template <class Motion, std::size_t N>
struct flat_walls {
  static constexpr std::size_t count = N;
  using motion_type = Motion;
  std::array<wall_plane, N> planes;
  Motion motion{};

  real height(std::size_t k, real t) const { return planes[k].z0 + motion.displacement(t); }
  real velocity(std::size_t, real t) const { return motion.velocity(t); }
  int side(std::size_t k) const { return planes[k].side; }
};

/// The paper's slab: a floor at z = V(t) and a lid at z = H + V(t).
template <class Motion>
using slab_walls = flat_walls<Motion, 2>;

template <class Motion>
slab_walls<Motion> make_slab(real H, Motion m) {
  return slab_walls<Motion>{{wall_plane{0.0, +1}, wall_plane{H, -1}}, m};
}

/// A scene without walls: count = 0, so the simulation compiles no wall code.
struct no_walls {
  static constexpr std::size_t count = 0;
};

} // namespace granular
