// One store of pair contacts for both stepping engines (contact/pair_contact_store.hpp): the
// store's own rules (ids given out and taken back, the carry across a list rebuild, a new
// layout, checkpoints), and the change of engine on a shaken mixture: when the skip engine
// starts, every contact stays where it is in the store (same id, same value),
// and when the step engine takes over, the store is laid out in its list's order with the
// skip engine's contacts.
#include <catch2/catch.hpp>

#include <cstddef>
#include <cstdint>
#include <map>
#include <stdexcept>
#include <type_traits>
#include <utility>
#include <vector>

#include <granular/contact/pair_contact_store.hpp>
#include <granular/integrate/skip_engine.hpp>
#include <granular/integrate/step_engine.hpp>
#include <granular/io/binary_archive.hpp>

#include "shaken_mixture.hpp"

using namespace granular;

namespace {

using store_t = pair_contact_store<vec3>;

/// A half list of n spheres from rows of partners.
pair_list list_of(const std::vector<std::vector<index_t>>& rows) {
  pair_list l;
  l.clear(rows.size());
  for (const auto& r : rows) {
    for (const index_t j : r) l.partner.push_back(j);
    l.offset.push_back(static_cast<index_t>(l.partner.size()));
  }
  return l;
}

} // namespace

TEST_CASE("contact store: ids are given out, taken back and given out again with a zero history", "[contact][store]") {
  store_t c;
  CHECK(c.add() == 0);
  CHECK(c.add() == 1);
  CHECK(c.add() == 2);
  c.history(1) = vec3(1, 2, 3);
  c.mark_touching(1);
  c.release(1);
  CHECK(c.add() == 1); // the released id, forgotten
  CHECK(c.history(1) == vec3::Zero());
  CHECK(!c.touching(1));
  CHECK(c.add() == 3);
  CHECK(c.size() == 4);
}

TEST_CASE("contact store: a rebuild carries the pairs that stay; a layout takes its sources", "[contact][store]") {
  // old list: (0,1) (0,2) (1,2); new list: (0,2) (1,2) (1,3)
  const pair_list before = list_of({{1, 2}, {2}, {}, {}});
  const pair_list after = list_of({{2}, {2, 3}, {}, {}});
  store_t c;
  for (int k = 0; k < 3; ++k) c.add();
  c.history(0) = vec3(1, 0, 0); // (0,1): dropped
  c.history(1) = vec3(0, 2, 0); // (0,2): stays
  c.mark_touching(1);
  c.history(2) = vec3::Zero(); // (1,2): stays, not touching
  CHECK(c.listed());
  c.carry(before, after);
  REQUIRE(c.size() == 3);
  CHECK(c.history(0) == vec3(0, 2, 0));
  CHECK(c.touching(0)); // from its non-zero history
  CHECK(c.history(1) == vec3::Zero());
  CHECK(!c.touching(1));
  CHECK(c.history(2) == vec3::Zero()); // the new pair (1,3)
  // a layout of two entries: the first takes id 0 turned over, the second nothing
  c.lay_out(2, [](std::size_t q) { return q == 0 ? contact_source{0, true} : contact_source{}; });
  REQUIRE(c.size() == 2);
  CHECK(c.history(0) == vec3(0, -2, 0));
  CHECK(c.touching(0));
  CHECK(c.history(1) == vec3::Zero());
  // while the rows hold the ids, there is no list order to carry from
  c.give_to_rows();
  CHECK_THROWS_AS(c.carry(after, before), std::logic_error);
}

TEST_CASE("contact store: checkpoints of the list's entries and of the rows' pool", "[contact][store]") {
  store_t c;
  for (int k = 0; k < 4; ++k) c.add();
  c.history(2) = vec3(4, 5, 6);
  c.mark_touching(2);
  c.release(3);
  SECTION("the pool round trip keeps ids, flags and the free ids") {
    binary_writer w;
    c.save_pool(w, true);
    store_t d;
    binary_reader r(w.bytes());
    d.load_pool(r, true);
    CHECK(!d.listed());
    CHECK(d.size() == 4);
    CHECK(d.history(2) == vec3(4, 5, 6));
    CHECK(d.touching(2));
    CHECK(d.add() == 3);
  }
  SECTION("an empty pool part leaves the store as the list left it") {
    binary_writer w;
    c.save_pool(w, false);
    c.save_entries(w, 4);
    store_t d;
    for (int k = 0; k < 2; ++k) d.add();
    d.history(1) = vec3(7, 7, 7);
    binary_reader r(w.bytes());
    d.load_pool(r, false);
    CHECK(d.listed());
    CHECK(d.size() == 2);
    CHECK(d.history(1) == vec3(7, 7, 7));
    d.load_entries(r); // the entries: touch flags from the histories
    CHECK(d.size() == 4);
    CHECK(d.touching(2));
    CHECK(!d.touching(3));
  }
  SECTION("while the rows hold the ids the list's part holds zero histories") {
    c.give_to_rows();
    binary_writer w;
    c.save_entries(w, 3);
    store_t d;
    binary_reader r(w.bytes());
    d.load_entries(r);
    REQUIRE(d.size() == 3);
    for (index_t k = 0; k < 3; ++k) CHECK(d.history(k) == vec3::Zero());
  }
}

