#pragma once
// The step with free flight skipped (docs/free-flight.md), one thread. Every pass walks the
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
// Valid only when a free sphere feels nothing but gravity: contact laws with friction (the
// touch flags say when a contact ended), flat walls, a search with a skin.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <utility>
#include <vector>

#include <granular/contact/interaction.hpp>
#include <granular/contact/pair_pass.hpp>
#include <granular/core/work_sharing.hpp>
#include <granular/integrate/free_flight.hpp>
#include <granular/integrate/free_flight_schedule.hpp>
#include <granular/neighbor/local_verlet_rows.hpp>

namespace granular {

template <class Sim>
struct free_flight_sequencer {
  static constexpr std::int64_t horizon = 50000; ///< steps a contact prediction looks ahead
  /// A sleeper's row is refreshed at least this often (its skin event is clipped here), so a
  /// pair prediction that reaches beyond the next refresh needs not be repeated at this one.
  static constexpr std::int64_t refresh_horizon = horizon / 2;
  static constexpr std::uint64_t audit_rows_every = 256; ///< at least; more for large N
  /// Up to this many spheres the audit also counts the touching pairs among all pairs at every
  /// step (N^2/2 tests) and compares with the pairs the pair pass evaluated.
  static constexpr std::size_t audit_every_pair_max = 1024;
  static_assert(horizon + 2 < free_flight_schedule::wheel_size, "every event must fit on the schedule's wheel");

  static void run(Sim& s, std::int64_t steps) {
    if (s.ff_.size() != s.p_.size()) start(s);
    for (std::int64_t k = 0; k < steps; ++k) {
      const bool close = k > 0;
      s.ff_.counters.events += s.ff_.fire_due(s.n_ + 1, [&](index_t i, wake_reason why) { due(s, i, why, close); });
      sphere_pass(s, close);
      if (!neighbor_phase(s)) break;
      pair_pass(s);
      auto& slot = s.slots_[0];
      if constexpr (Sim::wall_count > 0)
        slot.walls = s.wall_pass_.run_listed(s.p_, s.wall_params_, s.wall_pass_.state(s.walls_, s.time()), s.wall_settings_,
                                             s.n_, s.ff_.awake_list());
      if (!s.verdict(team<false>{})) break;
      sleep_phase(s);
      if (s.s_.audit_free_flight) audit(s);
    }
    if (!s.fault_) finish(s);
  }

  /// First use: everyone awake, rows from the current (wrapped) positions, the histories of
  /// the touching pairs taken over from the step path's list.
  static void start(Sim& s) {
    const std::size_t n = s.p_.size();
    s.ff_.resize(n);
    s.wrap_positions();
    s.rows_.build(s.p_, s.boundary_, s.list_.search().skin);
    const auto& l = s.list_.pairs();
    for (std::size_t i = 0; i < n; ++i)
      for (index_t k = l.begin(i); k < l.end(i); ++k) {
        if (!s.list_.touching(k)) continue;
        const auto id = s.rows_.find(static_cast<index_t>(i), l.partner[k]);
        if (id < 0) throw std::logic_error("free_flight_sequencer: a touching pair is out of its rows' range");
        s.rows_.history(static_cast<index_t>(id)) = s.list_.histories()[k];
        s.rows_.mark_touching(static_cast<index_t>(id));
      }
    s.touched_at_.assign(n, -1);
    s.turn_.assign(n, -1);
    s.clearance_.assign(n, {});
  }

  static void due(Sim& s, index_t i, wake_reason why, bool close) {
    if (why == wake_reason::skin) refresh_sleeper(s, i, close);
    else wake(s, i, s.n_, close);
  }

