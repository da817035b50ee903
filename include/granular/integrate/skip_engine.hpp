#pragma once
// The skip engine: the step with free flight skipped (docs/free-flight.md), one thread. Every pass walks the
// awake spheres only; a sleeper costs nothing until one of its events comes up. Per step:
//   1. the events due: a predicted pair or wall contact wakes the sleeper (its state set from
//      its flight as velocity Verlet would hold it); a predicted skin exit refreshes its row
//      (neighbor/local_verlet_rows.hpp) and it sleeps on, its events predicted afresh;
//   2. sphere pass over the awake spheres (the stepper's hooks, force reset); a sphere that
//      moved skin/2 from its own reference refreshes its row after the pass. There is no
//      global rebuild;
//   3. pair pass over the rows of the awake spheres, each pair once, a sleeper's position
//      taken from its flight; a sleeper found touching wakes at once and its row is checked
//      in the same pass (a wake may cascade); two sleepers' contact is an event, not checked;
//   4. wall pass over the awake spheres; the verdict of the sentinels;
//   5. an awake sphere free of contact for two steps falls asleep unless a contact or its
//      skin exit is predicted within a step; its wall, skin and sleeping-partner events are
//      scheduled;
//   6. with audit on, every sleeper is checked against its row, the walls and its skin, and
//      every few hundred steps the rows against all pairs.
// Valid only when a free sphere feels nothing but gravity and its flight is the exact parabola:
// the scene must be a SkipEligibleScene (integrate/skip_eligibility.hpp). The engine owns the
// schedule, the rows (whose pairs are ids in the state's contact store) and its scratch; it
// changes places with the step engine at a checkpoint by one conversion each way (begin,
// hand_over). While it runs, the awake
// spheres' fields live in a compact block (integrate/awake_block.hpp), read from the particle
// store at the start of run() and written back when a sphere falls asleep and at its end.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <limits>
#include <tuple>
#include <utility>
#include <vector>

#include <granular/contact/interaction.hpp>
#include <granular/contact/pair_pass.hpp>
#include <granular/core/work_sharing.hpp>
#include <granular/integrate/awake_block.hpp>
#include <granular/integrate/free_flight.hpp>
#include <granular/integrate/free_flight_schedule.hpp>
#include <granular/integrate/skip_eligibility.hpp>
#include <granular/neighbor/local_verlet_rows.hpp>
#include <granular/neighbor/neighbor_list.hpp>
#include <granular/simulation_state.hpp>

namespace granular {

/// The awake spheres at every step, the sleepers at their events (see the top of this file),
/// for a scene whose policies allow it.
template <SkipEligibleScene Scene>
class skip_engine {
public:
  using state_type = simulation_state<Scene>;
  static constexpr std::size_t wall_count = state_type::wall_count;
  using list_type = typename state_type::list_type;
  using rows_type = local_verlet_rows<typename state_type::history_type>;
  static constexpr std::int64_t horizon = 50000; ///< steps a contact prediction looks ahead
  /// A sleeper's row is refreshed at least this often (its skin event is clipped here), so a
  /// pair prediction that reaches beyond the next refresh needs not be repeated at this one.
  static constexpr std::int64_t refresh_horizon = horizon / 2;
  static constexpr std::uint64_t audit_rows_every = 256; ///< at least; more for large N
  /// Up to this many spheres the audit also counts the touching pairs among all pairs at every
  /// step (N^2/2 tests) and compares with the pairs the pair pass evaluated.
  static constexpr std::size_t audit_every_pair_max = 1024;
  static_assert(horizon + 2 < free_flight_schedule::wheel_size, "every event must fit on the schedule's wheel");

  /// Whether the engine holds a state of these spheres (begin() or load() gave it one).
  bool started(std::size_t spheres) const { return ff_.size() == spheres && spheres > 0; }

  /// Advance `steps` steps, on one thread, from the state begin() or load() gave it.
  void run(state_type& s, std::int64_t steps) {
    reserve_slot();
    read_awake(s);
    for (std::int64_t k = 0; k < steps; ++k) {
      const bool close = k > 0;
      ff_.counters.events += ff_.fire_due(s.n + 1, [&](index_t i, wake_reason why) { due(s, i, why, close); });
      sphere_pass(s, close);
      if (!neighbor_phase(s)) break;
      pair_pass(s);
      wall_phase(s);
      if (!s.verdict(team<false>{}, slots_)) break;
      sleep_phase(s);
      if (s.s.audit_free_flight) audit(s);
    }
    if (!s.fault) finish(s);
    else write_awake(s); // the state at the fault
  }

