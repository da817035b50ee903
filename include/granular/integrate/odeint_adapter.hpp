#pragma once
// Opt-in adapter so that any Boost.Odeint stepper can drive a small scene, for reference
// solutions at tight tolerance. The state is [x_0..x_{N-1}, v_0..v_{N-1}] (6N reals) and the
// right-hand side runs the simulation's own pair and wall passes (over an all-pairs list),
// with the true velocities (no half-step lag).
//
// Only frictionless laws: a Coulomb-limited history spring is not a smooth ODE, and an
// adaptive stepper cannot integrate it at the tolerance a reference needs.
#include <cstddef>
#include <limits>
#include <vector>

#include <granular/boundary/periodic.hpp>
#include <granular/contact/pair_pass.hpp>
#include <granular/contact/pair_table.hpp>
#include <granular/core/particles.hpp>
#include <granular/core/work_sharing.hpp>
#include <granular/neighbor/all_pairs.hpp>
#include <granular/neighbor/neighbor_list.hpp>
#include <granular/walls/flat_walls.hpp>
#include <granular/walls/wall_pass.hpp>

namespace granular {

template <ContactLaw Law, class Walls = no_walls, Boundary Bnd = open_boundary>
class odeint_system {
  static_assert(!Law::has_friction,
                "granular::odeint_system: only frictionless contact laws form a smooth ODE");

public:
  using state_type = std::vector<double>;
  using particles_type = particle_store<false>;

  odeint_system(particles_type p, pair_table<typename Law::params> pair_params,
                std::vector<typename Law::params> wall_params = {}, Walls walls = {}, Bnd bnd = {},
                vec3 gravity = vec3::Zero())
      : p_(std::move(p)), pair_(std::move(pair_params)), wall_(std::move(wall_params)),
        walls_(walls), bnd_(bnd), g_(gravity) {
    list_.rebuild(team<false>{}, p_, bnd_, contacts_);
    pairs_.reserve_threads(1);
    wall_pass_.resize(p_.size());
  }

  /// The initial state from the particle store.
  state_type initial_state() const {
    const std::size_t n = p_.size();
    state_type s(6 * n);
    for (std::size_t i = 0; i < n; ++i)
      for (int a = 0; a < 3; ++a) {
        s[3 * i + a] = p_.position[i][a];
        s[3 * (n + i) + a] = p_.velocity[i][a];
      }
    return s;
  }

  /// dx/dt = v, dv/dt = F(x, v, t)/m. A sphere beyond a wall in a trial state is an error
  /// (the wall pass's sentinel); overlaps are not limited (an adaptive step may try deep ones).
  void operator()(const state_type& s, state_type& dsdt, double t) {
    const std::size_t n = p_.size();
    load(s);
    for (std::size_t i = 0; i < n; ++i) p_.force[i] = p_.mass[i] * g_;
    pairs_.run(team<false>{}, p_, pair_, bnd_, list_.pairs(), contacts_, 0.0);
    if constexpr (Walls::count > 0) {
      const wall_settings ws{0.0, std::numeric_limits<real>::infinity(), false};
      const wall_tally w = wall_pass_.run(team<false>{}, p_, wall_, wall_pass_.state(walls_, t), ws, 0);
      if (w.fault) w.fault.raise();
    }
    dsdt.resize(6 * n);
    for (std::size_t i = 0; i < n; ++i)
      for (int a = 0; a < 3; ++a) {
        dsdt[3 * i + a] = s[3 * (n + i) + a];
        dsdt[3 * (n + i) + a] = p_.force[i][a] * p_.inv_mass[i];
      }
  }

  const particles_type& particles() const { return p_; }

  /// Overlap of pair (i, j) in state s (negative when apart), for event location.
  real overlap(const state_type& s, std::size_t i, std::size_t j) const {
    vec3 d;
    for (int a = 0; a < 3; ++a) d[a] = s[3 * i + a] - s[3 * j + a];
    bnd_.minimum_image(d);
    return p_.radius[i] + p_.radius[j] - d.norm();
  }

private:
  void load(const state_type& s) {
    const std::size_t n = p_.size();
    for (std::size_t i = 0; i < n; ++i)
      for (int a = 0; a < 3; ++a) {
        p_.position[i][a] = s[3 * i + a];
        p_.velocity[i][a] = s[3 * (n + i) + a];
      }
  }

  particles_type p_;
  pair_table<typename Law::params> pair_;
  std::vector<typename Law::params> wall_;
  Walls walls_;
  Bnd bnd_;
  vec3 g_;
  neighbor_list<all_pairs, typename Law::history_type> list_;
  pair_contact_store<typename Law::history_type> contacts_; ///< empty: a frictionless law keeps no history
  pair_pass<Law> pairs_;
  wall_pass<Law, Walls> wall_pass_;
};

} // namespace granular