  /// The sleeper's state at step m as the fused loop holds it after the force reset: x_m and
  /// the velocity before the closing half kick (v_m - h g), or v_m where that kick is done.
  static void wake(Sim& s, index_t i, std::int64_t m, bool before_closing_kick) {
    const auto& f = s.ff_.flight(i);
    const real t = s.s_.t0 + static_cast<real>(m) * s.s_.dt;
    s.p_.position[i] = f.position(t, s.s_.gravity);
    s.p_.velocity[i] = f.velocity(t, s.s_.gravity) - (before_closing_kick ? 0.5 * s.s_.dt : 0.0) * s.s_.gravity;
    s.p_.rotation.omega[i] = f.w0;
    s.p_.force[i] = s.p_.mass[i] * s.s_.gravity;
    s.p_.rotation.torque[i].setZero();
    s.ff_.wake(i);
    s.clearance_[i].valid = false;
  }

  /// Sleeper i is about to leave its skin: its row is refreshed at its flight's position now
  /// (wrapped, the flight moved with it), and its events are predicted from the new row.
  static void refresh_sleeper(Sim& s, index_t i, bool close) {
    const real t = s.time();
    const vec3 x = s.ff_.flight(i).position(t, s.s_.gravity);
    if (!x.allFinite()) return wake(s, i, s.n_, close); // the awake path names the fault
    vec3 w = x;
    s.boundary_.wrap(w);
    s.ff_.shift(i, w - x);
    const auto& f = s.ff_.flight(i);
    s.rows_.refresh(s.p_, s.boundary_, i, f.position(t, s.s_.gravity), [&](index_t, index_t j) { s.clearance_[j].valid = false; });
    ++s.ff_.counters.row_refreshes;
    if (!schedule_sleeper(s, i, f)) wake(s, i, s.n_, close);
  }

  /// Schedules sleeper i's skin exit, its wall contact when none is pending, and a contact
  /// with each sleeping partner whose last prediction does not reach past the next refresh
  /// (a new pair has none); false when one of them is due within a step.
  static bool schedule_sleeper(Sim& s, index_t i, const free_flight& f) {
    const std::int64_t n = s.n_, last = n + horizon;
    const std::int64_t skin = skin_exit(s, i, f);
    if (skin <= n + 1) return false;
    s.ff_.schedule(skin, wake_reason::skin, i);
    if (s.ff_.wall_due(i) == no_contact_step) {
      const std::int64_t wall = wall_contact(s, i, f, last);
      if (wall <= n + 1) return false;
      if (wall < last) s.ff_.schedule(wall, wake_reason::wall, i);
      s.ff_.set_wall_due(i, wall < last ? wall : no_contact_step);
    }
    for (const auto& [k, j] : s.rows_.row(i)) {
      if (s.ff_.awake(j) || s.rows_.mark(k) > n + refresh_horizon) continue;
      const auto e = pair_contact(s, i, f, j, last);
      s.rows_.set_mark(k, std::min(e, last));
      if (e < last) {
        s.ff_.schedule(e, wake_reason::pair, i);
        s.ff_.schedule(e, wake_reason::pair, j);
      }
    }
    return true;
  }

  static void sphere_pass(Sim& s, bool close) {
    auto v = s.view();
    const real h = 0.5 * s.s_.dt, dt = s.s_.dt;
    const real g[3] = {s.s_.gravity[0], s.s_.gravity[1], s.s_.gravity[2]};
    const real half_skin = 0.5 * s.rows_.skin(), limit = half_skin * half_skin;
    s.refresh_due_.clear();
    const auto& awake = s.ff_.awake_list();
    for (const index_t i : awake) {
      if (close) Sim::integrator::end_step(v, i, h);
      Sim::integrator::begin_step(v, i, h, dt);
      Sim::reset_force(v, i, g);
      if (!(s.rows_.displacement2(i, s.p_.position[i]) <= limit)) [[unlikely]] s.refresh_due_.push_back(i); // NaN too
    }
    s.ff_.counters.sphere_steps += s.p_.size();
    s.ff_.counters.awake_sphere_steps += awake.size();
  }

