// The set-up evaluation (contact/force_call.hpp, docs/model.md "The set-up evaluation"): a
// simulation built with contacts already closed writes no history, gives each such contact
// the tangential force of its dashpot, capped at Coulomb (physical, as-printed) or zero above
// the cap (lammps-2021, LAMMPS's rule), and its first step adds one v_t dt to the history.
#include <catch2/catch.hpp>

#include <cmath>
#include <vector>

#include <granular/boundary/periodic.hpp>
#include <granular/contact/laws.hpp>
#include <granular/contact/pair_table.hpp>
#include <granular/neighbor/all_pairs.hpp>
#include <granular/neighbor/verlet_list.hpp>
#include <granular/scene.hpp>
#include <granular/simulation.hpp>
#include <granular/walls/flat_walls.hpp>

using namespace granular;

namespace {

using law = hertz_mindlin;
const material paper{3e9, 0.34, 0.7, 0.38, 1000};
constexpr real R = 0.5e-3, delta = 1e-6;

run_settings no_gravity(bool skip = false) {
  run_settings rs;
  rs.dt = 3e-7;
  rs.gravity.setZero();
  rs.skip_free_flight = skip;
  return rs;
}

/// The dashpot force -eta v_t of a fresh contact at rest in the normal direction, capped at
/// mu F_ne or, with `zero_above`, zero above the cap (Hertz + Tsuji + Mindlin, docs/model.md).
vec3 expected_tangential(const contact_coefficients& c, real R_eff, real m_eff, const vec3& vt, bool zero_above) {
  const real a = std::sqrt(R_eff * delta);
  const real fn = c.kn * a * delta;
  const real eta = c.alpha * std::sqrt(m_eff * c.kn * a);
  const vec3 f = -eta * vt;
  const real cap = c.friction * fn;
  if (f.norm() <= cap) return f;
  return zero_above ? vec3::Zero() : vec3(cap * f.normalized());
}

// Spheres 0 and 1 (radius R) overlap by delta along x and slide along y at relative speed u.
particle_store<true> sliding_pair(real u) {
  particle_store<true> p;
  p.add(vec3(0, 0, 0), vec3(0, 0.5 * u, 0), R, 1000);
  p.add(vec3(2 * R - delta, 0, 0), vec3(0, -0.5 * u, 0), R, 1000);
  return p;
}

// One sphere on a static floor, overlapping it by delta, sliding along x at u.
particle_store<true> sliding_on_floor(real u) {
  particle_store<true> p;
  p.add(vec3(1e-3, 1e-3, R - delta), vec3(u, 0, 0), R, 1000);
  return p;
}

using floor_walls = flat_walls<static_motion, 1>;
floor_walls a_floor() { return floor_walls{{wall_plane{0.0, +1}}, {}}; }

periodic_xy box_4mm() {
  periodic_xy b;
  b.length = vec3(4e-3, 4e-3, 0);
  return b;
}

} // namespace

TEST_CASE("set-up: a closed pair writes no history; its force is the (capped) dashpot", "[contact][setup]") {
  for (const convention conv : {convention::physical, convention::lammps_2021, convention::as_printed})
    for (const real u : {0.1, 2.0}) { // below and above the Coulomb limit (threshold ~0.6-0.8 m/s)
      const std::vector<material> mats{paper};
      simulation<scene<law, no_walls, open_boundary, all_pairs>> sim(sliding_pair(u), material_pair_table<law>(mats, conv), {}, {}, {},
                                                                     {}, no_gravity());
      INFO("convention " << to_string(conv) << ", u = " << u);
      REQUIRE(sim.pair_contacts() == 1);
      for (const auto& h : sim.pair_histories()) CHECK(h.isZero(0.0));
      const real m = sim.particles().mass[0];
      const vec3 want = expected_tangential(pair_coefficients(paper, paper, conv), 0.5 * R, 0.5 * m, vec3(0, u, 0),
                                            conv == convention::lammps_2021);
      const vec3 f = sim.particles().force[0];
      CHECK(f.y() == Approx(want.y()).margin(1e-12 * std::abs(f.x())));
      CHECK(f.z() == 0.0);
      if (u > 1 && conv == convention::lammps_2021) CHECK(f.y() == 0.0);
      if (u > 1 && conv != convention::lammps_2021) CHECK(std::abs(f.y()) == Approx(0.38 * std::abs(f.x())).epsilon(1e-12));
    }
}

TEST_CASE("set-up: a sphere on a wall writes no history; its force is the (capped) dashpot", "[contact][setup][wall]") {
  for (const convention conv : {convention::physical, convention::lammps_2021, convention::as_printed})
    for (const real u : {0.1, 2.0}) {
      const std::vector<material> mats{paper};
      simulation<scene<law, floor_walls, open_boundary, all_pairs>> sim(
          sliding_on_floor(u), material_pair_table<law>(mats, conv), material_wall_table<law>(mats, paper, conv), a_floor(), {}, {},
          no_gravity());
      INFO("convention " << to_string(conv) << ", u = " << u);
      REQUIRE(sim.wall_contacts() == 1);
      CHECK(sim.wall_histories()[0][0].isZero(0.0));
      const real m = sim.particles().mass[0];
      const vec3 want = expected_tangential(wall_coefficients(paper, paper, conv), R, m, vec3(u, 0, 0), conv == convention::lammps_2021);
      const vec3 f = sim.particles().force[0];
      CHECK(f.x() == Approx(want.x()).margin(1e-12 * std::abs(f.z())));
      CHECK(f.y() == 0.0);
    }
}

TEST_CASE("set-up: the first step adds one v_t dt to an empty history, on both engines", "[contact][setup][skip]") {
  // A sphere resting on the floor and sliding below the Coulomb limit: after step 1 its
  // history is v_t dt at the half-step velocities (v, w kicked by the set-up force and torque
  // over dt/2; docs/lammps-reference.md, time integration), not twice that.
  for (const convention conv : {convention::physical, convention::lammps_2021}) {
    const std::vector<material> mats{paper};
    auto make = [&](bool skip) {
      return simulation<scene<law, floor_walls, periodic_xy, verlet_list>>(
          sliding_on_floor(0.1), material_pair_table<law>(mats, conv), material_wall_table<law>(mats, paper, conv), a_floor(),
          box_4mm(), verlet_list(1e-4), no_gravity(skip));
    };
    auto step = make(false), skip = make(true);
    const auto& p = step.particles();
    const real h = 0.5 * step.dt();
    const vec3 v_half = p.velocity[0] + h * p.inv_mass[0] * p.force[0];
    const vec3 w_half = p.rotation.omega[0] + h * p.rotation.inv_inertia[0] * p.rotation.torque[0];
    const vec3 n(0, 0, 1);
    const vec3 vt = v_half - v_half.dot(n) * n - (R * w_half).cross(n);
    step.run(1);
    skip.run(1);
    INFO("convention " << to_string(conv));
    const vec3 xi = step.wall_histories()[0][0];
    CHECK(xi.x() == Approx(vt.x() * step.dt()).epsilon(1e-13));
    CHECK(skip.wall_histories()[0][0].x() == Approx(xi.x()).epsilon(1e-15));
    CHECK(skip.particles().velocity[0].x() == Approx(p.velocity[0].x()).epsilon(1e-15));
    CHECK(skip.particles().rotation.omega[0].y() == Approx(p.rotation.omega[0].y()).epsilon(1e-15));
  }
}
