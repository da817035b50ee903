#pragma once
// The extra forces of a scene, as a compile-time list: scene<..., body_forces<F...>>. Each
// force adds to one sphere at a time, after the contacts of the step (with the half-step
// velocities, as damping), in the listed order, on the thread that owns the sphere:
//   void add(Particles& p, std::size_t i, real t) const   // adds to p.force[i] (p.rotation.torque[i])
// where i is a slot of the store p it is given, not an id: on the skip engine p is the engine's
// compact store of the awake spheres (integrate/awake_block.hpp), so a force reads whatever it
// needs of the sphere through p, never from arrays of its own indexed by i;
// and declares what it does beyond contact (DeclaresReach, core/concepts.hpp): a force on a
// sphere that touches nothing (drag, a field) declares `changes_free_motion = true`, and the
// scene then runs on the step engine only (integrate/skip_eligibility.hpp). Its parameters are
// the force object's members: the simulation holds one of each (simulation::forces()).
#include <cstddef>
#include <tuple>
#include <type_traits>

#include <granular/core/concepts.hpp>
#include <granular/core/types.hpp>

namespace granular {

/// A force on each sphere alone, for particles P (see the top of this file).
template <class F, class P>
concept BodyForce = DeclaresReach<F> && std::copy_constructible<F> && std::default_initializable<F> &&
                    requires(const F& f, P& p, std::size_t i, real t) { f.add(p, i, t); };

/// The list of a scene's extra forces (empty: nothing is compiled).
template <class... F>
struct body_forces {
  using tuple_type = std::tuple<F...>;
  static constexpr std::size_t count = sizeof...(F);
  /// Every force of the list acts only in contact (none changes a free sphere's motion).
  static constexpr bool contact_only = (ContactOnlyForce<F> && ...);
};

namespace detail {
template <class L, class P>
struct body_force_list : std::false_type {};
template <class... F, class P>
struct body_force_list<body_forces<F...>, P> : std::bool_constant<(BodyForce<F, P> && ...)> {};
} // namespace detail

/// A body_forces<F...> list whose every force is a BodyForce for particles P.
template <class L, class P>
concept BodyForceList = detail::body_force_list<L, P>::value;

namespace detail {
/// Member<Scene> when the scene type names it, else Default (a scene type of one's own may
/// name no force list).
template <class Scene, class Default, template <class> class Member>
struct member_or {
  using type = Default;
};
template <class Scene, class Default, template <class> class Member>
  requires requires { typename Member<Scene>; }
struct member_or<Scene, Default, Member> {
  using type = Member<Scene>;
};
template <class Scene>
using forces_member = typename Scene::forces;
} // namespace detail

/// A scene's force list: Scene::forces, or none for a scene type that names none.
template <class Scene>
using forces_of_t = typename detail::member_or<Scene, body_forces<>, detail::forces_member>::type;

namespace detail {
/// The first force of the list that is not ContactOnlyForce (void when none).
template <class... F>
struct first_free_motion_force {
  using type = void;
};
template <class F, class... R>
struct first_free_motion_force<F, R...> {
  using type = std::conditional_t<ContactOnlyForce<F>, typename first_free_motion_force<R...>::type, F>;
};
template <class List>
struct first_free_motion_force_of;
template <class... F>
struct first_free_motion_force_of<body_forces<F...>> {
  using type = typename first_free_motion_force<F...>::type;
};
} // namespace detail

} // namespace granular
