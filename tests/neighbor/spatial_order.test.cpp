// Spatial order (run_settings::spatial_order_every): renumbering the spheres in cell order
// changes where they live in memory and nothing else. Against an unrenumbered run, sphere by
// id: the same contact sequence, positions and contact histories (a pair whose order turns over
// carries the reversed history); checkpoints and thread counts keep bit-identity; faults and
// dumps name spheres by id.
#include <catch2/catch.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <set>
#include <string>
#include <vector>

#include <granular/boundary/periodic.hpp>
#include <granular/contact/laws.hpp>
#include <granular/contact/pair_table.hpp>
#include <granular/core/errors.hpp>
#include <granular/integrate/integrate.hpp>
#include <granular/io/binary_archive.hpp>
#include <granular/io/lammps_dump_writer.hpp>
#include <granular/neighbor/neighbor_list.hpp>
#include <granular/neighbor/spatial_order.hpp>
#include <granular/neighbor/verlet_list.hpp>
#include <granular/scene.hpp>
#include <granular/setup/slab_packing.hpp>
#include <granular/simulation.hpp>
#include <granular/walls/flat_walls.hpp>

#include "../integrate/shaken_mixture.hpp"

using namespace granular;

namespace {

using shaken_mixture::sim_t;
using shaken_mixture::L;
using shaken_mixture::H;

/// The paper's (0.55, 0.8) in a 12 mm box: 11 large and 147 small spheres, shaken.
particle_store<true> mixture() { return shaken_mixture::gas(11, 147, 7); }

run_settings ordered_every(std::int64_t order_every, int threads = 1) {
  run_settings rs;
  rs.threads = threads;
  rs.spatial_order_every = order_every;
  return rs;
}

sim_t make(const particle_store<true>& p, std::int64_t order_every, int threads = 1) {
  return shaken_mixture::make(p, ordered_every(order_every, threads));
}

/// Sphere k's slot in s.
std::size_t slot(const sim_t& s, std::size_t k) { return s.slot_by_id().empty() ? k : s.slot_by_id()[k]; }

real largest_position_difference(const sim_t& plain, const sim_t& ordered) {
  real worst = 0;
  for (std::size_t k = 0; k < plain.particles().size(); ++k) {
    vec3 d = plain.particles().position[k] - ordered.particles().position[slot(ordered, k)];
    plain.boundary().minimum_image(d);
    worst = std::max(worst, d.norm());
  }
  return worst;
}

/// The touching pairs of s by id (a < b), each with its tangential history as the pair (a, b)
/// would hold it, and how many of them s stores the other way round.
struct oriented_histories {
  std::vector<std::pair<std::pair<std::size_t, std::size_t>, vec3>> pairs;
  std::size_t reversed = 0;
};
oriented_histories histories_by_id(const sim_t& s) {
  oriented_histories out;
  const pair_list& l = s.pairs();
  for (std::size_t i = 0; i < l.particles(); ++i)
    for (index_t k = l.begin(i); k < l.end(i); ++k) {
      const vec3& h = s.pair_histories()[k];
      if (h.isZero(0.0)) continue;
      const std::size_t a = s.id(i), b = s.id(l.partner[k]);
      out.pairs.push_back({{std::min(a, b), std::max(a, b)}, a < b ? h : vec3(-h)});
      out.reversed += a > b;
    }
  std::sort(out.pairs.begin(), out.pairs.end(), [](const auto& x, const auto& y) { return x.first < y.first; });
  return out;
}

} // namespace

TEST_CASE("cell_order sorts by cell with x slowest and is a deterministic permutation", "[spatial_order]") {
  std::vector<vec3> x;
  for (int i = 0; i < 200; ++i) x.emplace_back(std::fmod(0.37 * i, 1.0), std::fmod(0.61 * i, 1.0), std::fmod(0.13 * i, 0.3));
  const auto order = cell_order(x, 0.1);
  REQUIRE(order.size() == x.size());
  CHECK(std::set<index_t>(order.begin(), order.end()).size() == x.size());
  for (std::size_t k = 1; k < order.size(); ++k) {
    const auto cell = [&](index_t i) {
      return std::array<long, 3>{long(std::floor(x[i][0] / 0.1)), long(std::floor(x[i][1] / 0.1)), long(std::floor(x[i][2] / 0.1))};
    };
    const auto a = cell(order[k - 1]), b = cell(order[k]);
    CHECK(a <= b);                               // cells in (x, y, z) order
    if (a == b) CHECK(order[k - 1] < order[k]); // ties keep their order
  }
  CHECK(cell_order(x, 0.1) == order);
  const auto inv = inverse_order(order);
  for (std::size_t k = 0; k < order.size(); ++k) CHECK(inv[order[k]] == index_t(k));
  // a sphere far away (an open box) widens the cells instead of overflowing the keys
  x.emplace_back(1e9, -1e9, 1e9);
  const auto far = cell_order(x, 0.1);
  CHECK(std::set<index_t>(far.begin(), far.end()).size() == x.size());
  CHECK(far.back() == index_t(x.size() - 1));
}

