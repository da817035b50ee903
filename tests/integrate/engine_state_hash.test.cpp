// Behaviour kept, bit for bit: both stepping engines run a shaken mixture for 100,000 steps
// from a shaken state and the hash of the full state (step, every particle field with forces
// and spins, the neighbour list with its contact histories, the wall histories, and for the
// skip engine its counters) equals the value recorded before the engines were redesigned.
// Chaotic dynamics spread a change in the last bit of any sphere to all of them within a few
// thousand steps, so any change of rounding or of event order anywhere shows here.
//
// The contact histories of the skip engine are read through the engine change at a checkpoint
// (the step engine's list of the same state): that view does not depend on how the skip
// engine stores them. A second hash, of the checkpoint bytes, also pins the file format of the
// step engine (the skip engine's checkpoint holds padding bytes of its event records, so its
// bytes differ from run to run while the state they hold does not).
#include <catch2/catch.hpp>

#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <string>
#include <type_traits>
#include <vector>

#include <granular/io/binary_archive.hpp>

#include "shaken_mixture.hpp"

using namespace granular;

namespace {

using shaken_mixture::sim_t;

/// FNV-1a, 64 bit, over raw bytes.
struct fnv1a {
  std::uint64_t h = 14695981039346656037ull;
  void bytes(const void* data, std::size_t n) {
    const auto* b = static_cast<const unsigned char*>(data);
    for (std::size_t k = 0; k < n; ++k) h = (h ^ b[k]) * 1099511628211ull;
  }
  template <class T>
  void value(const T& x) {
    static_assert(std::is_trivially_copyable_v<T>);
    bytes(&x, sizeof(T));
  }
  template <class T>
  void vector(const std::vector<T>& v) {
    value(std::uint64_t{v.size()});
    if (!v.empty()) bytes(v.data(), v.size() * sizeof(T));
  }
};

/// Hash of a step engine's state through the public accessors.
std::uint64_t state_hash(const sim_t& s) {
  fnv1a f;
  f.value(s.step_count());
  s.particles().for_each_field([&](const auto& field) { f.vector(field); });
  f.vector(s.pairs().offset);
  f.vector(s.pairs().partner);
  f.vector(s.pair_histories());
  for (const auto& h : s.wall_histories()) f.vector(h);
  return f.h;
}

std::uint64_t checkpoint_hash(const sim_t& s) {
  binary_writer w;
  s.save(w);
  fnv1a f;
  f.bytes(w.bytes().data(), w.bytes().size());
  return f.h;
}

/// Hash of a skip engine's state: its particles, its counters, and its contacts read on the
/// step engine's list after a change of engine at a checkpoint.
std::uint64_t skip_state_hash(const sim_t& s, const particle_store<true>& like) {
  fnv1a f;
  f.value(s.step_count());
  s.particles().for_each_field([&](const auto& field) { f.vector(field); });
  const auto& c = s.free_flight();
  for (const auto x : {c.sphere_steps, c.awake_sphere_steps, c.events, c.wakes_by_contact, c.row_refreshes}) f.value(x);
  for (std::size_t i = 0; i < s.particles().size(); ++i) f.value(s.sleeping(i));
  f.value(state_hash(shaken_mixture::restored(s, like, run_settings{})));
  return f.h;
}

std::string hex(std::uint64_t h) {
  char b[17];
  std::snprintf(b, sizeof b, "%016llx", static_cast<unsigned long long>(h));
  return b;
}

particle_store<true> gas() { return shaken_mixture::gas(3, 130, 5); }

/// The shaken state: 20,000 steps from the gas (several drive periods), on the given engine.
sim_t shaken(bool skip) {
  run_settings rs;
  rs.skip_free_flight = skip;
  auto s = shaken_mixture::make(gas(), rs);
  s.run(20000);
  return s;
}

} // namespace

TEST_CASE("state hash: the step engine after 100,000 steps from a shaken state", "[engine][hash]") {
  auto s = shaken(false);
  s.run(40000); // in two calls: a run split into calls is the same run
  s.run(60000);
  CHECK(s.step_count() == 120000);
  CHECK(hex(state_hash(s)) == "9d21f64f8bdd2187"); // recorded at a627b16
  CHECK(hex(checkpoint_hash(s)) == "c9b5d9904f37dd75"); // recorded at a627b16
}

TEST_CASE("state hash: the step engine on two threads is the same state", "[engine][hash]") {
  run_settings rs;
  rs.threads = 2;
  auto s = shaken_mixture::make(gas(), rs);
  s.run(120000);
  CHECK(hex(state_hash(s)) == "9d21f64f8bdd2187"); // recorded at a627b16
}

TEST_CASE("state hash: the skip engine after 100,000 steps from a shaken state", "[engine][hash]") {
  auto s = shaken(true);
  s.run(40000);
  s.run(60000);
  CHECK(s.step_count() == 120000);
  CHECK(s.free_flight().events > 1000);
  CHECK(s.free_flight().awake_sphere_steps < s.free_flight().sphere_steps / 2);
  CHECK(hex(skip_state_hash(s, gas())) == "1b956760d180ba6e"); // recorded at a627b16
}

TEST_CASE("state hash: a shaken state of the step engine continued on the skip engine", "[engine][hash]") {
  run_settings skip;
  skip.skip_free_flight = true;
  auto s = shaken_mixture::restored(shaken(false), gas(), skip);
  s.run(100000);
  CHECK(hex(skip_state_hash(s, gas())) == "c65bce2d6938cd77"); // recorded at a627b16
}

TEST_CASE("state hash: a shaken state of the skip engine continued on the step engine", "[engine][hash]") {
  auto s = shaken_mixture::restored(shaken(true), gas(), run_settings{});
  s.run(100000);
  CHECK(hex(state_hash(s)) == "d98832bf12b51e71"); // recorded at a627b16
  CHECK(hex(checkpoint_hash(s)) == "782a5c8a813cca62"); // recorded at a627b16
}

namespace {
struct contact {
  index_t i, j;
  vec3 history;
  bool operator==(const contact&) const = default;
};
template <class Sim>
std::vector<contact> contacts(const Sim& s) {
  std::vector<contact> c;
  s.for_each_pair_contact([&](index_t i, index_t j, const vec3& h) { c.push_back({i, j, h}); });
  std::sort(c.begin(), c.end(), [](const contact& a, const contact& b) { return a.i != b.i ? a.i < b.i : a.j < b.j; });
  return c;
}
} // namespace

TEST_CASE("contacts: each engine shows the pairs touching now with their histories, the same across a change of engine",
          "[engine]") {
  auto skip = shaken(true);
  for (int k = 0; k < 20000 && skip.pair_contacts() < 2; ++k) skip.run(1); // with live pair contacts
  REQUIRE(skip.pair_contacts() >= 2);
  const auto on_skip = contacts(skip);
  CHECK(on_skip.size() == skip.pair_contacts());
  const auto step = shaken_mixture::restored(skip, gas(), run_settings{});
  CHECK(contacts(step) == on_skip); // the histories cross over bit for bit
  bool some_history = false;
  for (const auto& c : on_skip) some_history |= c.history != vec3::Zero();
  CHECK(some_history);
  auto again = shaken(false);
  for (int k = 0; k < 20000 && again.pair_contacts() < 2; ++k) again.run(1);
  CHECK(contacts(again).size() == again.pair_contacts());
}
