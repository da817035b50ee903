#pragma once
// Verlet rows refreshed one sphere at a time (the neighbour structure of free-flight
// skipping, docs/free-flight.md). Each sphere i keeps its own reference position r_i, taken
// when its row was last refreshed, and the structure keeps the invariant
//
//     every pair with |r_i - r_j| < R_i + R_j + skin is in the rows of i and j,
//
// with minimum-image distances. While every sphere stays within skin/2 of its own reference,
// |x_i - x_j| >= |r_i - r_j| - skin > R_i + R_j for every pair outside the rows, so the rows
// hold every pair that can touch (Verlet 1967, with references that need not be taken at the
// same time). A sphere that reaches skin/2 refreshes alone: its reference moves to its
// position, its pairs out of range are dropped (a touching pair never is), the pairs now in
// range are added from a grid of the references. Nothing is set by the fastest sphere: a slow
// sphere keeps its row for as long as it stays within its skin.
//
// Pairs live in a pool (ids reused through a free list); a pair holds its two spheres (lower
// index first, as in the half list), one contact history and the touch flag. A row is the
// list of the sphere's pair ids, in the order they were added: the order of the pair pass,
// hence deterministic. The references are binned in one grid per size class (up to four
// distinct radii; more share one grid), each with cells at least 2 R_class + skin wide,
// wrapped on the periodic axes and clamped on the open ones: a small sphere among large ones
// scans few candidates (at the paper's (0.2, 1.0), about 20 instead of 120). The cells of a
// grid lie in one block with the same room each, so a query reads neighbouring cells from one
// array (a cell of its own heap block cost a cache miss per cell visited), and skips a cell
// whose nearest point is out of range.
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <span>
#include <type_traits>
#include <vector>

#include <granular/contact/history.hpp>
#include <granular/core/types.hpp>

namespace granular {

template <class History>
class local_verlet_rows {
public:
  static constexpr bool has_history = !std::is_empty_v<History>;
  using pair_id = index_t;
  /// An entry of a row: the pair and the partner (so the pass needs not look the pair up).
  struct row_entry {
    pair_id pair;
    index_t partner;
    friend bool operator==(const row_entry&, const row_entry&) = default;
  };

  /// Rows from scratch for positions x (wrapped), radii R and the skin.
  template <class Particles, class Boundary>
  void build(const Particles& p, const Boundary& b, real skin) {
    const std::size_t n = p.size();
    skin_ = skin;
    make_grids(p, b);
    ref_.assign(n, vec3::Zero());
    cell_of_.assign(n, 0);
    slot_.assign(n, 0);
    rows_.assign(n, {});
    first_.clear(); second_.clear(); hist_.clear(); touch_.clear(); free_.clear(); mark_.clear();
    for (std::size_t i = 0; i < n; ++i) {
      ref_[i] = p.position[i];
      insert(static_cast<index_t>(i), grids_[class_of_[i]].cell_index(ref_[i]));
    }
    for (std::size_t i = 0; i < n; ++i)
      add_partners(p, b, static_cast<index_t>(i), [&](index_t j) { return j > static_cast<index_t>(i); }, [](pair_id, index_t) {});
  }

  std::size_t size() const { return rows_.size(); }
  std::size_t pool_size() const { return first_.size(); }
  real skin() const { return skin_; }
  const vec3& reference(std::size_t i) const { return ref_[i]; }
  /// |x - r_i|^2 (no image: x and r_i are unwrapped alike between refreshes).
  real displacement2(std::size_t i, const vec3& x) const { return (x - ref_[i]).squaredNorm(); }

  const std::vector<row_entry>& row(std::size_t i) const { return rows_[i]; }
  index_t first(pair_id k) const { return first_[k]; }
  index_t second(pair_id k) const { return second_[k]; }
  index_t other(pair_id k, index_t i) const { return first_[k] ^ second_[k] ^ i; }
  /// The pair of i and j, or -1 when they share none.
  std::int64_t find(index_t i, index_t j) const {
    for (const row_entry& e : rows_[i])
      if (e.partner == j) return e.pair;
    return -1;
  }

  History& history(pair_id k) { return hist_[k]; }
  const History& history(pair_id k) const { return hist_[k]; }
  bool touching(pair_id k) const { return touch_[k] != 0; }
  void mark_touching(pair_id k) { touch_[k] = 1; }
  void forget(pair_id k) {
    clear_history(hist_[k]);
    touch_[k] = 0;
  }
  /// A step the user keeps with a pair (free-flight skipping: how far its contact prediction
  /// reaches); -1 for a pair just added.
  std::int64_t mark(pair_id k) const { return mark_[k]; }
  void set_mark(pair_id k, std::int64_t step) { mark_[k] = step; }

