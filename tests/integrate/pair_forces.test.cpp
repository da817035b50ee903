// Pair forces beyond contact: a scene lists them (pair_forces<F...>) with no library edit. A
// linear cohesion of one's own pulls two spheres together with the force of its law at a given
// gap, equal and opposite, and conserves their momentum while they fall together and collide;
// beyond its reach nothing is evaluated; in a gas every pair within reach is evaluated once at
// every step, the list rebuilt in time; the same on one thread and on two. A skin below the
// reach is refused naming both, and the scene is kept off the skip engine by the force's name.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <utility>
#include <vector>

#include <granular/boundary/periodic.hpp>
#include <granular/contact/laws.hpp>
#include <granular/contact/pair_table.hpp>
#include <granular/integrate/skip_eligibility.hpp>
#include <granular/neighbor/verlet_list.hpp>
#include <granular/scene.hpp>
#include <granular/simulation.hpp>
#include <granular/walls/flat_walls.hpp>

#include "../consumer/linear_cohesion.hpp"
#include "shaken_mixture.hpp"

using namespace granular;

namespace {

/// A pull of 1 mN along x whenever it is called: what it adds shows which pairs were evaluated.
struct constant_pull {
  static constexpr bool acts_beyond_contact = true;
  static constexpr real reach = 1e-4;
  template <class P>
  vec3 force(const P&, const pair_separation&, real) const { return vec3(1e-3, 0, 0); }
};

/// Records every pair it is called for (one thread), adds nothing.
struct pair_log {
  static constexpr bool acts_beyond_contact = true;
  static constexpr real reach = 1.5e-4;
  std::vector<std::pair<index_t, index_t>>* calls = nullptr;
  template <class P>
  vec3 force(const P&, const pair_separation& s, real) const {
    calls->emplace_back(s.i, s.j);
    return vec3::Zero();
  }
};

template <class... F>
using cohesive_scene = scene<hertz_mindlin, no_walls, periodic_xyz, verlet_list, velocity_verlet, body_forces<>, pair_forces<F...>>;

/// p in a periodic cube of 10 mm without gravity, Hertz-Mindlin between the spheres.
template <class... F>
simulation<cohesive_scene<F...>> make(particle_store<true> p, real skin, run_settings rs, F... forces) {
  rs.gravity = vec3::Zero();
  rs.dt = 2e-7;
  periodic_xyz box;
  box.length = vec3(0.01, 0.01, 0.01);
  const std::vector<material> mats{material{}};
  return simulation<cohesive_scene<F...>>(std::move(p), material_pair_table<hertz_mindlin>(mats, convention::physical), {},
                                          no_walls{}, box, verlet_list(skin), rs, {}, {forces...});
}

/// Two spheres at rest, their surfaces `gap` apart along n = (1, 2, 2)/3 (sphere 0 ahead).
particle_store<true> two(real gap, real r0 = 5e-4, real r1 = 3e-4) {
  particle_store<true> p;
  const vec3 n = vec3(1, 2, 2) / 3, c(5e-3, 5e-3, 5e-3);
  p.add(c + (r0 + r1 + gap) * n, vec3::Zero(), r0, 2500.0);
  p.add(c, vec3::Zero(), r1, 2500.0);
  return p;
}

/// 200 spheres of 0.4 mm on a jittered lattice (1.6 mm) with speeds of about 1.5 m/s.
particle_store<true> gas() {
  particle_store<true> p;
  for (int k = 0; k < 200; ++k) {
    const vec3 x(1.6e-3 * (k % 6) + 2e-4 * std::sin(k), 1.6e-3 * ((k / 6) % 6) + 2e-4 * std::cos(3.0 * k),
                 1.6e-3 * (k / 36) + 1e-4 * std::sin(7.0 * k));
    p.add(x, vec3(1.5 * std::sin(1.3 * k), 1.5 * std::cos(2.1 * k), 1.2 * std::sin(0.7 * k + 1)), 4e-4, 2500.0);
  }
  return p;
}

} // namespace

