// Rolling resistance (Ai, Chen, Rotter & Ooi 2011, Powder Technol. 206, 269) composed with
// the paper's law: a sphere rolling without slipping on a flat wall decelerates at
// a = -(5/7) mu_r g (rigid-body theory: m a R + I a / R = -mu_r R m g, I = 2/5 m R^2), with
// the constant torque of type A and, once fully mobilised, the spring of type C; type C then
// holds the stopped sphere at rest. Pair torques from the hook are equal and opposite.
#include <catch2/catch.hpp>

#include <cmath>
#include <vector>

#include <granular/boundary/periodic.hpp>
#include <granular/contact/interaction.hpp>
#include <granular/contact/laws.hpp>
#include <granular/contact/pair_table.hpp>
#include <granular/neighbor/verlet_list.hpp>
#include <granular/scene.hpp>
#include <granular/simulation.hpp>
#include <granular/walls/flat_walls.hpp>

#include "spinning_pair.hpp"

using namespace granular;

namespace {

constexpr real R = 1e-3, g = 9.8, mu_r = 0.1, v0 = 0.2;

/// One sphere on a floor at its resting height, rolling in +x without slipping.
template <class Law>
auto rolling_sphere() {
  using floor_t = flat_walls<static_motion, 1>;
  using sim_t = simulation<scene<Law, floor_t, periodic_xy, verlet_list>>;
  material m;
  m.rolling_friction = mu_r;
  const std::vector<material> mats{m};
  const auto walls = material_wall_table<Law>(mats, m, convention::physical);
  // Hertz resting overlap: m g = kn sqrt(R) delta^(3/2).
  particle_store<true> p;
  const index_t i = p.add(vec3(0.01, 0.01, R), vec3(v0, 0, 0), R, m.density);
  const real delta = std::pow(p.mass[i] * g / (walls[0].normal.kn * std::sqrt(R)), 2.0 / 3.0);
  p.position[i].z() = R - delta;
  p.rotation.omega[i] = vec3(0, v0 / R, 0); // v + w x (-R z) = 0
  periodic_xy box;
  box.length = vec3(0.02, 0.02, 1);
  run_settings rs;
  rs.dt = 2e-7;
  rs.gravity = vec3(0, 0, -g);
  return sim_t(p, material_pair_table<Law>(mats, convention::physical), walls,
               floor_t{{wall_plane{0.0, +1}}, static_motion{}}, box, verlet_list(1e-4), rs);
}

/// Deceleration from the velocity at two times, after the first 0.01 s (contact settled).
template <class Sim>
real deceleration(Sim& s) {
  s.run(50000);
  const real t1 = s.time(), v1 = s.particles().velocity[0].x();
  s.run(500000);
  return (s.particles().velocity[0].x() - v1) / (s.time() - t1);
}

} // namespace

TEST_CASE("type A: a sphere rolling on a wall decelerates at (5/7) mu_r g", "[contact][rolling]") {
  auto s = rolling_sphere<hertz_mindlin_rolling_a>();
  const real a = deceleration(s);
  INFO("a = " << a << " m/s^2, theory " << -5.0 / 7.0 * mu_r * g);
  CHECK(a == Approx(-5.0 / 7.0 * mu_r * g).epsilon(0.01));
  // Still rolling without slipping: v = w R.
  CHECK(s.particles().velocity[0].x() == Approx(s.particles().rotation.omega[0].y() * R).epsilon(1e-3));
}

TEST_CASE("type C: the same deceleration once mobilised, and the sphere stays at rest", "[contact][rolling]") {
  auto s = rolling_sphere<hertz_mindlin_rolling_c>();
  const real a = deceleration(s);
  CHECK(a == Approx(-5.0 / 7.0 * mu_r * g).epsilon(0.01));
  // v0 / a = 0.29 s to stop: run past it, then it must not move any more.
  s.run(1200000);
  const real x1 = s.particles().position[0].x();
  s.run(250000);
  INFO("v = " << s.particles().velocity[0].x() << " w = " << s.particles().rotation.omega[0].y());
  CHECK(std::abs(s.particles().position[0].x() - x1) < 1e-8);
  CHECK(std::abs(s.particles().velocity[0].x()) < 1e-5);
}

TEST_CASE("the paper's law without rolling is unchanged by the hook", "[contact][rolling]") {
  auto s = rolling_sphere<hertz_mindlin>();
  const real a = deceleration(s);
  CHECK(std::abs(a) < 1e-3); // no rolling resistance: rolls on
}

TEST_CASE("pair torques of the hook are equal and opposite, in the tangent plane, of size mu_r R_eff F_n",
          "[contact][rolling]") {
  const particle_store<true> p = spinning_pair();
  const real Ri = p.radius[0], Rj = p.radius[1];
  material m;
  m.rolling_friction = 0.2;
  const vec3 d = p.position[0] - p.position[1];
  const auto with = [&]<class Law>() {
    const auto prm = Law::params::from(pair_coefficients(m, m, convention::physical));
    typename Law::history_type h = zero_history<typename Law::history_type>();
    return sphere_contact<Law>(p, 0, 1, d, d.squaredNorm(), prm, h, 1e-7);
  };
  const contact_result plain = with.template operator()<hertz_mindlin>();
  const contact_result rolling = with.template operator()<hertz_mindlin_rolling_a>();
  const vec3 mi = rolling.torque_i - plain.torque_i, mj = rolling.torque_j - plain.torque_j;
  const vec3 n = d.normalized();
  const real fn = rolling.force_i.dot(n); // the normal force (the hook leaves forces unchanged: checked below)
  CHECK((rolling.force_i - plain.force_i).norm() == Approx(0.0).margin(1e-15));
  CHECK((mi + mj).norm() <= 1e-12 * mi.norm());
  CHECK(std::abs(mi.dot(n)) <= 1e-12 * mi.norm());
  CHECK(mi.norm() == Approx(0.2 * (Ri * Rj / (Ri + Rj)) * fn).epsilon(1e-9));
  // It opposes the relative rolling: M . (w_i - w_j) < 0.
  CHECK(mi.dot(p.rotation.omega[0] - p.rotation.omega[1]) < 0);
}