  /// Sphere i (now at x, wrapped) takes x as its reference; its row loses the pairs out of
  /// range that do not touch and gains those in range. on_new(k, j) for each new pair.
  template <class Particles, class Boundary, class OnNew>
  [[gnu::noinline]] void refresh(const Particles& p, const Boundary& b, index_t i, const vec3& x, OnNew&& on_new) {
    ref_[i] = x;
    const std::size_t c = grids_[class_of_[i]].cell_index(x);
    if (c != cell_of_[i]) {
      erase(i);
      insert(i, c);
    } else {
      grids_[class_of_[i]].cells.at(c, slot_[i]).reference = x;
    }
    auto& row = rows_[i];
    std::size_t kept = 0;
    for (std::size_t m = 0; m < row.size(); ++m) {
      const auto [k, j] = row[m];
      if (touch_[k] || in_range(p, b, i, j)) {
        row[kept++] = row[m];
        continue;
      }
      auto& rj = rows_[j];
      rj.erase(std::find(rj.begin(), rj.end(), row_entry{k, i}));
      free_.push_back(k);
    }
    row.resize(kept);
    add_partners(p, b, i, [&](index_t j) { return find(i, j) < 0; }, on_new);
  }

  template <class Archive>
  void save(Archive& a) const {
    a.put(skin_); a.put(ref_); a.put(cell_of_); a.put(class_of_);
    a.put(first_); a.put(second_); a.put(hist_); a.put(touch_); a.put(free_); a.put(mark_);
    put_nested(a, rows_);
    a.put(std::uint64_t{grids_.size()});
    for (const auto& g : grids_) {
      a.put(g.axes); a.put(g.radius);
      a.put(std::uint64_t{g.cells.cells()}); // the spheres of each cell (the references are ref_)
      std::vector<index_t> spheres;
      for (std::size_t c = 0; c < g.cells.cells(); ++c) {
        spheres.clear();
        for (const cell_entry& e : g.cells[c]) spheres.push_back(e.sphere);
        a.put(spheres);
      }
    }
  }
  template <class Archive>
  void load(Archive& a) {
    a.get(skin_); a.get(ref_); a.get(cell_of_); a.get(class_of_);
    a.get(first_); a.get(second_); a.get(hist_); a.get(touch_); a.get(free_); a.get(mark_);
    get_nested(a, rows_);
    std::uint64_t grids = 0;
    a.get(grids);
    grids_.assign(grids, {});
    for (auto& g : grids_) {
      a.get(g.axes); a.get(g.radius);
      std::vector<std::vector<index_t>> spheres;
      get_nested(a, spheres);
      g.cells.assign(spheres.size());
      for (std::size_t c = 0; c < spheres.size(); ++c)
        for (const index_t j : spheres[c]) g.cells.push(c, {ref_[j], j});
    }
    slot_.assign(ref_.size(), 0);
    for (const auto& g : grids_)
      for (std::size_t c = 0; c < g.cells.cells(); ++c) {
        const auto cell = g.cells[c];
        for (std::size_t m = 0; m < cell.size(); ++m) slot_[cell[m].sphere] = static_cast<index_t>(m);
      }
  }

