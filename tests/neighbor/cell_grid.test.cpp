// The one cell grid of both searches (neighbor/cell_grid.hpp): its traversal meets every point
// within range exactly once, in open, periodic and mixed boxes; its block keeps each cell in
// the order of a vector through pushes and erases, with room bounded by 4 cells + 2 entries
// whatever the crowding; the verlet list built on it holds exactly the pairs within
// R_i + R_j + skin with radii 20 times apart (queries spanning the widest cells); and the skip
// engine's rows of a bed that expands far past the bounding box they were built in keep every
// pair in range (checked against all pairs) with bounded memory.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cstdint>
#include <random>
#include <set>
#include <utility>
#include <vector>

#include <granular/boundary/periodic.hpp>
#include <granular/core/particles.hpp>
#include <granular/neighbor/cell_grid.hpp>
#include <granular/neighbor/local_verlet_rows.hpp>
#include <granular/neighbor/verlet_list.hpp>

using namespace granular;

namespace {

using pair_set = std::set<std::pair<index_t, index_t>>;

/// Every pair i < j with |x_i - x_j| < R_i + R_j + skin (minimum image), by brute force.
template <class Positions, class Radii, class Bnd>
pair_set pairs_in_range(const Positions& x, const Radii& r, const Bnd& b, real skin) {
  pair_set s;
  for (std::size_t i = 0; i < x.size(); ++i)
    for (std::size_t j = i + 1; j < x.size(); ++j) {
      vec3 d = x[i] - x[j];
      b.minimum_image(d);
      const real cut = r[i] + r[j] + skin;
      if (d.squaredNorm() < cut * cut) s.insert({static_cast<index_t>(i), static_cast<index_t>(j)});
    }
  return s;
}

/// Spheres with radii `r_small` and `r_large` (one in `every` large) at random in `box`, wrapped.
template <class Bnd>
particle_store<false> scatter(const Bnd& b, const vec3& box, std::size_t n, real r_small, real r_large, std::size_t every,
                              std::uint32_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<real> u(0, 1);
  particle_store<false> p;
  for (std::size_t k = 0; k < n; ++k) {
    vec3 x(box[0] * u(rng), box[1] * u(rng), box[2] * u(rng));
    b.wrap(x);
    const bool large = k % every == 0;
    p.add(x, vec3::Zero(), large ? r_large : r_small, 1000.0, large ? 1 : 0);
  }
  return p;
}

/// The traversal from random points meets every binned point within `range` once.
template <class Bnd>
void check_traversal(const Bnd& b, const vec3& box, real own_range, real widest_range) {
  const auto p = scatter(b, box, 600, 1e-4, 1e-4, 1, 5);
  cell_grid<index_t> g;
  const auto [lo, hi] = grid_region(p.position, b);
  g.template lay_out<Bnd>(lo, hi, own_range, widest_range);
  g.cells.fill(g.cell_count(), p.size(), [&](std::size_t k) { return g.cell_index(p.position[k]); },
               [](std::size_t k) { return static_cast<index_t>(k); });
  std::mt19937_64 rng(9);
  std::uniform_real_distribution<real> u(0, 1);
  std::size_t missed = 0, twice = 0, met_in_range = 0;
  for (int q = 0; q < 200; ++q) {
    vec3 x(box[0] * u(rng), box[1] * u(rng), box[2] * u(rng));
    b.wrap(x);
    const real range = widest_range * (0.2 + 0.8 * u(rng));
    std::vector<int> met(p.size(), 0);
    g.for_each_cell_near(x, range, [&](std::size_t c) {
      for (const index_t j : g.cells[c]) ++met[j];
    });
    for (std::size_t j = 0; j < p.size(); ++j) {
      vec3 d = x - p.position[j];
      b.minimum_image(d);
      twice += met[j] > 1;
      if (d.norm() < range) {
        missed += met[j] == 0;
        met_in_range += met[j] == 1;
      }
    }
  }
  CHECK(missed == 0);
  CHECK(twice == 0);
  CHECK(met_in_range > 300); // the queries met many points: the check has teeth
}

} // namespace

TEST_CASE("cell grid: a query meets every point within its range exactly once", "[neighbor][grid]") {
  SECTION("periodic xyz, cells a quarter of the widest range") {
    periodic_xyz b;
    b.length = vec3(4e-3, 5e-3, 3e-3);
    check_traversal(b, b.length, 1e-4, 1.6e-3);
  }
  SECTION("periodic xy, open z, a few cells per axis") {
    periodic_xy b;
    b.length = vec3(2e-3, 3e-3, 1.0);
    check_traversal(b, vec3(2e-3, 3e-3, 4e-3), 7e-4, 9e-4);
  }
  SECTION("open box") {
    open_boundary b;
    check_traversal(b, vec3(5e-3, 4e-3, 6e-3), 3e-4, 8e-4);
  }
}

