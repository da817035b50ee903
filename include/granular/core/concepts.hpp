#pragma once
// The named requirements of every policy. A policy that lacks what its concept asks for is
// rejected at the point of use with the concept's name in the diagnostic
// (tests/compile_fail/ checks this).
#include <concepts>
#include <cstddef>
#include <cstdint>
#include <type_traits>

#include <vector>

#include <granular/contact/contact_kinematics.hpp>
#include <granular/core/types.hpp>
#include <granular/io/binary_archive.hpp>
#include <granular/neighbor/pair_list.hpp>
#include <granular/walls/motion.hpp>

namespace granular {

/// Elastic normal part: `evaluate(params, delta, R_eff) -> normal_response`.
template <class N>
concept NormalModel = requires(const typename N::params& p, real delta, real R_eff) {
  { N::evaluate(p, delta, R_eff) } -> std::same_as<normal_response>;
};

/// Normal damping: `coefficient(params, m_eff, stiffness) -> eta_n`.
template <class D>
concept DampingModel = requires(const typename D::params& p, real m_eff, real k) {
  { D::coefficient(p, m_eff, k) } -> std::convertible_to<real>;
};

/// What every optional sub-model has: parameters and a per-contact history type (empty for none).
template <class M>
concept SubModel = std::default_initializable<typename M::history_type> && requires { typename M::params; };

/// Tangential part: a history type (empty for none) and, when it has history, a force.
template <class T>
concept TangentialModel =
    SubModel<T> && requires { { T::has_history } -> std::convertible_to<bool>; } &&
    (!T::has_history ||
     requires(const typename T::params& p, const contact_kinematics& c, const normal_response& nr,
              real eta, real fn, typename T::history_type& h, real dt) {
       { T::force(p, c, nr, eta, fn, h, dt) } -> std::same_as<vec3>;
     });

/// Rolling resistance sub-model: a history type (empty for none) and, when `has_torque`, a
/// torque on i (on j the opposite) from the kinematics, the elastic normal response and the
/// contact force.
template <class R>
concept RollingModel =
    SubModel<R> && requires { { R::has_torque } -> std::convertible_to<bool>; } &&
    (!R::has_torque ||
     requires(const typename R::params& p, const contact_kinematics& c, const normal_response& nr,
              const contact_force& f, typename R::history_type& h, real dt) {
       { R::torque(p, c, nr, f, h, dt) } -> std::same_as<vec3>;
     });

/// The optional torque hook of a law, for laws that declare `has_contact_torque = true`:
/// `torque(params, kinematics, force, history, dt) -> vec3`, the torque on i beyond the lever
/// arm times the tangential force (on j the opposite; a wall takes no torque). Such a law sees
/// the spins and inertias (contact_kinematics::w_rel, I_roll, inv_I_i, inv_I_j, twist_inertia()),
/// so it needs the rotational fields: it must have friction.
template <class L>
concept ContactTorque =
    bool(L::has_friction) &&
    requires(const typename L::params& p, const contact_kinematics& c, const contact_force& f,
             typename L::history_type& h, real dt) {
      { L::torque(p, c, f, h, dt) } -> std::same_as<vec3>;
    };

/// True when a law declares the torque hook.
template <class L>
inline constexpr bool declares_contact_torque = requires { requires bool(L::has_contact_torque); };

/// A law either does not declare the torque hook, or provides it as ContactTorque asks.
template <class L>
concept ContactTorqueIfDeclared = !declares_contact_torque<L> || ContactTorque<L>;

/// What a force declares about its reach, each as a constant bool (undeclared: false):
/// `acts_beyond_contact` (it acts between spheres that do not touch, as a cohesive law) and
/// `changes_free_motion` (it acts on a sphere that touches nothing, as drag or a field). A
/// declaration that is not a constant expression is rejected: read as "undeclared", it would
/// let the skip engine put to sleep a sphere that the force still moves.
template <class F>
concept DeclaresReach =
    (!requires { F::acts_beyond_contact; } || requires { typename std::bool_constant<bool(F::acts_beyond_contact)>; }) &&
    (!requires { F::changes_free_motion; } || requires { typename std::bool_constant<bool(F::changes_free_motion)>; });

/// A force that acts only between touching bodies (a contact law that declares neither flag):
/// a sphere that touches nothing feels gravity alone, so the skip engine may let it fly.
template <class F>
concept ContactOnlyForce = DeclaresReach<F> && !requires { requires bool(F::acts_beyond_contact); } &&
                           !requires { requires bool(F::changes_free_motion); };

/// A complete contact law, as the force loop uses it. A law that declares the optional torque
/// hook must provide it with the right signature (ContactTorque), or it is rejected; so is a
/// law whose reach is misdeclared (DeclaresReach).
template <class L>
concept ContactLaw =
    requires { typename L::params; typename L::history_type; { L::has_friction } -> std::convertible_to<bool>; } &&
    requires(const typename L::params& p, const contact_kinematics& c, typename L::history_type& h, real dt) {
      { L::force(p, c, h, dt) } -> std::same_as<contact_force>;
    } && ContactTorqueIfDeclared<L> && DeclaresReach<L>;

/// Motion of a wall along its normal: displacement and velocity at time t.
template <class M>
concept WallMotion = requires(const M& m, real t) {
  { m.displacement(t) } -> std::convertible_to<real>;
  { m.velocity(t) } -> std::convertible_to<real>;
};

/// A wall motion that states its flight bounds: `envelope()`, the range of its displacement over
/// all time; `max_speed()` and `max_acceleration()`, upper bounds of |z_w'| and |z_w''|. The skip
/// engine's wall search needs them (integrate/free_flight.hpp); a motion without them runs on
/// the step engine.
template <class M>
concept FlightBoundedMotion = WallMotion<M> && requires(const M& m) {
  { m.envelope() } -> std::same_as<displacement_range>;
  { m.max_speed() } -> std::convertible_to<real>;
  { m.max_acceleration() } -> std::convertible_to<real>;
};

/// A set of flat walls normal to z; `count` is a compile-time constant (0: no wall code).
template <class W>
concept WallSet = requires { { W::count } -> std::convertible_to<std::size_t>; } &&
                  (W::count == 0 || requires(const W& w, std::size_t k, real t) {
                    { w.height(k, t) } -> std::convertible_to<real>;
                    { w.velocity(k, t) } -> std::convertible_to<real>;
                    { w.side(k) } -> std::convertible_to<int>;
                  });

/// Boundary conditions: minimum image of a separation and wrapping of a position.
template <class B>
concept Boundary = requires(const B& b, vec3& d) {
  { B::periodic_mask } -> std::convertible_to<unsigned>;
  b.minimum_image(d);
  b.wrap(d);
};

/// A neighbour search for particles P in boundary B. It builds a half list (pairs i < j,
/// rows sorted), says from the largest squared displacement since the last build whether the
/// list must be rebuilt, and saves and restores what it needs to rebuild at the same step
/// after a restart. With `tracks_displacement` the simulation measures the displacements in
/// its own per-sphere pass, from `reference_data()` (3N reals: the positions at the build).
template <class S, class P, class B>
concept NeighborSearch =
    std::copy_constructible<S> &&
    requires(S& s, const S& cs, const P& p, const B& b, pair_list& out, real max_d2, binary_writer& w,
             binary_reader& r) {
      s.build(p, b, out);
      { cs.needs_rebuild(p, max_d2) } -> std::convertible_to<bool>;
      { S::tracks_displacement } -> std::convertible_to<bool>;
      cs.save_state(w);
      s.load_state(r);
    } &&
    (!S::tracks_displacement || requires(const S& cs) { { cs.reference_data() } -> std::convertible_to<const real*>; });

/// A search whose rows can be built in parallel: prepare() once (serial: grids, references),
/// then search_row() for every sphere independently (appends the sorted partners j > i).
template <class S, class P, class B>
concept ParallelNeighborSearch =
    NeighborSearch<S, P, B> && requires(S& s, const S& cs, const P& p, const B& b, std::size_t i, std::vector<index_t>& row) {
      s.prepare(p, b);
      cs.search_row(p, b, i, row);
    };

/// A search with a skin whose spheres' displacements the loop tracks: the step engine rebuilds when
/// a sphere has moved half the skin (less a pair force's reach), the skip engine refreshes that
/// sphere's row.
template <class S>
concept SkinSearch = bool(S::tracks_displacement) && requires(const S& s) {
  { s.skin } -> std::convertible_to<real>;
};

/// A stepper's declaration of exact free flight (below), when it makes one, is a constant bool.
template <class I>
concept DeclaresFreeFlight =
    !requires { I::exact_free_flight; } || requires { typename std::bool_constant<bool(I::exact_free_flight)>; };

/// A stepper's stage hooks, called per sphere on a raw particle view V by the step sequencer:
/// begin_step(v, i, h, dt) before the forces (velocity Verlet: half kick and drift) and
/// end_step(v, i, h) after them (the closing half kick), with h = dt/2.
template <class I, class V>
concept Stepper = requires(V& v, std::size_t i, real h, real dt) {
  I::begin_step(v, i, h, dt);
  I::end_step(v, i, h);
} && DeclaresFreeFlight<I>;

/// A stepper that declares `static constexpr bool exact_free_flight = true`: a sphere under the
/// constant force m g alone moves on the exact parabola x0 + v0 t + g t^2 / 2, to rounding (so
/// the skip engine may write its state from the parabola). Velocity Verlet does: its half kicks
/// sum to v0 + n dt g and each drift is the exact Taylor step of a quadratic.
template <class I>
concept ExactFreeFlightStepper = requires { requires bool(I::exact_free_flight); };

/// A stepping engine of a state St (simulation_state.hpp): it advances the state n steps
/// (`run(state, n)`), shows its pair contacts (`for_each_contact(state, f)`: f(i, j, history)
/// once for each pair touching at the last force evaluation, i < j), saves and loads what it
/// keeps beyond the state (`save(archive, state)`, `load(archive, state)`: the ids it holds in
/// the state's contact store are its own), and tells the bytes it holds. The step engine and the skip engine
/// (integrate/step_engine.hpp, integrate/skip_engine.hpp) are its models.
template <class E, class St>
concept SteppingEngine =
    requires(E& e, const E& ce, St& st, const St& cst, std::int64_t n, binary_writer& w, binary_reader& r,
             void (*f)(index_t, index_t, const typename St::history_type&)) {
      e.run(st, n);
      ce.for_each_contact(cst, f);
      ce.save(w, cst);
      e.load(r, st);
      { ce.memory_bytes() } -> std::convertible_to<std::size_t>;
    };

} // namespace granular
