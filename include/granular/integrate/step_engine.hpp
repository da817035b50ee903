#pragma once
// The step engine: every sphere is stepped at every step, on one thread or an OpenMP team. One
// step (velocity Verlet, as LAMMPS's fix nve/sphere) is a short sequence of phases:
//   1. sphere pass: the closing half kick of the previous step, the opening half kick and
//      drift (the integrator's stage hooks), the displacement tally, the force reset to m g;
//   2. neighbour phase: the rebuild decision, and a rebuild (positions checked and wrapped)
//      or, every check_interval steps, the position check alone;
//   3. pair pass; 4. wall pass, then the scene's pair forces (core/pair_forces.hpp) and body
//      forces (core/body_forces.hpp); 5. the verdict of the sentinels (simulation_state::verdict).
// Each phase is written once, for one thread or an OpenMP team (core/work_sharing.hpp); a
// phase reports to its thread's slot, and faults leave the loop as values, raised once.
// The engine owns the neighbour list, whose entries are the ids of the pair contacts in the
// state's store (contact/pair_contact_store.hpp), the pair pass's buffers and the threads'
// slots; it renumbers the spheres in cell order on request. With pair forces the list is also
// rebuilt when a sphere has moved (skin - reach)/2, so that it holds every pair within
// R_i + R_j + reach.
#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <vector>

#include <granular/contact/pair_pass.hpp>
#include <granular/core/concepts.hpp>
#include <granular/core/pair_forces.hpp>
#include <granular/core/work_sharing.hpp>
#include <granular/neighbor/neighbor_list.hpp>
#include <granular/neighbor/spatial_order.hpp>
#include <granular/simulation_state.hpp>

namespace granular {

/// Every sphere at every step (see the top of this file), for any scene.
template <class Scene>
class step_engine {
public:
  using state_type = simulation_state<Scene>;
  using list_type = typename state_type::list_type;
  static constexpr std::size_t wall_count = state_type::wall_count;
  using pair_force_list = typename state_type::pair_force_list;
  static constexpr bool has_pair_forces = pair_force_list::count > 0;
  static_assert(!has_pair_forces || SkinSearch<typename Scene::search>,
                "a scene with pair forces needs a neighbour search with a skin (SkinSearch, as verlet_list)");

  /// Refused (invalid_parameter) when the scene's pair forces reach beyond the search's skin.
  explicit step_engine(typename Scene::search search) : list_(std::move(search)) {
    if constexpr (has_pair_forces) {
      const real skin = list_.search().skin, margin = 0.5 * (skin - pair_force_list::reach);
      check_pair_reach<pair_force_list>(skin);
      reach_rebuild2_ = margin * margin;
    }
  }

  /// Advance `steps` steps on settings().threads threads (bit-identical for any count).
  void run(state_type& st, std::int64_t steps) {
    const int threads = std::max(1, st.s.threads);
    reserve_threads(threads);
    in_team(threads, [&](auto tm) { run_team(tm, st, steps); });
  }

  /// The list and its contacts from the current (wrapped) positions: set-up, and a state
  /// handed over by the skip engine.
  void rebuild(state_type& st) { list_.rebuild(team<false>{}, st.p, st.boundary, st.contacts); }

  /// Phases 3 to 5 on the current positions (set-up): forces must hold their reset values.
  /// A set-up call: no time passes, so no contact history is written (contact/force_call.hpp;
  /// docs/model.md, "The set-up evaluation"); both engines start from the state this leaves.
  bool evaluate_forces(state_type& st) {
    reserve_threads(1);
    force_passes(team<false>{}, st, force_call::set_up);
    return st.verdict(team<false>{}, slots_);
  }

  /// Renumber the spheres in cell order: every per-sphere array, the ids, the wall histories
  /// and the list (whose rebuild follows at once).
  void renumber(state_type& st) {
    if (st.p.size() == 0) return;
    const std::vector<index_t> order = cell_order(st.p);
    const std::vector<index_t> new_of_old = inverse_order(order);
    apply_order(st.p, order);
    st.wall_contacts.renumber(order);
    list_.renumber(new_of_old, st.contacts);
    if (st.ids.empty()) st.ids = order;
    else apply_order(st.ids, order);
    st.slot_by_id = inverse_order(st.ids);
    ++st.renumberings;
  }

  /// Every pair touching at the last force evaluation, once, as f(i, j, history), i < j, in list
  /// order (the history is an empty value for a law without one).
  template <class F>
  void for_each_contact(const state_type& st, F&& f) const {
    const auto& l = list_.pairs();
    for (std::size_t i = 0; i < l.particles(); ++i)
      for (index_t k = l.begin(i); k < l.end(i); ++k) {
        if (!st.touching(static_cast<index_t>(i), l.partner[k])) continue;
        if constexpr (list_type::has_history) f(static_cast<index_t>(i), l.partner[k], st.contacts.history(k));
        else f(static_cast<index_t>(i), l.partner[k], typename state_type::history_type{});
      }
  }

  const list_type& list() const { return list_; }
  list_type& list() { return list_; }