TEST_CASE("cell block: cells keep the order of vectors and a crowded cell does not widen the others", "[neighbor][grid]") {
  cell_block<std::uint64_t> block;
  const std::size_t cells = 500;
  block.assign(cells);
  std::vector<std::vector<std::uint64_t>> model(cells);
  std::mt19937_64 rng(3);
  std::uniform_int_distribution<std::size_t> any_cell(0, cells - 1);
  std::size_t entries = 0, peak = 0, most = 0;
  for (std::uint64_t k = 0; k < 20000; ++k) {
    // a quarter of the pushes go to cell 7, which ends with thousands while the rest hold a few
    const std::size_t c = k % 4 == 0 ? 7 : any_cell(rng);
    if (k % 3 == 2 && !model[c].empty()) {
      const auto m = static_cast<index_t>(rng() % model[c].size());
      const std::uint64_t moved = block.erase(c, m);
      REQUIRE(moved == model[c].back());
      model[c][m] = model[c].back();
      model[c].pop_back();
      --entries;
    } else {
      REQUIRE(block.push(c, k) == model[c].size());
      model[c].push_back(k);
      ++entries;
    }
    peak = std::max(peak, entries);
    most = std::max(most, model[c].size());
  }
  std::size_t differ = 0;
  for (std::size_t c = 0; c < cells; ++c) {
    const auto cell = block[c];
    differ += !std::equal(cell.begin(), cell.end(), model[c].begin(), model[c].end());
  }
  CHECK(differ == 0);
  INFO(entries << " entries, " << most << " at most in one cell");
  REQUIRE(most > 1000);
  // room for 4 per cell + twice the most entries held + 2 (a block with the same room for every
  // cell would hold cells x most, 500 x 2048 entries here); the index arrays hold 2 cells + 1
  CHECK(block.memory_bytes() <= (4 * cells + 2 * peak + 2) * sizeof(std::uint64_t) + (2 * cells + 1) * sizeof(index_t));
}

TEST_CASE("verlet list on the shared grid: exactly the pairs in range, radii 20 times apart", "[neighbor][grid]") {
  const real skin = 5e-5;
  auto check = [&](const auto& b, const vec3& box) {
    const auto p = scatter(b, box, 700, 5e-5, 1e-3, 50, 11);
    verlet_list v(skin);
    pair_list out;
    v.build(p, b, out);
    pair_set got;
    for (std::size_t i = 0; i < p.size(); ++i)
      for (index_t k = out.offset[i]; k < out.offset[i + 1]; ++k) got.insert({static_cast<index_t>(i), out.partner[k]});
    const pair_set want = pairs_in_range(p.position, p.radius, b, skin);
    CHECK(got.size() == out.partner.size()); // no pair twice
    CHECK(got == want);
    CHECK(want.size() > 100);
  };
  SECTION("periodic xyz") {
    periodic_xyz b;
    b.length = vec3(6e-3, 5e-3, 4e-3);
    check(b, b.length);
  }
  SECTION("periodic xy, open z") {
    periodic_xy b;
    b.length = vec3(6e-3, 5e-3, 1.0);
    check(b, vec3(6e-3, 5e-3, 4e-3));
  }
  SECTION("open box") { check(open_boundary{}, vec3(6e-3, 5e-3, 4e-3)); }
}

TEST_CASE("local rows: a bed expanding far past its first bounding box keeps its pairs, in bounded memory",
          "[neighbor][grid][rows]") {
  // A compact bed in an open box; every other sphere then moves out, in 40 rounds of refreshes,
  // to 6 times its distance from the centre: most of them leave the box the grids were laid
  // over and crowd its end cells (the 8 corners take about 58% of them), the others stay.
  open_boundary b;
  const real skin = 2e-4;
  auto p = scatter(b, vec3::Constant(1e-2), 1200, 3e-4, 6e-4, 8, 17);
  local_verlet_rows<vec3> rows;
  pair_contact_store<vec3> contacts;
  rows.build(p, b, skin, contacts);
  const std::size_t built = rows.memory_bytes();
  const vec3 centre = vec3::Constant(5e-3);
  const std::vector<vec3> start(p.position.begin(), p.position.end());
  for (int round = 1; round <= 40; ++round)
    for (std::size_t i = 1; i < p.size(); i += 2) {
      p.position[i] = centre + (1 + 5 * round / 40.0) * (start[i] - centre);
      rows.refresh(p, b, static_cast<index_t>(i), p.position[i], contacts, [](index_t, index_t) {});
    }
  pair_set got;
  for (std::size_t i = 0; i < p.size(); ++i)
    for (const auto& e : rows.row(i))
      if (e.partner > i) got.insert({static_cast<index_t>(i), e.partner});
  const pair_set want = pairs_in_range(p.position, p.radius, b, skin);
  CHECK(got == want);
  CHECK(want.size() > 50);
  // the grid's cells x largest occupancy would be about 10 times the memory at build
  INFO("memory at build " << built << " bytes, after " << rows.memory_bytes());
  CHECK(rows.memory_bytes() < 2 * built);
}
