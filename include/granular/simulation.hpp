#pragma once
// The simulation: owns the particles and the step's phases, composed from the scene's policies
// at compile time. What a scene lacks costs nothing: no friction -> no rotation fields,
// histories or torque work; no walls -> no wall pass; no observer -> nothing called.
//
// One step (velocity Verlet, as LAMMPS's fix nve/sphere) is a short sequence of phases:
//   1. sphere pass: the closing half kick of the previous step, the opening half kick and
//      drift (the integrator's stage hooks), the displacement tally, the force reset to m g;
//   2. neighbour phase: the rebuild decision, and a rebuild (positions checked and wrapped)
//      or, every check_interval steps, the position check alone;
//   3. pair pass; 4. wall pass; 5. the verdict of the sentinels.
// Each phase is written once, for one thread or an OpenMP team (core/work_sharing.hpp); a
// phase reports to its thread's slot, and faults leave the loop as values, raised once.
#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include <granular/contact/pair_pass.hpp>
#include <granular/contact/pair_table.hpp>
#include <granular/core/errors.hpp>
#include <granular/core/particles.hpp>
#include <granular/core/phase_timer.hpp>
#include <granular/core/sentinel.hpp>
#include <granular/core/work_sharing.hpp>
#include <granular/integrate/free_flight_schedule.hpp>
#include <granular/integrate/free_flight_sequencer.hpp>
#include <granular/integrate/skip_eligibility.hpp>
#include <granular/neighbor/local_verlet_rows.hpp>
#include <granular/neighbor/neighbor_list.hpp>
#include <granular/neighbor/spatial_order.hpp>
#include <granular/scene.hpp>
#include <granular/walls/wall_pass.hpp>

namespace granular {

/// Constructor tag: build the simulation without the initial force evaluation, because its
/// state is about to be replaced by load() from a checkpoint.
struct restore_from_checkpoint_t {};
inline constexpr restore_from_checkpoint_t restore_from_checkpoint{};

/// Run settings that are not policies.
struct run_settings {
  real dt = 3e-7;                    ///< time step [s]
  vec3 gravity = vec3(0, 0, -9.8);   ///< [m/s^2]
  real t0 = 0;                       ///< time of step 0; t = t0 + n dt (never accumulated)
  real overlap_limit = 0.5;          ///< sentinel: stop when delta > this * smaller radius
  std::int64_t check_interval = 1000; ///< steps between full finite-value checks
  int threads = 1;                    ///< OpenMP threads for run() (results do not depend on it)
  bool profile = false;               ///< time each phase of run() (see simulation::profile())
  bool wall_lever_full_radius = false; ///< wall torque lever R (LAMMPS) instead of R - delta/2
  /// Skip free flight (integrate/free_flight_sequencer.hpp; one thread): a sphere with no
  /// contact sleeps on its exact parabola until a predicted contact or skin exit.
  bool skip_free_flight = false;
  bool audit_free_flight = false; ///< with skip_free_flight: check every sleeper at every step
  /// With skip_free_flight: awake spheres skip their sleeping partners while a clearance holds
  /// (off: check them every step; the results are the same, only slower).
  bool free_flight_clearances = true;
  /// Renumber the spheres in cell order (neighbor/spatial_order.hpp) when the list is built at
  /// set-up and then at every n-th rebuild (0: never; step path only). Slot i then holds the
  /// sphere id(i): particles() is in slot order, outputs use the ids. Changes the order of
  /// the force sums, so results differ from an unordered run in the last bits.
  std::int64_t spatial_order_every = 0;
};

template <class Scene>
class simulation {
public:
  using law = typename Scene::law;
  using walls_type = typename Scene::walls;
  using boundary_type = typename Scene::boundary;
  using search_type = typename Scene::search;
  using integrator = typename Scene::integrator;
  using params_type = typename law::params;
  using history_type = typename law::history_type;
  using particles_type = particle_store<law::has_friction>;
  using list_type = neighbor_list<search_type, history_type>;
  using pair_pass_type = pair_pass<law>;
  static constexpr bool has_friction = law::has_friction;
  static constexpr std::size_t wall_count = walls_type::count;
  /// Free flight can be skipped when the scene's policies allow it (integrate/skip_eligibility.hpp:
  /// an exact-parabola stepper, walls with flight bounds, a contact-only law with touch flags, a
  /// search with a skin). Else run() is the step path only and the skip path is not compiled.
  static constexpr bool can_skip_free_flight = SkipEligibleScene<Scene>;

