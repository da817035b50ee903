#pragma once
// The simulation: a state (simulation_state.hpp: particles, parameter tables, walls, boundary,
// settings, clock, the pair contacts of both engines, wall contacts) and the engine that steps it, composed from the scene's
// policies at compile time. What a scene lacks costs nothing: no friction -> no rotation
// fields, histories or torque work; no walls -> no wall pass; no observer -> nothing called.
//
// Two engines model the step: the step engine (integrate/step_engine.hpp: every sphere every
// step, threads, spatial order) and, for a scene whose policies allow it (SkipEligibleScene,
// integrate/skip_eligibility.hpp), the skip engine (integrate/skip_engine.hpp: spheres in free
// flight sleep on their parabola). run_settings::skip_free_flight chooses between them; a
// checkpoint written by one continues on the other after one conversion. What the accessors
// show (particles, pairs and their histories, contacts) is exact after every run() call on
// either engine.
#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <string>
#include <type_traits>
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
#include <granular/integrate/pair_snapshot.hpp>
#include <granular/integrate/skip_eligibility.hpp>
#include <granular/integrate/skip_engine.hpp>
#include <granular/integrate/step_engine.hpp>
#include <granular/neighbor/neighbor_list.hpp>
#include <granular/neighbor/spatial_order.hpp>
#include <granular/scene.hpp>
#include <granular/simulation_state.hpp>
#include <granular/walls/wall_pass.hpp>

namespace granular {

/// Constructor tag: build the simulation without the initial force evaluation, because its
/// state is about to be replaced by load() from a checkpoint.
struct restore_from_checkpoint_t {};
inline constexpr restore_from_checkpoint_t restore_from_checkpoint{};

/// Constructor tag: the skip engine, chosen by type. The constructor exists only for a
/// SkipEligibleScene (elsewhere the call does not compile, naming the policy's concept) and
/// sets run_settings::skip_free_flight.
struct with_skip_engine_t {};
inline constexpr with_skip_engine_t with_skip_engine{};

namespace detail {
/// The skip engine of a scene that may skip, else nothing.
struct no_skip_engine {};
template <class Scene, bool = SkipEligibleScene<Scene>>
struct skip_engine_of {
  using type = no_skip_engine;
};
template <class Scene>
struct skip_engine_of<Scene, true> {
  using type = skip_engine<Scene>;
};
} // namespace detail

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
  using state_type = simulation_state<Scene>;
  using forces_type = typename state_type::forces_type; ///< the scene's extra forces (std::tuple)
  using pair_forces_type = typename state_type::pair_forces_type; ///< the scene's pair forces (std::tuple)
  static constexpr bool has_friction = law::has_friction;
  static constexpr std::size_t wall_count = walls_type::count;
  /// Free flight can be skipped when the scene's policies allow it (integrate/skip_eligibility.hpp:
  /// an exact-parabola stepper, walls with flight bounds, a contact-only law with touch flags, a
  /// search with a skin). Else run() is the step engine only and the skip engine is not compiled.
  static constexpr bool can_skip_free_flight = SkipEligibleScene<Scene>;

  simulation(particles_type particles, pair_table<params_type> pair_params, std::vector<params_type> wall_params,
             walls_type walls, boundary_type boundary, search_type search, run_settings settings,
             forces_type forces = {}, pair_forces_type pair_forces = {})
      : simulation(restore_from_checkpoint, std::move(particles), std::move(pair_params), std::move(wall_params),
                   std::move(walls), std::move(boundary), std::move(search), settings, std::move(forces),
                   std::move(pair_forces)) {
    if (const numeric_fault f = st_.finite_check()) f.raise();
    st_.wrap_positions();
    if (st_.s.spatial_order_every > 0) step_.renumber(st_);
    step_.rebuild(st_);
    compute_forces();
  }

