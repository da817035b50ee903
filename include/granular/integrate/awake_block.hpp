#pragma once
// The awake spheres of the skip engine in one compact block (integrate/skip_engine.hpp): slot a
// holds every field of the a-th sphere of the awake list (position, velocity, force, spin,
// torque, radius, mass, species, inertia), its row's reference and what the pair pass keeps
// for it, in slot order. The passes of a step walk a few dozen to a few hundred awake spheres
// among thousands: in the particle store their fields lie scattered over ten arrays, one cache
// line each per sphere, more lines than the level-1 cache holds; in the block they lie side by
// side. The slots follow the awake list: a woken sphere takes the next slot, a sleeper's slot is
// taken by the last. The block is the awake spheres' state while the engine runs; the particle
// store gets it back when a sphere falls asleep and at the end of every run() call, and reads
// it afresh at the start of the next (a change written to particles() in between counts).
#include <cstddef>
#include <cstdint>
#include <limits>
#include <type_traits>
#include <vector>

#include <granular/core/types.hpp>
#include <granular/integrate/free_flight_schedule.hpp>

namespace granular {

template <class Particles>
class awake_block {
public:
  static constexpr bool has_rotation = Particles::has_rotation;
  /// What the pair pass reads of an awake sphere, in one cache line: its clearance from its
  /// sleeping partners, the count of its awake partners, and the nearest sleeping partner at
  /// the clearance's last check of all of them (clearance.rest covers the others), or none.
  struct alignas(64) pair_scratch {
    static constexpr index_t none = std::numeric_limits<index_t>::max();
    free_flight_clearance clearance;
    std::int32_t awake_partners = 0;
    index_t nearest = none;
  };
  static_assert(sizeof(pair_scratch) == 64);

  Particles p;                         ///< slot a: the fields of the a-th awake sphere
  std::vector<vec3> reference;         ///< slot a: its row's reference position
  std::vector<pair_scratch> scratch;   ///< slot a: its clearance and count of awake partners
  std::vector<std::int64_t> touched_at; ///< slot a: the step of its last pair contact
  std::vector<std::uint32_t> turn;      ///< slot a: its last turn in the pair pass (skip_engine::turn_of)

  /// Room for n spheres, none held: the fields never move while the engine runs (a slot's
  /// address stays valid when a pass wakes a sleeper).
  void assign(std::size_t n) {
    Particles::zip_fields([n](auto& to, const auto&) {
      using T = typename std::decay_t<decltype(to)>::value_type;
      if constexpr (std::is_arithmetic_v<T>) to.assign(n, T{});
      else to.assign(n, T::Zero());
    }, p, p);
    reference.assign(n, vec3::Zero());
    scratch.assign(n, {});
    touched_at.assign(n, -1);
    turn.assign(n, 0);
    size_ = 0;
  }
  std::size_t size() const { return size_; }
  /// Spheres the block has room for.
  std::size_t capacity() const { return reference.size(); }

  /// Slot a takes every field of sphere i of the store q and the reference r.
  void read(const Particles& q, std::size_t i, std::size_t a, const vec3& r) {
    Particles::zip_fields([&](auto& to, const auto& from) { to[a] = from[i]; }, p, q);
    reference[a] = r;
  }
  /// Sphere i of the store q gets slot a's changing fields (position, velocity, force, spin,
  /// torque; the others are the store's own).
  void write(Particles& q, std::size_t i, std::size_t a) const {
    Particles::zip_moving_fields([&](auto& to, const auto& from) { to[i] = from[a]; }, q, p);
  }

  /// The first k slots are held; their fields are to be read.
  void hold(std::size_t k) { size_ = k; }
  /// A new last slot for sphere i of q (reference r; no contact yet); returns it.
  std::size_t push(const Particles& q, std::size_t i, const vec3& r) {
    const std::size_t a = size_++;
    read(q, i, a, r);
    touched_at[a] = -1;
    return a;
  }
  /// Slot a is left: the last slot moves into it (the awake list's own order).
  void remove(std::size_t a) {
    const std::size_t last = --size_;
    if (a == last) return;
    Particles::zip_fields([&](auto& to, const auto&) { to[a] = to[last]; }, p, p);
    reference[a] = reference[last];
    scratch[a] = scratch[last];
    touched_at[a] = touched_at[last];
    turn[a] = turn[last];
  }

  std::size_t memory_bytes() const {
    return p.memory_bytes() + reference.capacity() * sizeof(vec3) + scratch.capacity() * sizeof(pair_scratch) +
           touched_at.capacity() * sizeof(std::int64_t) + turn.capacity() * sizeof(std::uint32_t);
  }

private:
  std::size_t size_ = 0;
};

} // namespace granular
