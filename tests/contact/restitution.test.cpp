// The physical convention rebounds with the restitution asked for (Tsuji damping with
// alpha = sqrt(2) poly(e)), for pairs, unequal pairs and the wall, at the paper's time step
// and at a fine one.
#include <catch2/catch.hpp>

#include <granular/calibration/binary_collision.hpp>

using namespace granular;

TEST_CASE("physical convention: restitution within 1% of the target", "[contact][restitution]") {
  struct geometry { real d1, d2; bool wall; const char* name; };
  const geometry cases[] = {{1e-3, 1e-3, false, "1mm-1mm"},
                            {3e-3, 3e-3, false, "3mm-3mm"},
                            {3e-3, 1e-3, false, "3mm-1mm"},
                            {1e-3, 0, true, "1mm-wall"},
                            {3e-3, 0, true, "3mm-wall"}};
  for (real e : {0.3, 0.5, 0.7, 0.9})
    for (const auto& g : cases)
      for (real dt : {1e-7, 3e-8}) {
        collision_spec s;
        s.d1 = g.d1;
        s.d2 = g.d2;
        s.wall = g.wall;
        s.mat.restitution = e;
        s.dt = dt;
        const auto r = measure_collision(s);
        INFO(g.name << " e = " << e << " dt = " << dt << ": measured " << r.restitution);
        CHECK(r.restitution == Approx(e).epsilon(0.01));
      }
}

// At the paper's dt = 3e-7 s a 1 mm contact lasts ~31 steps: e >= 0.5 stays within 1%; the
// strongly damped e = 0.3 is off by up to 2.3% (measured: 0.2931 for a 1 mm sphere on the wall),
// the first-order error of damping evaluated with half-step velocities.
TEST_CASE("physical convention at the paper's time step", "[contact][restitution]") {
  for (real e : {0.3, 0.5, 0.7, 0.9})
    for (bool wall : {false, true})
      for (real d2 : {1e-3, 3e-3}) {
        collision_spec s;
        s.d1 = wall ? d2 : 3e-3;
        s.d2 = 1e-3;
        s.wall = wall;
        s.mat.restitution = e;
        s.dt = 3e-7;
        const auto r = measure_collision(s);
        INFO("e = " << e << (wall ? " wall" : " pair") << ": measured " << r.restitution);
        CHECK(r.restitution == Approx(e).epsilon(e < 0.4 ? 0.03 : 0.01));
      }
}

TEST_CASE("lammps-2021 and as-printed conventions rebound above the entered e", "[contact][restitution]") {
  collision_spec s;
  s.conv = convention::lammps_2021;
  s.dt = 3e-8;
  const real pp = measure_collision(s).restitution;
  CHECK(pp == Approx(0.778).margin(0.002));
  s.conv = convention::as_printed;
  const real printed = measure_collision(s).restitution;
  CHECK(printed == Approx(0.778).margin(0.002)); // alpha = poly(e) regardless of stiffness
  s.wall = true;
  CHECK(measure_collision(s).restitution == Approx(0.78).margin(0.003));
}