  simulation(particles_type particles, pair_table<params_type> pair_params, std::vector<params_type> wall_params,
             walls_type walls, boundary_type boundary, search_type search, run_settings settings)
      : simulation(restore_from_checkpoint, std::move(particles), std::move(pair_params), std::move(wall_params),
                   std::move(walls), std::move(boundary), std::move(search), settings) {
    if (const numeric_fault f = finite_check()) f.raise();
    wrap_positions();
    if (s_.spatial_order_every > 0) renumber();
    list_.rebuild(team<false>{}, p_, boundary_);
    compute_forces();
  }

  /// As above, but leave forces, lists and histories for load() to fill.
  simulation(restore_from_checkpoint_t, particles_type particles, pair_table<params_type> pair_params,
             std::vector<params_type> wall_params, walls_type walls, boundary_type boundary, search_type search,
             run_settings settings)
      : p_(std::move(particles)), pair_params_(std::move(pair_params)), wall_params_(std::move(wall_params)),
        walls_(std::move(walls)), boundary_(std::move(boundary)), list_(std::move(search)), s_(settings),
        wall_settings_{s_.dt, s_.overlap_limit, s_.wall_lever_full_radius}, timer_(s_.profile) {
    validate_setup();
    wall_pass_.resize(p_.size());
    if (s_.skip_free_flight && !can_skip_free_flight)
      throw invalid_parameter("skip_free_flight: this scene runs on the step engine only: " + skip_refusal<Scene>());
    if (s_.spatial_order_every < 0)
      throw invalid_parameter("spatial_order_every = " + std::to_string(s_.spatial_order_every) + " must be >= 0");
    if (s_.spatial_order_every > 0 && s_.skip_free_flight)
      throw invalid_parameter("spatial_order_every needs the step path (skip_free_flight keeps the spheres' order)");
  }

  /// Advance one step of velocity Verlet.
  void step() { run(1); }

  /// Advance `steps` steps. With settings().threads > 1 every phase is split over an OpenMP
  /// team; results are bit-identical for any thread count. Allocates nothing per call once the
  /// buffers have grown (except at list rebuilds).
  void run(std::int64_t steps) {
    if (steps <= 0) return;
    if constexpr (can_skip_free_flight) {
      if (s_.skip_free_flight) {
        reserve_threads(1);
        fault_ = {};
        timer_.start();
        free_flight_sequencer<simulation>::run(*this, steps);
        if (fault_) fault_by_id().raise();
        return;
      }
    }
    const int threads = std::max(1, s_.threads);
    reserve_threads(threads);
    fault_ = {};
    timer_.start();
    in_team(threads, [&](auto tm) { run_team(tm, steps); });
    if (fault_) fault_by_id().raise();
  }

  /// The id of the sphere in slot i: its index when the scene was built (the slots change
  /// only with run_settings::spatial_order_every).
  std::size_t id(std::size_t i) const { return ids_.empty() ? i : static_cast<std::size_t>(ids_[i]); }
  /// The slots in the order of their ids: slot_by_id()[k] holds sphere k (empty: slot = id).
  const std::vector<index_t>& slot_by_id() const { return slot_by_id_; }
  /// Spheres renumbered so far (set-up included).
  std::size_t renumberings() const { return renumberings_; }

  /// Threads for the next run() calls (results do not depend on the count).
  void set_threads(int threads) { s_.threads = std::max(1, threads); }

  // --- state ------------------------------------------------------------------------------
  /// The state at the end of the last run() call. With skip_free_flight, a sleeping sphere's
  /// motion is its flight: changes written here between calls reach the awake spheres only.
  particles_type& particles() { return p_; }
  const particles_type& particles() const { return p_; }
  std::int64_t step_count() const { return n_; }
  real time() const { return s_.t0 + static_cast<real>(n_) * s_.dt; }
  real dt() const { return s_.dt; }
  const run_settings& settings() const { return s_; }
  const boundary_type& boundary() const { return boundary_; }
  const walls_type& walls() const { return walls_; }
  const search_type& search() const { return list_.search(); }
  /// The step path's neighbour list (with skip_free_flight it is the list at the start: the
  /// skip path keeps its own rows, refreshed per sphere).
  const pair_list& pairs() const { return list_.pairs(); }
  const pair_table<params_type>& pair_parameters() const { return pair_params_; }
  const std::vector<params_type>& wall_parameters() const { return wall_params_; }