  /// As above, on the skip engine, chosen by type.
  simulation(with_skip_engine_t, particles_type particles, pair_table<params_type> pair_params,
             std::vector<params_type> wall_params, walls_type walls, boundary_type boundary, search_type search,
             run_settings settings, forces_type forces = {})
    requires SkipEligibleScene<Scene>
      : simulation(std::move(particles), std::move(pair_params), std::move(wall_params), std::move(walls),
                   std::move(boundary), std::move(search), skipping(settings), std::move(forces)) {}

  /// As above, but leave forces, lists and histories for load() to fill. A scene whose pair
  /// forces reach beyond the search's skin is refused (invalid_parameter, naming both).
  simulation(restore_from_checkpoint_t, particles_type particles, pair_table<params_type> pair_params,
             std::vector<params_type> wall_params, walls_type walls, boundary_type boundary, search_type search,
             run_settings settings, forces_type forces = {}, pair_forces_type pair_forces = {})
      : st_(std::move(particles), std::move(pair_params), std::move(wall_params), std::move(walls), std::move(boundary),
            settings, std::move(forces), std::move(pair_forces)),
        step_(std::move(search)) {
    const run_settings& s = st_.s;
    if (s.skip_free_flight && !can_skip_free_flight)
      throw invalid_parameter("skip_free_flight: this scene runs on the step engine only: " + skip_refusal<Scene>());
    if (s.spatial_order_every < 0)
      throw invalid_parameter("spatial_order_every = " + std::to_string(s.spatial_order_every) + " must be >= 0");
    if (s.spatial_order_every > 0 && s.skip_free_flight)
      throw invalid_parameter("spatial_order_every needs the step engine (skip_free_flight keeps the spheres' order)");
  }

  /// Advance one step of velocity Verlet.
  void step() { run(1); }

  /// Advance `steps` steps. With settings().threads > 1 every phase of the step engine is split
  /// over an OpenMP team; results are bit-identical for any thread count. Allocates nothing per
  /// call once the buffers have grown (except at list rebuilds).
  void run(std::int64_t steps) {
    if (steps <= 0) return;
    st_.fault = {};
    st_.timer.start();
    if constexpr (can_skip_free_flight) {
      skip_pairs_.stale();
      if (st_.s.skip_free_flight) {
        if (!skip_.started(st_.p.size())) skip_.begin(st_, step_.list()); // from the step engine's state
        skip_.run(st_, steps);
        if (st_.fault) st_.fault_by_id().raise();
        return;
      }
    }
    step_.run(st_, steps);
    if (st_.fault) st_.fault_by_id().raise();
  }

  /// The id of the sphere in slot i: its index when the scene was built (the slots change
  /// only with run_settings::spatial_order_every).
  std::size_t id(std::size_t i) const { return st_.id(i); }
  /// The slots in the order of their ids: slot_by_id()[k] holds sphere k (empty: slot = id).
  const std::vector<index_t>& slot_by_id() const { return st_.slot_by_id; }
  /// Spheres renumbered so far (set-up included).
  std::size_t renumberings() const { return st_.renumberings; }

  /// Threads for the next run() calls (results do not depend on the count).
  void set_threads(int threads) { st_.s.threads = std::max(1, threads); }

  // --- state ------------------------------------------------------------------------------
  /// The state at the end of the last run() call, on either engine (the skip engine writes its
  /// sleepers' positions and velocities from their flights). With skip_free_flight, a sleeping
  /// sphere's motion is its flight: changes written here between calls reach the awake spheres
  /// only.
  particles_type& particles() { return st_.p; }
  const particles_type& particles() const { return st_.p; }
  std::int64_t step_count() const { return st_.n; }
  real time() const { return st_.time(); }
  real dt() const { return st_.s.dt; }
  const run_settings& settings() const { return st_.s; }
  const boundary_type& boundary() const { return st_.boundary; }
  const walls_type& walls() const { return st_.walls; }
  /// The search policy with its state (on the skip engine: its skin; the state is the step
  /// engine's at the change of engine).
  const search_type& search() const { return step_.list().search(); }
  /// The pairs the engine holds, as a half list (pair_list: partners j > i, rows sorted): every
  /// pair that touched at the last force evaluation is in it, and more within the search's
  /// skin. On the step engine, its neighbour list; on the skip engine, the pairs of its rows,
  /// copied when read after a run() (integrate/pair_snapshot.hpp; not safe to call from two
  /// threads at once).
  const pair_list& pairs() const {
    if constexpr (can_skip_free_flight)
      if (on_skip_engine()) return skip_pairs().pairs();
    return step_.list().pairs();
  }
  const pair_table<params_type>& pair_parameters() const { return st_.pair_params; }
  const std::vector<params_type>& wall_parameters() const { return st_.wall_params; }
  /// The scene's extra forces with their parameters (std::get<F>(sim.forces()).member = ...).
  forces_type& forces() { return st_.forces; }
  const forces_type& forces() const { return st_.forces; }
  /// The scene's pair forces with their parameters (std::get<F>(sim.pair_forces()).member = ...).
  pair_forces_type& pair_forces() { return st_.pair_forces; }
  const pair_forces_type& pair_forces() const { return st_.pair_forces; }