  std::size_t memory_bytes() const {
    std::size_t b = ref_.capacity() * sizeof(vec3) + (cell_of_.capacity() + slot_.capacity()) * sizeof(index_t) +
                    (first_.capacity() + second_.capacity() + free_.capacity()) * sizeof(index_t) + touch_.capacity() +
                    mark_.capacity() * sizeof(std::int64_t) +
                    hist_.capacity() * sizeof(History) + class_of_.capacity();
    for (const auto& r : rows_) b += r.capacity() * sizeof(row_entry) + sizeof(r);
    for (const auto& g : grids_) b += g.cells.memory_bytes();
    return b;
  }

private:
  /// One axis of a grid: periodic (cells wrap) or open (clamped to the first and last).
  struct grid_axis {
    real origin = 0, width = 1;
    std::int32_t count = 1, periodic = 0;
    std::int32_t cell(real x) const {
      const auto c = static_cast<std::int64_t>(std::floor((x - origin) / width));
      if (periodic) return static_cast<std::int32_t>(((c % count) + count) % count);
      return static_cast<std::int32_t>(std::clamp<std::int64_t>(c, 0, count - 1));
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
    /// The distinct cells within `reach` of c (wrapped or clamped), in increasing offset.
    std::size_t around(std::int32_t c, std::int32_t reach, std::array<std::int32_t, 9>& out) const {
      if (2 * reach + 1 >= count) { // the whole axis
        for (std::int32_t e = 0; e < count && e < 9; ++e) out[static_cast<std::size_t>(e)] = e;
        return static_cast<std::size_t>(std::min(count, 9));
      }
      std::size_t k = 0;
      for (std::int32_t d = -reach; d <= reach; ++d) {
        const std::int32_t e = periodic ? (c + d + count) % count : c + d;
        if (e >= 0 && e < count) out[k++] = e;
      }
      return k;
    }
  };
  /// A sphere in a cell, with a copy of its reference: a query reads the cell in order
  /// instead of each candidate's reference elsewhere (a cache miss per candidate).
  struct cell_entry {
    vec3 reference;
    index_t sphere;
  };
  /// The cells of a grid in one block, each with room for the same number of entries (doubled
  /// for all when one overflows), so that a query reads neighbouring cells from one array
  /// instead of one heap block each. A cell keeps the order of a vector: push appends, and
  /// erase moves the last entry into the hole.
  struct cell_block {
    std::vector<cell_entry> entries; ///< cell c's entries at [c room, c room + size[c])
    std::vector<index_t> size;
    std::size_t room = 4;
    void assign(std::size_t cells) {
      size.assign(cells, 0);
      entries.assign(cells * room, {});
    }
    std::size_t cells() const { return size.size(); }
    std::span<const cell_entry> operator[](std::size_t c) const { return {entries.data() + c * room, size[c]}; }
    cell_entry& at(std::size_t c, index_t m) { return entries[c * room + m]; }
    /// Appends e to cell c; returns its slot.
    index_t push(std::size_t c, const cell_entry& e) {
      if (size[c] == room) widen();
      entries[c * room + size[c]] = e;
      return size[c]++;
    }
    /// Removes the entry of slot m from cell c (the last one takes its place); returns the
    /// entry that moved.
    cell_entry erase(std::size_t c, index_t m) {
      const cell_entry last = entries[c * room + --size[c]];
      entries[c * room + m] = last;
      return last;
    }
    std::size_t memory_bytes() const { return entries.capacity() * sizeof(cell_entry) + size.capacity() * sizeof(index_t); }

  private:
    void widen() {
      std::vector<cell_entry> wider(entries.size() * 2);
      for (std::size_t c = 0; c < size.size(); ++c)
        std::copy_n(entries.begin() + static_cast<std::ptrdiff_t>(c * room), size[c], wider.begin() + static_cast<std::ptrdiff_t>(2 * c * room));
      entries.swap(wider);
      room *= 2;
    }
  };
  /// The references of one size class binned in cells at least 2 R + skin wide.
  struct grid {
    std::array<grid_axis, 3> axes{};
    real radius = 0; ///< the class's largest radius
    cell_block cells;
    std::size_t flat(std::int32_t cx, std::int32_t cy, std::int32_t cz) const {
      return (static_cast<std::size_t>(cz) * axes[1].count + cy) * axes[0].count + cx;
    }
    std::size_t cell_index(const vec3& x) const { return flat(axes[0].cell(x[0]), axes[1].cell(x[1]), axes[2].cell(x[2])); }
  };

  /// Size classes (distinct radii, at most four; more share one class) and their grids.
  template <class Particles, class Boundary>
  void make_grids(const Particles& p, const Boundary& b) {
    std::vector<real> radii(p.radius.begin(), p.radius.end());
    std::sort(radii.begin(), radii.end());
    radii.erase(std::unique(radii.begin(), radii.end()), radii.end());
    if (radii.size() > 4) radii = {radii.back()};
    grids_.assign(radii.size(), {});
    class_of_.assign(p.size(), 0);
    for (std::size_t i = 0; i < p.size(); ++i)
      class_of_[i] = static_cast<std::uint8_t>(std::lower_bound(radii.begin(), radii.end(), p.radius[i]) - radii.begin());
    for (std::size_t c = 0; c < radii.size(); ++c) {
      grid& g = grids_[c];
      g.radius = radii[c];
      for (int a = 0; a < 3; ++a) {
        grid_axis& ax = g.axes[static_cast<std::size_t>(a)];
        real lo = 0, extent = b.length[a];
        if (!Boundary::is_periodic(a)) {
          lo = p.size() ? p.position[0][a] : 0;
          real hi = lo;
          for (std::size_t i = 0; i < p.size(); ++i) {
            lo = std::min(lo, p.position[i][a]);
            hi = std::max(hi, p.position[i][a]);
          }
          extent = hi - lo;
        }
        // a query reaches at most 4 cells each way: R_i + R + skin <= 4 widths for any R_i
        const real min_width = std::max(2 * g.radius + skin_, (radii.back() + g.radius + skin_) / 4);
        ax.periodic = Boundary::is_periodic(a) ? 1 : 0;
        ax.count = static_cast<std::int32_t>(std::clamp<real>(std::floor(extent / min_width), 1, 1024));
        ax.origin = lo;
        ax.width = ax.count > 1 ? extent / ax.count : min_width;
      }
      g.cells.assign(static_cast<std::size_t>(g.axes[0].count) * g.axes[1].count * g.axes[2].count);
    }
  }