  /// The clock advances; the awake spheres that reached skin/2 refresh their rows (position
  /// checked and wrapped first); all positions are checked now and then.
  static bool neighbor_phase(Sim& s) {
    s.timer_.lap(s.profile_.integrate);
    ++s.n_;
    for (const index_t i : s.refresh_due_) {
      vec3& x = s.p_.position[i];
      if (!x.allFinite() || !s.p_.velocity[i].allFinite()) {
        s.fault_ = numeric_fault::not_finite(s.n_, i, x);
        return false;
      }
      s.boundary_.wrap(x);
      s.clearance_[i].valid = false;
      s.rows_.refresh(s.p_, s.boundary_, i, x, [&](index_t, index_t j) { s.clearance_[j].valid = false; });
      ++s.ff_.counters.row_refreshes;
    }
    if (s.n_ % s.s_.check_interval == 0) {
      s.fault_ = s.finite_check();
      if (s.fault_) return false;
    }
    s.timer_.lap(s.profile_.neighbor);
    return true;
  }

  /// The skin exit, or the refresh horizon when it comes first.
  static std::int64_t skin_exit(const Sim& s, index_t i, const free_flight& f) {
    const std::int64_t last = s.n_ + refresh_horizon;
    return std::min(last, first_skin_exit_step(f, s.rows_.reference(i), 0.5 * s.rows_.skin(), s.s_.gravity, s.s_.dt,
                                               s.s_.t0, s.n_, last));
  }
  static std::int64_t pair_contact(const Sim& s, index_t i, const free_flight& f, index_t j, std::int64_t last) {
    return first_pair_contact_step(f, s.ff_.flight(j), s.p_.radius[i] + s.p_.radius[j], s.s_.gravity, s.s_.dt, s.s_.t0,
                                   s.n_, last, s.boundary_);
  }
  static std::int64_t wall_contact(const Sim& s, index_t i, const free_flight& f, std::int64_t last) {
    std::int64_t first = last;
    if constexpr (Sim::wall_count > 0)
      for (std::size_t w = 0; w < Sim::wall_count; ++w)
        first = std::min(first, first_wall_contact_step(f, s.p_.radius[i], s.walls_, w, s.s_.gravity, s.s_.dt, s.s_.t0, s.n_, last));
    return first;
  }

  /// Position of sphere i at the current step: its own, or its flight's.
  static vec3 where(const Sim& s, std::size_t i) {
    return s.ff_.awake(i) ? s.p_.position[i] : s.ff_.flight(i).position(s.time(), s.s_.gravity);
  }

