#pragma once
// A uniform grid of cells, the one grid both neighbour searches bin spheres in: the step
// engine's verlet_list (refilled at each build) and the skip engine's local_verlet_rows (one
// sphere moved at a time). Three pieces:
//  - geometry (grid_axis): along each axis, cells of one width over a region, periodic (the
//    box [0, L), an integer number of cells, wrapped) or open (the spheres' bounding box,
//    clamped: its end cells reach to infinity); cells are at least `target` wide, at most
//    1024 per axis;
//  - storage (cell_block): the cells in one block, each with its own room, so that a query
//    reads neighbouring cells from one array. A block is filled at once by counting sort, or
//    one entry at a time (push appends, erase moves the last entry into the hole); a cell that
//    overflows re-lays the block with room for twice each cell's entries (at least 4), so the
//    block never holds more than 4 per cell + twice the entries + 2, whatever the crowding
//    (one room for all cells, widened for all, would hold cells x the largest occupancy);
//  - traversal (cell_grid::for_each_cell_near): the cells within a range of a point, z
//    slowest and x fastest, cells along an axis in increasing offset (wrapped or clipped, or
//    the whole axis once), less those whose nearest point is out of range. The order is the
//    same for any storage, so a search that keeps it finds its candidates in the same order.
#include <algorithm>
#include <array>
#include <cassert>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <span>
#include <utility>
#include <vector>

#include <granular/core/types.hpp>

namespace granular {

/// One axis of a grid: periodic (cells wrap) or open (clamped to the first and last).
struct grid_axis {
  real origin = 0, width = 1;
  std::int32_t count = 1, periodic = 0;

  /// Cells over [lo, lo + extent], at least `target` wide (never narrower, whatever the
  /// rounding of extent / target), at most 1024; on a periodic axis extent = L is tiled exactly.
  static grid_axis over(real lo, real extent, real target, bool periodic) {
    auto n = static_cast<std::int32_t>(std::clamp<real>(std::floor(extent / target), 1, 1024));
    if (n > 1 && extent / n < target) --n;
    grid_axis ax;
    ax.origin = lo;
    ax.count = n;
    ax.width = n > 1 ? extent / n : std::max(extent, target);
    ax.periodic = periodic ? 1 : 0;
    return ax;
  }

  /// The cell of coordinate x: wrapped on a periodic axis, clamped on an open one.
  std::int32_t cell(real x) const {
    const auto c = static_cast<std::int64_t>(std::floor((x - origin) / width));
    if (c >= 0 && c < count) return static_cast<std::int32_t>(c);
    if (periodic) return static_cast<std::int32_t>(((c % count) + count) % count);
    return c < 0 ? 0 : count - 1;
  }

  /// A lower bound of |x - y| for every y binned in cell e (the nearest image on a periodic
  /// axis, whose cells and x lie within [origin, origin + L]; an end cell of an open axis
  /// reaches to infinity), less 1e-7 of a width against the rounding of the binning and of
  /// the box length (~1e-16 of it). Zero for a NaN x.
  real gap(real x, std::int32_t e) const {
    real g;
    if (periodic) {
      const real L = width * count;
      real dc = std::abs(x - (origin + (static_cast<real>(e) + 0.5) * width));
      if (dc > 0.5 * L) dc = L - dc;
      g = dc - 0.5 * width;
    } else {
      const real lo = origin + static_cast<real>(e) * width, hi = lo + width;
      g = std::max(e > 0 ? lo - x : real(0), e < count - 1 ? x - hi : real(0));
    }
    return std::max<real>(0, g - 1e-7 * width);
  }