  /// The change of engine from the step engine (set-up, or a state of the step engine): everyone
  /// awake, rows from the current (wrapped) positions. A pair of the rows that the list holds
  /// keeps its contact (the list entry's id in the store, with its history); the list's other
  /// entries go back to the store.
  void begin(state_type& s, const list_type& list) {
    const std::size_t n = s.p.size();
    ff_.resize(n);
    s.wrap_positions();
    auto& c = s.contacts;
    if (!c.listed() || (state_type::list_type::has_history && c.size() != list.pairs().pairs()))
      throw std::logic_error("skip_engine::begin: the contact store is not laid out in the list's order");
    std::vector<std::uint8_t> kept(c.size(), 0);
    rows_.build(s.p, s.boundary, list.search().skin, c, [&](index_t i, index_t j) {
      const index_t k = list.find(static_cast<std::size_t>(i), j);
      if (k != contact_source::none) kept[k] = 1;
      return k;
    });
    c.give_to_rows();
    for (std::size_t k = 0; k < kept.size(); ++k) {
      if (kept[k]) continue;
      if (c.touching(static_cast<index_t>(k)))
        throw std::logic_error("skip_engine: a touching pair is out of its rows' range");
      c.release(static_cast<index_t>(k));
    }
    reset_scratch(n);
  }

  /// The change of engine to the step engine, between run() calls, when every sleeper already
  /// holds its exact state at this step: what the step engine lacks is the sleepers' free-flight
  /// force and torque (a sleeper touches nothing) and a list of the current positions, with the
  /// store laid out in its order (each entry takes its pair's contact from the rows, as a
  /// rebuild carries them). The engine is left empty.
  void hand_over(state_type& s, list_type& list) {
    const std::size_t n = s.p.size();
    if (ff_.size() != n) throw invalid_parameter("checkpoint holds a free-flight state of " + std::to_string(ff_.size()) + " spheres for " + std::to_string(n));
    for (std::size_t i = 0; i < n; ++i)
      if (!ff_.awake(i)) {
        s.p.force[i] = s.p.mass[i] * s.s.gravity;
        s.p.rotation.torque[i].setZero();
      }
    s.wrap_positions();
    std::size_t touching = 0, handed = 0;
    for (std::size_t i = 0; i < n; ++i)
      for (const auto& e : rows_.row(i)) touching += e.partner > static_cast<index_t>(i) && s.contacts.touching(e.pair);
    list.rebuild_laid_out(s.p, s.boundary, s.contacts, [&](index_t i, index_t j) {
      const auto k = rows_.find(i, j);
      if (k < 0 || !s.contacts.touching(static_cast<index_t>(k))) return contact_source{};
      ++handed;
      return contact_source{static_cast<index_t>(k)};
    });
    if (handed != touching) // cannot happen: the rows' skin is the list's
      throw std::logic_error("skip_engine: a touching pair of the skip path is out of the list's range");
    clear();
  }

  /// Forget the state: the next run needs begin() or load().
  void clear() {
    ff_ = free_flight_schedule{};
    rows_ = rows_type{};
  }

  template <class Archive>
  void save(Archive& a, const state_type& s) const {
    ff_.save(a);
    rows_.save(a, s.contacts);
  }
  template <class Archive>
  void load(Archive& a, state_type& s) {
    ff_.load(a);
    rows_.load(a, s.contacts);
    reset_scratch(ff_.size());
  }

  /// Every pair touching at the last force evaluation, once, as f(i, j, history), i < j, in the
  /// order of the rows (exact at the end of run(), when the sleepers hold their state).
  template <class F>
  void for_each_contact(const state_type& s, F&& f) const {
    for (std::size_t i = 0; i < ff_.size(); ++i)
      for (const auto& e : rows_.row(i))
        if (e.partner > static_cast<index_t>(i) && s.touching(static_cast<index_t>(i), e.partner))
          f(static_cast<index_t>(i), e.partner, s.contacts.history(e.pair));
  }
  /// Every pair of the rows, touching or not, once, as f(i, j, history), i < j, in the order of
  /// the rows: the pairs that can touch before the next refresh (simulation::pairs()).
  template <class F>
  void for_each_pair(const state_type& s, F&& f) const {
    for (std::size_t i = 0; i < ff_.size(); ++i)
      for (const auto& e : rows_.row(i))
        if (e.partner > static_cast<index_t>(i)) f(static_cast<index_t>(i), e.partner, s.contacts.history(e.pair));
  }

  const free_flight_counters& counters() const { return ff_.counters; }
  /// Whether sphere i is asleep on its flight (false before the first run).
  bool sleeping(std::size_t i) const { return ff_.size() > i && !ff_.awake(i); }
  std::size_t spheres() const { return ff_.size(); }
  std::size_t memory_bytes() const { return rows_.memory_bytes() + awake_.memory_bytes() + slot_.capacity() * sizeof(index_t); }

private:
  using block_type = awake_block<typename state_type::particles_type>;