  /// Tangential histories: one per entry of pairs() (zero for a pair not touching), on either
  /// engine; and one per particle per wall.
  const std::vector<history_type>& pair_histories() const {
    if constexpr (can_skip_free_flight)
      if (on_skip_engine()) return skip_pairs().histories();
    return st_.contacts.histories();
  }
  const auto& wall_histories() const { return st_.wall_contacts.histories(); }

  /// Every pair touching at the last force evaluation, once, as f(i, j, history) with slots
  /// i < j, on either engine (the engine's own contacts, without a copy).
  template <class F>
  void for_each_pair_contact(F&& f) const {
    if constexpr (can_skip_free_flight)
      if (on_skip_engine()) return skip_.for_each_contact(st_, f);
    step_.for_each_contact(st_, f);
  }

  /// Touching sphere-sphere pairs and sphere-wall contacts at the last force evaluation.
  std::size_t pair_contacts() const { return st_.pair_touching; }
  std::size_t wall_contacts() const { return st_.wall_touching; }
  std::size_t neighbor_builds() const { return step_.list().builds(); }
  /// What the free-flight schedule counted (run_settings::skip_free_flight).
  const free_flight_counters& free_flight() const {
    if constexpr (can_skip_free_flight) return skip_.counters();
    else return no_counters_;
  }
  /// Whether sphere i is asleep on its flight (skip_free_flight; false on the step engine and
  /// before the first run() call).
  bool sleeping(std::size_t i) const {
    if constexpr (can_skip_free_flight) return skip_.spheres() == st_.p.size() && skip_.sleeping(i);
    else return false;
  }
  /// Time per phase accumulated by run() when run_settings::profile is set.
  const phase_profile& profile() const { return st_.profile; }

  /// Write the full dynamic state (particles with forces, step counter, neighbour list and
  /// its search state, contact histories) into an archive: a simulation restored from it
  /// continues bit-identically.
  template <class Archive>
  void save(Archive& a) const {
    a.put(std::uint64_t{st_.p.size()});
    a.put(st_.n);
    st_.p.for_each_field([&](const auto& field) { a.put(field); });
    step_.save(a, st_);
    st_.wall_contacts.save(a);
    // One byte of flags: 1 = the skip engine's state follows, 2 = the ids follow (a file
    // written before renumbering existed has 0 or 1 here and loads as unrenumbered).
    a.put(static_cast<std::uint8_t>((st_.s.skip_free_flight ? 1 : 0) | (st_.ids.empty() ? 0 : 2)));
    if (!st_.ids.empty()) {
      a.put(st_.ids);
      a.put(std::uint64_t{st_.renumberings});
    }
    if constexpr (can_skip_free_flight)
      if (st_.s.skip_free_flight) skip_.save(a, st_);
  }

