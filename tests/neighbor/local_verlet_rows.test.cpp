// Rows refreshed one sphere at a time (neighbor/local_verlet_rows.hpp): after any sequence of
// random moves and single refreshes, every pair within R_i + R_j + skin of its references is
// in both spheres' rows (checked against all pairs), in open, periodic and mixed boxes, with
// two sizes, a continuous spread and one size; touching pairs keep their histories; a
// checkpoint round trip gives the same rows and the same refreshes after it.
#include <catch2/catch.hpp>

#include <cstdint>
#include <random>
#include <vector>

#include <granular/boundary/periodic.hpp>
#include <granular/io/binary_archive.hpp>
#include <granular/neighbor/local_verlet_rows.hpp>

#include "random_config.hpp"

using namespace granular;
using rows_t = local_verlet_rows<vec3>;
using contacts_t = pair_contact_store<vec3>;

namespace {

/// Pairs in range of their references that some row misses, and rows that are not symmetric.
template <class Bnd>
std::size_t invariant_violations(const rows_t& rows, const particle_store<false>& p, const Bnd& b) {
  std::size_t bad = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    for (std::size_t j = i + 1; j < p.size(); ++j) {
      vec3 d = rows.reference(i) - rows.reference(j);
      b.minimum_image(d);
      const real range = p.radius[i] + p.radius[j] + rows.skin();
      const auto ij = rows.find(static_cast<index_t>(i), static_cast<index_t>(j));
      const auto ji = rows.find(static_cast<index_t>(j), static_cast<index_t>(i));
      if (ij != ji) ++bad; // a pair is in both rows or in neither
      if (d.squaredNorm() < range * range && ij < 0) ++bad;
    }
    for (const auto& e : rows.row(i))
      bad += rows.first(e.pair) >= rows.second(e.pair) || rows.other(e.pair, static_cast<index_t>(i)) != e.partner;
  }
  return bad;
}

/// Random walk: each step one sphere moves up to `jump`; any sphere beyond skin/2 refreshes.
template <class Bnd>
std::size_t walk(rows_t& rows, contacts_t& c, particle_store<false>& p, const Bnd& b, std::mt19937& rng, int moves,
                 real jump) {
  std::uniform_int_distribution<std::size_t> pick(0, p.size() - 1);
  std::uniform_real_distribution<real> u(-jump, jump);
  std::size_t refreshes = 0;
  for (int m = 0; m < moves; ++m) {
    const std::size_t i = pick(rng);
    p.position[i] += vec3(u(rng), u(rng), u(rng));
    if (rows.displacement2(i, p.position[i]) > 0.25 * rows.skin() * rows.skin()) {
      b.wrap(p.position[i]);
      rows.refresh(p, b, static_cast<index_t>(i), p.position[i], c, [](index_t, index_t) {});
      ++refreshes;
    }
  }
  return refreshes;
}

template <class Bnd>
void check_invariant_under_refreshes(test::config_spec spec, unsigned mask) {
  auto p = test::random_config<false>(spec, mask);
  Bnd b;
  b.length = spec.box;
  for (auto& x : p.position) b.wrap(x);
  rows_t rows;
  contacts_t c;
  rows.build(p, b, 2e-4, c);
  REQUIRE(invariant_violations(rows, p, b) == 0);
  std::mt19937 rng(spec.seed);
  const std::size_t refreshes = walk(rows, c, p, b, rng, 20000, 6e-5);
  INFO(refreshes << " refreshes");
  CHECK(refreshes > 500);
  CHECK(invariant_violations(rows, p, b) == 0);
}

} // namespace

TEST_CASE("local rows: every pair in range stays in both rows through single refreshes", "[neighbor][rows]") {
  test::config_spec two_sizes;
  SECTION("periodic xyz, size ratio 4") { check_invariant_under_refreshes<periodic_xyz>(two_sizes, 7u); }
  SECTION("periodic xy, open z, ratio 4") {
    two_sizes.box = vec3(9e-3, 9e-3, 3.5e-3);
    check_invariant_under_refreshes<periodic_xy>(two_sizes, 3u);
  }
  SECTION("open box, continuous sizes (one size class)") {
    test::config_spec spread;
    spread.continuous = true;
    spread.n_large = 0;
    spread.n_small = 80;
    spread.box = vec3::Constant(1.2e-2);
    spread.seed = 3;
    check_invariant_under_refreshes<open_boundary>(spread, 0u);
  }
  SECTION("periodic, one size, a box of few cells") {
    test::config_spec mono;
    mono.n_large = 0;
    mono.n_small = 25;
    mono.box = vec3::Constant(2.5e-3);
    mono.seed = 7;
    check_invariant_under_refreshes<periodic_xyz>(mono, 7u);
  }
}