  /// The awake spheres take the block's slots in the order of the awake list, with their counts
  /// of awake partners (their fields are read at the start of each run()).
  void reset_scratch(std::size_t n) {
    awake_.assign(n);
    slot_.assign(n, asleep);
    const auto& awake = ff_.awake_list();
    for (std::size_t a = 0; a < awake.size(); ++a) slot_[awake[a]] = static_cast<index_t>(a);
    awake_.hold(awake.size());
    for (std::size_t a = 0; a < awake.size(); ++a) awake_.scratch[a].awake_partners = count_awake_partners(awake[a]);
  }
  void reserve_slot() { slots_.resize(1); }

  /// Start of run(): the awake spheres' fields from the particle store (set-up, the end of the
  /// last run(), or what was written there since), none of them had its turn.
  [[gnu::noinline]] void read_awake(const state_type& s) {
    const auto& awake = ff_.awake_list();
    for (std::size_t a = 0; a < awake.size(); ++a) {
      awake_.read(s.p, awake[a], a, rows_.reference(awake[a]));
      awake_.turn[a] = not_had_turn(s.n);
    }
  }
  /// The awake spheres' changing fields back to the particle store.
  [[gnu::noinline]] void write_awake(state_type& s) const {
    const auto& awake = ff_.awake_list();
    for (std::size_t a = 0; a < awake.size(); ++a) awake_.write(s.p, awake[a], a);
  }

  void due(state_type& s, index_t i, wake_reason why, bool close) {
    if (why == wake_reason::skin) refresh_sleeper(s, i, close);
    else wake(s, i, s.n, close);
  }

  /// The sleeper's state at step m as the fused loop holds it after the force reset: x_m and
  /// the velocity before the closing half kick (v_m - h g), or v_m where that kick is done. It
  /// takes the block's next slot.
  [[gnu::noinline]] void wake(state_type& s, index_t i, std::int64_t m, bool before_closing_kick) {
    const auto& f = ff_.flight(i);
    const real t = s.s.t0 + static_cast<real>(m) * s.s.dt;
    const std::size_t a = awake_.push(s.p, i, rows_.reference(i));
    auto& q = awake_.p;
    q.position[a] = f.position(t, s.s.gravity);
    q.velocity[a] = f.velocity(t, s.s.gravity) - (before_closing_kick ? 0.5 * s.s.dt : 0.0) * s.s.gravity;
    q.rotation.omega[a] = f.w0;
    q.force[a] = q.mass[a] * s.s.gravity;
    q.rotation.torque[a].setZero();
    ff_.wake(i);
    slot_[i] = static_cast<index_t>(a);
    awake_.turn[a] = not_had_turn(s.n);
    for (const auto& e : rows_.row(i))
      if (awake_slot(e.partner) != asleep) ++awake_.scratch[awake_slot(e.partner)].awake_partners;
    awake_.scratch[a].awake_partners = count_awake_partners(i);
    awake_.scratch[a].clearance.drop();
  }
  /// The slot of sphere i in the block, or `asleep`.
  index_t awake_slot(index_t i) const { return slot_[i]; }
  /// Drops the clearance of sphere j if it is awake (a new sleeping partner near it).
  void drop_clearance(index_t j) {
    if (awake_slot(j) != asleep) awake_.scratch[awake_slot(j)].clearance.drop();
  }

  /// Sleeper i is about to leave its skin: its row is refreshed at its flight's position now
  /// (wrapped, the flight moved with it), and its events are predicted from the new row.
  [[gnu::noinline]] void refresh_sleeper(state_type& s, index_t i, bool close) {
    const real t = s.time();
    const vec3 x = ff_.flight(i).position(t, s.s.gravity);
    if (!x.allFinite()) return wake(s, i, s.n, close); // the awake path names the fault
    vec3 w = x;
    s.boundary.wrap(w);
    ff_.shift(i, w - x);
    const auto& f = ff_.flight(i);
    rows_.refresh(s.p, s.boundary, i, f.position(t, s.s.gravity), s.contacts, [&](index_t, index_t j) { drop_clearance(j); });
    ++ff_.counters.row_refreshes;
    if (!schedule_sleeper(s, i, f)) wake(s, i, s.n, close);
  }

