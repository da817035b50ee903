#pragma once
// Opt-in adapter so that any Boost.Odeint stepper can drive a small scene, for reference
// solutions at tight tolerance. The state is [x_0..x_{N-1}, v_0..v_{N-1}] (6N reals) and the
// right-hand side evaluates the same contact kernels as the simulation over all pairs, with
// the true velocities (no half-step lag).
//
// Only frictionless laws: a Coulomb-limited history spring is not a smooth ODE, and an
// adaptive stepper cannot integrate it at the tolerance a reference needs.
#include <cstddef>
#include <vector>

#include <granular/boundary/periodic.hpp>
#include <granular/contact/interaction.hpp>
#include <granular/contact/pair_table.hpp>
#include <granular/core/particles.hpp>
#include <granular/walls/flat_walls.hpp>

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
        walls_(walls), bnd_(bnd), g_(gravity) {}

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

  /// dx/dt = v, dv/dt = F(x, v, t)/m.
  void operator()(const state_type& s, state_type& dsdt, double t) {
    const std::size_t n = p_.size();
    load(s);
    typename Law::history_type none{};
    for (std::size_t i = 0; i < n; ++i) p_.force[i] = p_.mass[i] * g_;
    for (std::size_t i = 0; i < n; ++i)
      for (std::size_t j = i + 1; j < n; ++j) {
        vec3 d = p_.position[i] - p_.position[j];
        bnd_.minimum_image(d);
        const real r2 = d.squaredNorm(), rs = p_.radius[i] + p_.radius[j];
        if (!(r2 < rs * rs)) continue;
        const auto c = sphere_contact<Law>(p_, static_cast<index_t>(i), static_cast<index_t>(j), d, r2,
                                           pair_(p_.species[i], p_.species[j]), none, 0.0);
        p_.force[i] += c.force_i;
        p_.force[j] -= c.force_i;
      }
    if constexpr (Walls::count > 0)
      for (std::size_t w = 0; w < Walls::count; ++w)
        for (std::size_t i = 0; i < n; ++i) {
          const real delta = p_.radius[i] - walls_.side(w) * (p_.position[i].z() - walls_.height(w, t));
          if (!(delta > 0)) continue;
          p_.force[i] += wall_contact<Law>(p_, static_cast<index_t>(i), delta, walls_.side(w),
                                           walls_.velocity(w, t), wall_[p_.species[i]], none, 0.0)
                             .force_i;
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
};

} // namespace granular
