#pragma once
// The state of a simulation, apart from the engine that steps it: the particles, the parameter
// tables, walls, boundary, settings, the scene's extra forces (body and pair), the clock, the
// pair contacts (one store for both engines, contact/pair_contact_store.hpp) and the wall
// contacts, the ids of the slots, and what the last step found (contacts, fault, profile).
// Both stepping engines (integrate/step_engine.hpp, integrate/skip_engine.hpp) advance it; each
// keeps its own working members (the step engine's list, the skip engine's rows and schedule)
// apart. The phases that both engines share on it live here: the force reset, the finite
// check, wrapping, and the verdict of a step.
#include <cstddef>
#include <cstdint>
#include <string>
#include <tuple>
#include <vector>

#include <granular/contact/pair_contact_store.hpp>
#include <granular/contact/pair_pass.hpp>
#include <granular/contact/pair_table.hpp>
#include <granular/core/body_forces.hpp>
#include <granular/core/errors.hpp>
#include <granular/core/pair_forces.hpp>
#include <granular/core/particles.hpp>
#include <granular/core/phase_timer.hpp>
#include <granular/core/sentinel.hpp>
#include <granular/core/types.hpp>
#include <granular/core/work_sharing.hpp>
#include <granular/neighbor/neighbor_list.hpp>
#include <granular/walls/wall_pass.hpp>

namespace granular {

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
  /// Skip free flight (the skip engine, integrate/skip_engine.hpp; one thread): a sphere with
  /// no contact sleeps on its exact parabola until a predicted contact or skin exit.
  bool skip_free_flight = false;
  bool audit_free_flight = false; ///< with skip_free_flight: check every sleeper at every step
  /// With skip_free_flight: awake spheres skip their sleeping partners while a clearance holds
  /// (off: check them every step; the results are the same, only slower).
  bool free_flight_clearances = true;
  /// Renumber the spheres in cell order (neighbor/spatial_order.hpp) when the list is built at
  /// set-up and then at every n-th rebuild (0: never; step engine only). Slot i then holds the
  /// sphere id(i): particles() is in slot order, outputs use the ids. Changes the order of
  /// the force sums, so results differ from an unordered run in the last bits.
  std::int64_t spatial_order_every = 0;
};

/// What one thread's share of a step reports: read by the others after a barrier.
struct step_slot {
  displacement_tally moved;
  pair_tally pairs;
  wall_tally walls;
};

template <class Scene>
struct simulation_state {
  using law = typename Scene::law;
  using walls_type = typename Scene::walls;
  using boundary_type = typename Scene::boundary;
  using params_type = typename law::params;
  using particles_type = particle_store<law::has_friction>;
  using view_type = particle_view<law::has_friction>;
  using integrator = typename Scene::integrator;
  using history_type = typename law::history_type;
  /// The neighbour list of the step engine (the skip engine starts from it and hands back to it).
  using list_type = neighbor_list<typename Scene::search, history_type>;
  static constexpr bool has_friction = law::has_friction;
  static constexpr std::size_t wall_count = walls_type::count;
  using forces_type = typename forces_of_t<Scene>::tuple_type;
  static constexpr std::size_t force_count = forces_of_t<Scene>::count;
  using pair_force_list = pair_forces_of_t<Scene>;
  using pair_forces_type = typename pair_force_list::tuple_type;
  static constexpr std::size_t pair_force_count = pair_force_list::count;

  particles_type p;
  pair_table<params_type> pair_params;
  std::vector<params_type> wall_params;
  walls_type walls;
  boundary_type boundary;
  run_settings s;
  wall_settings wall_s;
  pair_contact_store<history_type> contacts;    ///< the pair contacts (histories, touch flags) of either engine
  wall_pass<law, walls_type> wall_contacts; ///< the wall pass with its contacts (histories, touch flags)
  [[no_unique_address]] forces_type forces; ///< the scene's extra forces, with their parameters
  [[no_unique_address]] pair_forces_type pair_forces; ///< the scene's pair forces, with their parameters
  std::int64_t n = 0;                       ///< the step
  std::size_t pair_touching = 0, wall_touching = 0; ///< contacts at the last force evaluation
  phase_timer timer;
  phase_profile profile;
  numeric_fault fault;
  // Spatial order only: the id of each slot and its inverse (empty: slot = id).
  std::vector<index_t> ids, slot_by_id;
  std::size_t renumberings = 0;

  simulation_state(particles_type particles, pair_table<params_type> pairs, std::vector<params_type> wall_table,
                   walls_type w, boundary_type b, run_settings settings, forces_type extra = {},
                   pair_forces_type pair_extra = {})
      : p(std::move(particles)), pair_params(std::move(pairs)), wall_params(std::move(wall_table)), walls(std::move(w)),
        boundary(std::move(b)), s(settings), wall_s{s.dt, s.overlap_limit, s.wall_lever_full_radius},
        forces(std::move(extra)), pair_forces(std::move(pair_extra)), timer(s.profile) {
    validate();
    wall_contacts.resize(p.size());
  }

  real time() const { return s.t0 + static_cast<real>(n) * s.dt; }

  /// Raw, non-aliasing pointers to the fields the integrator touches.
  view_type view() { return view_of(p); }
  /// The same for a store of one's own (the skip engine's block of awake spheres).
  static view_type view_of(particles_type& q) {
    view_type v;
    v.x = q.position.data()->data();
    v.v = q.velocity.data()->data();
    v.f = q.force.data()->data();
    v.m = q.mass.data();
    v.inv_m = q.inv_mass.data();
    v.r = q.radius.data();
    if constexpr (has_friction) {
      v.w = q.rotation.omega.data()->data();
      v.t = q.rotation.torque.data()->data();
      v.inv_i = q.rotation.inv_inertia.data();
    }
    return v;
  }

