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
// A pair is named by its id in the simulation's contact store (contact/pair_contact_store.hpp), which
// holds its history and touch flag and reuses the ids of dropped pairs; the rows keep each
// pair's two spheres (lower index first, as in the half list) and a mark. At the start the
// rows take the ids of the pairs they share with the step engine's list, so no history moves.
// A row is the list of the sphere's pair ids, in the order they were added: the order of the
// pair pass, hence deterministic. The references are binned in one grid per size class (up to four
// distinct radii; more share one grid), each with cells at least 2 R_class + skin wide,
// wrapped on the periodic axes and clamped on the open ones (neighbor/cell_grid.hpp, the grid
// of the step engine's verlet_list too): a small sphere among large ones scans few candidates
// (at the paper's (0.2, 1.0), about 20 instead of 120). The cells of a grid lie in one block,
// each with its own room, so a query reads neighbouring cells from one array (a cell of its
// own heap block cost a cache miss per cell visited), and skips a cell whose nearest point is
// out of range.
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <span>
#include <vector>

#include <granular/contact/pair_contact_store.hpp>
#include <granular/core/types.hpp>
#include <granular/neighbor/cell_grid.hpp>

namespace granular {

template <class History>
class local_verlet_rows {
public:
  using pair_id = index_t;
  /// An entry of a row: the pair and the partner (so the pass needs not look the pair up).
  struct row_entry {
    pair_id pair;
    index_t partner;
    friend bool operator==(const row_entry&, const row_entry&) = default;
  };

  /// Every pair a new id (build's default).
  struct new_ids {
    index_t operator()(index_t, index_t) const { return contact_source::none; }
  };

  /// Rows from scratch for positions x (wrapped), radii R and the skin. A pair (i, j), i < j,
  /// takes the id adopt(i, j) (a contact of the store that it keeps, with its history), or a
  /// new one when that is contact_source::none.
  template <class Particles, class Boundary, class Adopt = new_ids>
  void build(const Particles& p, const Boundary& b, real skin, pair_contact_store<History>& contacts, Adopt&& adopt = {}) {
    const std::size_t n = p.size();
    skin_ = skin;
    make_grids(p, b);
    ref_.assign(n, vec3::Zero());
    cell_of_.assign(n, 0);
    slot_.assign(n, 0);
    rows_.assign(n, {});
    first_.assign(contacts.size(), 0); second_.assign(contacts.size(), 0); mark_.assign(contacts.size(), -1);
    for (std::size_t i = 0; i < n; ++i) {
      ref_[i] = p.position[i];
      insert(static_cast<index_t>(i), grids_[class_of_[i]].cell_index(ref_[i]));
    }
    for (std::size_t i = 0; i < n; ++i)
      add_partners(p, b, static_cast<index_t>(i), [&](index_t j) { return j > static_cast<index_t>(i); },
                   [&](index_t j) {
                     const index_t k = adopt(static_cast<index_t>(i), j);
                     return k == contact_source::none ? contacts.add() : k;
                   },
                   [](pair_id, index_t) {});
  }

  std::size_t size() const { return rows_.size(); }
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

  /// A step the user keeps with a pair (free-flight skipping: how far its contact prediction
  /// reaches); -1 for a pair just added.
  std::int64_t mark(pair_id k) const { return mark_[k]; }
  void set_mark(pair_id k, std::int64_t step) { mark_[k] = step; }

  /// Sphere i (now at x, wrapped) takes x as its reference; its row loses the pairs out of
  /// range that do not touch (their ids go back to the store) and gains those in range (new
  /// ids). on_new(k, j) for each new pair.
  template <class Particles, class Boundary, class OnNew>
  [[gnu::noinline]] void refresh(const Particles& p, const Boundary& b, index_t i, const vec3& x,
                                 pair_contact_store<History>& contacts, OnNew&& on_new) {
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
      if (contacts.touching(k) || in_range(p, b, i, j)) {
        row[kept++] = row[m];
        continue;
      }
      auto& rj = rows_[j];
      rj.erase(std::find(rj.begin(), rj.end(), row_entry{k, i}));
      contacts.release(k);
    }
    row.resize(kept);
    add_partners(p, b, i, [&](index_t j) { return find(i, j) < 0; }, [&](index_t) { return contacts.add(); }, on_new);
  }