  /// Tangential histories: one per neighbour-list entry, and one per particle per wall.
  const std::vector<history_type>& pair_histories() const { return list_.histories(); }
  const auto& wall_histories() const { return wall_pass_.histories(); }

  /// Touching sphere-sphere pairs and sphere-wall contacts at the last force evaluation.
  std::size_t pair_contacts() const { return pair_contacts_; }
  std::size_t wall_contacts() const { return wall_contacts_; }
  std::size_t neighbor_builds() const { return list_.builds(); }
  /// What the free-flight schedule counted (run_settings::skip_free_flight).
  const free_flight_counters& free_flight() const { return ff_.counters; }
  /// Whether sphere i is asleep on its flight (skip_free_flight; false on the step path and
  /// before the first run() call).
  bool sleeping(std::size_t i) const { return ff_.size() == p_.size() && !ff_.awake(i); }
  /// Time per phase accumulated by run() when run_settings::profile is set.
  const phase_profile& profile() const { return profile_; }

  /// Write the full dynamic state (particles with forces, step counter, neighbour list and
  /// its search state, contact histories) into an archive: a simulation restored from it
  /// continues bit-identically.
  template <class Archive>
  void save(Archive& a) const {
    a.put(std::uint64_t{p_.size()});
    a.put(n_);
    p_.for_each_field([&](const auto& field) { a.put(field); });
    list_.save(a);
    wall_pass_.save(a);
    // One byte of flags: 1 = the free-flight state follows, 2 = the ids follow (a file
    // written before renumbering existed has 0 or 1 here and loads as unrenumbered).
    a.put(static_cast<std::uint8_t>((s_.skip_free_flight ? 1 : 0) | (ids_.empty() ? 0 : 2)));
    if (!ids_.empty()) {
      a.put(ids_);
      a.put(std::uint64_t{renumberings_});
    }
    if (s_.skip_free_flight) {
      ff_.save(a);
      rows_.save(a);
    }
  }

  /// Read a state written by save() (same scene type and particle count).
  template <class Archive>
  void load(Archive& a) {
    std::uint64_t n;
    a.get(n);
    if (n != p_.size())
      throw invalid_parameter("checkpoint holds " + std::to_string(n) + " particles, the scene has " +
                              std::to_string(p_.size()));
    a.get(n_);
    p_.for_each_field([&](auto& field) { a.get(field); });
    list_.load(a);
    wall_pass_.load(a);
    std::uint8_t flags = 0;
    a.get(flags);
    const std::uint8_t skipping = flags & 1;
    ids_.clear();
    slot_by_id_.clear();
    renumberings_ = 0;
    if (flags & 2) {
      a.get(ids_);
      std::uint64_t r = 0;
      a.get(r);
      renumberings_ = r;
      if (ids_.size() != p_.size()) throw invalid_parameter("checkpoint holds " + std::to_string(ids_.size()) + " ids for " + std::to_string(p_.size()) + " particles");
      slot_by_id_ = inverse_order(ids_);
    }
    if (skipping) {
      ff_.load(a);
      rows_.load(a);
      touched_at_.assign(ff_.size(), -1);
      turn_.assign(ff_.size(), -1);
      clearance_.assign(ff_.size(), {});
      if (!s_.skip_free_flight) leave_free_flight();
    }
    // A state of the step path continued with skipping: the first run() starts the skip path
    // from it (everyone awake, the touching pairs' histories taken from the list), as it does
    // for a new scene. On the step path the skip state is not kept.
    if (!skipping || !s_.skip_free_flight) {
      ff_ = free_flight_schedule{};
      rows_ = local_verlet_rows<history_type>{};
    }
  }

  /// Bytes held by the simulation's own arrays (particles, lists, histories, grids).
  std::size_t memory_bytes() const {
    return p_.memory_bytes() + list_.memory_bytes() + wall_pass_.memory_bytes() + rows_.memory_bytes();
  }

private:
  template <class>
  friend struct free_flight_sequencer;

  /// What one thread's share of a step reports: read by the others after a barrier.
  struct step_slot {
    displacement_tally moved;
    pair_tally pairs;
    wall_tally walls;
  };