TEST_CASE("local rows: a touching pair keeps its history; a far pair is dropped", "[neighbor][rows]") {
  particle_store<false> p;
  p.add(vec3(1e-3, 1e-3, 1e-3), vec3::Zero(), 5e-4, 1.0);
  p.add(vec3(1.9e-3, 1e-3, 1e-3), vec3::Zero(), 5e-4, 1.0); // overlapping the first
  p.add(vec3(2.5e-3, 1e-3, 1e-3), vec3::Zero(), 5e-4, 1.0);
  periodic_xyz b;
  b.length = vec3::Constant(8e-3);
  rows_t rows;
  contacts_t c;
  rows.build(p, b, 2e-4, c);
  const auto k01 = rows.find(0, 1), k12 = rows.find(1, 2);
  REQUIRE(k01 >= 0);
  REQUIRE(k12 >= 0);
  CHECK(c.size() == 2);
  c.history(static_cast<index_t>(k01)) = vec3(1, 2, 3);
  c.mark_touching(static_cast<index_t>(k01));
  c.history(static_cast<index_t>(k12)) = vec3(4, 5, 6); // as a stale value the store must not keep
  // sphere 1 jumps away from both: the touching pair is kept, the other dropped
  p.position[1] = vec3(5e-3, 5e-3, 5e-3);
  rows.refresh(p, b, 1, p.position[1], c, [](index_t, index_t) {});
  CHECK(rows.find(0, 1) == k01);
  CHECK(c.history(static_cast<index_t>(k01)) == vec3(1, 2, 3));
  CHECK(rows.find(1, 2) < 0);
  CHECK(rows.find(2, 1) < 0);
  // once forgotten and still far, the next refresh drops it too
  c.forget(static_cast<index_t>(k01));
  std::vector<index_t> added;
  rows.refresh(p, b, 1, p.position[1], c, [&](index_t, index_t j) { added.push_back(j); });
  CHECK(rows.find(0, 1) < 0);
  CHECK(added.empty());
  // back next to sphere 2: the pair is new again, on a released id, with a zero history
  p.position[1] = vec3(3.4e-3, 1e-3, 1e-3);
  rows.refresh(p, b, 1, p.position[1], c, [&](index_t, index_t j) { added.push_back(j); });
  REQUIRE(added == std::vector<index_t>{2});
  const auto k = rows.find(1, 2);
  REQUIRE(k >= 0);
  CHECK((k == k01 || k == k12));
  CHECK(c.size() == 2);
  CHECK(c.history(static_cast<index_t>(k)) == vec3::Zero());
  CHECK(!c.touching(static_cast<index_t>(k)));
}

TEST_CASE("local rows: pairs adopted from a list keep their store ids and histories", "[neighbor][rows]") {
  particle_store<false> p;
  p.add(vec3(1e-3, 1e-3, 1e-3), vec3::Zero(), 5e-4, 1.0);
  p.add(vec3(1.9e-3, 1e-3, 1e-3), vec3::Zero(), 5e-4, 1.0);
  p.add(vec3(2.5e-3, 1e-3, 1e-3), vec3::Zero(), 5e-4, 1.0);
  periodic_xyz b;
  b.length = vec3::Constant(8e-3);
  contacts_t c;
  for (int k = 0; k < 3; ++k) c.add(); // ids 0, 1, 2 as a list's entries
  c.history(2) = vec3(7, 8, 9);
  c.mark_touching(2);
  rows_t rows;
  // pair (0, 1) adopts id 2; every other pair gets a new id
  rows.build(p, b, 2e-4, c, [](index_t i, index_t j) { return i == 0 && j == 1 ? index_t(2) : contact_source::none; });
  CHECK(rows.find(0, 1) == 2);
  CHECK(c.history(2) == vec3(7, 8, 9));
  CHECK(c.touching(2));
  const auto k12 = rows.find(1, 2);
  CHECK(k12 == 3); // the next id after the adopted ones
  CHECK(c.size() == 4);
  CHECK(c.history(static_cast<index_t>(k12)) == vec3::Zero());
}

TEST_CASE("local rows: a checkpoint round trip gives the same rows and refreshes", "[neighbor][rows]") {
  test::config_spec spec;
  spec.box = vec3(9e-3, 9e-3, 3.5e-3);
  auto p = test::random_config<false>(spec, 3u);
  periodic_xy b;
  b.length = spec.box;
  for (auto& x : p.position) b.wrap(x);
  rows_t a;
  contacts_t ca;
  a.build(p, b, 2e-4, ca);
  std::mt19937 rng(11);
  walk(a, ca, p, b, rng, 5000, 6e-5);
  binary_writer w;
  a.save(w, ca);
  rows_t c;
  contacts_t cc;
  binary_reader r(w.bytes());
  c.load(r, cc);
  CHECK(cc.size() == ca.size());
  auto q = p;
  std::mt19937 rng_a(5), rng_c(5);
  walk(a, ca, p, b, rng_a, 5000, 6e-5);
  walk(c, cc, q, b, rng_c, 5000, 6e-5);
  for (std::size_t i = 0; i < p.size(); ++i) {
    CHECK(a.row(i) == c.row(i));
    CHECK(a.reference(i) == c.reference(i));
  }
  CHECK(cc.size() == ca.size());
  CHECK(invariant_violations(c, q, b) == 0);
}
