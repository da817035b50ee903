#pragma once
// The simulation: owns the particles, the neighbour list, the tangential histories, and the
// one force loop; composes the scene's policies at compile time. What a scene lacks costs
// nothing: no friction -> no rotation fields, histories or torque work; no walls -> no wall
// loop; no observer -> nothing called.
#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <exception>
#include <string>
#include <utility>
#include <vector>

#include <granular/contact/interaction.hpp>
#include <granular/contact/pair_table.hpp>
#include <granular/core/errors.hpp>
#include <granular/core/parallel.hpp>
#include <granular/core/particles.hpp>
#include <granular/neighbor/pair_list.hpp>
#include <granular/scene.hpp>

namespace granular {

/// Wall-clock seconds spent in each phase of run() (with run_settings::profile).
struct phase_profile {
  double integrate = 0; ///< kicks, drift, displacement check, force reset
  double neighbor = 0;  ///< list rebuilds (wrap, grids, rows, history carry)
  double pairs = 0;     ///< distance checks and contact forces
  double walls = 0;     ///< wall checks and forces
  double total() const { return integrate + neighbor + pairs + walls; }
};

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
  static constexpr bool has_friction = law::has_friction;
  static constexpr std::size_t wall_count = walls_type::count;
  static_assert(wall_count <= 8, "granular::simulation: at most 8 walls (one contact bit each)");
  /// Neighbour searches that expose prepare()/search_row() are rebuilt in parallel.
  static constexpr bool parallel_search = requires(search_type& s, const particle_store<law::has_friction>& p,
                                                   const boundary_type& b, std::vector<index_t>& row) {
    s.prepare(p, b);
    s.search_row(p, b, std::size_t{0}, row);
  };

  simulation(particles_type particles, pair_table<params_type> pair_params,
             std::vector<params_type> wall_params, walls_type walls, boundary_type boundary,
             search_type search, run_settings settings)
      : p_(std::move(particles)), pair_params_(std::move(pair_params)),
        wall_params_(std::move(wall_params)), walls_(std::move(walls)),
        boundary_(std::move(boundary)), search_(std::move(search)), s_(settings) {
    validate_setup();
    rebuild();
    compute_forces();
  }

  /// As above, but leave forces, lists and histories for load() to fill.
  simulation(restore_from_checkpoint_t, particles_type particles, pair_table<params_type> pair_params,
             std::vector<params_type> wall_params, walls_type walls, boundary_type boundary,
             search_type search, run_settings settings)
      : p_(std::move(particles)), pair_params_(std::move(pair_params)),
        wall_params_(std::move(wall_params)), walls_(std::move(walls)),
        boundary_(std::move(boundary)), search_(std::move(search)), s_(settings) {
    validate_setup();
    if constexpr (has_friction)
      for (auto& w : wall_hist_) w.resize(p_.size(), vec3::Zero());
    derive_touch_flags();
  }

  /// Advance one step of velocity Verlet.
  void step() { run(1); }

  /// Advance `steps` steps of velocity Verlet (LAMMPS fix nve/sphere: half kick, drift,
  /// forces, half kick). Per step: one pass over the spheres (the closing half kick of the
  /// previous step, computed as (v + h a) + h a so that the result is bit-identical to
  /// separate kicks however the run is split into calls, the opening half kick, the drift, the
  /// displacement check of the neighbour list, the force reset), the pair loop, and a light
  /// pass for the walls. The paper's scene is dilute (about 1% of spheres touch something at
  /// a time), so per-sphere work and distance checks, not contact forces, set the cost; contact
  /// work is out of line.
  ///
  /// With settings().threads > 1 (OpenMP) every pass is split over the threads. Contacts found
  /// by a thread are evaluated there into its buffer (a pair's history belongs to its row, so
  /// to one thread) and then added to the spheres in the order of the neighbour list, the same
  /// order as the serial loop: results are bit-identical for any thread count.
  void run(std::int64_t steps) {
    if (steps <= 0) return;
    const int threads = std::max(1, s_.threads);
    ensure_thread_buffers(threads);
    run_shared sh;
    sh.slots.resize(static_cast<std::size_t>(threads));
    sh.t_mark = std::chrono::steady_clock::now();
    if (threads > 1) {
#pragma omp parallel num_threads(threads)
      run_team<true>(steps, sh);
    } else {
      run_team<false>(steps, sh); // no OpenMP runtime calls at all on one thread
    }
    if (sh.error) std::rethrow_exception(sh.error);
  }