  /// The list with the contacts in its order (none while the skip engine holds them).
  template <class Archive>
  void save(Archive& a, const state_type& st) const { list_.save(a, st.contacts); }
  template <class Archive>
  void load(Archive& a, state_type& st) { list_.load(a, st.contacts); }
  std::size_t memory_bytes() const { return list_.memory_bytes(); }

private:
  void reserve_threads(int threads) {
    slots_.resize(static_cast<std::size_t>(threads));
    pairs_.reserve_threads(static_cast<std::size_t>(threads));
    if constexpr (has_pair_forces) pair_forces_.reserve_threads(static_cast<std::size_t>(threads));
  }

  /// The step sequencer, run by every thread of the team.
  template <class Team>
  void run_team(Team tm, state_type& st, std::int64_t steps) {
    for (std::int64_t k = 0; k < steps; ++k) {
      sphere_pass(tm, st, k > 0);
      tm.single([&] { neighbor_decision(tm, st); });
      if (st.fault) break; // every thread reads it after the single's barrier
      if (rebuild_now_) list_.rebuild(tm, st.p, st.boundary, st.contacts);
      tm.master([&] { st.timer.lap(st.profile.neighbor); });
      force_passes(tm, st);
      if (!st.verdict(tm, slots_)) break;
    }
    if (!st.fault) {
      auto v = st.view();
      const real h = 0.5 * st.s.dt;
      tm.for_owned(st.p.size(), [&](std::size_t i) { state_type::integrator::end_step(v, i, h); });
      tm.master([&] { st.timer.lap(st.profile.integrate); });
    }
  }

  /// Phase 1, per sphere: the sphere's step (simulation_state::advance) and its displacement
  /// since the last list build.
  template <class Team>
  void sphere_pass(Team tm, state_type& st, bool close_previous) {
    auto v = st.view();
    const real h = 0.5 * st.s.dt, dt = st.s.dt;
    const real g[3] = {st.s.gravity[0], st.s.gravity[1], st.s.gravity[2]};
    const real* __restrict ref = nullptr;
    if constexpr (list_type::tracks_displacement) ref = list_.reference_data();
    displacement_tally moved;
    tm.for_owned_nowait(st.p.size(), [&](std::size_t i) {
      state_type::advance(v, i, h, dt, g, close_previous);
      if constexpr (list_type::tracks_displacement) {
        const real dx = v.x[3 * i] - ref[3 * i], dy = v.x[3 * i + 1] - ref[3 * i + 1], dz = v.x[3 * i + 2] - ref[3 * i + 2];
        moved.add(dx * dx + dy * dy + dz * dz);
      }
    });
    slots_[static_cast<std::size_t>(tm.rank())].moved = moved;
    tm.barrier();
  }

  /// Phase 2, on one thread: the clock advances; rebuild when some sphere moved more than the
  /// search allows (positions checked and wrapped first), else check positions now and then.
  template <class Team>
  void neighbor_decision(Team tm, state_type& st) {
    const auto moved = slots_.reduce(static_cast<std::size_t>(tm.size()), displacement_tally{},
                                     [](displacement_tally a, const step_slot& s) { return displacement_tally::combine(a, s.moved); });
    st.timer.lap(st.profile.integrate);
    ++st.n;
    rebuild_now_ = list_.needs_rebuild(st.p, moved);
    if constexpr (has_pair_forces) rebuild_now_ = rebuild_now_ || !(moved.max_d2 <= reach_rebuild2_);
    if (rebuild_now_) {
      st.fault = st.finite_check();
      if (!st.fault) st.wrap_positions();
      if (!st.fault && st.s.spatial_order_every > 0 &&
          list_.builds() % static_cast<std::size_t>(st.s.spatial_order_every) == 0)
        renumber(st);
    } else if (st.n % st.s.check_interval == 0) {
      st.fault = st.finite_check();
    }
  }

  /// Phases 3 and 4: contact forces of the pairs, then of the walls (LAMMPS's order), then the
  /// scene's pair forces and body forces; each thread's tallies go to its slot. No barrier
  /// between them (but the pair forces' own): each thread adds only to the spheres it owns.
  template <class Team>
  void force_passes(Team tm, state_type& st, force_call call = force_call::step) {
    step_slot& slot = slots_[static_cast<std::size_t>(tm.rank())];
    slot.pairs = pairs_.run(tm, st.p, st.pair_params, st.boundary, list_.pairs(), st.contacts, st.s.dt, call);
    tm.master([&] { st.timer.lap(st.profile.pairs); });
    if constexpr (wall_count > 0)
      slot.walls = st.wall_contacts.run(tm, st.p, st.wall_params, st.wall_contacts.state(st.walls, st.time()), st.wall_s, st.n,
                                         call);
    if constexpr (has_pair_forces) pair_forces_.run(tm, st.p, st.boundary, list_.pairs(), st.pair_forces, st.time());
    if constexpr (state_type::force_count > 0) {
      const real t = st.time();
      tm.for_owned_nowait(st.p.size(), [&](std::size_t i) { st.add_forces(i, t); });
    }
    tm.barrier();
  }

  list_type list_;
  pair_pass<typename Scene::law> pairs_;
  thread_slots<step_slot> slots_;
  [[no_unique_address]] pair_force_pass<pair_force_list> pair_forces_;
  real reach_rebuild2_ = 0; ///< with pair forces: ((skin - reach)/2)^2, the displacement that rebuilds
  bool rebuild_now_ = false;
};

} // namespace granular