  /// Every pair with an awake sphere, once: at the turn of whichever of its awake spheres
  /// comes first in the awake list (a sphere's turn is stamped with the step), which grows
  /// when a touched sleeper wakes, so the woken row is checked too.
  ///
  /// An awake sphere's sleeping partners are skipped while its clearance holds: at the last
  /// check of all of them, the smallest gap c and the largest speed V among them, and its own
  /// position x_c; a sleeper moves at most V tau + |g| tau^2 / 2 in the time tau since (its
  /// flight is a parabola), so while |x_i - x_c| + V tau + |g| tau^2 / 2 < c none can touch.
  /// The clearance is dropped when the row changes or a partner falls asleep on a new flight.
  /// Skipping a pair that cannot touch changes nothing: the results are those of checking it.
  static void pair_pass(Sim& s) {
    using pass = typename Sim::pair_pass_type;
    auto& rows = s.rows_;
    const std::int64_t n = s.n_;
    const real t = s.time(), G = s.s_.gravity.norm();
    const vec3& g = s.s_.gravity;
    pair_tally tally;
    const auto& awake = s.ff_.awake_list();
    for (std::size_t a = 0; a < awake.size(); ++a) {
      const index_t i = awake[a];
      s.turn_[i] = n;
      const vec3 xi = s.p_.position[i];
      const real ri = s.p_.radius[i];
      auto& cl = s.clearance_[i];
      bool clear = false;
      if (cl.valid && s.s_.free_flight_clearances) {
        const real tau = static_cast<real>(n - cl.step) * s.s_.dt;
        clear = (xi - cl.position).norm() + cl.speed * tau + 0.5 * G * tau * tau < cl.gap;
      }
      real gap = std::numeric_limits<real>::infinity(), speed2 = 0;
      for (const auto& [k, j] : rows.row(i)) {
        if (s.turn_[j] == n) continue; // checked at j's turn
        const bool sleeper = !s.ff_.awake(j);
        if (sleeper && clear) continue;
        vec3 d = xi - (sleeper ? s.ff_.flight(j).position(t, g) : s.p_.position[j]);
        s.boundary_.minimum_image(d);
        const real r2 = d.squaredNorm(), rs = ri + s.p_.radius[j];
        if (r2 < rs * rs) [[unlikely]] {
          if (sleeper) {
            wake(s, j, n, true);
            ++s.ff_.counters.wakes_by_contact;
          }
          if (j < i) d = -d; // the pair's own order: lower index first, d = x_lo - x_hi
          const index_t lo = std::min(i, j), hi = std::max(i, j);
          const auto c = pass::evaluate(s.p_, s.pair_params_, rows, lo, hi, k, d, r2, s.s_.dt);
          pass::apply(s.p_, c);
          s.touched_at_[lo] = s.touched_at_[hi] = n;
          ++tally.contacts;
          tally.worst.add(c.i, c.j, c.c.delta, std::min(ri, s.p_.radius[j]));
        } else {
          if (rows.touching(k)) [[unlikely]] rows.forget(k);
          if (sleeper) {
            gap = std::min(gap, std::sqrt(r2) - rs);
            speed2 = std::max(speed2, s.ff_.flight(j).velocity(t, g).squaredNorm());
          }
        }
      }
      if (!clear) // margin: 1e-9 of the contact distance against rounding
        cl = {xi, gap - 1e-9 * ri, std::sqrt(speed2), n, gap > 0};
    }
    s.slots_[0].pairs = tally;
    s.timer_.lap(s.profile_.pairs);
  }

  /// Walks the awake list; a sphere that falls asleep leaves its place to the last one, which
  /// is visited next.
  static void sleep_phase(Sim& s) {
    const auto& awake = s.ff_.awake_list();
    for (std::size_t a = 0; a < awake.size();) {
      const index_t i = awake[a];
      const bool contact = s.touched_at_[i] == s.n_ || (Sim::wall_count > 0 && s.wall_pass_.touching(i));
      if (s.ff_.quiet_steps(i, contact) >= 2 && s.ff_.may_try(i, s.n_) && try_sleep(s, i)) continue;
      ++a;
    }
  }

  /// Predicts sphere i's contacts and skin exit from its flight; it sleeps unless one is within
  /// a step (then it tries again at that step). Returns whether it fell asleep.
  static bool try_sleep(Sim& s, index_t i) {
    const vec3& g = s.s_.gravity;
    const free_flight f{s.p_.position[i], s.p_.velocity[i] + (0.5 * s.s_.dt) * g, s.p_.rotation.omega[i], s.time()};
    const std::int64_t n = s.n_, last = n + horizon;
    const std::int64_t wall = wall_contact(s, i, f, last), skin = skin_exit(s, i, f);
    std::int64_t first = std::min(wall, skin);
    auto& pending = s.ff_pending_;
    pending.clear();
    for (const auto& [k, j] : s.rows_.row(i)) {
      if (s.ff_.awake(j)) continue;
      const auto e = pair_contact(s, i, f, j, last);
      first = std::min(first, e);
      pending.emplace_back(k, std::min(e, last));
    }
    if (first <= n + 1) { // about to touch something: stays awake until then
      s.ff_.retry_at(i, first);
      return false;
    }
    s.ff_.sleep(i, f, wall < last ? wall : no_contact_step);
    if (wall < last) s.ff_.schedule(wall, wake_reason::wall, i);
    s.ff_.schedule(skin, wake_reason::skin, i);
    for (const auto& [k, e] : pending) {
      s.rows_.set_mark(k, e);
      if (e == last) continue;
      s.ff_.schedule(e, wake_reason::pair, s.rows_.other(k, i));
      s.ff_.schedule(e, wake_reason::pair, i);
    }
    for (const auto& [k, j] : s.rows_.row(i)) s.clearance_[j].valid = false; // a new flight near them
    return true;
  }