  // --- state ------------------------------------------------------------------------------
  particles_type& particles() { return p_; }
  const particles_type& particles() const { return p_; }
  std::int64_t step_count() const { return n_; }
  real time() const { return s_.t0 + static_cast<real>(n_) * s_.dt; }
  real dt() const { return s_.dt; }
  const run_settings& settings() const { return s_; }
  const boundary_type& boundary() const { return boundary_; }
  const walls_type& walls() const { return walls_; }
  const search_type& search() const { return search_; }
  const pair_list& pairs() const { return list_; }
  const pair_table<params_type>& pair_parameters() const { return pair_params_; }
  const std::vector<params_type>& wall_parameters() const { return wall_params_; }

  /// Tangential histories: one per neighbour-list entry, and one per particle per wall.
  const std::vector<history_type>& pair_histories() const { return pair_hist_; }
  const std::array<std::vector<history_type>, wall_count>& wall_histories() const { return wall_hist_; }

  /// Touching sphere-sphere pairs and sphere-wall contacts at the last force evaluation.
  std::size_t pair_contacts() const { return pair_contacts_; }
  std::size_t wall_contacts() const { return wall_contacts_; }
  std::size_t neighbor_builds() const { return builds_; }
  /// Time per phase accumulated by run() when run_settings::profile is set.
  const phase_profile& profile() const { return profile_; }

  /// Write the full dynamic state (particles with forces, step counter, neighbour list and
  /// its reference positions, tangential histories) into an archive: a simulation restored
  /// from it continues bit-identically.
  template <class Archive>
  void save(Archive& a) const {
    a.put(std::uint64_t{p_.size()});
    a.put(n_);
    a.put(p_.position); a.put(p_.velocity); a.put(p_.force);
    a.put(p_.radius); a.put(p_.mass); a.put(p_.inv_mass); a.put(p_.species);
    if constexpr (has_friction) {
      a.put(p_.rotation.omega); a.put(p_.rotation.torque); a.put(p_.rotation.inv_inertia);
    }
    a.put(list_.offset); a.put(list_.partner);
    a.put(pair_hist_);
    for (const auto& w : wall_hist_) a.put(w);
    a.put(search_.reference_positions());
    a.put(std::uint64_t{builds_});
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
    a.get(p_.position); a.get(p_.velocity); a.get(p_.force);
    a.get(p_.radius); a.get(p_.mass); a.get(p_.inv_mass); a.get(p_.species);
    if constexpr (has_friction) {
      a.get(p_.rotation.omega); a.get(p_.rotation.torque); a.get(p_.rotation.inv_inertia);
    }
    a.get(list_.offset); a.get(list_.partner);
    a.get(pair_hist_);
    for (auto& w : wall_hist_) a.get(w);
    std::vector<vec3> ref;
    a.get(ref);
    search_.set_reference_positions(std::move(ref));
    std::uint64_t builds;
    a.get(builds);
    builds_ = builds;
    derive_touch_flags();
  }

  /// Bytes held per the simulation's own arrays (particles, lists, histories, grids).
  std::size_t memory_bytes() const {
    std::size_t b = p_.memory_bytes() + list_.memory_bytes() + old_list_.memory_bytes();
    if constexpr (has_friction) {
      b += (pair_hist_.capacity() + old_hist_.capacity()) * sizeof(history_type);
      for (const auto& w : wall_hist_) b += w.capacity() * sizeof(history_type);
    }
    if constexpr (requires { search_.memory_bytes(); }) b += search_.memory_bytes();
    return b;
  }

private:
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