TEST_CASE("pair forces: the cohesion's force at a gap, equal and opposite", "[forces][pair_forces]") {
  const real gap = 4e-5, f_c = 2e-4, range = 1e-4;
  auto s = make(two(gap), 2e-4, {}, linear_cohesion{f_c, range});
  const auto& p = s.particles();
  const vec3 n = (p.position[0] - p.position[1]).normalized();
  // The set-up forces: F_c (1 - gap / range) on sphere 0 towards sphere 1, the opposite on 1.
  const vec3 expected = -f_c * (1 - gap / range) * n;
  CHECK((p.force[0] - expected).norm() < 1e-12 * expected.norm());
  CHECK(p.force[0] == -p.force[1]); // bit for bit: one evaluation per pair, added and subtracted
  CHECK(std::get<linear_cohesion>(s.pair_forces()).f_c == f_c);
}

TEST_CASE("pair forces: momentum is conserved while the spheres fall together and collide", "[forces][pair_forces]") {
  auto s = make(two(8e-5), 2e-4, {}, linear_cohesion{2e-4, 1e-4});
  const auto momentum = [&] {
    const auto& p = s.particles();
    return vec3(p.mass[0] * p.velocity[0] + p.mass[1] * p.velocity[1]);
  };
  const real m0 = s.particles().mass[0];
  real closest = 1, largest_speed = 0, drift = 0;
  bool touched = false;
  for (int k = 0; k < 400; ++k) {
    s.run(100);
    const auto& p = s.particles();
    closest = std::min(closest, (p.position[0] - p.position[1]).norm() - p.radius[0] - p.radius[1]);
    largest_speed = std::max(largest_speed, p.velocity[0].norm());
    drift = std::max(drift, momentum().norm());
    touched |= s.pair_contacts() > 0;
  }
  INFO("closest gap " << closest << " m, largest speed of sphere 0 " << largest_speed << " m/s, momentum " << drift);
  CHECK(touched);        // pulled into contact from 80 um apart
  CHECK(closest < 0);
  CHECK(largest_speed > 1e-3);
  CHECK(drift < 1e-12 * m0 * largest_speed); // zero to rounding over 40,000 steps
}

TEST_CASE("pair forces: nothing is evaluated beyond the reach", "[forces][pair_forces]") {
  const real reach = constant_pull::reach;
  auto inside = make(two(0.999 * reach), 2e-4, {}, constant_pull{});
  auto beyond = make(two(1.001 * reach), 2e-4, {}, constant_pull{});
  CHECK(inside.pairs().pairs() == 1); // both in the list: the cut is the pass's
  CHECK(beyond.pairs().pairs() == 1);
  CHECK(inside.particles().force[0] == vec3(1e-3, 0, 0));
  CHECK(beyond.particles().force[0] == vec3::Zero());
  CHECK(beyond.particles().force[1] == vec3::Zero());
  // The cohesion's own range ends before its reach: zero between them.
  auto past_range = make(two(0.7e-4), 2e-4, {}, linear_cohesion{2e-4, 0.5e-4});
  CHECK(past_range.particles().force[0] == vec3::Zero());
}

