// Two torque sub-models in one law (docs/architecture.md, "Several torque sub-models"): a sphere
// on a floor that rolls and spins about the vertical at once, under rolling (Ai et al. 2011,
// type C) and twisting resistance together. Each acts as it would alone: the roll slows at
// (5/7) mu_r g (m a R + I a / R = -mu_r R m g), the spin at mu_t a m g / I (I = 2/5 m R^2,
// a = sqrt(R delta) the Hertz contact radius at rest). Non-zero exit: a failure.
#include <cmath>
#include <cstdio>
#include <vector>

#include <granular/granular.hpp>

#include "twisting_resistance.hpp"

using namespace granular;
using law = hertz_mindlin_rolling_twisting;

constexpr real R = 1e-3, g = 9.8, v0 = 0.1, w0 = 20, mu_r = 0.1, mu_t = 0.3; // SI

int main() {
  using floor_t = flat_walls<static_motion, 1>;
  material m;
  m.rolling_friction = mu_r; // type C's mu_r comes from the material
  const auto with_twisting = [](law::params p) {
    p.rolling.get<1>() = {.kappa = 0.5, .mu_t = mu_t, .damping_ratio = 0.3};
    return p;
  };
  const law::params wall = with_twisting(law::params::from(wall_coefficients(m, m, convention::physical)));
  const pair_table<law::params> pairs(1, [&](std::size_t, std::size_t) {
    return with_twisting(law::params::from(pair_coefficients(m, m, convention::physical)));
  });
  particle_store<true> p;
  p.add(vec3(0.01, 0.01, R), vec3(v0, 0, 0), R, m.density);
  const real delta = std::pow(p.mass[0] * g / (wall.normal.kn * std::sqrt(R)), 2.0 / 3.0); // Hertz at rest
  p.position[0].z() = R - delta;
  p.rotation.omega[0] = vec3(0, v0 / R, w0); // rolls in +x without slipping, spins about z
  periodic_xy box;
  box.length = vec3(0.02, 0.02, 1);
  run_settings rs;
  rs.dt = 2e-7;
  rs.gravity = vec3(0, 0, -g);
  simulation<scene<law, floor_t, periodic_xy, verlet_list>> sim(
      p, pairs, std::vector<law::params>{wall}, floor_t{{wall_plane{0.0, +1}}, static_motion{}}, box, verlet_list(1e-4), rs);

  sim.run(50000); // 10 ms: the contact settles and both springs reach their caps
  const real t1 = sim.time(), v1 = sim.particles().velocity[0].x(), w1 = sim.particles().rotation.omega[0].z();
  sim.run(250000);
  const real dt = sim.time() - t1;
  const real roll = (sim.particles().velocity[0].x() - v1) / dt;
  const real spin = (sim.particles().rotation.omega[0].z() - w1) / dt;
  const real roll_theory = -5.0 / 7.0 * mu_r * g;
  const real spin_theory = -mu_t * std::sqrt(R * delta) * g / (0.4 * R * R);
  std::printf("roll %.4f m/s^2 (theory %.4f), spin %.3f rad/s^2 (theory %.3f)\n", roll, roll_theory, spin, spin_theory);
  int failures = 0;
  const auto check = [&](bool ok, const char* what) {
    std::printf("%s: %s\n", ok ? "ok  " : "FAIL", what);
    failures += !ok;
  };
  check(std::abs(roll / roll_theory - 1) < 0.01, "rolling resistance: the roll slows at (5/7) mu_r g");
  check(std::abs(spin / spin_theory - 1) < 0.01, "twisting resistance: the spin slows at mu_t a m g / I");
  return failures == 0 ? 0 : 1;
}
