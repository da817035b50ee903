// The particle store carries rotational fields only when the contact law needs them, and a
// scene without walls compiles no wall state: a scene skips what it does not need.
#include <catch2/catch.hpp>

#include <cmath>
#include <type_traits>
#include <vector>

#include <granular/contact/laws.hpp>
#include <granular/contact/pair_table.hpp>
#include <granular/core/particles.hpp>
#include <granular/neighbor/all_pairs.hpp>
#include <granular/scene.hpp>
#include <granular/simulation.hpp>

using namespace granular;

TEST_CASE("a frictionless particle store has no rotational storage", "[core][particles]") {
  STATIC_REQUIRE(std::is_empty_v<decltype(particle_store<false>::rotation)>);
  STATIC_REQUIRE_FALSE(std::is_empty_v<decltype(particle_store<true>::rotation)>);
  STATIC_REQUIRE_FALSE(particle_store<false>::has_rotation);
  STATIC_REQUIRE(particle_store<true>::has_rotation);
  // [[no_unique_address]]: the empty placeholder adds no bytes to the store object itself.
  STATIC_REQUIRE(sizeof(particle_store<false>) < sizeof(particle_store<true>));
  STATIC_REQUIRE(sizeof(particle_store<true>) - sizeof(particle_store<false>) ==
                 sizeof(rotational_fields));
  // The simulation picks the store from the law.
  STATIC_REQUIRE(std::is_same_v<simulation<scene<hertz_frictionless>>::particles_type, particle_store<false>>);
  STATIC_REQUIRE(std::is_same_v<simulation<scene<hooke_frictionless>>::particles_type, particle_store<false>>);
  STATIC_REQUIRE(std::is_same_v<simulation<scene<hertz_mindlin>>::particles_type, particle_store<true>>);
  STATIC_REQUIRE(std::is_same_v<simulation<scene<hooke_coulomb>>::particles_type, particle_store<true>>);
  // Frictionless laws have an empty history type.
  STATIC_REQUIRE(std::is_empty_v<hertz_frictionless::history_type>);
  STATIC_REQUIRE_FALSE(hertz_frictionless::has_friction);
  STATIC_REQUIRE(hertz_mindlin::has_friction);
}

TEST_CASE("memory per particle: rotation costs exactly omega, torque and 1/I", "[core][particles]") {
  particle_store<false> a;
  particle_store<true> b;
  const std::size_t n = 1000;
  for (std::size_t k = 0; k < n; ++k) {
    const vec3 x(1e-3 * k, 0, 0);
    a.add(x, vec3::Zero(), 5e-4, 1000.0);
    b.add(x, vec3::Zero(), 5e-4, 1000.0);
  }
  for (auto* s : {&a.position, &a.velocity, &a.force}) s->shrink_to_fit();
  a.radius.shrink_to_fit(); a.mass.shrink_to_fit(); a.inv_mass.shrink_to_fit(); a.species.shrink_to_fit();
  for (auto* s : {&b.position, &b.velocity, &b.force, &b.rotation.omega, &b.rotation.torque}) s->shrink_to_fit();
  b.radius.shrink_to_fit(); b.mass.shrink_to_fit(); b.inv_mass.shrink_to_fit(); b.species.shrink_to_fit();
  b.rotation.inv_inertia.shrink_to_fit();

  const std::size_t per_a = 3 * sizeof(vec3) + 3 * sizeof(real) + sizeof(species_t);
  const std::size_t per_rot = 2 * sizeof(vec3) + sizeof(real);
  CHECK(a.memory_bytes() == n * per_a);
  CHECK(b.memory_bytes() == n * (per_a + per_rot));
  CHECK(b.memory_bytes() - a.memory_bytes() == n * per_rot);
}

TEST_CASE("a frictional store sizes omega, torque and 1/I with the particles; I = m d^2/10",
          "[core][particles]") {
  particle_store<true> p;
  const std::vector<real> radii{3.75e-4, 5e-4, 1.5e-3};
  const real rho = 1000.0;
  for (std::size_t k = 0; k < radii.size(); ++k)
    p.add(vec3(0.01 * k, 0, 0), vec3(0.1, 0, 0), radii[k], rho, static_cast<species_t>(k));
  REQUIRE(p.size() == radii.size());
  REQUIRE(p.rotation.omega.size() == p.size());
  REQUIRE(p.rotation.torque.size() == p.size());
  REQUIRE(p.rotation.inv_inertia.size() == p.size());
  for (std::size_t k = 0; k < radii.size(); ++k) {
    const real d = 2 * radii[k];
    const real m = rho * pi * d * d * d / 6; // docs/model.md §1: m = rho pi d^3/6
    CHECK(p.mass[k] == Approx(m).epsilon(1e-14));
    CHECK(p.inv_mass[k] * p.mass[k] == Approx(1.0).epsilon(1e-15));
    CHECK(1.0 / p.rotation.inv_inertia[k] == Approx(m * d * d / 10).epsilon(1e-14));
    CHECK(p.rotation.omega[k] == vec3::Zero());
    CHECK(p.rotation.torque[k] == vec3::Zero());
    CHECK(p.species[k] == k);
  }
}

