// Skipping free flight (run_settings::skip_free_flight): with the audit on, no sleeper ever
// overlaps a neighbour or a wall, or leaves its skin; the contact sequence and positions follow
// the step path; a checkpoint resumes bit-identically; most sphere-steps are skipped.
#include <catch2/catch.hpp>

#include <cmath>
#include <cstdint>
#include <vector>

#include <granular/boundary/periodic.hpp>
#include <granular/contact/laws.hpp>
#include <granular/contact/pair_table.hpp>
#include <granular/integrate/integrate.hpp>
#include <granular/io/binary_archive.hpp>
#include <granular/neighbor/verlet_list.hpp>
#include <granular/scene.hpp>
#include <granular/setup/slab_packing.hpp>
#include <granular/simulation.hpp>
#include <granular/walls/flat_walls.hpp>

#include "shaken_mixture.hpp"
#include "skip_follows_step.hpp"

using namespace granular;

namespace {

using shaken_mixture::sim_t;
using shaken_mixture::L;
using shaken_mixture::H;

particle_store<true> mixture() { return shaken_mixture::gas(3, 130, 5); }

sim_t make(const particle_store<true>& p, bool skip, bool audit = false, bool restore = false, bool clearances = true) {
  run_settings rs;
  rs.skip_free_flight = skip;
  rs.audit_free_flight = audit;
  rs.free_flight_clearances = clearances;
  return shaken_mixture::make(p, rs, restore);
}

} // namespace

TEST_CASE("audit: no sleeper touches anything or leaves its skin in 10^5 shaken steps", "[free_flight][skip]") {
  auto s = make(mixture(), true, true);
  s.run(100000);
  const auto& c = s.free_flight();
  INFO("awake fraction " << double(c.awake_sphere_steps) / double(c.sphere_steps) << ", events " << c.events
                         << ", wakes by contact " << c.wakes_by_contact << ", audited steps " << c.audit_steps);
  CHECK(c.audit_steps == 100000);
  CHECK(c.audit_missed == 0);
  CHECK(c.audit_late == 0);
  CHECK(c.awake_sphere_steps < c.sphere_steps / 2); // most sphere-steps were skipped
  CHECK(c.events > 100);
  CHECK(s.wall_contacts() + s.pair_contacts() < s.particles().size()); // a dilute, collisional scene
}

TEST_CASE("the skip path follows the step path: contacts and positions", "[free_flight][skip]") {
  auto step = make(mixture(), false), skip = make(mixture(), true);
  check_skip_follows_step(step, skip, 2000);
  CHECK(skip.free_flight().awake_sphere_steps < skip.free_flight().sphere_steps);
}

TEST_CASE("a checkpoint of the skip path resumes bit-identically", "[free_flight][skip]") {
  auto a = make(mixture(), true);
  a.run(20000);
  run_settings rs;
  rs.skip_free_flight = true;
  auto b = shaken_mixture::restored(a, mixture(), rs);
  a.run(20000);
  b.run(20000);
  for (std::size_t i = 0; i < a.particles().size(); ++i) {
    CHECK(a.particles().position[i] == b.particles().position[i]);
    CHECK(a.particles().velocity[i] == b.particles().velocity[i]);
  }
  CHECK(a.free_flight().events > 0);
}

TEST_CASE("a change written to particles() between run() calls reaches an awake sphere", "[free_flight][skip]") {
  // While it runs, the skip engine keeps the awake spheres' fields in a block of its own
  // (integrate/awake_block.hpp): it must read them afresh from particles() at each run().
  auto a = make(mixture(), true), b = make(mixture(), true);
  a.run(5000);
  b.run(5000);
  std::size_t i = 0;
  while (i < a.particles().size() && a.sleeping(i)) ++i;
  REQUIRE(i < a.particles().size());
  REQUIRE(!b.sleeping(i));
  const vec3 dv(1e-3, 0, 0); // [m/s]
  b.particles().velocity[i] += dv;
  a.run(1);
  b.run(1);
  // one step of velocity Verlet from the same x, F: x + dt (v + h F/m), so the change moves it by dt dv
  const vec3 moved = b.particles().position[i] - a.particles().position[i];
  CHECK(moved.x() == Approx(a.dt() * dv.x()).epsilon(1e-6));
  CHECK(moved.y() == 0);
  CHECK(moved.z() == 0);
}

namespace {
/// Hertz-Mindlin that says it also acts at a distance (as a cohesive law would).
struct reaching_law : hertz_mindlin {
  static constexpr bool acts_beyond_contact = true;
};
} // namespace

