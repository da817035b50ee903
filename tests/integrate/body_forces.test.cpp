// The open force loop: a scene lists extra forces (body_forces<F...>) with no library edit. A
// Stokes drag of one's own gives a falling sphere its terminal velocity, the same on one thread
// and on two, and keeps the scene off the skip engine (refused by the force's name); a force that
// acts only in contact keeps the skip engine.
#include <catch2/catch.hpp>

#include <cmath>
#include <cstddef>
#include <vector>

#include <granular/boundary/periodic.hpp>
#include <granular/contact/laws.hpp>
#include <granular/contact/pair_table.hpp>
#include <granular/integrate/skip_eligibility.hpp>
#include <granular/neighbor/verlet_list.hpp>
#include <granular/scene.hpp>
#include <granular/simulation.hpp>
#include <granular/walls/flat_walls.hpp>

#include "../consumer/stokes_drag_force.hpp"
#include "shaken_mixture.hpp"

using namespace granular;

namespace {

using drag_scene = scene<hertz_mindlin, slab_walls<sinusoidal_motion>, periodic_xy, verlet_list, velocity_verlet,
                         body_forces<stokes_drag_force>>;
using drag_sim = simulation<drag_scene>;

drag_sim make(particle_store<true> p, real mu_f, run_settings rs) {
  rs.dt = 4e-7;
  rs.wall_lever_full_radius = true;
  periodic_xy box;
  box.length = vec3(shaken_mixture::L, shaken_mixture::L, 0);
  const std::vector<material> mats{material{}, material{}};
  return drag_sim(std::move(p), material_pair_table<hertz_mindlin>(mats, convention::lammps_2021),
                  material_wall_table<hertz_mindlin>(mats, material{}, convention::lammps_2021),
                  make_slab(0.05, sinusoidal_motion::paper(0, 0)), box, verlet_list(2e-4), rs, {stokes_drag_force{mu_f}});
}

/// A force that says it acts only in contact (it adds nothing): the scene keeps the skip engine.
struct nothing_at_a_distance {
  template <class P>
  void add(P&, std::size_t, real) const {}
};

} // namespace

TEST_CASE("body forces: a Stokes drag of one's own gives the terminal velocity", "[forces]") {
  particle_store<true> p;
  p.add(vec3(0.006, 0.006, 0.04), vec3(0, 0, -0.01), 5e-4, 1000.0); // R = 0.5 mm, water's density
  const real mu = 0.1;                                               // [Pa s]
  auto s = make(p, mu, {});
  const real m = s.particles().mass[0], R = 5e-4;
  // The set-up forces include it: m g and the drag of the initial velocity.
  CHECK(s.particles().force[0] == m * s.settings().gravity + (-6 * pi * mu * R) * vec3(0, 0, -0.01));
  const real tau = m / (6 * pi * mu * R), v_t = 9.8 * tau; // relaxation time, terminal speed m g / (6 pi mu R)
  s.run(static_cast<std::int64_t>(40 * tau / s.dt()));     // 40 relaxation times
  CHECK(std::get<stokes_drag_force>(s.forces()).mu_f == mu);
  CHECK(s.particles().velocity[0].z() == Approx(-v_t).epsilon(1e-9));
  CHECK(s.particles().velocity[0].x() == 0);
}

TEST_CASE("body forces: the same on one thread and on two", "[forces]") {
  run_settings two;
  two.threads = 2;
  auto a = make(shaken_mixture::gas(3, 130, 5), 1.8e-5, {}), b = make(shaken_mixture::gas(3, 130, 5), 1.8e-5, two);
  a.run(5000);
  b.run(5000);
  for (std::size_t i = 0; i < a.particles().size(); ++i) {
    CHECK(a.particles().position[i] == b.particles().position[i]);
    CHECK(a.particles().velocity[i] == b.particles().velocity[i]);
  }
}

TEST_CASE("body forces: a force that changes free motion keeps the scene off the skip engine", "[forces][eligibility]") {
  STATIC_REQUIRE_FALSE(SkipEligibleScene<drag_scene>);
  STATIC_REQUIRE(SkipEligibleScene<scene<hertz_mindlin, slab_walls<sinusoidal_motion>, periodic_xy, verlet_list,
                                         velocity_verlet, body_forces<nothing_at_a_distance>>>);
  run_settings skip;
  skip.skip_free_flight = true;
  CHECK_THROWS_WITH(make(shaken_mixture::gas(3, 130, 5), 1.8e-5, skip),
                    Catch::Contains("stokes_drag_force") && Catch::Contains("ContactOnlyForce"));
}
