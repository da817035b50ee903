// Exact views on both engines. From the same shaken state the step engine and the skip engine
// run side by side, and at several steps an observer records what a user sees: the particles,
// the contacts with their histories, pairs() and pair_histories(), the wall histories and the
// energies. On each engine pairs() is a half list that holds every touching pair, whose entries
// carry the contacts' histories and a zero history elsewhere; across the engines every view
// agrees element for element (the same pairs, the same spheres; values to the engines'
// rounding, which differs only because a sleeper's state is written from its parabola).
#include <catch2/catch.hpp>

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <vector>

#include <granular/integrate/integrate.hpp>
#include <granular/observe/granular_temperature.hpp>
#include <granular/observe/hertz_energy.hpp>

#include "shaken_mixture.hpp"

using namespace granular;

namespace {

using shaken_mixture::sim_t;

struct contact {
  index_t i, j;
  vec3 history;
};

/// What an observer sees at one step.
struct view {
  std::int64_t step = 0;
  particle_store<true> p;
  std::vector<contact> contacts, listed_touching; ///< for_each_pair_contact; pairs() entries that touch
  std::vector<std::vector<vec3>> wall_histories;
  std::size_t pair_contacts = 0, sleeping = 0;
  real kinetic = 0, mechanical = 0;
};

bool touching(const sim_t& s, index_t i, index_t j) {
  vec3 d = s.particles().position[i] - s.particles().position[j];
  s.boundary().minimum_image(d);
  const real rs = s.particles().radius[i] + s.particles().radius[j];
  return d.squaredNorm() < rs * rs;
}

/// pairs() on its own: a half list with sorted rows, one history per entry, every touching
/// pair in it, a zero history on every entry that does not touch. Returns the touching entries.
std::vector<contact> check_pairs(const sim_t& s) {
  const pair_list& l = s.pairs();
  const auto& h = s.pair_histories();
  const std::size_t n = s.particles().size();
  REQUIRE(l.particles() == n);
  REQUIRE(h.size() == l.pairs());
  std::vector<contact> touching_entries;
  std::size_t untouched_nonzero = 0, unsorted = 0;
  for (std::size_t i = 0; i < n; ++i)
    for (index_t k = l.begin(i); k < l.end(i); ++k) {
      const index_t j = l.partner[k];
      unsorted += !(j > static_cast<index_t>(i)) || (k > l.begin(i) && !(l.partner[k - 1] < j));
      if (touching(s, static_cast<index_t>(i), j)) touching_entries.push_back({static_cast<index_t>(i), j, h[k]});
      else untouched_nonzero += h[k] != vec3::Zero();
    }
  CHECK(unsorted == 0);
  CHECK(untouched_nonzero == 0);
  std::size_t touching_all = 0; // every pair, to see that none is missing from the list
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t j = i + 1; j < n; ++j) touching_all += touching(s, static_cast<index_t>(i), static_cast<index_t>(j));
  CHECK(touching_entries.size() == touching_all);
  return touching_entries;
}

view look(const sim_t& s) {
  view v;
  v.step = s.step_count();
  v.p = s.particles();
  s.for_each_pair_contact([&](index_t i, index_t j, const vec3& h) { v.contacts.push_back({i, j, h}); });
  std::sort(v.contacts.begin(), v.contacts.end(), [](const contact& a, const contact& b) { return a.i != b.i ? a.i < b.i : a.j < b.j; });
  v.listed_touching = check_pairs(s);
  for (const auto& w : s.wall_histories()) v.wall_histories.push_back(w);
  v.pair_contacts = s.pair_contacts();
  for (std::size_t i = 0; i < s.particles().size(); ++i) v.sleeping += s.sleeping(i);
  v.kinetic = kinetic_energy(s.particles());
  v.mechanical = hertz_gas_energy(s.particles(), s.boundary(), s.pair_parameters()(0, 0).normal.kn);
  return v;
}

/// The largest |a - b| of two contact lists with the same pairs (false: not the same pairs).
bool same_pairs(const std::vector<contact>& a, const std::vector<contact>& b, real& worst) {
  if (a.size() != b.size()) return false;
  for (std::size_t k = 0; k < a.size(); ++k) {
    if (a[k].i != b[k].i || a[k].j != b[k].j) return false;
    worst = std::max(worst, (a[k].history - b[k].history).norm());
  }
  return true;
}

/// Largest differences between the two engines' views, over all observed steps.
struct differences {
  real position = 0, velocity = 0, spin = 0, force = 0, history = 0, wall_history = 0, energy = 0;
};

void compare(const view& a, const view& b, differences& d, const periodic_xy& box) {
  REQUIRE(a.step == b.step);
  CHECK(a.pair_contacts == b.pair_contacts);
  CHECK(a.contacts.size() == a.pair_contacts);
  CHECK(same_pairs(a.contacts, b.contacts, d.history));
  // The pairs() entries that touch are the contacts, with their histories, on each engine.
  real self = 0;
  CHECK(same_pairs(a.contacts, a.listed_touching, self));
  CHECK(same_pairs(b.contacts, b.listed_touching, self));
  CHECK(self == 0);
  for (std::size_t i = 0; i < a.p.size(); ++i) {
    vec3 dx = a.p.position[i] - b.p.position[i];
    box.minimum_image(dx); // a sleeper's flight and the step engine wrap at different steps
    d.position = std::max(d.position, dx.norm());
    d.velocity = std::max(d.velocity, (a.p.velocity[i] - b.p.velocity[i]).norm());
    d.spin = std::max(d.spin, (a.p.rotation.omega[i] - b.p.rotation.omega[i]).norm());
    d.force = std::max(d.force, (a.p.force[i] - b.p.force[i]).norm());
  }
  REQUIRE(a.wall_histories.size() == b.wall_histories.size());
  for (std::size_t w = 0; w < a.wall_histories.size(); ++w)
    for (std::size_t i = 0; i < a.wall_histories[w].size(); ++i)
      d.wall_history = std::max(d.wall_history, (a.wall_histories[w][i] - b.wall_histories[w][i]).norm());
  d.energy = std::max({d.energy, std::abs(a.kinetic / b.kinetic - 1), std::abs(a.mechanical / b.mechanical - 1)});
}

