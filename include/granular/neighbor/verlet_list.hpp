#pragma once
// Verlet list with a skin, built from cell lists: one grid per species (size class), each
// with cells fitted to that species' diameter (neighbor/cell_grid.hpp, the grid the skip
// engine's rows bin their references in too; cells are also at least a quarter of the widest
// reach, so a query spans at most 9 cells per axis). A sphere of species a looks for partners of
// species b in b's grid with a stencil just wide enough for R_a + R_b,max + skin, so large
// spheres never sweep the small spheres' box with huge cells, and small spheres never scan
// oversized cells (the idea of LAMMPS's `neigh_modify multi`). The list is rebuilt only when
// some sphere moved more than half the skin since the last build.
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <utility>
#include <vector>

#include <granular/core/types.hpp>
#include <granular/neighbor/cell_grid.hpp>
#include <granular/neighbor/pair_list.hpp>

namespace granular {

struct verlet_list {
  real skin = 2e-4; ///< extra distance beyond contact [m] (the paper's scene: 0.2 mm)

  verlet_list() = default;
  explicit verlet_list(real s) : skin(s) {}

  template <class Particles, class Bnd>
  void build(const Particles& p, const Bnd& bnd, pair_list& out) {
    prepare(p, bnd);
    out.clear(p.size());
    for (std::size_t i = 0; i < p.size(); ++i) {
      search_row(p, bnd, i, out.partner);
      out.offset.push_back(static_cast<index_t>(out.partner.size()));
    }
  }

  /// The serial part of a build: reference positions, size classes, grids. A parallel
  /// caller then runs search_row() for every sphere (rows are independent) and assembles.
  template <class Particles, class Bnd>
  void prepare(const Particles& p, const Bnd& bnd) {
    const std::size_t n = p.size();
    reference_.assign(p.position.begin(), p.position.end());
    ++builds_;
    if (n == 0) return;

    // Size classes = species.
    std::size_t ns = 0;
    for (auto s : p.species) ns = std::max<std::size_t>(ns, s + 1);
    members_.resize(ns);
    r_max_.assign(ns, 0.0);
    for (auto& m : members_) m.clear();
    for (std::size_t i = 0; i < n; ++i) {
      members_[p.species[i]].push_back(static_cast<index_t>(i));
      r_max_[p.species[i]] = std::max(r_max_[p.species[i]], p.radius[i]);
    }

    // One grid per species over the periodic box, or the spheres' bounding box on open axes.
    const auto [lo, hi] = grid_region(p.position, bnd);
    const real r_widest = *std::max_element(r_max_.begin(), r_max_.end());
    grids_.resize(ns);
    for (std::size_t s = 0; s < ns; ++s) {
      if (members_[s].empty()) continue;
      cell_grid<index_t>& g = grids_[s];
      g.lay_out<Bnd>(lo, hi, 2 * r_max_[s] + skin, r_widest + r_max_[s] + skin);
      const auto& m = members_[s];
      g.cells.fill(g.cell_count(), m.size(), [&](std::size_t k) { return g.cell_index(p.position[m[k]]); },
                   [&](std::size_t k) { return m[k]; });
    }
  }

  /// Append the partners j > i of sphere i (sorted) to `row`.
  template <class Particles, class Bnd>
  void search_row(const Particles& p, const Bnd& bnd, std::size_t i, std::vector<index_t>& row) const {
    const std::size_t first = row.size();
    const vec3& xi = p.position[i];
    const real ri = p.radius[i];
    for (std::size_t s = 0; s < grids_.size(); ++s) {
      if (members_[s].empty()) continue;
      const cell_grid<index_t>& g = grids_[s];
      g.for_each_cell_near(xi, ri + r_max_[s] + skin, [&](std::size_t cell) {
        for (const index_t j : g.cells[cell]) {
          if (j <= i) continue;
          vec3 d = xi - p.position[j];
          bnd.minimum_image(d);
          const real cut = ri + p.radius[j] + skin;
          if (d.squaredNorm() < cut * cut) row.push_back(j);
        }
      });
    }
    std::sort(row.begin() + static_cast<std::ptrdiff_t>(first), row.end());
  }

  /// The simulation measures displacements from these reference positions in its own pass.
  static constexpr bool tracks_displacement = true;
  const real* reference_data() const { return reinterpret_cast<const real*>(reference_.data()); }
  /// Rebuild when the largest squared displacement since the last build exceeds (skin/2)^2
  /// (or the particle count changed).
  template <class Particles>
  bool needs_rebuild(const Particles& p, real max_displacement2) const {
    return reference_.size() != p.size() || !(max_displacement2 <= 0.25 * skin * skin);
  }

  /// The same test for a caller that does not tally displacements itself (set-up code): true
  /// when some sphere moved more than skin/2 since the last build, or a coordinate is NaN.
  template <class Particles>
  bool needs_rebuild(const Particles& p) const {
    if (reference_.size() != p.size()) return true;
    const real limit = 0.25 * skin * skin;
    for (std::size_t i = 0; i < p.size(); ++i)
      if (!((p.position[i] - reference_[i]).squaredNorm() <= limit)) return true;
    return false;
  }

  /// Checkpoint state: the positions at the last build, so a restart rebuilds at the same step.
  template <class Archive>
  void save_state(Archive& a) const { a.put(reference_); }
  template <class Archive>
  void load_state(Archive& a) { a.get(reference_); }

  std::size_t builds() const { return builds_; }

  std::size_t memory_bytes() const {
    std::size_t b = reference_.capacity() * sizeof(vec3);
    for (const auto& g : grids_) b += g.memory_bytes();
    for (const auto& m : members_) b += m.capacity() * sizeof(index_t);
    return b;
  }

private:
  std::vector<vec3> reference_;
  std::vector<std::vector<index_t>> members_;
  std::vector<real> r_max_;
  std::vector<cell_grid<index_t>> grids_;
  std::size_t builds_ = 0;
};

} // namespace granular