  // --- work sharing: the same code runs on one thread (Par = false: plain loops) or on
  // every thread of an OpenMP team (Par = true: the constructs are orphaned and bind to it).
  /// The spheres [begin, end) a thread owns: a fixed contiguous block per thread, so that
  /// every pass gives a sphere to the same thread (its data stays in that core's cache).
  static std::pair<std::size_t, std::size_t> owned_range(std::size_t n) {
    const auto t = static_cast<std::size_t>(parallel::thread_id()), T = static_cast<std::size_t>(parallel::team_size());
    return {n * t / T, n * (t + 1) / T};
  }
  template <bool Par, class F>
  static void team_for(std::size_t n, F&& f) {
    if constexpr (Par) {
      const auto [b, e] = owned_range(n);
      for (std::size_t i = b; i < e; ++i) f(i);
#pragma omp barrier
    } else {
      for (std::size_t i = 0; i < n; ++i) f(i);
    }
  }
  /// As team_for, without the closing barrier (the caller publishes partials, then waits).
  template <bool Par, class F>
  static void team_for_nowait(std::size_t n, F&& f) {
    if constexpr (Par) {
      const auto [b, e] = owned_range(n);
      for (std::size_t i = b; i < e; ++i) f(i);
    } else {
      for (std::size_t i = 0; i < n; ++i) f(i);
    }
  }
  template <bool Par, class F>
  static void team_single(F&& f) {
    if constexpr (Par) {
#pragma omp single
      f();
    } else {
      f();
    }
  }
  template <bool Par, class F>
  static void team_single_nowait(F&& f) {
    if constexpr (Par) {
#pragma omp single nowait
      f();
    } else {
      f();
    }
  }
  template <bool Par, class F>
  static void team_master(F&& f) {
    if constexpr (Par) {
#pragma omp master
      f();
    } else {
      f();
    }
  }
  template <bool Par, class F>
  static void team_critical(F&& f) {
    if constexpr (Par) {
#pragma omp critical(granular_team)
      f();
    } else {
      f();
    }
  }
  template <bool Par>
  static void team_barrier() {
    if constexpr (Par) {
#pragma omp barrier
    }
  }

  /// The deepest pair overlap of a pass, relative to the smaller radius (the sentinel's input).
  struct worst_overlap {
    real ratio = 0, delta = 0, radius = 0;
    index_t i = 0, j = 0;
  };

  /// One thread's partial results of a pass, on its own cache line (no critical sections).
  struct alignas(64) thread_slot {
    real max_d2 = 0, sum_d2 = 0;
    std::size_t wall_contacts = 0, pair_contacts = 0;
    worst_overlap worst;
  };

  /// What the threads of run() share.
  struct run_shared {
    real max_d2 = 0, sum_d2 = 0;
    bool rebuild_now = false;
    std::vector<thread_slot> slots;
    std::exception_ptr error;
    std::size_t error_rank = static_cast<std::size_t>(-1);
    std::chrono::steady_clock::time_point t_mark;
  };

  /// Adds the time since the last mark to a phase (one thread, after a barrier).
  void lap(run_shared& sh, double& phase) {
    if (!s_.profile) return;
    const auto now = std::chrono::steady_clock::now();
    phase += std::chrono::duration<double>(now - sh.t_mark).count();
    sh.t_mark = now;
  }

