// Which scenes may skip free flight, from their policies: a user's wall motion without flight
// bounds runs on the step engine (and asking it to skip names the motion); the same motion with
// its bounds skips and keeps the audit clean; a user stepper asked to skip is refused by name.
#include <catch2/catch.hpp>

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <vector>

#include <granular/boundary/periodic.hpp>
#include <granular/contact/laws.hpp>
#include <granular/contact/pair_table.hpp>
#include <granular/integrate/integrate.hpp>
#include <granular/integrate/skip_eligibility.hpp>
#include <granular/neighbor/verlet_list.hpp>
#include <granular/scene.hpp>
#include <granular/simulation.hpp>
#include <granular/walls/flat_walls.hpp>

#include "shaken_mixture.hpp"
#include "skip_follows_step.hpp"

using namespace granular;

namespace {

/// A floor that rises at constant speed: displacement v t, velocity v. No flight bounds.
struct ramp_motion {
  real speed = 0; // [m/s]
  real displacement(real t) const { return speed * t; }
  real velocity(real) const { return speed; }
};

/// Two superposed sines, z = A1 sin(w1 t) + A2 sin(w2 t), without its flight bounds...
struct two_sines {
  real a1 = 0, w1 = 0, a2 = 0, w2 = 0;
  real displacement(real t) const { return a1 * std::sin(w1 * t) + a2 * std::sin(w2 * t); }
  real velocity(real t) const { return a1 * w1 * std::cos(w1 * t) + a2 * w2 * std::cos(w2 * t); }
};

/// ... and with them: |z| <= |A1| + |A2|, |z'| <= |A1| w1 + |A2| w2, |z''| <= |A1| w1^2 + |A2| w2^2.
struct bounded_two_sines : two_sines {
  displacement_range envelope() const { return {-(std::abs(a1) + std::abs(a2)), std::abs(a1) + std::abs(a2)}; }
  real max_speed() const { return std::abs(a1 * w1) + std::abs(a2 * w2); }
  real max_acceleration() const { return std::abs(a1) * w1 * w1 + std::abs(a2) * w2 * w2; }
};

/// Semi-implicit Euler: a valid stepper, but its free flight is not the exact parabola.
struct semi_implicit_euler {
  template <class View>
  static void begin_step(View& p, std::size_t i, real, real dt) {
    for (int k = 0; k < 3; ++k) {
      p.v[3 * i + k] += dt * p.inv_m[i] * p.f[3 * i + k];
      p.x[3 * i + k] += dt * p.v[3 * i + k];
    }
  }
  template <class View>
  static void end_step(View&, std::size_t, real) {}
};

template <class Motion, class Stepper = velocity_verlet>
using slab_scene = scene<hertz_mindlin, slab_walls<Motion>, periodic_xy, verlet_list, Stepper>;

/// The shaken mixture of the other stepping tests, with the given wall motion and stepper.
template <class Motion, class Stepper = velocity_verlet>
simulation<slab_scene<Motion, Stepper>> mixture(Motion m, bool skip, bool audit = false) {
  run_settings rs;
  rs.dt = 4e-7;
  rs.wall_lever_full_radius = true;
  rs.skip_free_flight = skip;
  rs.audit_free_flight = audit;
  periodic_xy box;
  box.length = vec3(shaken_mixture::L, shaken_mixture::L, 0);
  const std::vector<material> mats{material{}, material{}};
  return simulation<slab_scene<Motion, Stepper>>(
      shaken_mixture::gas(3, 130, 5), material_pair_table<hertz_mindlin>(mats, convention::lammps_2021),
      material_wall_table<hertz_mindlin>(mats, material{}, convention::lammps_2021), make_slab(shaken_mixture::H, m), box,
      verlet_list(2e-4), rs);
}

// The second sine at 2.7 times the first frequency: the floor's path is no single sine.
const bounded_two_sines drive{{0.2e-3, 890, 0.08e-3, 2403}};

} // namespace