  /// Schedules sleeper i's skin exit, its wall contact when none is pending, and a contact
  /// with each sleeping partner whose last prediction does not reach past the next refresh
  /// (a new pair has none); false when one of them is due within a step.
  bool schedule_sleeper(state_type& s, index_t i, const free_flight& f) {
    const std::int64_t n = s.n, last = n + horizon;
    const std::int64_t skin = skin_exit(s, i, f);
    if (skin <= n + 1) return false;
    ff_.schedule(skin, wake_reason::skin, i);
    if (ff_.wall_due(i) == no_contact_step) {
      const std::int64_t wall = wall_contact(s, i, f, last);
      if (wall <= n + 1) return false;
      if (wall < last) ff_.schedule(wall, wake_reason::wall, i);
      ff_.set_wall_due(i, wall < last ? wall : no_contact_step);
    }
    const bounded_flight fb = bounded(s, f, last);
    for (const auto& [k, j] : rows_.row(i)) {
      if (ff_.awake(j) || rows_.mark(k) > n + refresh_horizon) continue;
      const auto e = pair_contact(s, i, fb, j, last);
      rows_.set_mark(k, std::min(e, last));
      if (e < last) {
        ff_.schedule(e, wake_reason::pair, i);
        ff_.schedule(e, wake_reason::pair, j);
      }
    }
    return true;
  }

  /// The wall pass over the awake spheres' slots, then the scene's contact-only forces (the
  /// block and a slot are what such a force sees on this engine).
  [[gnu::noinline]] void wall_phase(state_type& s) {
    if constexpr (wall_count > 0)
      slots_[0].walls = s.wall_contacts.run_listed(awake_.p, s.wall_params, s.wall_contacts.state(s.walls, s.time()),
                                                   s.wall_s, s.n, ff_.awake_list());
    if constexpr (state_type::force_count > 0) {
      const real t = s.time();
      for (std::size_t a = 0; a < awake_.size(); ++a)
        std::apply([&](const auto&... f) { (f.add(awake_.p, a, t), ...); }, s.forces);
    }
  }

  /// The awake spheres' slots in order; a slot whose sphere moved skin/2 from its reference
  /// (|x - r|^2 as local_verlet_rows::displacement2) is due for a refresh.
  [[gnu::noinline]] void sphere_pass(state_type& s, bool close) {
    auto v = state_type::view_of(awake_.p);
    const real h = 0.5 * s.s.dt, dt = s.s.dt;
    const real g[3] = {s.s.gravity[0], s.s.gravity[1], s.s.gravity[2]};
    const real half_skin = 0.5 * rows_.skin(), limit = half_skin * half_skin;
    refresh_due_.clear();
    const std::size_t awake = awake_.size();
    for (std::size_t a = 0; a < awake; ++a) {
      state_type::advance(v, a, h, dt, g, close);
      if (!((awake_.p.position[a] - awake_.reference[a]).squaredNorm() <= limit)) [[unlikely]]
        refresh_due_.push_back(static_cast<index_t>(a)); // NaN too
    }
    ff_.counters.sphere_steps += s.p.size();
    ff_.counters.awake_sphere_steps += awake;
  }

  /// The clock advances; the awake spheres that reached skin/2 refresh their rows (position
  /// checked and wrapped first); all positions are checked now and then.
  bool neighbor_phase(state_type& s) {
    s.timer.lap(s.profile.integrate);
    ++s.n;
    for (const index_t a : refresh_due_) {
      const index_t i = ff_.awake_list()[a];
      vec3& x = awake_.p.position[a];
      if (!x.allFinite() || !awake_.p.velocity[a].allFinite()) {
        s.fault = numeric_fault::not_finite(s.n, i, x);
        return false;
      }
      s.boundary.wrap(x);
      awake_.scratch[a].clearance.drop();
      add_to_partners(i, -1); // i leaves its old partners' counts
      rows_.refresh(s.p, s.boundary, i, x, s.contacts, [&](index_t, index_t j) { drop_clearance(j); });
      awake_.reference[a] = x;
      add_to_partners(i, +1); // and joins its new ones'
      awake_.scratch[a].awake_partners = count_awake_partners(i);
      ++ff_.counters.row_refreshes;
    }
    if (s.n % s.s.check_interval == 0) {
      write_awake(s); // the check reads the store
      s.fault = s.finite_check();
      if (s.fault) return false;
    }
    s.timer.lap(s.profile.neighbor);
    return true;
  }