TEST_CASE("a scene without walls has no wall state", "[core][scene]") {
  using sim_t = simulation<scene<hertz_mindlin, no_walls, periodic_xyz, all_pairs>>;
  STATIC_REQUIRE(sim_t::wall_count == 0);
  STATIC_REQUIRE(std::tuple_size_v<std::decay_t<decltype(std::declval<const sim_t&>().wall_histories())>> == 0);
  using slab_t = simulation<scene<hertz_mindlin, slab_walls<static_motion>, periodic_xy, all_pairs>>;
  STATIC_REQUIRE(slab_t::wall_count == 2);

  // Runs without any wall parameters, and reports no wall contacts.
  const std::vector<material> mats{material{}};
  particle_store<true> p;
  p.add(vec3(1e-3, 1e-3, 1e-3), vec3(0.1, 0, 0), 5e-4, 1000.0);
  p.add(vec3(2.2e-3, 1e-3, 1e-3), vec3(-0.1, 0, 0), 5e-4, 1000.0);
  periodic_xyz box;
  box.length = vec3::Constant(4e-3);
  run_settings rs;
  rs.gravity.setZero();
  sim_t sim(p, material_pair_table<hertz_mindlin>(mats, convention::lammps_2021), {}, {}, box, {}, rs);
  sim.run(6000);
  CHECK(sim.wall_contacts() == 0);
  CHECK(sim.pair_histories().size() == 1);
  // The spheres did collide (they approach at 0.2 m/s from a 0.2 mm gap).
  CHECK(sim.particles().velocity[0].x() < 0);
}

TEST_CASE("two stores zipped: every field in for_each_field's order, the moving ones alone on request",
          "[core][particles]") {
  particle_store<true> a, b;
  a.add(vec3(1, 2, 3), vec3(4, 5, 6), 5e-4, 1000.0, 1);
  b.add(vec3::Zero(), vec3::Zero(), 1e-3, 2000.0, 0);
  a.force[0] = vec3(7, 8, 9);
  a.rotation.omega[0] = vec3(10, 11, 12);
  a.rotation.torque[0] = vec3(13, 14, 15);
  // the addresses of a's fields, in the order each visitor meets them
  std::vector<const void*> every, zipped, moving;
  a.for_each_field([&](const auto& field) { every.push_back(&field); });
  particle_store<true>::zip_fields([&](auto& x, auto&) { zipped.push_back(&x); }, a, b);
  CHECK(zipped == every);
  particle_store<true>::zip_moving_fields([&](auto& x, auto&) { moving.push_back(&x); }, a, b);
  CHECK(moving == std::vector<const void*>{&a.position, &a.velocity, &a.force, &a.rotation.omega, &a.rotation.torque});
  // copying the moving fields of sphere 0 from a to b leaves b's radius, mass, species and 1/I
  particle_store<true>::zip_moving_fields([](auto& to, const auto& from) { to[0] = from[0]; }, b, a);
  CHECK(b.position[0] == a.position[0]);
  CHECK(b.velocity[0] == a.velocity[0]);
  CHECK(b.force[0] == a.force[0]);
  CHECK(b.rotation.omega[0] == a.rotation.omega[0]);
  CHECK(b.rotation.torque[0] == a.rotation.torque[0]);
  CHECK(b.radius[0] == 1e-3);
  CHECK(b.species[0] == 0);
  CHECK(b.rotation.inv_inertia[0] != a.rotation.inv_inertia[0]);
  particle_store<true>::zip_fields([](auto& to, const auto& from) { to[0] = from[0]; }, b, a);
  CHECK(b.radius[0] == a.radius[0]);
  CHECK(b.mass[0] == a.mass[0]);
  CHECK(b.species[0] == 1);
  CHECK(b.rotation.inv_inertia[0] == a.rotation.inv_inertia[0]);
  // a frictionless store has no spin or torque to visit
  particle_store<false> c, d;
  int n = 0;
  particle_store<false>::zip_moving_fields([&](auto&, auto&) { ++n; }, c, d);
  CHECK(n == 3);
}