  /// The cells within `range` of x (range <= 4 widths: at most 9), in increasing offset from
  /// x's cell, wrapped or clipped, or the whole axis once when it has no more than 2 reach + 1
  /// cells; with each, a lower bound of the squared distance from x to its points along the
  /// axis (gap()). Returns how many.
  std::size_t near(real x, real range, std::array<std::int32_t, 9>& cells, std::array<real, 9>& gap2) const {
    const auto reach = static_cast<std::int32_t>(std::ceil(range / width));
    assert(reach <= 4);
    if (2 * reach + 1 >= count) { // the whole axis
      const auto n = static_cast<std::size_t>(std::min(count, 9));
      for (std::size_t e = 0; e < n; ++e) {
        cells[e] = static_cast<std::int32_t>(e);
        const real g = gap(x, cells[e]);
        gap2[e] = g * g;
      }
      return n;
    }
    // x lies u past the low face of cell c0, unwrapped (a periodic x rounded onto the box's far
    // face, or beyond it, keeps its offsets: cell c0 + d wraps to the same cell as cell(x) + d)
    // or clamped (beyond an end, u < 0 or u > width): a point in the cell d > 0 cells up lies at
    // least d width - u away, d < 0 cells down at least u - (d + 1) width, less 1e-7 of a width.
    const auto raw = static_cast<std::int64_t>(std::floor((x - origin) / width));
    const std::int64_t c0 = periodic ? raw : std::clamp<std::int64_t>(raw, 0, count - 1);
    const real u = x - (origin + static_cast<real>(c0) * width);
    const std::int32_t c = cell(x);
    std::size_t k = 0;
    for (std::int32_t d = -reach; d <= reach; ++d) {
      std::int32_t e = c + d; // count > 2 reach + 1: one wrap at most
      if (e < 0 || e >= count) {
        if (!periodic) continue;
        e += e < 0 ? count : -count;
      }
      const real g = d > 0 ? d * width - u : (d < 0 ? u - (d + 1) * width : real(0));
      const real gm = std::max<real>(0, g - 1e-7 * width);
      cells[k] = e;
      gap2[k++] = gm * gm;
    }
    return k;
  }
};

/// The region a grid covers: [0, L) on the periodic axes, the bounding box of the positions on
/// the open ones (zero for no positions).
template <class Positions, class Boundary>
std::pair<vec3, vec3> grid_region(const Positions& x, const Boundary& b) {
  vec3 lo = vec3::Zero(), hi = vec3::Zero();
  if (!x.empty()) lo = hi = x[0];
  for (const vec3& p : x)
    for (int a = 0; a < 3; ++a) {
      lo[a] = std::min(lo[a], p[a]);
      hi[a] = std::max(hi[a], p[a]);
    }
  for (int a = 0; a < 3; ++a)
    if (Boundary::is_periodic(a)) {
      lo[a] = 0;
      hi[a] = b.length[a];
    }
  return {lo, hi};
}

/// The cells of a grid in one block: cell c holds entries [start, start + size) of the block,
/// with room up to the next cell's start (a cell's start and size lie together: a query reads
/// one line per cell). A cell keeps the order of a vector: push appends, erase moves the last
/// entry into the hole, a re-layout copies each cell in order.
template <class Entry>
class cell_block {
public:
  /// `cells` empty cells with room for `room` entries each.
  void assign(std::size_t cells, std::size_t room = 4) {
    cell_.resize(cells + 1);
    for (std::size_t c = 0; c <= cells; ++c) cell_[c] = {static_cast<index_t>(c * room), 0};
    entries_.assign(cells * room, Entry{});
  }

  /// Every cell from scratch by counting sort: item k (of n) goes to cell `cell_of(k)` as
  /// `entry(k)`, each cell in the order of k, with no room to spare.
  template <class CellOf, class EntryOf>
  void fill(std::size_t cells, std::size_t n, CellOf&& cell_of, EntryOf&& entry) {
    cell_.assign(cells + 1, {0, 0});
    scratch_.resize(n);
    for (std::size_t k = 0; k < n; ++k) {
      scratch_[k] = static_cast<index_t>(cell_of(k));
      ++cell_[scratch_[k] + 1].start;
    }
    for (std::size_t c = 0; c < cells; ++c) cell_[c + 1].start += cell_[c].start;
    entries_.resize(n);
    for (std::size_t k = 0; k < n; ++k) {
      span_of& c = cell_[scratch_[k]];
      entries_[c.start + c.size++] = entry(k);
    }
  }

  std::size_t cells() const { return cell_.size() - 1; }
  std::span<const Entry> operator[](std::size_t c) const { return {entries_.data() + cell_[c].start, cell_[c].size}; }
  Entry& at(std::size_t c, index_t m) { return entries_[cell_[c].start + m]; }