  template <class Particles, class Boundary>
  bool in_range(const Particles& p, const Boundary& b, index_t i, index_t j) const {
    vec3 d = ref_[i] - ref_[j];
    b.minimum_image(d);
    const real s = p.radius[i] + p.radius[j] + skin_;
    return d.squaredNorm() < s * s;
  }

  /// Adds a pair (i, j) for every j in range of i's reference that `wanted(j)`, in grid order.
  template <class Particles, class Boundary, class Wanted, class OnNew>
  void add_partners(const Particles& p, const Boundary& b, index_t i, Wanted&& wanted, OnNew&& on_new) {
    const vec3& x = ref_[i];
    const real ri = p.radius[i];
    for (const grid& g : grids_) {
      const real range = ri + g.radius + skin_, range2 = range * range;
      std::array<std::array<std::int32_t, 9>, 3> c{};
      std::array<std::size_t, 3> m{};
      std::array<std::array<real, 9>, 3> gap2{}; // per listed cell, a lower bound of the squared distance along the axis
      for (std::size_t a = 0; a < 3; ++a) {
        const auto reach = static_cast<std::int32_t>(std::ceil(range / g.axes[a].width)); // <= 4 (make_grids)
        m[a] = g.axes[a].around(g.axes[a].cell(x[a]), reach, c[a]);
        for (std::size_t q = 0; q < m[a]; ++q) {
          const real gq = g.axes[a].gap(x[a], c[a][q]);
          gap2[a][q] = gq * gq;
        }
      }
      // A cell whose nearest point lies out of range holds no candidate in range: it is not read
      // (the candidates read, and their order, are those of reading every cell).
      for (std::size_t az = 0; az < m[2]; ++az)
        for (std::size_t ay = 0; ay < m[1]; ++ay) {
          const real gyz = gap2[2][az] + gap2[1][ay];
          if (!(gyz < range2)) continue;
          for (std::size_t ax = 0; ax < m[0]; ++ax) {
            if (!(gyz + gap2[0][ax] < range2)) continue;
            for (const cell_entry& e : g.cells[g.flat(c[0][ax], c[1][ay], c[2][az])]) {
              if (e.sphere == i) continue;
              vec3 d = x - e.reference;
              b.minimum_image(d);
              const real d2 = d.squaredNorm();
              if (!(d2 < range2)) continue; // out of range of the class's largest radius
              const index_t j = e.sphere;
              const real s = ri + p.radius[j] + skin_; // as in_range
              if (d2 < s * s && wanted(j)) on_new(add_pair(i, j), j);
            }
          }
        }
    }
  }

  pair_id add_pair(index_t i, index_t j) {
    pair_id k;
    if (!free_.empty()) {
      k = free_.back();
      free_.pop_back();
    } else {
      k = static_cast<pair_id>(first_.size());
      first_.push_back(0); second_.push_back(0); hist_.push_back(zero_history<History>()); touch_.push_back(0);
      mark_.push_back(-1);
    }
    first_[k] = std::min(i, j);
    second_[k] = std::max(i, j);
    hist_[k] = zero_history<History>();
    touch_[k] = 0;
    mark_[k] = -1;
    rows_[i].push_back({k, j});
    rows_[j].push_back({k, i});
    return k;
  }

  void insert(index_t i, std::size_t c) {
    cell_of_[i] = static_cast<index_t>(c);
    slot_[i] = grids_[class_of_[i]].cells.push(c, {ref_[i], i});
  }
  void erase(index_t i) {
    const cell_entry moved = grids_[class_of_[i]].cells.erase(cell_of_[i], slot_[i]);
    slot_[moved.sphere] = slot_[i];
  }

  template <class Archive, class T>
  static void put_nested(Archive& a, const std::vector<std::vector<T>>& v) {
    a.put(std::uint64_t{v.size()});
    for (const auto& x : v) a.put(x);
  }
  template <class Archive, class T>
  static void get_nested(Archive& a, std::vector<std::vector<T>>& v) {
    std::uint64_t n = 0;
    a.get(n);
    v.assign(n, {});
    for (auto& x : v) a.get(x);
  }

  real skin_ = 0;
  std::vector<grid> grids_;
  std::vector<std::uint8_t> class_of_;
  std::vector<vec3> ref_;
  std::vector<index_t> cell_of_, slot_;
  std::vector<index_t> first_, second_, free_;
  std::vector<History> hist_;
  std::vector<std::uint8_t> touch_;
  std::vector<std::int64_t> mark_;
  std::vector<std::vector<row_entry>> rows_;
};

} // namespace granular