namespace {

using scene_t = scene<hertz_mindlin, slab_walls<sinusoidal_motion>, periodic_xy, verlet_list>; // as sim_t's
static_assert(std::is_same_v<shaken_mixture::sim_t, simulation<scene_t>>);

struct change_counts {
  std::size_t touching = 0, nonzero = 0, kept_in_place = 0, skip_contacts = 0, handed_back = 0;
};

/// The state of `sim` with both engines side by side: the skip engine started from the step
/// engine's list, run a while, and handed back. The state is read from the first part of the
/// simulation's checkpoint (the particles, then the step engine's list with its contacts).
void change_engines(const shaken_mixture::sim_t& sim, change_counts& n) {
  binary_writer w;
  sim.save(w);
  run_settings rs = sim.settings();
  simulation_state<scene_t> st(sim.particles(), sim.pair_parameters(), sim.wall_parameters(), sim.walls(), sim.boundary(), rs);
  step_engine<scene_t> step(verlet_list(2e-4));
  binary_reader r(w.bytes());
  std::uint64_t spheres = 0;
  r.get(spheres);
  r.get(st.n);
  st.p.for_each_field([&](auto& field) { r.get(field); });
  step.load(r, st);
  // the touching entries: their pair, their id in the store and their history
  struct entry {
    std::ptrdiff_t id;
    vec3 value;
  };
  std::map<std::pair<index_t, index_t>, entry> touching;
  const pair_list& l = step.list().pairs();
  for (std::size_t i = 0; i < l.particles(); ++i)
    for (index_t k = l.begin(i); k < l.end(i); ++k)
      if (st.contacts.touching(k)) touching[{static_cast<index_t>(i), l.partner[k]}] = {k, st.contacts.history(k)};
  n.touching += touching.size();
  for (const auto& [pair, e] : touching) n.nonzero += !e.value.isZero(0.0);

  skip_engine<scene_t> skip;
  skip.begin(st, step.list());
  CHECK(!st.contacts.listed());
  skip.for_each_pair(st, [&](index_t i, index_t j, const vec3& h) {
    const auto it = touching.find({i, j});
    // the id of the history seen (the store may have grown, so not its address)
    if (it != touching.end()) n.kept_in_place += &h - st.contacts.histories().data() == it->second.id && h == it->second.value;
  });

  // a while on the skip engine, then back: the list's entries carry the skip engine's contacts
  skip.run(st, 3000);
  std::map<std::pair<index_t, index_t>, vec3> contacts;
  skip.for_each_contact(st, [&](index_t i, index_t j, const vec3& h) { contacts[{i, j}] = h; });
  n.skip_contacts += contacts.size();
  skip.hand_over(st, step.list());
  CHECK(st.contacts.listed());
  const pair_list& m = step.list().pairs();
  CHECK(st.contacts.size() == m.pairs());
  for (std::size_t i = 0; i < m.particles(); ++i)
    for (index_t k = m.begin(i); k < m.end(i); ++k) {
      const auto it = contacts.find({static_cast<index_t>(i), m.partner[k]});
      if (it == contacts.end()) CHECK(st.contacts.history(k) == vec3::Zero());
      else n.handed_back += st.contacts.history(k) == it->second;
    }
}

} // namespace

TEST_CASE("contact store: the skip engine starts on the step engine's contacts where they are, and hands them back",
          "[contact][store][skip]") {
  // a dense gas (5 + 250 spheres) on the step engine, changed over at six instants 20,000 steps apart
  auto sim = shaken_mixture::make(shaken_mixture::gas(5, 250, 5), run_settings{});
  change_counts n;
  for (int instant = 0; instant < 6; ++instant) {
    sim.run(20000);
    change_engines(sim, n);
  }
  INFO(n.touching << " touching pairs (" << n.nonzero << " with a history), " << n.skip_contacts << " on the skip engine");
  REQUIRE(n.touching >= 15);
  REQUIRE(n.nonzero >= 8);
  REQUIRE(n.skip_contacts >= 15);
  CHECK(n.kept_in_place == n.touching);
  CHECK(n.handed_back == n.skip_contacts);
}

TEST_CASE("contact store: a skip run's checkpoint of step 0 continues on the step engine", "[contact][store][skip]") {
  // Written before the first run(), the skip engine's part is empty (it has not started): the
  // list holds the state's contacts, and the step engine continues from them as a step run
  // would (loading used to try to hand an empty skip state over, and threw).
  const auto p = shaken_mixture::gas(5, 250, 7);
  run_settings skipping;
  skipping.skip_free_flight = true;
  const auto at_zero = shaken_mixture::make(p, skipping);
  auto resumed = shaken_mixture::restored(at_zero, p, run_settings{});
  auto plain = shaken_mixture::make(p, run_settings{});
  resumed.run(3000);
  plain.run(3000);
  CHECK(resumed.particles().position == plain.particles().position);
  CHECK(resumed.particles().velocity == plain.particles().velocity);
  CHECK(resumed.pair_histories() == plain.pair_histories());
}
