#pragma once
// Calibration: one collision of two spheres, or of a sphere with a static flat wall, run with
// the real simulation (velocity Verlet, the scene's contact kernels) and measured.
// A restitution that differs from the one entered is the most common surprise in DEM codes;
// this is how a user sees what a convention and time step really give.
#include <cmath>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

#include <granular/boundary/periodic.hpp>
#include <granular/contact/laws.hpp>
#include <granular/contact/pair_table.hpp>
#include <granular/neighbor/all_pairs.hpp>
#include <granular/simulation.hpp>
#include <granular/walls/flat_walls.hpp>

namespace granular {

struct collision_spec {
  real d1 = 1e-3;      ///< diameter of sphere 1 [m]
  real d2 = 1e-3;      ///< diameter of sphere 2 [m] (ignored with wall)
  bool wall = false;   ///< sphere 1 against a static floor
  real speed = 0.3;    ///< approach speed (relative, at the contact) [m/s]
  real angle = 0;      ///< impact angle from the normal [rad]; 0 = head-on
  material mat{};      ///< both spheres and the wall
  real dt = 3e-7;      ///< time step [s]
  convention conv = convention::physical;
  real gap_steps = 0.25; ///< initial surface gap in units of speed * dt
};

struct collision_result {
  real restitution = 0;            ///< -v_n'/v_n
  std::int64_t contact_steps = 0;  ///< force evaluations that saw an overlap
  real contact_time = 0;           ///< contact_steps * dt [s]
  real max_overlap = 0;            ///< [m]
  real max_force = 0;              ///< peak normal force [N]
  real tangential_restitution = 0; ///< v_t'/v_t at the contact point's centre (oblique only)
  real spin_after = 0;             ///< omega' of sphere 1 about the axis of its rolling [rad/s]
};

namespace detail {
inline void check_positive(const char* name, real v) {
  if (!(v > 0) || !std::isfinite(v))
    throw invalid_parameter(std::string(name) + " = " + std::to_string(v) + " must be a positive number");
}
} // namespace detail

inline collision_result measure_collision(const collision_spec& s) {
  using law = hertz_mindlin;
  detail::check_positive("d1", s.d1);
  if (!s.wall) detail::check_positive("d2", s.d2);
  detail::check_positive("v", s.speed);
  detail::check_positive("dt", s.dt);
  detail::check_positive("E", s.mat.youngs_modulus);
  detail::check_positive("rho", s.mat.density);
  if (!(s.mat.poisson_ratio > -1 && s.mat.poisson_ratio < 0.5))
    throw invalid_parameter("nu = " + std::to_string(s.mat.poisson_ratio) + " outside (-1, 0.5)");
  if (!(s.mat.restitution > 0 && s.mat.restitution <= 1))
    throw invalid_parameter("e = " + std::to_string(s.mat.restitution) + " outside (0, 1]");
  if (!(s.mat.friction >= 0)) throw invalid_parameter("mu = " + std::to_string(s.mat.friction) + " must be >= 0");
  if (!(std::abs(s.angle) < pi / 2)) throw invalid_parameter("angle must be in (-90, 90) degrees");

  const std::vector<material> species{s.mat};
  auto pairs = material_pair_table<law>(species, s.conv);
  auto walls_p = material_wall_table<law>(species, s.mat, s.conv);
  run_settings rs;
  rs.dt = s.dt;
  rs.gravity.setZero();
  rs.overlap_limit = 0.9;
  rs.wall_lever_full_radius = s.conv == convention::lammps_2021;

  const real vn = s.speed * std::cos(s.angle), vt = s.speed * std::sin(s.angle);
  const real r1 = 0.5 * s.d1, r2 = 0.5 * s.d2;
  // Start apart by gap_steps * v dt. With ~30 steps per contact the measured restitution
  // depends on where in a step the contact begins (about +-0.3% at dt = 3e-7 s for 1 mm
  // spheres): compare codes at the same initial gap.
  const real gap = s.gap_steps * s.speed * s.dt;

  collision_result out;
  auto track = [&](auto& sim, auto normal_force, auto overlap, auto normal_velocity,
                   auto tangential_velocity, auto spin) {
    const real v0 = normal_velocity(), t0 = tangential_velocity();
    bool touched = false;
    const std::int64_t max_steps = 50'000'000;
    for (std::int64_t k = 0; k < max_steps; ++k) {
      sim.step();
      const real d = overlap();
      if (d > 0) {
        touched = true;
        ++out.contact_steps;
        out.max_overlap = std::max(out.max_overlap, d);
        out.max_force = std::max(out.max_force, normal_force());
      } else if (touched) {
        break;
      }
    }
    if (!touched) throw std::runtime_error("measure_collision: the spheres never touched");
    out.restitution = -normal_velocity() / v0;
    out.contact_time = static_cast<real>(out.contact_steps) * s.dt;
    if (t0 != 0) out.tangential_restitution = tangential_velocity() / t0;
    out.spin_after = spin();
  };

  if (s.wall) {
    using sc = scene<law, flat_walls<static_motion, 1>, open_boundary, all_pairs>;
    particle_store<true> p;
    p.add(vec3(0, 0, r1 + gap), vec3(vt, 0, -vn), r1, s.mat.density);
    simulation<sc> sim(p, pairs, walls_p, flat_walls<static_motion, 1>{{wall_plane{0.0, +1}}, {}}, {},
                       {}, rs);
    const auto& q = sim.particles();
    track(
        sim, [&] { return q.force[0].z(); }, [&] { return r1 - q.position[0].z(); },
        [&] { return -q.velocity[0].z(); }, [&] { return q.velocity[0].x(); },
        [&] { return q.rotation.omega[0].y(); });
  } else {
    using sc = scene<law, no_walls, open_boundary, all_pairs>;
    particle_store<true> p;
    const real m1 = s.mat.density * 4.0 / 3.0 * pi * r1 * r1 * r1;
    const real m2 = s.mat.density * 4.0 / 3.0 * pi * r2 * r2 * r2;
    // Centre-of-mass frame: relative velocity (vn, vt) of sphere 1 with respect to 2.
    const vec3 vrel(vn, vt, 0);
    p.add(vec3(-(r1 + 0.5 * gap), 0, 0), vrel * m2 / (m1 + m2), r1, s.mat.density);
    p.add(vec3(r2 + 0.5 * gap, 0, 0), -vrel * m1 / (m1 + m2), r2, s.mat.density);
    simulation<sc> sim(p, pairs, {}, {}, {}, {}, rs);
    const auto& q = sim.particles();
    track(
        sim, [&] { return -q.force[0].x(); },
        [&] { return r1 + r2 - (q.position[1] - q.position[0]).norm(); },
        [&] { return q.velocity[0].x() - q.velocity[1].x(); },
        [&] { return q.velocity[0].y() - q.velocity[1].y(); },
        [&] { return q.rotation.omega[0].z(); });
  }
  return out;
}

} // namespace granular