  void validate_setup() const {
    const std::size_t n = p_.size();
    if (!(s_.dt > 0)) throw invalid_parameter("dt = " + std::to_string(s_.dt) + " must be > 0");
    for (std::size_t i = 0; i < n; ++i) {
      if (!(p_.radius[i] > 0) || !(p_.mass[i] > 0))
        throw invalid_parameter("particle " + std::to_string(i) + " has non-positive radius or mass");
      if (p_.species[i] >= pair_params_.species())
        throw invalid_parameter("particle " + std::to_string(i) + " has species " +
                                std::to_string(p_.species[i]) + " outside the parameter table (0.." +
                                std::to_string(pair_params_.species() - 1) + ")");
    }
    if constexpr (wall_count > 0)
      if (wall_params_.size() < pair_params_.species())
        throw invalid_parameter("wall parameter table has " + std::to_string(wall_params_.size()) +
                                " entries, need one per species (" +
                                std::to_string(pair_params_.species()) + ")");
  }

  void reserve_threads(int threads) {
    slots_.resize(static_cast<std::size_t>(threads));
    pairs_.reserve_threads(static_cast<std::size_t>(threads));
  }

  /// The step sequencer, run by every thread of the team.
  template <class Team>
  void run_team(Team tm, std::int64_t steps) {
    for (std::int64_t k = 0; k < steps; ++k) {
      sphere_pass(tm, k > 0);
      tm.single([&] { neighbor_decision(tm); });
      if (fault_) break; // every thread reads it after the single's barrier
      if (rebuild_now_) list_.rebuild(tm, p_, boundary_);
      tm.master([&] { timer_.lap(profile_.neighbor); });
      force_passes(tm);
      if (!verdict(tm)) break;
    }
    if (!fault_) {
      auto v = view();
      const real h = 0.5 * s_.dt;
      tm.for_owned(p_.size(), [&](std::size_t i) { integrator::end_step(v, i, h); });
      tm.master([&] { timer_.lap(profile_.integrate); });
    }
  }

  /// Phase 1, per sphere: closing half kick of the previous step (computed as (v + h a) + h a,
  /// bit-identical to separate kicks however a run is split into calls), opening half kick,
  /// drift, displacement since the last list build, force reset.
  template <class Team>
  void sphere_pass(Team tm, bool close_previous) {
    auto v = view();
    const real h = 0.5 * s_.dt, dt = s_.dt;
    const real g[3] = {s_.gravity[0], s_.gravity[1], s_.gravity[2]};
    const real* __restrict ref = nullptr;
    if constexpr (list_type::tracks_displacement) ref = list_.reference_data();
    displacement_tally moved;
    tm.for_owned_nowait(p_.size(), [&](std::size_t i) {
      if (close_previous) integrator::end_step(v, i, h);
      integrator::begin_step(v, i, h, dt);
      if constexpr (list_type::tracks_displacement) {
        const real dx = v.x[3 * i] - ref[3 * i], dy = v.x[3 * i + 1] - ref[3 * i + 1], dz = v.x[3 * i + 2] - ref[3 * i + 2];
        moved.add(dx * dx + dy * dy + dz * dz);
      }
      reset_force(v, i, g);
    });
    slots_[static_cast<std::size_t>(tm.rank())].moved = moved;
    tm.barrier();
  }

  static void reset_force(const particle_view<has_friction>& v, std::size_t i, const real* g) {
    const real mi = v.m[i];
    v.f[3 * i] = mi * g[0];
    v.f[3 * i + 1] = mi * g[1];
    v.f[3 * i + 2] = mi * g[2];
    if constexpr (has_friction) v.t[3 * i] = v.t[3 * i + 1] = v.t[3 * i + 2] = 0;
  }

  /// Phase 2, on one thread: the clock advances; rebuild when some sphere moved more than the
  /// search allows (positions checked and wrapped first), else check positions now and then.
  template <class Team>
  void neighbor_decision(Team tm) {
    const auto moved = slots_.reduce(static_cast<std::size_t>(tm.size()), displacement_tally{},
                                     [](displacement_tally a, const step_slot& s) { return displacement_tally::combine(a, s.moved); });
    timer_.lap(profile_.integrate);
    ++n_;
    rebuild_now_ = list_.needs_rebuild(p_, moved);
    if (rebuild_now_) {
      fault_ = finite_check();
      if (!fault_) wrap_positions();
      if (!fault_ && s_.spatial_order_every > 0 && list_.builds() % static_cast<std::size_t>(s_.spatial_order_every) == 0)
        renumber();
    } else if (n_ % s_.check_interval == 0) {
      fault_ = finite_check();
    }
  }