  /// Appends e to cell c; returns its slot.
  index_t push(std::size_t c, const Entry& e) {
    if (cell_[c].start + cell_[c].size == cell_[c + 1].start) relayout(c);
    entries_[cell_[c].start + cell_[c].size] = e;
    return cell_[c].size++;
  }
  /// Removes the entry of slot m from cell c (the last one takes its place); returns the entry
  /// that moved.
  Entry erase(std::size_t c, index_t m) {
    const Entry last = entries_[cell_[c].start + --cell_[c].size];
    entries_[cell_[c].start + m] = last;
    return last;
  }

  std::size_t memory_bytes() const {
    return entries_.capacity() * sizeof(Entry) + cell_.capacity() * sizeof(span_of) + scratch_.capacity() * sizeof(index_t);
  }

private:
  struct span_of {
    index_t start, size;
  };

  /// Room for twice the entries of each cell (at least 4), and one more in cell `full`.
  void relayout(std::size_t full) {
    std::vector<span_of> cell(cell_.size(), {0, 0});
    for (std::size_t c = 0; c + 1 < cell_.size(); ++c) {
      cell[c].size = cell_[c].size;
      cell[c + 1].start = cell[c].start + std::max<index_t>(4, 2 * (cell_[c].size + (c == full ? 1 : 0)));
    }
    std::vector<Entry> entries(cell.back().start);
    for (std::size_t c = 0; c + 1 < cell_.size(); ++c)
      std::copy_n(entries_.begin() + cell_[c].start, cell_[c].size, entries.begin() + cell[c].start);
    entries_.swap(entries);
    cell_.swap(cell);
  }

  std::vector<Entry> entries_;
  std::vector<span_of> cell_{span_of{0, 0}}; ///< per cell, and one past the last (its start: the block's room)
  std::vector<index_t> scratch_;             ///< fill's cell of each item
};

/// A grid: its axes and its cells.
template <class Entry>
struct cell_grid {
  std::array<grid_axis, 3> axes{};
  cell_block<Entry> cells;

  /// Lays the axes over [lo, hi] (the cells are the caller's to assign or fill) with cells at
  /// least `own_range` wide (2 R + skin for the grid's largest radius R: two of its spheres in
  /// range lie in the same or adjacent cells) and at least a quarter of `widest_range`, the
  /// widest query it serves (R_max + R + skin), which then spans at most 9 cells per axis.
  template <class Boundary>
  void lay_out(const vec3& lo, const vec3& hi, real own_range, real widest_range) {
    const real target = std::max(own_range, widest_range / 4);
    for (int a = 0; a < 3; ++a)
      axes[static_cast<std::size_t>(a)] = grid_axis::over(lo[a], hi[a] - lo[a], target, Boundary::is_periodic(a));
  }

  std::size_t cell_count() const { return static_cast<std::size_t>(axes[0].count) * axes[1].count * axes[2].count; }
  std::size_t flat(std::int32_t cx, std::int32_t cy, std::int32_t cz) const {
    return (static_cast<std::size_t>(cz) * axes[1].count + cy) * axes[0].count + cx;
  }
  std::size_t cell_index(const vec3& x) const { return flat(axes[0].cell(x[0]), axes[1].cell(x[1]), axes[2].cell(x[2])); }

  /// visit(cell) for every cell that may hold a point within `range` of x (range at most the
  /// widest_range of lay_out), in traversal order (see the top of this file). A cell whose
  /// nearest point lies out of range is not visited: the candidates met, and their order, are those of visiting
  /// every cell, less some out of range.
  template <class Visit>
  void for_each_cell_near(const vec3& x, real range, Visit&& visit) const {
    const real range2 = range * range;
    // per axis, the listed cells and a lower bound of the squared distance to each (only the
    // first m[a] are written and read)
    std::array<std::array<std::int32_t, 9>, 3> c;
    std::array<std::array<real, 9>, 3> gap2;
    std::array<std::size_t, 3> m;
    for (std::size_t a = 0; a < 3; ++a) m[a] = axes[a].near(x[a], range, c[a], gap2[a]);
    for (std::size_t az = 0; az < m[2]; ++az)
      for (std::size_t ay = 0; ay < m[1]; ++ay) {
        const real gyz = gap2[2][az] + gap2[1][ay];
        if (!(gyz < range2)) continue;
        for (std::size_t ax = 0; ax < m[0]; ++ax)
          if (gyz + gap2[0][ax] < range2) visit(flat(c[0][ax], c[1][ay], c[2][az]));
      }
  }

  std::size_t memory_bytes() const { return cells.memory_bytes(); }
};

} // namespace granular
