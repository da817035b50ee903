#pragma once
// Particle storage: structure of arrays, one std::vector per field (Cabana/HOOMD layout).
// Rotational fields (angular velocity, torque, inverse inertia) exist only when the scene's
// contact law needs them: a frictionless scene carries no storage for them at all.
#include <cstddef>
#include <type_traits>
#include <vector>

#include <granular/core/types.hpp>

namespace granular {

/// Angular velocity, torque and 1/I for solid spheres (I = m d^2 / 10 = 2/5 m R^2).
struct rotational_fields {
  std::vector<vec3> omega;
  std::vector<vec3> torque;
  std::vector<real> inv_inertia;
};
/// Placeholder that occupies no storage in a scene without rotation.
struct no_rotational_fields {};

template <bool Rotation>
struct particle_store {
  static constexpr bool has_rotation = Rotation;

  std::vector<vec3> position;
  std::vector<vec3> velocity;
  std::vector<vec3> force;
  std::vector<real> radius;
  std::vector<real> mass;
  std::vector<real> inv_mass;
  std::vector<species_t> species;
  [[no_unique_address]] std::conditional_t<Rotation, rotational_fields, no_rotational_fields> rotation;

  std::size_t size() const { return position.size(); }

  /// f(field) for every per-particle array, always in this order (a checkpoint's layout).
  template <class F>
  void for_each_field(F&& f) { fields([&](auto, auto& field) { f(field); }, *this); }
  template <class F>
  void for_each_field(F&& f) const { fields([&](auto, const auto& field) { f(field); }, *this); }

  /// f(field of a, field of b) for every per-particle array of two stores, in the order of
  /// for_each_field (copying spheres between stores of one layout).
  template <class F, class A, class B>
  static void zip_fields(F&& f, A& a, B& b) {
    fields([&](auto, auto& x, auto& y) { f(x, y); }, a, b);
  }
  /// The same for the arrays that change as a sphere moves: position, velocity, force, and
  /// spin and torque with rotation (radius, mass, species and inertia stay).
  template <class F, class A, class B>
  static void zip_moving_fields(F&& f, A& a, B& b) {
    fields([&](auto moving, auto& x, auto& y) {
      if constexpr (decltype(moving)::value) f(x, y);
    }, a, b);
  }

  /// Append a solid sphere of given radius and density; returns its index.
  index_t add(const vec3& x, const vec3& v, real r, real density, species_t s = 0) {
    const real m = density * (4.0 / 3.0) * pi * r * r * r;
    position.push_back(x);
    velocity.push_back(v);
    force.push_back(vec3::Zero());
    radius.push_back(r);
    mass.push_back(m);
    inv_mass.push_back(1.0 / m);
    species.push_back(s);
    if constexpr (Rotation) {
      rotation.omega.push_back(vec3::Zero());
      rotation.torque.push_back(vec3::Zero());
      rotation.inv_inertia.push_back(1.0 / (0.4 * m * r * r));
    }
    return static_cast<index_t>(position.size() - 1);
  }

  /// Bytes held by the per-particle arrays (capacity, not size).
  std::size_t memory_bytes() const {
    std::size_t b = 0;
    for_each_field([&](const auto& field) { b += field.capacity() * sizeof(typename std::decay_t<decltype(field)>::value_type); });
    return b;
  }

private:
  /// The one list of the fields: f(moving, field of each store...), where moving is
  /// std::true_type for the arrays that change as a sphere moves.
  template <class F, class... Stores>
  static void fields(F&& f, Stores&... s) {
    using moves = std::true_type;
    using stays = std::false_type;
    f(moves{}, s.position...); f(moves{}, s.velocity...); f(moves{}, s.force...);
    f(stays{}, s.radius...); f(stays{}, s.mass...); f(stays{}, s.inv_mass...); f(stays{}, s.species...);
    if constexpr (Rotation) {
      f(moves{}, s.rotation.omega...); f(moves{}, s.rotation.torque...); f(stays{}, s.rotation.inv_inertia...);
    }
  }
};

/// Raw pointers into a particle_store for hot loops: x, v, f, (w, t) are 3N contiguous reals.
/// Valid until the store is resized.
template <bool Rotation>
struct particle_view {
  static constexpr bool has_rotation = Rotation;
  real* __restrict x = nullptr;
  real* __restrict v = nullptr;
  real* __restrict f = nullptr;
  const real* __restrict m = nullptr;
  const real* __restrict inv_m = nullptr;
  const real* __restrict r = nullptr;
  real* __restrict w = nullptr;
  real* __restrict t = nullptr;
  const real* __restrict inv_i = nullptr;
};

} // namespace granular
