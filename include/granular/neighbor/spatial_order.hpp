#pragma once
// Spatial order of the spheres: a renumbering that puts spheres close in space close in memory.
// Placement is random, so without it the partners of a sphere lie anywhere in the arrays, every
// pair check misses the cache, and on a team most partners belong to another thread (whose core
// has just written their positions). Sorted by cells with x the slowest index, the contiguous
// blocks that work_sharing.hpp hands to the threads are slabs across x, and a thread's partners
// are its own except along two planes.
//
// A renumbering is an array `order`: the sphere in new slot k was in old slot order[k]. The
// simulation keeps an id per slot for its outputs (simulation::id), so that dumps and faults
// still name spheres by the number they had when the scene was built.
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <utility>
#include <vector>

#include <granular/core/particles.hpp>
#include <granular/core/types.hpp>

namespace granular {

/// The permutation that sorts positions by cell of width `cell` (x slowest, then y, then z),
/// ties kept in their present order, so the result is deterministic. An axis spans at most
/// 2^21 cells (wider cells where spheres spread far, as in an open box), so keys never overflow.
inline std::vector<index_t> cell_order(const std::vector<vec3>& x, real cell) {
  const std::size_t n = x.size();
  std::vector<index_t> order(n);
  if (n == 0) return order;
  vec3 lo = x[0], hi = x[0];
  for (const vec3& p : x) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  constexpr real max_cells = real(1 << 21);
  std::uint64_t cells[3];
  real width[3];
  for (int a = 0; a < 3; ++a) {
    width[a] = std::max(cell, (hi[a] - lo[a]) / (max_cells - 1));
    cells[a] = static_cast<std::uint64_t>(std::floor((hi[a] - lo[a]) / width[a])) + 1;
  }
  std::vector<std::pair<std::uint64_t, index_t>> key(n);
  for (std::size_t i = 0; i < n; ++i) {
    std::uint64_t c[3];
    for (int a = 0; a < 3; ++a)
      c[a] = std::min(static_cast<std::uint64_t>(std::floor((x[i][a] - lo[a]) / width[a])), cells[a] - 1);
    key[i] = {(c[0] * cells[1] + c[1]) * cells[2] + c[2], static_cast<index_t>(i)};
  }
  std::sort(key.begin(), key.end());
  for (std::size_t k = 0; k < n; ++k) order[k] = key[k].second;
  return order;
}

/// The cell order of a store's spheres, cells of one largest diameter (a sphere's partners are
/// then in its own cell or the next ones).
template <bool Rot>
std::vector<index_t> cell_order(const particle_store<Rot>& p) {
  if (p.size() == 0) return {};
  return cell_order(p.position, 2 * *std::max_element(p.radius.begin(), p.radius.end()));
}

/// The inverse of a renumbering: new_of_old[order[k]] = k.
inline std::vector<index_t> inverse_order(const std::vector<index_t>& order) {
  std::vector<index_t> inv(order.size());
  for (std::size_t k = 0; k < order.size(); ++k) inv[order[k]] = static_cast<index_t>(k);
  return inv;
}

/// v[k] <- v[order[k]] for every k.
template <class T, class A>
void apply_order(std::vector<T, A>& v, const std::vector<index_t>& order) {
  std::vector<T, A> out;
  out.reserve(v.size());
  for (const index_t o : order) out.push_back(v[o]);
  v.swap(out);
}

/// Every per-particle array of p renumbered: slot k now holds the sphere of old slot order[k].
template <bool Rot>
void apply_order(particle_store<Rot>& p, const std::vector<index_t>& order) {
  p.for_each_field([&](auto& field) { apply_order(field, order); });
}

} // namespace granular