  /// Phases 3 and 4: pair forces, then wall forces (LAMMPS's order); each thread's tallies go
  /// to its slot. No barrier between them: each thread adds only to the spheres it owns.
  template <class Team>
  void force_passes(Team tm) {
    step_slot& slot = slots_[static_cast<std::size_t>(tm.rank())];
    slot.pairs = pairs_.run(tm, p_, pair_params_, boundary_, list_, s_.dt);
    tm.master([&] { timer_.lap(profile_.pairs); });
    if constexpr (wall_count > 0)
      slot.walls = wall_pass_.run(tm, p_, wall_params_, wall_pass_.state(walls_, time()), wall_settings_, n_);
    tm.barrier();
  }

  /// Phase 5, on every thread after the barrier: the slots combined in thread order (= sphere
  /// and list order, as one thread would see them), so every thread reaches the same verdict.
  /// A pair fault comes before a wall fault. Returns false when the team must leave the loop.
  template <class Team>
  bool verdict(Team tm) {
    const auto threads = static_cast<std::size_t>(tm.size());
    const auto worst = slots_.reduce(threads, deepest_overlap{},
                                     [](const deepest_overlap& a, const step_slot& s) { return deepest_overlap::deeper(a, s.pairs.worst); });
    const numeric_fault* wall_fault = nullptr;
    for (std::size_t t = 0; t < threads && !wall_fault; ++t)
      if (slots_[t].walls.fault) wall_fault = &slots_[t].walls.fault;
    const numeric_fault pair_fault = worst.judge(n_, s_.overlap_limit);
    if (pair_fault || wall_fault) [[unlikely]] {
      tm.single([&] { fault_ = pair_fault ? pair_fault : *wall_fault; });
      return false;
    }
    tm.single_nowait([&] { // bookkeeping only: nothing below waits for it
      pair_contacts_ = slots_.reduce(threads, std::size_t{0}, [](std::size_t a, const step_slot& s) { return a + s.pairs.contacts; });
      wall_contacts_ = slots_.reduce(threads, std::size_t{0}, [](std::size_t a, const step_slot& s) { return a + s.walls.contacts; });
      if constexpr (wall_count > 0) timer_.lap(profile_.walls);
    });
    return true;
  }

  /// Renumber the spheres in cell order: every per-sphere array, the ids, the wall histories
  /// and the list (whose rebuild follows at once).
  void renumber() {
    if (p_.size() == 0) return;
    const std::vector<index_t> order = cell_order(p_);
    const std::vector<index_t> new_of_old = inverse_order(order);
    apply_order(p_, order);
    wall_pass_.renumber(order);
    list_.renumber(new_of_old);
    if (ids_.empty()) ids_ = order;
    else apply_order(ids_, order);
    slot_by_id_ = inverse_order(ids_);
    ++renumberings_;
  }

  /// A fault names spheres by their ids (the slot is an internal matter).
  numeric_fault fault_by_id() const {
    numeric_fault f = fault_;
    if (ids_.empty()) return f;
    if (f.particle >= 0) f.particle = static_cast<std::int64_t>(id(static_cast<std::size_t>(f.particle)));
    if (f.other >= 0 && f.kind == fault::overlap) f.other = static_cast<std::int64_t>(id(static_cast<std::size_t>(f.other)));
    return f;
  }

  /// Forces of the current state from scratch (set-up), with the step's own passes.
  void compute_forces() {
    reserve_threads(1);
    const real g[3] = {s_.gravity[0], s_.gravity[1], s_.gravity[2]};
    const auto v = view();
    for (std::size_t i = 0; i < p_.size(); ++i) reset_force(v, i, g);
    fault_ = {};
    force_passes(team<false>{});
    verdict(team<false>{});
    profile_ = {};
    if (fault_) fault_by_id().raise();
  }