TEST_CASE("skipping is refused where a free sphere would feel more than gravity", "[free_flight][skip]") {
  run_settings rs;
  rs.dt = 4e-7;
  rs.skip_free_flight = true;
  periodic_xy box;
  box.length = vec3(L, L, 0);
  const std::vector<material> mats{material{}, material{}};
  const auto slab = make_slab(H, sinusoidal_motion::paper(0.31e-3, 890));
  using reaching = simulation<scene<reaching_law, slab_walls<sinusoidal_motion>, periodic_xy, verlet_list>>;
  using frictionless = simulation<scene<hertz_frictionless, slab_walls<sinusoidal_motion>, periodic_xy, verlet_list>>;
  STATIC_REQUIRE_FALSE(reaching::can_skip_free_flight);
  STATIC_REQUIRE_FALSE(frictionless::can_skip_free_flight);
  STATIC_REQUIRE(sim_t::can_skip_free_flight);
  CHECK_THROWS_WITH(reaching(mixture(), material_pair_table<reaching_law>(mats, convention::lammps_2021),
                             material_wall_table<reaching_law>(mats, material{}, convention::lammps_2021), slab, box,
                             verlet_list(2e-4), rs),
                    Catch::Contains("acts only in contact"));
}

TEST_CASE("clearances only skip checks that cannot find a contact: the run is bit-identical without them",
          "[free_flight][skip]") {
  auto with = make(mixture(), true), without = make(mixture(), true, false, false, false);
  with.run(30000);
  without.run(30000);
  for (std::size_t i = 0; i < with.particles().size(); ++i) {
    CHECK(with.particles().position[i] == without.particles().position[i]);
    CHECK(with.particles().velocity[i] == without.particles().velocity[i]);
  }
  CHECK(with.free_flight().events == without.free_flight().events);
}

namespace {
/// Largest distance between the spheres of two runs of the same scene (minimum image).
real largest_distance(const sim_t& a, const sim_t& b) {
  real worst = 0;
  for (std::size_t i = 0; i < a.particles().size(); ++i) {
    vec3 d = a.particles().position[i] - b.particles().position[i];
    a.boundary().minimum_image(d);
    worst = std::max(worst, d.norm());
  }
  return worst;
}
} // namespace

TEST_CASE("a run changes path at a checkpoint: step to skip and skip to step follow the path they leave", "[free_flight][skip]") {
  // Both paths integrate the same physics; a state saved by one and loaded by the other goes on
  // as the first would have (the lockstep bound of the test above, from a shaken state with
  // live contacts whose histories must cross over).
  run_settings step_rs, skip_rs;
  skip_rs.skip_free_flight = true;
  for (const bool from_skip : {false, true}) {
    DYNAMIC_SECTION((from_skip ? "skip to step" : "step to skip")) {
      auto a = make(mixture(), from_skip);
      a.run(20000);
      for (int k = 0; k < 20000 && a.pair_contacts() == 0; ++k) a.run(1); // switch with pairs in contact:
      REQUIRE(a.pair_contacts() > 0);                                     // their histories cross over
      auto b = shaken_mixture::restored(a, mixture(), from_skip ? step_rs : skip_rs);
      std::vector<std::size_t> ca, cb;
      integrate(a, 2000, every(1, [&](const sim_t& s) { ca.push_back(s.pair_contacts() * 1000 + s.wall_contacts()); }));
      integrate(b, 2000, every(1, [&](const sim_t& s) { cb.push_back(s.pair_contacts() * 1000 + s.wall_contacts()); }));
      CHECK(ca == cb);
      const real worst = largest_distance(a, b);
      INFO("largest position difference 2000 steps after the switch: " << worst << " m");
      CHECK(worst < 1e-9);
      CHECK((from_skip ? a : b).free_flight().awake_sphere_steps < (from_skip ? a : b).free_flight().sphere_steps);
      CHECK((from_skip ? b : a).free_flight().sphere_steps == 0); // the step path keeps no free-flight state
    }
  }
}

TEST_CASE("a run that changes path twice resumes on its first path as if it had stayed", "[free_flight][skip]") {
  // skip -> step -> skip with the contact histories (not only positions) carried both ways:
  // without them the tangential springs restart at zero and the runs part by far more.
  run_settings step_rs, skip_rs;
  skip_rs.skip_free_flight = true;
  auto a = make(mixture(), true);
  a.run(20000);
  for (int k = 0; k < 20000 && a.pair_contacts() == 0; ++k) a.run(1);
  REQUIRE(a.pair_contacts() > 0);
  auto b = shaken_mixture::restored(a, mixture(), step_rs);
  b.run(500);
  auto c = shaken_mixture::restored(b, mixture(), skip_rs);
  a.run(500);
  c.run(1500);
  a.run(1500);
  const real worst = largest_distance(a, c);
  INFO("largest position difference: " << worst << " m");
  CHECK(worst < 1e-9);
}