TEST_CASE("a renumbered list keeps its pairs sorted and reverses the history of a pair that turns over",
          "[spatial_order]") {
  // Three spheres in a triangle, all pairs in the list; renumber so that the order reverses.
  particle_store<true> p;
  p.add(vec3(0, 0, 0), vec3::Zero(), 1e-3, 1000.0);
  p.add(vec3(1.9e-3, 0, 0), vec3::Zero(), 1e-3, 1000.0);
  p.add(vec3(0.95e-3, 1.6e-3, 0), vec3::Zero(), 1e-3, 1000.0);
  open_boundary box;
  neighbor_list<verlet_list, vec3> list(verlet_list(2e-4));
  pair_contact_store<vec3> c;
  list.rebuild(team<false>{}, p, box, c);
  REQUIRE(list.pairs().pairs() == 3);
  REQUIRE(c.size() == 3);
  for (index_t k = 0; k < 3; ++k) {
    c.history(k) = vec3(1.0 + k, 2.0, 3.0);
    c.mark_touching(k);
  }
  // old pairs (0,1) (0,2) (1,2); new slot of old i: 2 - i
  list.renumber({2, 1, 0}, c);
  const pair_list& l = list.pairs();
  REQUIRE(l.pairs() == 3);
  // new pairs, sorted: (0,1) = old (2,1), (0,2) = old (2,0), (1,2) = old (1,0): all reversed
  CHECK(l.partner[l.begin(0)] == 1);
  CHECK(l.partner[l.begin(0) + 1] == 2);
  CHECK(l.partner[l.begin(1)] == 2);
  CHECK(c.history(l.begin(0)) == vec3(-3.0, -2.0, -3.0));     // old (1,2)
  CHECK(c.history(l.begin(0) + 1) == vec3(-2.0, -2.0, -3.0)); // old (0,2)
  CHECK(c.history(l.begin(1)) == vec3(-1.0, -2.0, -3.0));     // old (0,1)
  for (index_t k = 0; k < 3; ++k) CHECK(c.touching(k));
  // a rolling spring history (paired) reverses both parts
  const paired_history<vec3, vec3> h{vec3(1, 0, 0), vec3(0, 2, 0)};
  CHECK(reversed_history(h).tangential == vec3(-1, 0, 0));
  CHECK(reversed_history(h).rolling == vec3(0, -2, 0));
}

TEST_CASE("a renumbered run follows the unrenumbered one sphere by sphere", "[spatial_order]") {
  auto plain = make(mixture(), 0), ordered = make(mixture(), 1);
  CHECK(ordered.renumberings() == 1); // at set-up
  bool moved = false;
  for (std::size_t k = 0; k < ordered.particles().size(); ++k) moved = moved || slot(ordered, k) != k;
  CHECK(moved);
  std::vector<std::size_t> a, b;
  integrate(plain, 2000, every(1, [&](const sim_t& s) { a.push_back(s.pair_contacts() * 1000 + s.wall_contacts()); }));
  integrate(ordered, 2000, every(1, [&](const sim_t& s) { b.push_back(s.pair_contacts() * 1000 + s.wall_contacts()); }));
  CHECK(a == b);
  CHECK(ordered.renumberings() == ordered.neighbor_builds());
  CHECK(ordered.renumberings() > 1);
  const real worst = largest_position_difference(plain, ordered);
  INFO("largest position difference after 2000 steps: " << worst << " m");
  CHECK(worst < 1e-9);
}