  /// Raw, non-aliasing pointers to the fields the integrator touches.
  using view_type = particle_view<has_friction>;
  view_type view() {
    view_type v;
    v.x = p_.position.data()->data();
    v.v = p_.velocity.data()->data();
    v.f = p_.force.data()->data();
    v.m = p_.mass.data();
    v.inv_m = p_.inv_mass.data();
    v.r = p_.radius.data();
    if constexpr (has_friction) {
      v.w = p_.rotation.omega.data()->data();
      v.t = p_.rotation.torque.data()->data();
      v.inv_i = p_.rotation.inv_inertia.data();
    }
    return v;
  }

  /// The position/velocity/spin sentinel: the first sphere with a non-finite value.
  numeric_fault finite_check() const {
    for (std::size_t i = 0; i < p_.size(); ++i) {
      bool ok = p_.position[i].allFinite() && p_.velocity[i].allFinite();
      if constexpr (has_friction) ok = ok && p_.rotation.omega[i].allFinite();
      if (!ok) return numeric_fault::not_finite(n_, static_cast<std::int64_t>(i), p_.position[i]);
    }
    return {};
  }

  void wrap_positions() {
    for (auto& x : p_.position) boundary_.wrap(x);
  }

  /// A state of the skip path (loaded) continued on the step path. A checkpoint is written
  /// between run() calls, when every sleeper already holds its exact state at this step; what
  /// the step path lacks is the sleepers' free-flight force and torque (a sleeper touches
  /// nothing), a list of the current positions, and the contact histories, which the skip path
  /// keeps in its rows.
  void leave_free_flight() {
    if constexpr (can_skip_free_flight) {
      const std::size_t n = p_.size();
      if (ff_.size() != n) throw invalid_parameter("checkpoint holds a free-flight state of " + std::to_string(ff_.size()) + " spheres for " + std::to_string(n));
      for (std::size_t i = 0; i < n; ++i)
        if (!ff_.awake(i)) {
          p_.force[i] = p_.mass[i] * s_.gravity;
          p_.rotation.torque[i].setZero();
        }
      wrap_positions();
      list_.rebuild(team<false>{}, p_, boundary_);
      const auto& l = list_.pairs();
      for (index_t k = 0; k < static_cast<index_t>(l.pairs()); ++k)
        list_.forget(k); // the list's own histories are those of the skip path's start
      for (std::size_t i = 0; i < n; ++i)
        for (const auto& e : rows_.row(i)) {
          if (!rows_.touching(e.pair) || e.partner < static_cast<index_t>(i)) continue; // each pair once, from its first sphere
          index_t k = l.begin(i);
          while (k < l.end(i) && l.partner[k] != e.partner) ++k;
          if (k == l.end(i)) // cannot happen: the rows' skin is the list's
            throw std::logic_error("simulation: a touching pair of the skip path is out of the list's range");
          list_.history(k) = rows_.history(e.pair);
          list_.mark_touching(k);
        }
    } else {
      throw invalid_parameter("checkpoint was written with free-flight skipping, which this scene cannot do");
    }
  }

  particles_type p_;
  pair_table<params_type> pair_params_;
  std::vector<params_type> wall_params_;
  walls_type walls_;
  boundary_type boundary_;
  list_type list_;
  run_settings s_;
  wall_settings wall_settings_;
  pair_pass<law> pairs_;
  wall_pass<law, walls_type> wall_pass_;
  std::int64_t n_ = 0;
  std::size_t pair_contacts_ = 0, wall_contacts_ = 0;
  phase_timer timer_;
  phase_profile profile_;
  thread_slots<step_slot> slots_;
  bool rebuild_now_ = false;
  numeric_fault fault_;
  // Free-flight skipping only: sleep states and events, the rows refreshed per sphere (they
  // replace list_), the step of each sphere's last contact and pair-pass turn, scratch.
  free_flight_schedule ff_;
  local_verlet_rows<history_type> rows_;
  std::vector<std::int64_t> touched_at_, turn_;
  std::vector<free_flight_clearance> clearance_;
  std::vector<index_t> refresh_due_;
  // Spatial order only: the id of each slot and its inverse (empty: slot = id).
  std::vector<index_t> ids_, slot_by_id_;
  std::size_t renumberings_ = 0;
  std::vector<std::pair<index_t, std::int64_t>> ff_pending_;
  std::vector<vec3> audit_positions_; ///< the audit's every-pair check (small scenes)
};

} // namespace granular
