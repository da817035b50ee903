#pragma once
// The named requirements of every policy. A policy that lacks what its concept asks for is
// rejected at the point of use with the concept's name in the diagnostic
// (tests/compile_fail/ checks this).
#include <concepts>
#include <cstddef>

#include <granular/contact/contact_kinematics.hpp>
#include <granular/core/types.hpp>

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

/// Tangential part: a history type (empty for none) and, when it has history, a force.
template <class T>
concept TangentialModel =
    std::default_initializable<typename T::history_type> && requires { typename T::params; } &&
    requires { { T::has_history } -> std::convertible_to<bool>; } &&
    (!T::has_history ||
     requires(const typename T::params& p, const contact_kinematics& c, const normal_response& nr,
              real eta, real fn, typename T::history_type& h, real dt) {
       { T::force(p, c, nr, eta, fn, h, dt) } -> std::same_as<vec3>;
     });

/// A complete contact law, as the force loop uses it.
template <class L>
concept ContactLaw =
    requires { typename L::params; typename L::history_type; { L::has_friction } -> std::convertible_to<bool>; } &&
    requires(const typename L::params& p, const contact_kinematics& c, typename L::history_type& h, real dt) {
      { L::force(p, c, h, dt) } -> std::same_as<contact_force>;
    };

/// Motion of a wall along its normal: displacement and velocity at time t.
template <class M>
concept WallMotion = requires(const M& m, real t) {
  { m.displacement(t) } -> std::convertible_to<real>;
  { m.velocity(t) } -> std::convertible_to<real>;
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

} // namespace granular
