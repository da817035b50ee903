#pragma once
// Which scenes may skip free flight, decided from their policies at compile time. The skip
// engine (integrate/skip_engine.hpp) lets a sphere that touches nothing sleep on its
// parabola and wakes it at its predicted first contact, so it exists for a scene only when
//   - its stepper moves a free sphere on the exact parabola (ExactFreeFlightStepper),
//   - its walls can predict a flight's first contact (FlightBoundedWalls: for flat_walls, a
//     motion with its flight bounds, FlightBoundedMotion),
//   - its law and its extra forces act only in contact (ContactOnlyForce; a scene with pair
//     forces, which reach beyond contact, fails PairForcesOnlyInContact), and the law keeps
//     touch flags, which say when a contact ended (ContactEndsTracked: a law with friction),
//   - its search has a skin and tracks the displacements (SkinSearch, core/concepts.hpp:
//     verlet_list).
// A scene that fails any of them runs on the step engine; asking it to skip is refused with a
// message that names the policy (skip_refusal).
#include <concepts>
#include <string>
#include <type_traits>

#include <granular/core/body_forces.hpp>
#include <granular/core/concepts.hpp>
#include <granular/core/pair_forces.hpp>
#include <granular/core/type_name.hpp>
#include <granular/core/types.hpp>
#include <granular/integrate/free_flight.hpp>

namespace granular {

/// A law that keeps per-contact touch flags (laws with friction do), so that the loop knows
/// when a sphere's last contact ended.
template <class L>
concept ContactEndsTracked = bool(L::has_friction);

/// A scene whose free flights may be skipped (see the top of this file).
template <class Scene>
concept SkipEligibleScene = ExactFreeFlightStepper<typename Scene::integrator> && FlightBoundedWalls<typename Scene::walls> &&
                            ContactOnlyForce<typename Scene::law> && forces_of_t<Scene>::contact_only &&
                            PairForcesOnlyInContact<pair_forces_of_t<Scene>> &&
                            ContactEndsTracked<typename Scene::law> &&
                            SkinSearch<typename Scene::search>;

namespace detail {
template <class W>
struct wall_motion_of {
  using type = void;
};
template <class W>
  requires requires { typename W::motion_type; }
struct wall_motion_of<W> {
  using type = typename W::motion_type;
};

/// Why the walls cannot be skipped over: their motion lacks its bounds, or the set its search.
template <class W>
std::string walls_refusal() {
  using M = typename wall_motion_of<W>::type;
  if constexpr (!std::is_void_v<M> && !FlightBoundedMotion<M>)
    return "its wall motion " + std::string(type_name<M>()) +
           " states no flight bounds (FlightBoundedMotion: envelope(), max_speed(), max_acceleration())";
  else
    return "its wall set " + std::string(type_name<W>()) +
           " has no first_wall_contact_step for a free flight (FlightBoundedWalls)";
}
} // namespace detail

/// Empty when the scene may skip free flight; else the first policy that prevents it, named by
/// its type and the concept it fails.
template <class Scene>
std::string skip_refusal() {
  using L = typename Scene::law;
  using I = typename Scene::integrator;
  using S = typename Scene::search;
  if constexpr (!ExactFreeFlightStepper<I>)
    return "its stepper " + std::string(type_name<I>()) +
           " does not declare that a free sphere moves on the exact parabola (ExactFreeFlightStepper: "
           "static constexpr bool exact_free_flight = true)";
  else if constexpr (!FlightBoundedWalls<typename Scene::walls>)
    return detail::walls_refusal<typename Scene::walls>();
  else if constexpr (!ContactOnlyForce<L>)
    return "its law " + std::string(type_name<L>()) +
           " acts beyond contact or on a free sphere (ContactOnlyForce: a force that acts only in contact)";
  else if constexpr (!forces_of_t<Scene>::contact_only)
    return "its force " +
           std::string(type_name<typename detail::first_free_motion_force_of<forces_of_t<Scene>>::type>()) +
           " acts beyond contact or on a free sphere (ContactOnlyForce: a force that acts only in contact)";
  else if constexpr (!PairForcesOnlyInContact<pair_forces_of_t<Scene>>)
    return "its pair force " + pair_force_names<pair_forces_of_t<Scene>>() + " acts beyond contact (reach " +
           length_text(pair_forces_of_t<Scene>::reach) +
           "; ContactOnlyForce: a force that acts only in contact, PairForcesOnlyInContact)";
  else if constexpr (!ContactEndsTracked<L>)
    return "its law " + std::string(type_name<L>()) +
           " keeps no touch flags to tell when a contact ended (ContactEndsTracked: a law with friction)";
  else if constexpr (!SkinSearch<S>)
    return "its search " + std::string(type_name<S>()) + " has no skin (SkinSearch: a search like verlet_list)";
  else
    return {};
}

} // namespace granular