  /// The skin exit, or the refresh horizon when it comes first.
  std::int64_t skin_exit(const state_type& s, index_t i, const free_flight& f) const {
    const std::int64_t last = s.n + refresh_horizon;
    return std::min(last, first_skin_exit_step(f, rows_.reference(i), 0.5 * rows_.skin(), s.s.gravity, s.s.dt,
                                               s.s.t0, s.n, last));
  }
  /// Flight f of sphere i with its rounding bound up to step `last` and its position and
  /// velocity now, for its pair predictions.
  static bounded_flight bounded(const state_type& s, const free_flight& f, std::int64_t last) {
    return bounded_flight::over(f, flight_step_time(s.s.t0, s.n, s.s.dt), flight_step_time(s.s.t0, last, s.s.dt), s.s.gravity);
  }
  std::int64_t pair_contact(const state_type& s, index_t i, const bounded_flight& f, index_t j, std::int64_t last) const {
    return first_pair_contact_step(f, ff_.flight(j), s.p.radius[i] + s.p.radius[j], s.s.gravity, s.s.dt, s.s.t0,
                                   s.n, last, s.boundary);
  }
  std::int64_t wall_contact(const state_type& s, index_t i, const free_flight& f, std::int64_t last) const {
    std::int64_t first = last;
    if constexpr (wall_count > 0)
      for (std::size_t w = 0; w < wall_count; ++w)
        first = std::min(first, first_wall_contact_step(f, s.p.radius[i], s.walls, w, s.s.gravity, s.s.dt, s.s.t0, s.n, last));
    return first;
  }

  /// Position of sphere i at the current step: its own, or its flight's.
  vec3 where(const state_type& s, std::size_t i) const {
    return ff_.awake(i) ? awake_.p.position[awake_slot(static_cast<index_t>(i))] : ff_.flight(i).position(s.time(), s.s.gravity);
  }
  /// Adds `by` to the count of awake partners of each awake partner of sphere i.
  void add_to_partners(index_t i, std::int32_t by) {
    for (const auto& e : rows_.row(i))
      if (awake_slot(e.partner) != asleep) awake_.scratch[awake_slot(e.partner)].awake_partners += by;
  }

  /// Every pair with an awake sphere, once: at the turn of whichever of its awake spheres
  /// comes first in the awake list (a sphere's turn is stamped with the step), which grows
  /// when a touched sleeper wakes, so the woken row is checked too.
  ///
  /// An awake sphere's sleeping partners are skipped while its clearance holds: at the last
  /// check of all of them, the smallest gap c and the largest speed V among them, and its own
  /// position x_c; a sleeper moves at most V tau + |g| tau^2 / 2 in the time tau since (its
  /// flight is a parabola), so while |x_i - x_c| + V tau + |g| tau^2 / 2 < c none can touch.
  /// The nearest sleeper has a bound of its own in the clearance: when only that one runs out,
  /// the nearest alone is checked (nearest_apart). The clearance is dropped when the row
  /// changes or a partner falls asleep on a new flight.
  /// Skipping a pair that cannot touch changes nothing: the results are those of checking it.
  [[gnu::noinline]] void pair_pass(state_type& s) {
    const std::int64_t n = s.n;
    const real G = s.s.gravity.norm();
    pair_tally tally;
    const auto& awake = ff_.awake_list();
    for (std::size_t a = 0; a < awake.size(); ++a) {
      const index_t i = awake[a];
      awake_.turn[a] = turn_of(n);
      const auto& cl = awake_.scratch[a].clearance;
      if (s.s.free_flight_clearances) {
        const real tau = static_cast<real>(n - cl.step) * s.s.dt;
        const real dx = (awake_.p.position[a] - cl.position).norm(), L = dx + cl.speed * tau + 0.5 * G * tau * tau;
        if (L < cl.gap || (L < cl.rest && nearest_apart(s, a, dx, L))) {
          check_awake_partners(s, a, i, tally);
          continue;
        }
      }
      check_all_partners(s, a, i, tally);
    }
    slots_[0].pairs = tally;
    s.timer.lap(s.profile.pairs);
  }

  /// The clearance of awake slot a holds but for its nearest sleeping partner (L = dx + V tau
  /// + |g| tau^2 / 2, dx = |x - x_c|): the nearest is checked alone, at its flight's position;
  /// false when it touches (then every partner is checked, in the order of the row). Else its
  /// bound is taken anew on the clearance's base (its gap is the smaller of it and the rest's):
  /// from here the sphere moves at most
  /// |x' - x_c| + dx, and the nearest, whose speed is at most V + |g| tau now, at most
  /// (V tau' + |g| tau'^2 / 2) - (V tau + |g| tau^2 / 2), so its gap g shrinks by at most
  /// L' - L + 2 dx: it cannot touch while L' < g + L - 2 dx. A nearest that woke is checked as
  /// an awake partner (a new flight of it drops the clearance).
  [[gnu::noinline]] bool nearest_apart(const state_type& s, std::size_t a, real dx, real L) {
    auto& cl = awake_.scratch[a].clearance;
    const index_t j = awake_.scratch[a].nearest;
    if (j == no_sphere || slot_[j] != asleep) {
      cl.gap = cl.rest;
      return true;
    }
    const vec3& x = awake_.p.position[a];
    vec3 d = x - ff_.flight(j).position(s.time(), s.s.gravity);
    s.boundary.minimum_image(d);
    const real r2 = d.squaredNorm(), ri = awake_.p.radius[a], rs = ri + s.p.radius[j];
    if (r2 < rs * rs) return false;
    cl.gap = std::min(cl.rest, (std::sqrt(r2) - rs - 1e-9 * ri) + L - 2 * dx); // the margin of check_all_partners
    return true;
  }

