// Random initial velocities: zero mean, the requested spread, reproducible, independent of the
// positions' draws, and refused when negative.
#include <catch2/catch.hpp>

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
  CHECK(sum.norm() / p.size() < 1e-15);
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

TEST_CASE("initial velocities: rms 0 is at rest, a negative or NaN rms is refused", "[setup]") {
  auto p = spheres(10);
  draw_initial_velocities(p, 0.0, 1);
  for (const auto& v : p.velocity) CHECK(v == vec3::Zero());
  CHECK_THROWS_AS(draw_initial_velocities(p, -0.1, 1), invalid_parameter);
  CHECK_THROWS_AS(draw_initial_velocities(p, std::nan(""), 1), invalid_parameter);
}
