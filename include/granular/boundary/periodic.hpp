#pragma once
// Periodic boundaries on a compile-time set of axes (bit 0 = x, 1 = y, 2 = z); the other
// axes are open. Positions are wrapped into [0, L) when the neighbour list is rebuilt;
// between rebuilds a separation is at most a few skins outside [-L/2, L/2], so the minimum
// image needs at most one correction per axis (the loop form stays exact for any drift).
#include <cmath>

#include <granular/core/types.hpp>

namespace granular {

template <unsigned Mask>
struct periodic {
  static constexpr unsigned periodic_mask = Mask;
  vec3 length = vec3::Ones(); ///< box side on periodic axes [m] (others unused)

  static constexpr bool is_periodic(int axis) { return (Mask >> axis) & 1u; }

  // always inline: called per row entry in the skip engine's pair pass, where GCC kept it out of line
  [[gnu::always_inline]] void minimum_image(vec3& d) const {
    if constexpr (is_periodic(0)) image_axis(d[0], length[0]);
    if constexpr (is_periodic(1)) image_axis(d[1], length[1]);
    if constexpr (is_periodic(2)) image_axis(d[2], length[2]);
  }
  static void image_axis(real& d, real L) {
    // Between list rebuilds a separation is at most one box length off: one test, rarely
    // taken; the loop keeps it exact for any drift (all_pairs never rewraps).
    while (std::abs(d) > 0.5 * L) d -= std::copysign(L, d);
  }
  void wrap(vec3& x) const {
    for (int a = 0; a < 3; ++a) {
      if (!is_periodic(a) || !std::isfinite(x[a])) continue;
      const real L = length[a];
      x[a] -= L * std::floor(x[a] / L);
      if (x[a] >= L) x[a] -= L; // rounding of the line above
      if (x[a] < 0) x[a] = 0;
    }
  }
};

using open_boundary = periodic<0u>;
using periodic_xy = periodic<0b011u>;
using periodic_xyz = periodic<0b111u>;

} // namespace granular