  /// Read a state written by save() (same scene type and particle count), by either engine: a
  /// state of the other engine is converted once (the skip engine's begin or hand_over).
  template <class Archive>
  void load(Archive& a) {
    if constexpr (can_skip_free_flight) skip_pairs_.stale(); // first: a load that throws leaves no stale view
    std::uint64_t n;
    a.get(n);
    if (n != st_.p.size())
      throw invalid_parameter("checkpoint holds " + std::to_string(n) + " particles, the scene has " +
                              std::to_string(st_.p.size()));
    a.get(st_.n);
    st_.p.for_each_field([&](auto& field) { a.get(field); });
    step_.load(a, st_);
    st_.wall_contacts.load(a);
    std::uint8_t flags = 0;
    a.get(flags);
    load_ids(a, flags & 2);
    if constexpr (can_skip_free_flight) {
      // A state of the step engine continued with skipping: the first run() starts the skip
      // engine from it (everyone awake, the rows keeping the list's contacts), as it does for a
      // new scene. On the step engine the skip state is not kept; one that never ran (a
      // checkpoint of step 0) holds nothing to hand over: the list has the contacts.
      skip_.clear();
      if (flags & 1) {
        skip_.load(a, st_);
        if (!st_.s.skip_free_flight) {
          if (skip_.started(st_.p.size())) skip_.hand_over(st_, step_.list());
          else skip_.clear();
        }
      }
    } else if (flags & 1) {
      throw invalid_parameter("checkpoint was written with free-flight skipping, which this scene cannot do");
    }
  }

  /// Bytes held by the simulation's own arrays (particles, lists, histories, grids).
  std::size_t memory_bytes() const {
    std::size_t b = st_.p.memory_bytes() + st_.contacts.memory_bytes() + step_.memory_bytes() + st_.wall_contacts.memory_bytes();
    if constexpr (can_skip_free_flight) b += skip_.memory_bytes();
    return b;
  }

private:
  /// Whether the skip engine holds the state (skip_free_flight, after its first run() or load()).
  bool on_skip_engine() const {
    if constexpr (can_skip_free_flight) return st_.s.skip_free_flight && skip_.started(st_.p.size());
    else return false;
  }

  /// The skip engine's pairs, copied once per state.
  const auto& skip_pairs() const {
    if (!skip_pairs_.current())
      skip_pairs_.assign(st_.p.size(), [&](auto&& f) { skip_.for_each_pair(st_, f); });
    return skip_pairs_;
  }

  static run_settings skipping(run_settings s) {
    s.skip_free_flight = true;
    return s;
  }

  /// Forces of the current state from scratch (set-up), with the step engine's own passes.
  void compute_forces() {
    const real g[3] = {st_.s.gravity[0], st_.s.gravity[1], st_.s.gravity[2]};
    const auto v = st_.view();
    for (std::size_t i = 0; i < st_.p.size(); ++i) state_type::reset_force(v, i, g);
    st_.fault = {};
    step_.evaluate_forces(st_);
    st_.profile = {};
    if (st_.fault) st_.fault_by_id().raise();
  }

  template <class Archive>
  void load_ids(Archive& a, bool present) {
    st_.ids.clear();
    st_.slot_by_id.clear();
    st_.renumberings = 0;
    if (!present) return;
    a.get(st_.ids);
    std::uint64_t r = 0;
    a.get(r);
    st_.renumberings = r;
    if (st_.ids.size() != st_.p.size())
      throw invalid_parameter("checkpoint holds " + std::to_string(st_.ids.size()) + " ids for " + std::to_string(st_.p.size()) + " particles");
    st_.slot_by_id = inverse_order(st_.ids);
  }

  static_assert(SteppingEngine<step_engine<Scene>, state_type>);
  static_assert(!can_skip_free_flight || SteppingEngine<typename detail::skip_engine_of<Scene>::type, state_type>);

  state_type st_;
  step_engine<Scene> step_;
  [[no_unique_address]] typename detail::skip_engine_of<Scene>::type skip_;
  /// pairs() and pair_histories() on the skip engine (a cache: filled when read).
  [[no_unique_address]] mutable std::conditional_t<can_skip_free_flight, pair_snapshot<history_type>, detail::no_skip_engine>
      skip_pairs_;
  static inline const free_flight_counters no_counters_{};
};

} // namespace granular