  /// Awake sphere i's turn while its clearance holds: its awake partners whose turn is still to
  /// come. The walk ends at the last of its awake partners (it knows how many it has).
  void check_awake_partners(state_type& s, std::size_t a, index_t i, pair_tally& tally) {
    const std::uint32_t n = turn_of(s.n);
    std::int32_t left = awake_.scratch[a].awake_partners;
    if (left == 0) return;
    const auto& q = awake_.p;
    const vec3 xi = q.position[a];
    const real ri = q.radius[a];
    for (const auto& [k, j] : rows_.row(i)) {
      const index_t b = slot_[j];
      if (b == asleep) continue;
      if (awake_.turn[b] == n) { // checked at j's turn
        if (--left == 0) return;
        continue;
      }
      --left;
      vec3 d = xi - q.position[b];
      s.boundary.minimum_image(d);
      const real r2 = d.squaredNorm(), rs = ri + q.radius[b];
      if (r2 < rs * rs) [[unlikely]] touch(s, {i, a}, {j, b}, k, d, r2, tally);
      else if (s.contacts.touching(k)) [[unlikely]] s.contacts.forget(k);
      if (left == 0) return;
    }
  }

  /// The awake spheres among i's partners (pair_scratch::awake_partners).
  std::int32_t count_awake_partners(index_t i) const {
    std::int32_t c = 0;
    for (const auto& e : rows_.row(i)) c += ff_.awake(e.partner) ? 1 : 0;
    return c;
  }

  /// Awake sphere i's turn without a clearance: every partner whose turn is still to come, a
  /// sleeper at its flight's position (woken when it touches); the clearance is taken anew.
  void check_all_partners(state_type& s, std::size_t a, index_t i, pair_tally& tally) {
    const std::int64_t n = s.n;
    const real t = s.time();
    const vec3& g = s.s.gravity;
    const vec3 xi = awake_.p.position[a];
    const real ri = awake_.p.radius[a];
    // the smallest gap (gap1, the nearest's), the smallest of the others (gap), the largest speed
    real gap = std::numeric_limits<real>::infinity(), gap1 = gap, speed2 = 0;
    index_t near = no_sphere;
    for (const auto& [k, j] : rows_.row(i)) {
      const index_t b = slot_[j];
      const bool sleeper = b == asleep;
      if (!sleeper && awake_.turn[b] == turn_of(n)) continue; // checked at j's turn
      vec3 d = xi - (sleeper ? ff_.flight(j).position(t, g) : awake_.p.position[b]);
      s.boundary.minimum_image(d);
      const real r2 = d.squaredNorm(), rs = ri + (sleeper ? s.p.radius[j] : awake_.p.radius[b]);
      if (r2 < rs * rs) [[unlikely]] {
        if (sleeper) {
          wake(s, j, n, true);
          ++ff_.counters.wakes_by_contact;
        }
        touch(s, {i, a}, {j, awake_slot(j)}, k, d, r2, tally);
      } else {
        if (s.contacts.touching(k)) [[unlikely]] s.contacts.forget(k);
        if (sleeper) {
          const real gj = std::sqrt(r2) - rs;
          if (gj < gap1) { // a new nearest: the one before joins the others
            gap = gap1;
            gap1 = gj;
            near = j;
          } else {
            gap = std::min(gap, gj);
          }
          speed2 = std::max(speed2, ff_.flight(j).velocity(t, g).squaredNorm());
        }
      }
    }
    // margin: 1e-9 of the contact distance against rounding
    awake_.scratch[a].clearance = {xi, gap1 - 1e-9 * ri, gap - 1e-9 * ri, std::sqrt(speed2), n};
    awake_.scratch[a].nearest = near;
  }