  /// A sleeper may not touch anything (a missed contact) nor be beyond its skin (its refresh
  /// came late). Every few hundred steps, the rows against all pairs (a pair in range of its
  /// references that no row holds is a missed pair) and the awake spheres' skins. In scenes of
  /// up to audit_every_pair_max spheres, at every step, the number of touching pairs among all
  /// pairs must equal the number the pair pass evaluated: a touching pair of two awake spheres
  /// left out of the pass (or one evaluated twice) is a missed contact too.
  static void audit(Sim& s) {
    auto& c = s.ff_.counters;
    ++c.audit_steps;
    const real half_skin = 0.5 * s.rows_.skin();
    const std::size_t n = s.p_.size();
    for (std::size_t i = 0; i < n; ++i) {
      if (s.ff_.awake(i)) continue;
      const vec3 xi = where(s, i);
      c.audit_late += (xi - s.rows_.reference(i)).norm() > half_skin;
      bool touching = false;
      if constexpr (Sim::wall_count > 0)
        for (std::size_t w = 0; w < Sim::wall_count; ++w)
          touching |= s.p_.radius[i] > s.walls_.side(w) * (xi.z() - s.walls_.height(w, s.time()));
      for (const auto& [k, j] : s.rows_.row(i)) {
        vec3 d = xi - where(s, j);
        s.boundary_.minimum_image(d);
        const real rs = s.p_.radius[i] + s.p_.radius[j];
        touching |= d.squaredNorm() < rs * rs;
      }
      c.audit_missed += touching;
    }
    if (n <= audit_every_pair_max) {
      auto& x = s.audit_positions_;
      x.resize(n);
      for (std::size_t i = 0; i < n; ++i) x[i] = where(s, i);
      std::size_t touching = 0;
      for (std::size_t i = 0; i < n; ++i)
        for (std::size_t j = i + 1; j < n; ++j) {
          vec3 d = x[i] - x[j];
          s.boundary_.minimum_image(d);
          const real rs = s.p_.radius[i] + s.p_.radius[j];
          touching += d.squaredNorm() < rs * rs;
        }
      c.audit_missed += touching != s.slots_[0].pairs.contacts;
    }
    // all pairs: about 16384 pair tests per step on average, at least every 256 steps
    const std::uint64_t every = std::max<std::uint64_t>(audit_rows_every, n * (n - 1) / 2 / 16384);
    if (c.audit_steps % every != 0) return;
    const real skin = s.rows_.skin();
    for (std::size_t i = 0; i < n; ++i) {
      c.audit_late += (where(s, i) - s.rows_.reference(i)).norm() > half_skin;
      for (std::size_t j = i + 1; j < n; ++j) {
        vec3 d = s.rows_.reference(i) - s.rows_.reference(j);
        s.boundary_.minimum_image(d);
        const real range = s.p_.radius[i] + s.p_.radius[j] + skin;
        if (d.squaredNorm() < range * range) c.audit_missed += s.rows_.find(static_cast<index_t>(i), static_cast<index_t>(j)) < 0;
      }
    }
  }

  /// End of run(): the closing half kick of the awake spheres, every sleeper's state written out.
  static void finish(Sim& s) {
    auto v = s.view();
    const real h = 0.5 * s.s_.dt;
    for (std::size_t i = 0; i < s.p_.size(); ++i) {
      if (s.ff_.awake(i)) {
        Sim::integrator::end_step(v, i, h);
      } else {
        const auto& f = s.ff_.flight(i);
        s.p_.position[i] = f.position(s.time(), s.s_.gravity);
        s.p_.velocity[i] = f.velocity(s.time(), s.s_.gravity);
      }
    }
    s.timer_.lap(s.profile_.integrate);
  }
};

} // namespace granular
