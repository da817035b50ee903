#pragma once
// A uniform grid of cells over the box, filled by counting sort (no per-cell allocation).
// Periodic axes span [0, L) with an integer number of cells; open axes span the particles'
// bounding box.
#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <vector>

#include <granular/core/types.hpp>

namespace granular {

struct cell_grid {
  std::array<int, 3> cells{1, 1, 1};
  vec3 origin = vec3::Zero();
  vec3 size = vec3::Ones(); ///< cell edge per axis
  std::vector<index_t> start; ///< first item of cell c is items[start[c]]
  std::vector<index_t> items; ///< particle indices, grouped by cell

  int linear(int cx, int cy, int cz) const { return (cz * cells[1] + cy) * cells[0] + cx; }

  int coord(const vec3& x, int a) const {
    const int c = static_cast<int>(std::floor((x[a] - origin[a]) / size[a]));
    return std::clamp(c, 0, cells[a] - 1);
  }

  /// Lay the grid: `lo`, `hi` bound the region per axis, `target` is the wanted cell edge.
  /// On periodic axes the cell edge is L / floor(L / target) >= target.
  void layout(const vec3& lo, const vec3& hi, real target, unsigned periodic_mask) {
    for (int a = 0; a < 3; ++a) {
      const real extent = std::max(hi[a] - lo[a], target);
      int n = static_cast<int>(std::floor(extent / target));
      n = std::clamp(n, 1, 1 << 10);
      cells[a] = n;
      origin[a] = lo[a];
      size[a] = ((periodic_mask >> a) & 1u) ? extent / n : std::max(extent / n, target);
    }
  }

  /// Sort the given particle indices into cells.
  template <class Positions, class Indices>
  void fill(const Positions& x, const Indices& which) {
    const std::size_t nc = static_cast<std::size_t>(cells[0]) * cells[1] * cells[2];
    start.assign(nc + 1, 0);
    cell_of_.resize(which.size());
    for (std::size_t k = 0; k < which.size(); ++k) {
      const vec3& p = x[which[k]];
      const int c = linear(coord(p, 0), coord(p, 1), coord(p, 2));
      cell_of_[k] = c;
      ++start[c + 1];
    }
    for (std::size_t c = 0; c < nc; ++c) start[c + 1] += start[c];
    items.resize(which.size());
    fill_pos_.assign(start.begin(), start.end() - 1);
    for (std::size_t k = 0; k < which.size(); ++k) items[fill_pos_[cell_of_[k]]++] = which[k];
  }

  std::size_t memory_bytes() const {
    return (start.capacity() + items.capacity() + fill_pos_.capacity()) * sizeof(index_t) +
           cell_of_.capacity() * sizeof(int);
  }

private:
  std::vector<int> cell_of_;
  std::vector<index_t> fill_pos_;
};

} // namespace granular