  /// An awake sphere and its slot in the block.
  struct awake_sphere {
    index_t sphere;
    std::size_t slot;
  };
  /// The contact of awake spheres i and j (d = x_i - x_j, r2 = |d|^2), evaluated in the pair's
  /// own order (lower sphere first) on their slots and added to both.
  void touch(state_type& s, awake_sphere i, awake_sphere j, index_t k, vec3 d, real r2, pair_tally& tally) {
    using pass = granular::pair_pass<typename Scene::law>;
    if (j.sphere < i.sphere) { // the pair's own order: lower index first, d = x_lo - x_hi
      d = -d;
      std::swap(i, j);
    }
    auto& q = awake_.p;
    const auto c = pass::evaluate(q, s.pair_params, s.contacts, static_cast<index_t>(i.slot), static_cast<index_t>(j.slot), k,
                                  d, r2, s.s.dt);
    pass::apply(q, c);
    awake_.touched_at[i.slot] = awake_.touched_at[j.slot] = s.n;
    ++tally.contacts;
    tally.worst.add(i.sphere, j.sphere, c.c.delta, std::min(q.radius[i.slot], q.radius[j.slot]));
  }

  /// Walks the awake list; a sphere that falls asleep leaves its place to the last one, which
  /// is visited next.
  [[gnu::noinline]] void sleep_phase(state_type& s) {
    const auto& awake = ff_.awake_list();
    for (std::size_t a = 0; a < awake.size();) {
      const index_t i = awake[a];
      const bool contact = awake_.touched_at[a] == s.n || (wall_count > 0 && s.wall_contacts.touching(i));
      if (ff_.quiet_steps(i, contact) >= 2 && ff_.may_try(i, s.n) && try_sleep(s, {i, a})) continue;
      ++a;
    }
  }

  /// Predicts sphere i's contacts and skin exit from its flight; it sleeps unless one is within
  /// a step (then it tries again at that step). Returns whether it fell asleep.
  bool try_sleep(state_type& s, awake_sphere sphere) {
    const index_t i = sphere.sphere;
    const vec3& g = s.s.gravity;
    const auto& q = awake_.p;
    const std::size_t a = sphere.slot;
    const free_flight f{q.position[a], q.velocity[a] + (0.5 * s.s.dt) * g, q.rotation.omega[a], s.time()};
    const std::int64_t n = s.n, last = n + horizon;
    const std::int64_t wall = wall_contact(s, i, f, last), skin = skin_exit(s, i, f);
    std::int64_t first = std::min(wall, skin);
    auto& pending = pending_;
    pending.clear();
    const bounded_flight fb = bounded(s, f, last);
    for (const auto& [k, j] : rows_.row(i)) {
      if (ff_.awake(j)) continue;
      const auto e = pair_contact(s, i, fb, j, last);
      first = std::min(first, e);
      pending.emplace_back(k, std::min(e, last));
    }
    if (first <= n + 1) { // about to touch something: stays awake until then
      ff_.retry_at(i, first);
      return false;
    }
    leave_block(s, sphere);
    ff_.sleep(i, f, wall < last ? wall : no_contact_step);
    if (wall < last) ff_.schedule(wall, wake_reason::wall, i);
    ff_.schedule(skin, wake_reason::skin, i);
    for (const auto& [k, e] : pending) {
      rows_.set_mark(k, e);
      if (e == last) continue;
      ff_.schedule(e, wake_reason::pair, rows_.other(k, i));
      ff_.schedule(e, wake_reason::pair, i);
    }
    for (const auto& e : rows_.row(i))
      if (const index_t b = awake_slot(e.partner); b != asleep) {
        awake_.scratch[b].clearance.drop(); // a new flight near it
        --awake_.scratch[b].awake_partners;
      }
    return true;
  }

  /// Sphere i falls asleep: its fields go back to the store, the last slot moves into its own
  /// (as the awake list's last sphere takes its place).
  void leave_block(state_type& s, awake_sphere i) {
    awake_.write(s.p, i.sphere, i.slot);
    const index_t last = ff_.awake_list().back();
    slot_[last] = static_cast<index_t>(i.slot);
    slot_[i.sphere] = asleep;
    awake_.remove(i.slot);
  }

