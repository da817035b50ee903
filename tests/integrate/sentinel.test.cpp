// Numerical sentinels: a broken run stops with a granular::simulation_error that names what
// happened (fault kind), when (step) and to whom (particle), instead of writing garbage.
#include <catch2/catch.hpp>

#include <cmath>
#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include <granular/boundary/periodic.hpp>
#include <granular/contact/laws.hpp>
#include <granular/contact/pair_table.hpp>
#include <granular/core/errors.hpp>
#include <granular/neighbor/all_pairs.hpp>
#include <granular/neighbor/verlet_list.hpp>
#include <granular/scene.hpp>
#include <granular/simulation.hpp>
#include <granular/walls/flat_walls.hpp>

using namespace granular;

namespace {

using law = hertz_mindlin;
constexpr real H = 3.5e-3;  // slab height
constexpr real L = 10e-3;   // periodic side
constexpr real r = 5e-4;    // 1 mm spheres

template <class Search>
using slab_scene = scene<law, slab_walls<static_motion>, periodic_xy, Search>;

/// Six spheres far apart on a row at mid-height, at rest.
particle_store<true> quiet_row() {
  particle_store<true> p;
  for (int k = 0; k < 6; ++k) p.add(vec3(0.8e-3 + 1.6e-3 * k, 5e-3, 0.5 * H), vec3::Zero(), r, 1000.0);
  return p;
}

template <class Search = verlet_list>
simulation<slab_scene<Search>> make(const particle_store<true>& p, run_settings rs) {
  const std::vector<material> mats{material{}};
  periodic_xy box;
  box.length = vec3(L, L, 1);
  return simulation<slab_scene<Search>>(p, material_pair_table<law>(mats, convention::lammps_2021),
                                        material_wall_table<law>(mats, material{}, convention::lammps_2021),
                                        make_slab(H, static_motion{}), box, Search{}, rs);
}

run_settings huge_dt() {
  run_settings rs;
  rs.dt = 1e-5; // 30x the paper's step: 50 m/s moves a sphere by its own radius per step
  rs.gravity.setZero();
  return rs;
}

/// Run up to `steps` steps; return the error the run stopped with (fails if none).
template <class Sim>
simulation_error stop_of(Sim& sim, std::int64_t steps) {
  try {
    sim.run(steps);
  } catch (const simulation_error& e) {
    return e;
  }
  FAIL("the run did not stop within " << steps << " steps");
  return simulation_error(fault::not_finite, -1, -1, "unreachable");
}

} // namespace

TEST_CASE("two spheres colliding at 50 m/s with a huge dt: fault::overlap names the pair",
          "[integrate][sentinel]") {
  auto p = quiet_row();
  // Spheres 3 and 5 are moved next to each other, 10 um apart, approaching at 50 m/s.
  p.position[5] = p.position[3] + vec3(2 * r + 1e-5, 0, 0);
  p.position[4].y() = 8e-3; // out of the way
  p.velocity[3] = vec3(25, 0, 0);
  p.velocity[5] = vec3(-25, 0, 0);
  auto sim = make(p, huge_dt());
  const simulation_error e = stop_of(sim, 10);
  CHECK(e.kind == fault::overlap);
  CHECK(e.step == 1); // one step: 0.49 mm of overlap, limit 0.5 x 0.5 mm
  CHECK((e.particle == 3 || e.particle == 5));
  CHECK(std::string(e.what()).find("time step") != std::string::npos);

  // The same impact at the paper's dt = 3e-7 s is violent but resolved: no fault.
  auto calm = make(p, [] { run_settings rs; rs.gravity.setZero(); return rs; }());
  CHECK_NOTHROW(calm.run(200));
}

TEST_CASE("a sphere hitting a wall at 50 m/s with a huge dt: fault::overlap names it",
          "[integrate][sentinel]") {
  auto p = quiet_row();
  p.position[2].z() = r + 1e-5;
  p.velocity[2] = vec3(0, 0, -50);
  auto sim = make(p, huge_dt());
  const simulation_error e = stop_of(sim, 10);
  CHECK(e.kind == fault::overlap);
  CHECK(e.step == 1);
  CHECK(e.particle == 2);
}

TEST_CASE("a sphere beyond a wall: fault::escaped", "[integrate][sentinel]") {
  SECTION("placed below the floor: detected when the simulation is built") {
    auto p = quiet_row();
    p.position[4].z() = -1e-4;
    try {
      auto sim = make(p, run_settings{});
      FAIL("no error");
    } catch (const simulation_error& e) {
      CHECK(e.kind == fault::escaped);
      CHECK(e.particle == 4);
      CHECK(e.step == 0);
    }
  }
  SECTION("placed above the lid") {
    auto p = quiet_row();
    p.position[1].z() = H + 2e-4;
    try {
      auto sim = make(p, run_settings{});
      FAIL("no error");
    } catch (const simulation_error& e) {
      CHECK(e.kind == fault::escaped);
      CHECK(e.particle == 1);
    }
  }
  SECTION("tunnelling through the lid in one step") {
    auto p = quiet_row();
    p.position[0].z() = H - r - 1e-5;
    p.velocity[0] = vec3(0, 0, 300); // 3 mm per step of 1e-5 s
    auto sim = make(p, huge_dt());
    const simulation_error e = stop_of(sim, 10);
    CHECK(e.kind == fault::escaped);
    CHECK(e.particle == 0);
    CHECK(e.step == 1);
  }
}