  template <bool Par>
  void run_team(std::int64_t steps, run_shared& sh) {
    const int tid = parallel::thread_id();
    const real h = 0.5 * s_.dt, dt = s_.dt;
    const std::size_t n = p_.size();
    const real g[3] = {s_.gravity[0], s_.gravity[1], s_.gravity[2]};
    thread_slot& slot = sh.slots[static_cast<std::size_t>(tid)];
    for (std::int64_t k = 0; k < steps; ++k) {
      {
        auto v = view();
        const real* __restrict ref = nullptr;
        if constexpr (search_type::tracks_displacement) ref = search_.reference_data();
        real max_d2 = 0, sum_d2 = 0;
        team_for_nowait<Par>(n, [&](std::size_t i) {
          if (k > 0) integrator::end_step(v, i, h); // closing half kick of the previous step
          integrator::begin_step(v, i, h, dt);
          if constexpr (search_type::tracks_displacement) {
            const real dx = v.x[3 * i] - ref[3 * i], dy = v.x[3 * i + 1] - ref[3 * i + 1],
                       dz = v.x[3 * i + 2] - ref[3 * i + 2];
            const real d2 = dx * dx + dy * dy + dz * dz;
            max_d2 = d2 > max_d2 ? d2 : max_d2;
            sum_d2 += d2; // a NaN anywhere poisons the sum: caught below
          }
          const real mi = v.m[i];
          v.f[3 * i] = mi * g[0];
          v.f[3 * i + 1] = mi * g[1];
          v.f[3 * i + 2] = mi * g[2];
          if constexpr (has_friction) v.t[3 * i] = v.t[3 * i + 1] = v.t[3 * i + 2] = 0;
        });
        slot.max_d2 = max_d2; // published, then one barrier
        slot.sum_d2 = sum_d2;
        team_barrier<Par>();
      }
      team_single<Par>([&] {
        sh.max_d2 = 0;
        sh.sum_d2 = 0;
        for (const auto& sl : sh.slots) { // max is order-free; the sum only carries NaN
          sh.max_d2 = std::max(sh.max_d2, sl.max_d2);
          sh.sum_d2 += sl.sum_d2;
        }
        lap(sh, profile_.integrate);
        try {
          ++n_;
          sh.rebuild_now = search_.needs_rebuild(p_, sh.max_d2) || !(sh.sum_d2 == sh.sum_d2);
          if (sh.rebuild_now) {
            if constexpr (parallel_search) rebuild_begin();
            else rebuild();
          } else if (n_ % s_.check_interval == 0) {
            check_finite();
          }
        } catch (...) {
          sh.error = std::current_exception();
        }
      });
      if (sh.error) break;
      if constexpr (parallel_search)
        if (sh.rebuild_now) rebuild_rows<Par>(tid);
      team_master<Par>([&] { lap(sh, profile_.neighbor); });
      pair_phase<Par>(tid, slot, sh);
      team_master<Par>([&] { lap(sh, profile_.pairs); });
      if constexpr (!Par)
        if (sh.error) break;
      if constexpr (wall_count > 0) {
        // Walls after the pairs (LAMMPS's order): a pass over z, contacts out of line. Each
        // thread adds to the spheres it owns (the gather's partition), so no barrier before.
        const auto ws = wall_state(time());
        const real* __restrict x = p_.position.data()->data();
        const real* __restrict r = p_.radius.data();
        std::size_t contacts = 0;
        team_for_nowait<Par>(n, [&](std::size_t i) {
          const real zi = x[3 * i + 2], ri = r[i];
          bool touching = false;
          for (std::size_t w = 0; w < wall_count; ++w) touching |= ri > ws[w].s * (zi - ws[w].z);
          if constexpr (has_friction) touching |= wall_touch_[i] != 0;
          if (touching || !(zi == zi)) [[unlikely]] {
            // A sphere that would fault is not evaluated here (no exception leaves a thread's
            // share of the loop): the lowest such index is noted, and one thread raises its
            // fault below, with the message the serial loop gives.
            bool faulty = !(zi == zi);
            for (std::size_t w = 0; w < wall_count; ++w) {
              const real dist = ws[w].s * (zi - ws[w].z);
              faulty |= (ri - dist > 0) && (dist < 0 || ri - dist > s_.overlap_limit * ri);
            }
            if (faulty) {
              team_critical<Par>([&] { sh.error_rank = std::min(sh.error_rank, i); });
            } else {
              contacts += wall_forces(i, ws, n_);
            }
          }
        });
        slot.wall_contacts = contacts;
        team_barrier<Par>();
        if (team_fault<Par>(sh)) break;
        // Every thread reads error_rank after the barrier, so all take the same branch.
        if (sh.error_rank != static_cast<std::size_t>(-1)) [[unlikely]] {
          team_single<Par>([&] {
            try {
              wall_forces(sh.error_rank, ws, n_); // throws the sentinel's error
              sh.error = std::make_exception_ptr(simulation_error(fault::not_finite, n_, static_cast<std::int64_t>(sh.error_rank), "non-finite position"));
            } catch (...) {
              sh.error = std::current_exception();
            }
          });
          break;
        }
        team_single_nowait<Par>([&] { // bookkeeping only: nothing below waits for it
          std::size_t walls = 0, pairs = 0;
          for (const auto& sl : sh.slots) {
            walls += sl.wall_contacts;
            pairs += sl.pair_contacts;
          }
          wall_contacts_ = walls;
          if constexpr (Par) pair_contacts_ = pairs;
          lap(sh, profile_.walls);
        });
      } else if constexpr (Par) {
        team_barrier<Par>();
        if (team_fault<Par>(sh)) break;
        team_single_nowait<Par>([&] {
          std::size_t pairs = 0;
          for (const auto& sl : sh.slots) pairs += sl.pair_contacts;
          pair_contacts_ = pairs;
        });
      }
    }
    if (!sh.error) {
      auto v = view();
      team_for<Par>(n, [&](std::size_t i) { integrator::end_step(v, i, h); });
      team_master<Par>([&] { lap(sh, profile_.integrate); });
    }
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

  bool spin_finite(std::size_t i) const {
    if constexpr (has_friction) return p_.rotation.omega[i].allFinite();
    else return true;
  }

  void check_finite() const {
    for (std::size_t i = 0; i < p_.size(); ++i)
      if (!p_.position[i].allFinite() || !p_.velocity[i].allFinite() || !spin_finite(i))
        throw simulation_error(fault::not_finite, n_, static_cast<std::int64_t>(i),
                               "x = (" + std::to_string(p_.position[i].x()) + ", " +
                                   std::to_string(p_.position[i].y()) + ", " +
                                   std::to_string(p_.position[i].z()) + ")");
  }

  void rebuild() {
    check_finite();
    for (auto& x : p_.position) boundary_.wrap(x);
    std::swap(list_, old_list_);
    search_.build(p_, boundary_, list_);
    ++builds_;
    if constexpr (has_friction) {
      std::swap(pair_hist_, old_hist_);
      carry_pair_values(old_list_, old_hist_, list_, pair_hist_, history_type(vec3::Zero()));
      for (auto& w : wall_hist_) w.resize(p_.size(), vec3::Zero());
      derive_touch_flags();
    }
    release_old_list();
  }

  /// The previous list and its histories are dead once carried: free them (memory per
  /// sphere matters at L = 100 mm; a rebuild every few hundred steps may allocate).
  void release_old_list() {
    old_list_ = pair_list{};
    old_hist_ = std::vector<history_type>{};
  }

  void derive_touch_flags() {
    if constexpr (has_friction) {
      pair_touch_.resize(pair_hist_.size());
      for (std::size_t k = 0; k < pair_hist_.size(); ++k) pair_touch_[k] = !pair_hist_[k].isZero(0.0);
      wall_touch_.assign(p_.size(), 0);
      for (std::size_t w = 0; w < wall_count; ++w)
        for (std::size_t i = 0; i < p_.size(); ++i)
          if (!wall_hist_[w][i].isZero(0.0)) wall_touch_[i] |= static_cast<std::uint8_t>(1u << w);
    }
  }

  [[noreturn]] void overlap_fault(index_t i, real delta, real radius, const char* with) const {
    overlap_fault(i, delta, radius, with, n_);
  }
  [[noreturn]] void overlap_fault(index_t i, real delta, real radius, const char* with, std::int64_t step) const {
    throw simulation_error(fault::overlap, step, i,
                           "overlap " + std::to_string(delta) + " m with " + with + " exceeds " +
                               std::to_string(s_.overlap_limit) + " x radius " +
                               std::to_string(radius) + " m (time step too large for the impact speed?)");
  }

  /// Forces of the current state from scratch (set-up only; step() fuses this work).
  void compute_forces() {
    const std::size_t n = p_.size();
    for (std::size_t i = 0; i < n; ++i) p_.force[i] = p_.mass[i] * s_.gravity;
    if constexpr (has_friction)
      for (auto& t : p_.rotation.torque) t.setZero();
    ensure_thread_buffers(1);
    run_shared sh;
    thread_slot slot;
    pair_phase<false>(0, slot, sh);
    if (sh.error) std::rethrow_exception(sh.error);
    if constexpr (wall_count > 0) {
      const auto ws = wall_state(time());
      std::size_t contacts = 0;
      for (std::size_t i = 0; i < n; ++i) contacts += wall_forces(i, ws, n_);
      wall_contacts_ = contacts;
    }
  }

  void ensure_thread_buffers(int threads) {
    if (contact_buf_.size() < static_cast<std::size_t>(threads)) {
      contact_buf_.resize(threads);
      row_buf_.resize(threads);
      row_first_.resize(threads);
    }
  }

  /// A touching pair evaluated but not yet applied (the parallel loop's unit of work).
  struct contact_record {
    index_t i, j;
    contact_result c;
  };

  [[gnu::noinline]] contact_record evaluate_pair(index_t i, index_t j, index_t k, const vec3& d, real r2) {
    [[maybe_unused]] history_type none{};
    history_type& h = [&]() -> history_type& {
      if constexpr (has_friction) return pair_hist_[k]; else return none;
    }();
    if constexpr (has_friction) pair_touch_[k] = 1;
    return {i, j, sphere_contact<law>(p_, i, j, d, r2, pair_params_(p_.species[i], p_.species[j]), h, s_.dt)};
  }

  void apply(const contact_record& r) {
    const auto& c = r.c;
    p_.force[r.i] += c.force_i;
    p_.force[r.j] -= c.force_i;
    if constexpr (has_friction) {
      p_.rotation.torque[r.i] += c.torque_i;
      p_.rotation.torque[r.j] += c.torque_j;
    }
  }

  /// The pair loop of run(), called by every thread of the team: distance checks over this
  /// thread's rows, contacts evaluated into its buffer, then applied in list order.
  template <bool Par>
  void pair_phase(int tid, thread_slot& slot, run_shared& sh) {
    const std::size_t n = p_.size();
    const real* __restrict x = p_.position.data()->data();
    const real* __restrict r = p_.radius.data();
    const index_t* __restrict partner = list_.partner.data();
    const index_t* __restrict offset = list_.offset.data();
    auto& buf = contact_buf_[tid];
    buf.clear();
    team_for<Par>(n, [&](std::size_t i) {
      const real xi = x[3 * i], yi = x[3 * i + 1], zi = x[3 * i + 2], ri = r[i];
      const index_t end = offset[i + 1];
      for (index_t k = offset[i]; k < end; ++k) {
        const index_t j = partner[k];
        vec3 d(xi - x[3 * j], yi - x[3 * j + 1], zi - x[3 * j + 2]);
        boundary_.minimum_image(d);
        const real r2 = d[0] * d[0] + d[1] * d[1] + d[2] * d[2];
        const real rs = ri + r[j];
        if (r2 < rs * rs) [[unlikely]] {
          buf.push_back(evaluate_pair(static_cast<index_t>(i), j, k, d, r2));
        } else if constexpr (has_friction) {
          if (pair_touch_[k]) [[unlikely]] { // the contact opened: forget its history
            pair_hist_[k].setZero();
            pair_touch_[k] = 0;
          }
        }
      }
    });
    if constexpr (Par) {
      // Each thread adds the contacts' forces to the spheres it owns, walking all buffers in
      // list order: every sphere gets its sum in the serial order, and no core writes another
      // core's spheres.
      const auto [b, e] = owned_range(n);
      for (const auto& buf_t : contact_buf_)
        for (const auto& c : buf_t) {
          if (c.i >= b && c.i < e) {
            p_.force[c.i] += c.c.force_i;
            if constexpr (has_friction) p_.rotation.torque[c.i] += c.c.torque_i;
          }
          if (c.j >= b && c.j < e) {
            p_.force[c.j] -= c.c.force_i;
            if constexpr (has_friction) p_.rotation.torque[c.j] += c.c.torque_j;
          }
        }
    }
    // This thread's contact count and deepest overlap, in its buffer's (list) order. Serially
    // the contacts are applied here and judged at once; on a team, the slots are combined in
    // thread order after the next barrier (team_fault), so no barrier here.
    std::size_t count = 0;
    worst_overlap worst;
    for (const auto& c : buf) {
      ++count;
      const real r_min = std::min(r[c.i], r[c.j]);
      if (c.c.delta > worst.ratio * r_min) worst = {c.c.delta / r_min, c.c.delta, r_min, c.i, c.j};
      if constexpr (!Par) apply(c);
    }
    slot.pair_contacts = count;
    slot.worst = worst;
    if constexpr (!Par) {
      pair_contacts_ = count;
      if (worst.ratio > s_.overlap_limit) sh.error = overlap_error(worst);
    }
  }

  std::exception_ptr overlap_error(const worst_overlap& w) const {
    try {
      overlap_fault(w.i, w.delta, w.radius, ("sphere " + std::to_string(w.j)).c_str());
    } catch (...) {
      return std::current_exception();
    }
  }

  /// The team's pair verdict, after a barrier that follows pair_phase: every thread combines
  /// the slots in thread order (= list order, as a serial loop), so all get the same answer;
  /// on an overlap fault one thread records it and all return true (leave the step loop).
  template <bool Par>
  bool team_fault(run_shared& sh) {
    if constexpr (!Par) {
      return false; // the serial pair_phase has checked already
    } else {
      worst_overlap worst;
      for (const auto& sl : sh.slots)
        if (sl.worst.ratio > worst.ratio) worst = sl.worst;
      if (!(worst.ratio > s_.overlap_limit)) [[likely]]
        return false;
      team_single<Par>([&] { sh.error = overlap_error(worst); });
      return true;
    }
  }

  /// Serial part of a rebuild inside run(): checks, wrap, grids.
  void rebuild_begin() {
    check_finite();
    for (auto& x : p_.position) boundary_.wrap(x);
    std::swap(list_, old_list_);
    search_.prepare(p_, boundary_);
    ++builds_;
    row_count_.assign(p_.size(), 0);
  }

  /// Parallel part of a rebuild, called by every thread: search rows, assemble, carry histories.
  template <bool Par>
  void rebuild_rows(int tid) {
    const std::size_t n = p_.size();
    auto& rows = row_buf_[tid];
    rows.clear();
    row_first_[tid] = n;
    team_for<Par>(n, [&](std::size_t i) {
      if (row_first_[tid] == n) row_first_[tid] = i; // blocks are contiguous and in thread order
      const std::size_t before = rows.size();
      search_.search_row(p_, boundary_, i, rows);
      row_count_[i] = static_cast<index_t>(rows.size() - before);
    });
    team_single<Par>([&] {
      list_.clear(n);
      for (std::size_t i = 0; i < n; ++i) list_.offset.push_back(list_.offset.back() + row_count_[i]);
      list_.partner.resize(list_.offset.back());
    });
    if (!rows.empty())
      std::copy(rows.begin(), rows.end(), list_.partner.begin() + list_.offset[row_first_[tid]]);
    team_barrier<Par>();
    team_single<Par>([&] {
      if constexpr (has_friction) {
        std::swap(pair_hist_, old_hist_);
        carry_pair_values(old_list_, old_hist_, list_, pair_hist_, history_type(vec3::Zero()));
        for (auto& w : wall_hist_) w.resize(p_.size(), vec3::Zero());
        derive_touch_flags();
      }
      release_old_list();
    });
  }

  struct wall_now {
    real z, v;
    int side;
    real s; ///< side as a real (no int-to-real conversion in the per-sphere check)
  };
  /// Wall heights and velocities at the current time (one sin/cos per step).
  std::array<wall_now, wall_count> wall_state(real t) const {
    std::array<wall_now, wall_count> ws{};
    if constexpr (wall_count > 0)
      for (std::size_t w = 0; w < wall_count; ++w) ws[w] = {walls_.height(w, t), walls_.velocity(w, t), walls_.side(w), real(walls_.side(w))};
    return ws;
  }

  /// Forces of every wall on sphere i; returns the number of wall contacts.
  [[gnu::noinline]] std::size_t wall_forces(std::size_t i, const std::array<wall_now, wall_count>& ws,
                                            std::int64_t step) {
    std::size_t contacts = 0;
    [[maybe_unused]] history_type none{};
    const real zi = p_.position[i].z(), ri = p_.radius[i];
    for (std::size_t w = 0; w < wall_count; ++w) {
      const real dist = ws[w].side * (zi - ws[w].z);
      const real delta = ri - dist;
      history_type& h = [&]() -> history_type& {
        if constexpr (has_friction) return wall_hist_[w][i]; else return none;
      }();
      if (!(delta > 0)) {
        if constexpr (has_friction)
          if (wall_touch_[i] & (1u << w)) {
            h.setZero();
            wall_touch_[i] &= static_cast<std::uint8_t>(~(1u << w));
          }
        continue;
      }
      if constexpr (has_friction) wall_touch_[i] |= static_cast<std::uint8_t>(1u << w);
      if (dist < 0)
        throw simulation_error(fault::escaped, step, static_cast<std::int64_t>(i),
                               "centre at z = " + std::to_string(zi) + " m is beyond wall " + std::to_string(w) +
                                   " at z = " + std::to_string(ws[w].z) + " m");
      if (delta > s_.overlap_limit * ri) overlap_fault(static_cast<index_t>(i), delta, ri, "a wall", step);
      const contact_result c = wall_contact<law>(p_, static_cast<index_t>(i), delta, ws[w].side, ws[w].v,
                                                 wall_params_[p_.species[i]], h, s_.dt, s_.wall_lever_full_radius);
      ++contacts;
      p_.force[i] += c.force_i;
      if constexpr (has_friction) p_.rotation.torque[i] += c.torque_i;
    }
    return contacts;
  }

  particles_type p_;
  pair_table<params_type> pair_params_;
  std::vector<params_type> wall_params_;
  walls_type walls_;
  boundary_type boundary_;
  search_type search_;
  run_settings s_;
  std::int64_t n_ = 0;
  pair_list list_, old_list_;
  std::vector<history_type> pair_hist_, old_hist_;
  // "In contact at the last evaluation" flags, derived from the histories after a rebuild or
  // a restart (a flag only decides whether a zero history is written again: no numerical effect).
  std::vector<std::uint8_t> pair_touch_, wall_touch_;
  std::array<std::vector<history_type>, wall_count> wall_hist_;
  std::size_t pair_contacts_ = 0, wall_contacts_ = 0, builds_ = 0;
  phase_profile profile_;
  // Per-thread buffers of run(): contacts found, neighbour rows searched, first row searched.
  std::vector<std::vector<contact_record>> contact_buf_;
  std::vector<std::vector<index_t>> row_buf_;
  std::vector<std::size_t> row_first_;
  std::vector<index_t> row_count_;
};

} // namespace granular