  /// The rows with the store's contacts, which they hold (none when the rows are empty).
  template <class Archive>
  void save(Archive& a, const pair_contact_store<History>& contacts) const {
    a.put(skin_); a.put(ref_); a.put(cell_of_); a.put(class_of_);
    a.put(first_); a.put(second_);
    contacts.save_pool(a, !ref_.empty());
    a.put(mark_);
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
  void load(Archive& a, pair_contact_store<History>& contacts) {
    a.get(skin_); a.get(ref_); a.get(cell_of_); a.get(class_of_);
    a.get(first_); a.get(second_);
    contacts.load_pool(a, !ref_.empty());
    a.get(mark_);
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
                    (first_.capacity() + second_.capacity()) * sizeof(index_t) +
                    mark_.capacity() * sizeof(std::int64_t) + class_of_.capacity();
    for (const auto& r : rows_) b += r.capacity() * sizeof(row_entry) + sizeof(r);
    for (const auto& g : grids_) b += g.cells.memory_bytes();
    return b;
  }

private:
  /// A sphere in a cell, with a copy of its reference: a query reads the cell in order
  /// instead of each candidate's reference elsewhere (a cache miss per candidate).
  struct cell_entry {
    vec3 reference;
    index_t sphere;
  };
  /// The references of one size class binned in cells at least 2 R + skin wide
  /// (neighbor/cell_grid.hpp, the grid of the step engine's verlet_list too).
  struct grid : cell_grid<cell_entry> {
    real radius = 0; ///< the class's largest radius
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
    const auto [lo, hi] = grid_region(p.position, b);
    for (std::size_t c = 0; c < radii.size(); ++c) {
      grid& g = grids_[c];
      g.radius = radii[c];
      // a query reaches at most R_max + R + skin: 4 cells each way
      g.template lay_out<Boundary>(lo, hi, 2 * g.radius + skin_, radii.back() + g.radius + skin_);
      g.cells.assign(g.cell_count());
    }
  }

  template <class Particles, class Boundary>
  bool in_range(const Particles& p, const Boundary& b, index_t i, index_t j) const {
    vec3 d = ref_[i] - ref_[j];
    b.minimum_image(d);
    const real s = p.radius[i] + p.radius[j] + skin_;
    return d.squaredNorm() < s * s;
  }

  /// Adds a pair (i, j) for every j in range of i's reference that `wanted(j)`, in grid order,
  /// with the id id_for(j).
  template <class Particles, class Boundary, class Wanted, class IdFor, class OnNew>
  void add_partners(const Particles& p, const Boundary& b, index_t i, Wanted&& wanted, IdFor&& id_for, OnNew&& on_new) {
    const vec3& x = ref_[i];
    const real ri = p.radius[i];
    for (const grid& g : grids_) {
      const real range = ri + g.radius + skin_, range2 = range * range;
      g.for_each_cell_near(x, range, [&](std::size_t cell) {
        for (const cell_entry& e : g.cells[cell]) {
          if (e.sphere == i) continue;
          vec3 d = x - e.reference;
          b.minimum_image(d);
          const real d2 = d.squaredNorm();
          if (!(d2 < range2)) continue; // out of range of the class's largest radius
          const index_t j = e.sphere;
          const real s = ri + p.radius[j] + skin_; // as in_range
          if (d2 < s * s && wanted(j)) on_new(add_pair(i, j, id_for(j)), j);
        }
      });
    }
  }

  /// Pair (i, j) with the store's id k (its history zero, or adopted with its own).
  pair_id add_pair(index_t i, index_t j, pair_id k) {
    if (static_cast<std::size_t>(k) >= first_.size()) {
      first_.resize(k + 1); second_.resize(k + 1); mark_.resize(k + 1);
    }
    first_[k] = std::min(i, j);
    second_[k] = std::max(i, j);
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
  std::vector<index_t> first_, second_;
  std::vector<std::int64_t> mark_;
  std::vector<std::vector<row_entry>> rows_;
};

} // namespace granular