TEST_CASE("a renumbering in the middle of contacts carries their histories, reversed where a pair turns over",
          "[spatial_order]") {
  // Shake without renumbering until contacts hold histories, then continue the same state in a
  // simulation that renumbers at its next rebuild, so that every live contact moves to new
  // slots; eight such forks along one run.
  auto plain = make(mixture(), 0);
  plain.run(20000);
  std::size_t live = 0, reversed = 0, compared = 0;
  for (int fork = 0; fork < 8; ++fork) {
    plain.run(4000);
    auto ordered = shaken_mixture::restored(plain, mixture(), ordered_every(1));
    REQUIRE(ordered.renumberings() == 0);
    auto twin = plain; // the unrenumbered run from the same state
    for (int k = 0; k < 5000 && ordered.renumberings() == 0; ++k) {
      const auto before = histories_by_id(twin);
      twin.step();
      ordered.step();
      if (ordered.renumberings() > 0) {
        live += before.pairs.size();
        reversed += histories_by_id(ordered).reversed;
      }
    }
    REQUIRE(ordered.renumberings() == 1);
    twin.run(300);
    ordered.run(300);
    const auto ht = histories_by_id(twin), ho = histories_by_id(ordered);
    REQUIRE(ht.pairs.size() == ho.pairs.size());
    for (std::size_t k = 0; k < ht.pairs.size(); ++k) {
      CHECK(ht.pairs[k].first == ho.pairs[k].first);
      CHECK((ht.pairs[k].second - ho.pairs[k].second).norm() <= 1e-9 * ht.pairs[k].second.norm() + 1e-18);
    }
    compared += ht.pairs.size();
    const real worst = largest_position_difference(twin, ordered);
    INFO("fork " << fork << ": largest position difference 300 steps after the renumbering: " << worst << " m");
    CHECK(worst < 1e-12);
  }
  INFO("contacts with a history at the renumberings: " << live << ", stored the other way round after them: " << reversed
                                                       << ", histories compared 300 steps later: " << compared);
  CHECK(live >= 5);
  CHECK(reversed >= 2);
  CHECK(compared >= 5);
}

TEST_CASE("a renumbered run resumes bit-identically from a checkpoint and does not depend on the thread count",
          "[spatial_order]") {
  auto a = make(mixture(), 1);
  a.run(20000);
  auto b = shaken_mixture::restored(a, mixture(), ordered_every(1));
  CHECK(b.renumberings() == a.renumberings());
  auto c = make(mixture(), 1, 2);
  a.run(20000);
  b.run(20000);
  c.run(40000);
  CHECK(a.renumberings() > 2);
  for (std::size_t i = 0; i < a.particles().size(); ++i) {
    CHECK(a.id(i) == b.id(i));
    CHECK(a.id(i) == c.id(i));
    CHECK(a.particles().position[i] == b.particles().position[i]);
    CHECK(a.particles().velocity[i] == b.particles().velocity[i]);
    CHECK(a.particles().position[i] == c.particles().position[i]);
  }
}

TEST_CASE("a renumbered run names spheres by id in faults and dumps", "[spatial_order]") {
  auto s = make(mixture(), 1);
  const std::size_t n = s.particles().size();
  // the slot of sphere 5 is not 5: a NaN put there must be reported as sphere 5
  const std::size_t victim = 5, at = slot(s, victim);
  REQUIRE(at != victim);
  REQUIRE(s.id(at) == victim);
  // dump rows in id order: row k is sphere k
  std::FILE* f = std::tmpfile();
  write_dump_frame(f, 0, s.particles(), vec3(0, 0, 0), vec3(L, L, H), s.slot_by_id());
  std::rewind(f);
  char line[512];
  for (int k = 0; k < 9; ++k) REQUIRE(std::fgets(line, sizeof line, f));
  for (std::size_t k = 0; k < n; ++k) {
    REQUIRE(std::fgets(line, sizeof line, f));
    unsigned long id = 0;
    int type = 0;
    double r = 0, x = 0;
    REQUIRE(std::sscanf(line, "%lu %d %lf %lf", &id, &type, &r, &x) == 4);
    CHECK(id == k + 1);
    CHECK(std::abs(x - s.particles().position[slot(s, k)].x()) <= 1e-8 * L);
  }
  std::fclose(f);
  s.particles().velocity[at] = vec3(std::nan(""), 0, 0);
  try {
    s.run(2000);
    FAIL("no fault");
  } catch (const simulation_error& e) {
    CHECK(e.particle == std::int64_t(victim));
  }
}

TEST_CASE("spatial order is refused with a negative interval and on the skip path", "[spatial_order]") {
  CHECK_THROWS_AS(make(mixture(), -1), invalid_parameter);
  run_settings rs = ordered_every(1);
  rs.skip_free_flight = true;
  CHECK_THROWS_AS(shaken_mixture::make(mixture(), rs), invalid_parameter);
}