TEST_CASE("eligibility: what each policy declares decides whether a scene may skip", "[free_flight][eligibility]") {
  STATIC_REQUIRE(SkipEligibleScene<slab_scene<sinusoidal_motion>>);
  STATIC_REQUIRE(SkipEligibleScene<slab_scene<bounded_two_sines>>);
  STATIC_REQUIRE_FALSE(SkipEligibleScene<slab_scene<ramp_motion>>);
  STATIC_REQUIRE_FALSE(SkipEligibleScene<slab_scene<two_sines>>);
  STATIC_REQUIRE_FALSE(SkipEligibleScene<slab_scene<sinusoidal_motion, semi_implicit_euler>>);
  STATIC_REQUIRE(FlightBoundedMotion<bounded_two_sines>);
  STATIC_REQUIRE_FALSE(FlightBoundedMotion<two_sines>);
  STATIC_REQUIRE(ExactFreeFlightStepper<velocity_verlet>);
  STATIC_REQUIRE_FALSE(ExactFreeFlightStepper<semi_implicit_euler>);
  CHECK(skip_refusal<slab_scene<sinusoidal_motion>>().empty());
}

TEST_CASE("eligibility: a user wall motion without flight bounds runs on the step engine", "[free_flight][eligibility]") {
  for (const real v : {0.0, 0.02}) { // a floor at rest, and one rising at 2 cm/s
    auto s = mixture(ramp_motion{v}, false);
    s.run(5000);
    const real floor = s.walls().height(0, s.time());
    CHECK(floor == Approx(v * s.time()));
    real lowest = 1;
    for (std::size_t i = 0; i < s.particles().size(); ++i)
      lowest = std::min(lowest, s.particles().position[i].z() - s.particles().radius[i]);
    CHECK(lowest > floor - 1e-4); // nobody left through the moving floor
  }
  auto t = mixture(two_sines(drive), false);
  t.run(5000);
  CHECK(t.step_count() == 5000);
  CHECK_THROWS_WITH(mixture(ramp_motion{0.02}, true), Catch::Contains("ramp_motion") && Catch::Contains("FlightBoundedMotion"));
  CHECK_THROWS_WITH(mixture(two_sines(drive), true), Catch::Contains("two_sines") && Catch::Contains("envelope()"));
}

TEST_CASE("eligibility: two superposed sines with their flight bounds skip, and the skip engine follows the step engine",
          "[free_flight][eligibility]") {
  auto audited = mixture(drive, true, true);
  audited.run(50000);
  const auto& c = audited.free_flight();
  CHECK(c.audit_steps == 50000);
  CHECK(c.audit_missed == 0);
  CHECK(c.audit_late == 0);
  CHECK(c.events > 100);
  CHECK(c.awake_sphere_steps < c.sphere_steps / 2);

  auto step = mixture(drive, false), skip = mixture(drive, true);
  check_skip_follows_step(step, skip, 2000);
}

TEST_CASE("eligibility: a user stepper asked to skip is refused by name", "[free_flight][eligibility]") {
  auto s = mixture<sinusoidal_motion, semi_implicit_euler>(sinusoidal_motion::paper(0.31e-3, 890), false);
  s.run(1000);
  CHECK(s.step_count() == 1000);
  CHECK_THROWS_AS((mixture<sinusoidal_motion, semi_implicit_euler>(sinusoidal_motion::paper(0.31e-3, 890), true)),
                  invalid_parameter);
  CHECK_THROWS_WITH((mixture<sinusoidal_motion, semi_implicit_euler>(sinusoidal_motion::paper(0.31e-3, 890), true)),
                    Catch::Contains("semi_implicit_euler") && Catch::Contains("ExactFreeFlightStepper"));
}

TEST_CASE("eligibility: the skip engine chosen by type is the skip engine chosen by the settings", "[free_flight][eligibility]") {
  run_settings rs;
  rs.dt = 4e-7;
  rs.wall_lever_full_radius = true; // skip_free_flight left false: the tag sets it
  periodic_xy box;
  box.length = vec3(shaken_mixture::L, shaken_mixture::L, 0);
  const std::vector<material> mats{material{}, material{}};
  simulation<slab_scene<bounded_two_sines>> by_type(
      with_skip_engine, shaken_mixture::gas(3, 130, 5), material_pair_table<hertz_mindlin>(mats, convention::lammps_2021),
      material_wall_table<hertz_mindlin>(mats, material{}, convention::lammps_2021), make_slab(shaken_mixture::H, drive), box,
      verlet_list(2e-4), rs);
  auto by_settings = mixture(drive, true);
  CHECK(by_type.settings().skip_free_flight);
  by_type.run(10000);
  by_settings.run(10000);
  CHECK(by_type.free_flight().events == by_settings.free_flight().events);
  CHECK(by_type.free_flight().events > 0);
  for (std::size_t i = 0; i < by_type.particles().size(); ++i)
    CHECK(by_type.particles().position[i] == by_settings.particles().position[i]);
}