particle_store<true> gas() { return shaken_mixture::gas(3, 130, 5); }

/// Both engines from the same state, viewed by an observer every 97 steps (a prime: the views
/// fall at varied phases of the drive) for 25 views; returns the largest differences.
differences side_by_side(sim_t& step, sim_t& skip) {
  std::vector<view> on_step, on_skip;
  integrate(step, 25 * 97, every(97, [&](const sim_t& s) { on_step.push_back(look(s)); }));
  integrate(skip, 25 * 97, every(97, [&](const sim_t& s) { on_skip.push_back(look(s)); }));
  REQUIRE(on_step.size() == 25);
  REQUIRE(on_skip.size() == on_step.size());
  differences d;
  std::size_t touching_views = 0, most_asleep = 0;
  bool some_history = false;
  for (std::size_t k = 0; k < on_step.size(); ++k) {
    compare(on_step[k], on_skip[k], d, step.boundary());
    touching_views += on_step[k].pair_contacts > 0;
    most_asleep = std::max(most_asleep, on_skip[k].sleeping);
    for (const auto& c : on_skip[k].contacts) some_history |= c.history != vec3::Zero();
  }
  // The views are not trivial: contacts with histories, and sleepers whose state the skip
  // engine writes out.
  CHECK(touching_views >= 5);
  CHECK(some_history);
  CHECK(most_asleep > on_skip[0].p.size() / 2);
  INFO("largest differences: position " << d.position << " m, velocity " << d.velocity << " m/s, spin " << d.spin
                                        << " 1/s, force " << d.force << " N, pair history " << d.history
                                        << " m, wall history " << d.wall_history << " m, energy (relative) " << d.energy);
  return d;
}

/// The engines' rounding differs (a sleeper's state comes from its parabola, not from stepped
/// kicks and drifts); collisions amplify it. Measured over these 25 views: from the gas, 1.4e-11 m,
/// 3.8e-7 m/s, 1.2e-3 1/s, 6.4e-8 N, histories 7.3e-12 m (pairs) and 2.4e-12 m (walls), energies
/// 1.5e-7 (relative); from the shaken state 100-1000 times less. A stale view is off by whole
/// contacts (millimetres, metres per second).
void check_close(const differences& d) {
  CHECK(d.position < 1e-10);
  CHECK(d.velocity < 1e-5);
  CHECK(d.spin < 1e-2);
  CHECK(d.force < 1e-6);
  CHECK(d.history < 1e-10);
  CHECK(d.wall_history < 1e-10);
  CHECK(d.energy < 1e-5);
}

} // namespace

TEST_CASE("exact views: the skip engine shows what the step engine shows, at every observed step", "[engine][views]") {
  run_settings skipping;
  skipping.skip_free_flight = true;
  SECTION("from the gas") {
    auto step = shaken_mixture::make(gas(), {});
    auto skip = shaken_mixture::make(gas(), skipping);
    check_close(side_by_side(step, skip));
  }
  SECTION("from a shaken state, continued on each engine") {
    auto base = shaken_mixture::make(gas(), {});
    base.run(20000);
    auto step = shaken_mixture::restored(base, gas(), {});
    auto skip = shaken_mixture::restored(base, gas(), skipping);
    check_close(side_by_side(step, skip));
  }
}

TEST_CASE("exact views: pairs() on the skip engine after a plain run(), and across a change of engine", "[engine][views]") {
  run_settings skipping;
  skipping.skip_free_flight = true;
  auto skip = shaken_mixture::make(gas(), skipping);
  skip.run(20000);
  for (int k = 0; k < 20000 && skip.pair_contacts() < 2; ++k) skip.run(1);
  REQUIRE(skip.pair_contacts() >= 2);
  const auto before = check_pairs(skip); // read twice between runs: the same snapshot
  CHECK(&skip.pairs() == &skip.pairs());
  skip.run(1);
  const auto after = check_pairs(skip); // and read again after a step: the state of that step
  CHECK(after.size() == skip.pair_contacts());
  // The same state continued on the step engine (one conversion) lists the same touching pairs
  // with the same histories, bit for bit.
  const auto on_step = shaken_mixture::restored(skip, gas(), run_settings{});
  real worst = 0;
  CHECK(same_pairs(after, check_pairs(on_step), worst));
  // And loaded on the skip engine, before its first run: the rows of the checkpoint.
  const auto reloaded = shaken_mixture::restored(skip, gas(), skipping);
  CHECK(same_pairs(after, check_pairs(reloaded), worst));
  CHECK(worst == 0);
  CHECK(before.size() > 0);
}
