// Random initial velocities: zero mean, the requested spread, reproducible, independent of the
// positions' draws, and refused when negative.
#include <catch2/catch.hpp>

#include <cmath>

#include <granular/core/particles.hpp>
#include <granular/setup/initial_velocities.hpp>

using namespace granular;

namespace {
particle_store<false> spheres(std::size_t n) {
  particle_store<false> p;
  for (std::size_t i = 0; i < n; ++i) p.add(vec3(0.001 * i, 0, 0.002), vec3(1, 2, 3), 5e-4, 1000, 0);
  return p;
}
} // namespace

TEST_CASE("initial velocities: no net drift, rms per component as asked, same seed same draws", "[setup]") {
  auto p = spheres(20000);
  const real rms = 0.03;
  draw_initial_velocities(p, rms, 7);
  vec3 sum = vec3::Zero(), sq = vec3::Zero();
  for (const auto& v : p.velocity) {
    sum += v;
    sq += v.cwiseProduct(v);
  }
  CHECK(sum.norm() / p.size() < 1e-15); // equal masses: zero mean velocity is zero momentum
  // rms of 20000 normal draws: relative standard error 1/sqrt(2n) = 0.5%; 5 errors allowed
  for (int k = 0; k < 3; ++k) CHECK(std::sqrt(sq[k] / p.size()) == Approx(rms).epsilon(0.025));
  CHECK(std::abs(p.velocity[0].x() - p.velocity[1].x()) > 0);

  auto q = spheres(20000);
  draw_initial_velocities(q, rms, 7);
  CHECK(q.velocity == p.velocity);
  draw_initial_velocities(q, rms, 8);
  CHECK(q.velocity != p.velocity);
  CHECK(q.position == p.position);
}

TEST_CASE("initial velocities: no net momentum for unequal masses", "[setup]") {
  particle_store<false> p;
  for (std::size_t i = 0; i < 1000; ++i) p.add(vec3(0.001 * i, 0, 0.002), vec3::Zero(), i % 10 ? 5e-4 : 1.5e-3, 1000, 0);
  draw_initial_velocities(p, 0.05, 3);
  vec3 momentum = vec3::Zero(), mean = vec3::Zero();
  real scale = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    momentum += p.mass[i] * p.velocity[i];
    mean += p.velocity[i];
    scale += p.mass[i] * p.velocity[i].norm();
  }
  CHECK(momentum.norm() < 1e-14 * scale);
  CHECK(mean.norm() / p.size() > 1e-4); // the large spheres (27 times heavier) are not at the mean velocity
}

TEST_CASE("initial velocities: rms 0 is exactly at rest (+0), an empty store is left alone, a negative or NaN rms is refused", "[setup]") {
  auto p = spheres(10);
  draw_initial_velocities(p, 0.0, 1);
  for (const auto& v : p.velocity)
    for (int k = 0; k < 3; ++k) {
      CHECK(v[k] == 0.0);
      CHECK_FALSE(std::signbit(v[k]));
    }
  particle_store<false> empty;
  draw_initial_velocities(empty, 0.1, 1);
  CHECK(empty.size() == 0);
  CHECK_THROWS_AS(draw_initial_velocities(p, -0.1, 1), invalid_parameter);
  CHECK_THROWS_AS(draw_initial_velocities(p, std::nan(""), 1), invalid_parameter);
}