  /// A sleeper may not touch anything (a missed contact) nor be beyond its skin (its refresh
  /// came late). Every few hundred steps, the rows against all pairs (a pair in range of its
  /// references that no row holds is a missed pair) and the awake spheres' skins. In scenes of
  /// up to audit_every_pair_max spheres, at every step, the number of touching pairs among all
  /// pairs must equal the number the pair pass evaluated: a touching pair of two awake spheres
  /// left out of the pass (or one evaluated twice) is a missed contact too.
  [[gnu::noinline]] void audit(state_type& s) {
    auto& c = ff_.counters;
    ++c.audit_steps;
    const real half_skin = 0.5 * rows_.skin();
    const std::size_t n = s.p.size();
    for (std::size_t i = 0; i < n; ++i) {
      if (ff_.awake(i)) continue;
      const vec3 xi = where(s, i);
      c.audit_late += (xi - rows_.reference(i)).norm() > half_skin;
      bool touching = false;
      if constexpr (wall_count > 0)
        for (std::size_t w = 0; w < wall_count; ++w)
          touching |= s.p.radius[i] > s.walls.side(w) * (xi.z() - s.walls.height(w, s.time()));
      for (const auto& [k, j] : rows_.row(i)) {
        vec3 d = xi - where(s, j);
        s.boundary.minimum_image(d);
        const real rs = s.p.radius[i] + s.p.radius[j];
        touching |= d.squaredNorm() < rs * rs;
      }
      c.audit_missed += touching;
    }
    const auto& awake = ff_.awake_list(); // a wrong count of awake partners could skip a contact
    for (std::size_t a = 0; a < awake.size(); ++a) {
      c.audit_missed += awake_.scratch[a].awake_partners != count_awake_partners(awake[a]);
      c.audit_missed += awake_slot(awake[a]) != a;
    }
    if (n <= audit_every_pair_max) {
      auto& x = audit_positions_;
      x.resize(n);
      for (std::size_t i = 0; i < n; ++i) x[i] = where(s, i);
      std::size_t touching = 0;
      for (std::size_t i = 0; i < n; ++i)
        for (std::size_t j = i + 1; j < n; ++j) {
          vec3 d = x[i] - x[j];
          s.boundary.minimum_image(d);
          const real rs = s.p.radius[i] + s.p.radius[j];
          touching += d.squaredNorm() < rs * rs;
        }
      c.audit_missed += touching != slots_[0].pairs.contacts;
    }
    // all pairs: about 16384 pair tests per step on average, at least every 256 steps
    const std::uint64_t every = std::max<std::uint64_t>(audit_rows_every, n * (n - 1) / 2 / 16384);
    if (c.audit_steps % every != 0) return;
    const real skin = rows_.skin();
    for (std::size_t i = 0; i < n; ++i) {
      c.audit_late += (where(s, i) - rows_.reference(i)).norm() > half_skin;
      for (std::size_t j = i + 1; j < n; ++j) {
        vec3 d = rows_.reference(i) - rows_.reference(j);
        s.boundary.minimum_image(d);
        const real range = s.p.radius[i] + s.p.radius[j] + skin;
        if (d.squaredNorm() < range * range) c.audit_missed += rows_.find(static_cast<index_t>(i), static_cast<index_t>(j)) < 0;
      }
    }
  }

  /// End of run(): the closing half kick of the awake spheres, their state written back, every
  /// sleeper's state written out.
  [[gnu::noinline]] void finish(state_type& s) {
    auto v = state_type::view_of(awake_.p);
    const real h = 0.5 * s.s.dt;
    for (std::size_t a = 0; a < awake_.size(); ++a) state_type::integrator::end_step(v, a, h);
    write_awake(s);
    for (std::size_t i = 0; i < s.p.size(); ++i) {
      if (!ff_.awake(i)) {
        const auto& f = ff_.flight(i);
        s.p.position[i] = f.position(s.time(), s.s.gravity);
        s.p.velocity[i] = f.velocity(s.time(), s.s.gravity);
      }
    }
    s.timer.lap(s.profile.integrate);
  }

  free_flight_schedule ff_; ///< sleep states and events
  rows_type rows_;          ///< the rows refreshed per sphere (their pairs: ids in the state's contact store)
  block_type awake_; ///< the awake spheres' fields, clearances and counts, by slot
  /// slot_[i]: sphere i's slot in the block, or `asleep`: the one load per row entry that tells
  /// the pair pass whether a partner sleeps (4 bytes a sphere, so that more of them stay in
  /// cache). An awake partner's turn is then read in the block.
  static constexpr index_t asleep = std::numeric_limits<index_t>::max();
  std::vector<index_t> slot_;
  /// No nearest sleeping partner (awake_block::pair_scratch::nearest).
  static constexpr index_t no_sphere = block_type::pair_scratch::none;
  /// A turn is a step's low 32 bits (an awake sphere's last turn is this step, the last one,
  /// or not_had_turn, so the bits tell them apart).
  static std::uint32_t turn_of(std::int64_t n) { return static_cast<std::uint32_t>(n); }
  /// A turn that is neither step n's nor step n + 1's: a sphere woken at step n has its turn to come.
  static std::uint32_t not_had_turn(std::int64_t n) { return turn_of(n - 1); }
  std::vector<index_t> refresh_due_; ///< slots
  std::vector<std::pair<index_t, std::int64_t>> pending_;
  std::vector<vec3> audit_positions_; ///< the audit's every-pair check (small scenes)
  thread_slots<step_slot> slots_;
};

} // namespace granular