TEST_CASE("a NaN velocity: fault::not_finite within check_interval steps", "[integrate][sentinel]") {
  const real nan = std::numeric_limits<real>::quiet_NaN();
  run_settings rs;
  rs.check_interval = 50;

  SECTION("in the initial state: detected when the simulation is built") {
    auto p = quiet_row();
    p.velocity[3] = vec3(0.1, nan, 0);
    try {
      auto sim = make(p, rs);
      FAIL("no error");
    } catch (const simulation_error& e) {
      CHECK(e.kind == fault::not_finite);
      CHECK(e.step == 0);
      CHECK(e.particle == 3);
    }
  }
  SECTION("appearing during a run, Verlet list") {
    auto sim = make<verlet_list>(quiet_row(), rs);
    sim.run(7);
    sim.particles().velocity[3] = vec3(0.1, nan, 0);
    const simulation_error e = stop_of(sim, 10 * rs.check_interval);
    CHECK(e.kind == fault::not_finite);
    CHECK(e.step > 7);
    CHECK(e.step <= 7 + rs.check_interval);
    CHECK(e.particle == 3);
  }
  SECTION("appearing during a run, all pairs") {
    auto sim = make<all_pairs>(quiet_row(), rs);
    sim.run(7);
    sim.particles().velocity[3] = vec3(0.1, nan, 0);
    const simulation_error e = stop_of(sim, 10 * rs.check_interval);
    CHECK(e.kind == fault::not_finite);
    CHECK(e.step > 7);
    CHECK(e.step <= 7 + rs.check_interval);
    // Which particle is named: see the next test case.
  }
  SECTION("a NaN spin of a sphere touching the floor") {
    auto q = quiet_row();
    q.position[2].z() = r - 1e-6;
    auto sim = make<verlet_list>(q, rs);
    sim.run(7);
    sim.particles().rotation.omega[2] = vec3(nan, 0, 0);
    const simulation_error e = stop_of(sim, 10 * rs.check_interval);
    CHECK(e.kind == fault::not_finite);
    CHECK(e.step <= 7 + rs.check_interval);
    CHECK(e.particle == 2);
  }
}

// Known library bug (reported): the force loop rejects a pair with `if (r2 >= rs * rs)`, which
// lets a NaN distance through as a contact, so one NaN position turns every listed partner's
// force into NaN within a step. With all pairs that is every sphere, and the sentinel, which
// reports the first non-finite index, names particle 0 instead of the sphere that went bad.
// Remove  when the loop tests `!(r2 < rs * rs)` (and `!(delta > 0)` for walls).
TEST_CASE("a NaN velocity with all pairs: the sentinel names the sphere that went bad",
          "[integrate][sentinel]") {
  run_settings rs;
  rs.check_interval = 50;
  auto sim = make<all_pairs>(quiet_row(), rs);
  sim.run(7);
  sim.particles().velocity[3] = vec3(0.1, std::numeric_limits<real>::quiet_NaN(), 0);
  const simulation_error e = stop_of(sim, 10 * rs.check_interval);
  CHECK(e.kind == fault::not_finite);
  CHECK(e.particle == 3);
  // The spheres that never touched the bad one keep finite states.
  CHECK(sim.particles().velocity[0].allFinite());
}

TEST_CASE("the skip path raises the step path's faults, also when the spheres slept first", "[integrate][sentinel][skip]") {
  auto pair_far = quiet_row(); // 3 and 5, 2 mm apart, approaching at 2 x 25 m/s: 3-4 steps of free flight
  pair_far.position[5] = pair_far.position[3] + vec3(2 * r + 2e-3, 0, 0);
  pair_far.position[4].y() = 8e-3;
  pair_far.velocity[3] = vec3(25, 0, 0);
  pair_far.velocity[5] = vec3(-25, 0, 0);
  auto lid_far = quiet_row(); // sphere 0 tunnels through the lid after a few free steps
  lid_far.position[0].z() = 0.5 * H;
  lid_far.velocity[0] = vec3(0, 0, 60); // 0.6 mm per step
  auto floor_far = quiet_row(); // sphere 2 hits the floor hard after a few free steps
  floor_far.position[2].z() = 0.5 * H;
  floor_far.velocity[2] = vec3(0, 0, -50);
  for (const auto* p : {&pair_far, &lid_far, &floor_far}) {
    auto step = make(*p, huge_dt());
    run_settings rs = huge_dt();
    rs.skip_free_flight = true;
    auto skip = make(*p, rs);
    const simulation_error a = stop_of(step, 50), b = stop_of(skip, 50);
    INFO("step path: " << a.what() << "\nskip path: " << b.what());
    CHECK(a.kind == b.kind);
    CHECK(a.step == b.step);
    CHECK(a.particle == b.particle);
    CHECK(a.step > 2); // the fault came after the spheres could sleep
    CHECK(skip.free_flight().awake_sphere_steps < skip.free_flight().sphere_steps);
  }
}