  /// The force reset of the sphere pass: m g, no torque.
  static void reset_force(const view_type& v, std::size_t i, const real* g) {
    const real mi = v.m[i];
    v.f[3 * i] = mi * g[0];
    v.f[3 * i + 1] = mi * g[1];
    v.f[3 * i + 2] = mi * g[2];
    if constexpr (has_friction) v.t[3 * i] = v.t[3 * i + 1] = v.t[3 * i + 2] = 0;
  }

  /// Phase 1 of a step for sphere i, the same on both engines: the closing half kick of the
  /// previous step (when `close`; computed as (v + h a) + h a, bit-identical to separate kicks
  /// however a run is split into calls), the opening half kick and drift (the integrator's
  /// stage hooks), the force reset.
  static void advance(view_type& v, std::size_t i, real h, real dt, const real* g, bool close) {
    if (close) integrator::end_step(v, i, h);
    integrator::begin_step(v, i, h, dt);
    reset_force(v, i, g);
  }

  /// The scene's extra forces on sphere i at time t, in the listed order (after the contacts).
  void add_forces(std::size_t i, real t) {
    if constexpr (force_count > 0) std::apply([&](const auto&... f) { (f.add(p, i, t), ...); }, forces);
  }

  /// Whether spheres i and j touch at the current positions: at the end of a run() call, the
  /// pairs the last force evaluation found touching (the pair pass's own test).
  bool touching(index_t i, index_t j) const {
    vec3 d = p.position[i] - p.position[j];
    boundary.minimum_image(d);
    const real rs = p.radius[i] + p.radius[j];
    return d.squaredNorm() < rs * rs;
  }

  /// The position/velocity/spin sentinel: the first sphere with a non-finite value.
  numeric_fault finite_check() const {
    for (std::size_t i = 0; i < p.size(); ++i) {
      bool ok = p.position[i].allFinite() && p.velocity[i].allFinite();
      if constexpr (has_friction) ok = ok && p.rotation.omega[i].allFinite();
      if (!ok) return numeric_fault::not_finite(n, static_cast<std::int64_t>(i), p.position[i]);
    }
    return {};
  }

  void wrap_positions() {
    for (auto& x : p.position) boundary.wrap(x);
  }

  /// The id of the sphere in slot i.
  std::size_t id(std::size_t i) const { return ids.empty() ? i : static_cast<std::size_t>(ids[i]); }

  /// A fault names spheres by their ids (the slot is an internal matter).
  numeric_fault fault_by_id() const {
    numeric_fault f = fault;
    if (ids.empty()) return f;
    if (f.particle >= 0) f.particle = static_cast<std::int64_t>(id(static_cast<std::size_t>(f.particle)));
    if (f.other >= 0 && f.kind == fault::overlap) f.other = static_cast<std::int64_t>(id(static_cast<std::size_t>(f.other)));
    return f;
  }

  /// Phase 5 of a step, on every thread after the barrier: the slots combined in thread order
  /// (= sphere and list order, as one thread would see them), so every thread reaches the same
  /// verdict. A pair fault comes before a wall fault. Returns false when the team must leave
  /// the loop.
  template <class Team>
  bool verdict(Team tm, const thread_slots<step_slot>& slots) {
    const auto threads = static_cast<std::size_t>(tm.size());
    const auto worst = slots.reduce(threads, deepest_overlap{},
                                    [](const deepest_overlap& a, const step_slot& x) { return deepest_overlap::deeper(a, x.pairs.worst); });
    const numeric_fault* wall_fault = nullptr;
    for (std::size_t t = 0; t < threads && !wall_fault; ++t)
      if (slots[t].walls.fault) wall_fault = &slots[t].walls.fault;
    const numeric_fault pair_fault = worst.judge(n, s.overlap_limit);
    if (pair_fault || wall_fault) [[unlikely]] {
      tm.single([&] { fault = pair_fault ? pair_fault : *wall_fault; });
      return false;
    }
    tm.single_nowait([&] { // bookkeeping only: nothing below waits for it
      pair_touching = slots.reduce(threads, std::size_t{0}, [](std::size_t a, const step_slot& x) { return a + x.pairs.contacts; });
      wall_touching = slots.reduce(threads, std::size_t{0}, [](std::size_t a, const step_slot& x) { return a + x.walls.contacts; });
      if constexpr (wall_count > 0) timer.lap(profile.walls);
    });
    return true;
  }

private:
  void validate() const {
    if (!(s.dt > 0)) throw invalid_parameter("dt = " + std::to_string(s.dt) + " must be > 0");
    for (std::size_t i = 0; i < p.size(); ++i) {
      if (!(p.radius[i] > 0) || !(p.mass[i] > 0))
        throw invalid_parameter("particle " + std::to_string(i) + " has non-positive radius or mass");
      if (p.species[i] >= pair_params.species())
        throw invalid_parameter("particle " + std::to_string(i) + " has species " + std::to_string(p.species[i]) +
                                " outside the parameter table (0.." + std::to_string(pair_params.species() - 1) + ")");
    }
    if constexpr (wall_count > 0)
      if (wall_params.size() < pair_params.species())
        throw invalid_parameter("wall parameter table has " + std::to_string(wall_params.size()) +
                                " entries, need one per species (" + std::to_string(pair_params.species()) + ")");
  }
};

} // namespace granular