TEST_CASE("pair forces: in a gas every pair within reach is evaluated once at every step", "[forces][pair_forces]") {
  std::vector<std::pair<index_t, index_t>> calls;
  auto s = make(gas(), 2e-4, {}, pair_log{&calls});
  const auto& p = s.particles();
  std::size_t missing = 0, extra = 0, evaluated = 0;
  for (int k = 0; k < 3000; ++k) {
    calls.clear();
    s.run(1);
    std::vector<std::pair<index_t, index_t>> expected; // every pair, by its minimum image
    for (std::size_t i = 0; i < p.size(); ++i)
      for (std::size_t j = i + 1; j < p.size(); ++j) {
        vec3 d = p.position[i] - p.position[j];
        s.boundary().minimum_image(d);
        const real cut = p.radius[i] + p.radius[j] + pair_log::reach;
        if (d.squaredNorm() < cut * cut) expected.emplace_back(static_cast<index_t>(i), static_cast<index_t>(j));
      }
    std::sort(calls.begin(), calls.end());
    std::vector<std::pair<index_t, index_t>> m, e;
    std::set_difference(expected.begin(), expected.end(), calls.begin(), calls.end(), std::back_inserter(m));
    std::set_difference(calls.begin(), calls.end(), expected.begin(), expected.end(), std::back_inserter(e));
    missing += m.size();
    extra += e.size() + (std::adjacent_find(calls.begin(), calls.end()) != calls.end());
    evaluated += calls.size();
  }
  INFO("pairs evaluated over 3000 steps: " << evaluated << ", list builds " << s.neighbor_builds());
  CHECK(evaluated > 3000);
  CHECK(s.neighbor_builds() > 5);
  CHECK(missing == 0);
  CHECK(extra == 0);
}

TEST_CASE("pair forces: the same on one thread and on two", "[forces][pair_forces]") {
  run_settings two_threads;
  two_threads.threads = 2;
  auto a = make(gas(), 2e-4, {}, linear_cohesion{}), b = make(gas(), 2e-4, two_threads, linear_cohesion{});
  a.run(3000);
  b.run(3000);
  CHECK(a.pair_contacts() > 0);
  for (std::size_t i = 0; i < a.particles().size(); ++i) {
    CHECK(a.particles().position[i] == b.particles().position[i]);
    CHECK(a.particles().velocity[i] == b.particles().velocity[i]);
  }
}

TEST_CASE("pair forces: a skin below the reach is refused, naming both", "[forces][pair_forces]") {
  CHECK_THROWS_WITH(make(two(5e-5), 5e-5, {}, linear_cohesion{}),
                    Catch::Contains("linear_cohesion") && Catch::Contains("reach = 0.0001 m") &&
                        Catch::Contains("skin = 5e-05 m"));
  CHECK_NOTHROW(make(two(5e-5), 1.2e-4, {}, linear_cohesion{}));
}

TEST_CASE("pair forces: a force beyond contact keeps the scene off the skip engine", "[forces][pair_forces][eligibility]") {
  using base = scene<hertz_mindlin, slab_walls<sinusoidal_motion>, periodic_xy, verlet_list>;
  using cohesive = scene<hertz_mindlin, slab_walls<sinusoidal_motion>, periodic_xy, verlet_list, velocity_verlet,
                         body_forces<>, pair_forces<linear_cohesion>>;
  STATIC_REQUIRE(SkipEligibleScene<base>);
  STATIC_REQUIRE_FALSE(SkipEligibleScene<cohesive>);
  STATIC_REQUIRE_FALSE(simulation<cohesive>::can_skip_free_flight);
  CHECK_THAT(skip_refusal<cohesive>(), Catch::Contains("its pair force linear_cohesion acts beyond contact") &&
                                           Catch::Contains("reach 0.0001 m"));
  run_settings skip;
  skip.skip_free_flight = true;
  periodic_xy box;
  box.length = vec3(shaken_mixture::L, shaken_mixture::L, 0);
  const std::vector<material> mats{material{}, material{}};
  CHECK_THROWS_WITH(simulation<cohesive>(shaken_mixture::gas(3, 130, 5), material_pair_table<hertz_mindlin>(mats, convention::lammps_2021),
                                         material_wall_table<hertz_mindlin>(mats, material{}, convention::lammps_2021),
                                         make_slab(shaken_mixture::H, sinusoidal_motion::paper(0.31e-3, 890)), box,
                                         verlet_list(2e-4), skip),
                    Catch::Contains("linear_cohesion") && Catch::Contains("step engine only"));
}
