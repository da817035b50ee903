#pragma once
// The check that the skip engine follows the step engine: over `steps` steps from the same
// state, the same sequence of (pair, wall) contact counts at every step, and positions within
// 1e-9 m at the end (the engines differ only in rounding: free flight is an exact parabola).
#include <catch2/catch.hpp>

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <vector>

#include <granular/integrate/integrate.hpp>

template <class Sim>
void check_skip_follows_step(Sim& step, Sim& skip, std::int64_t steps) {
  using namespace granular;
  std::vector<std::size_t> a, b;
  integrate(step, steps, every(1, [&](const Sim& s) { a.push_back(s.pair_contacts() * 1000 + s.wall_contacts()); }));
  integrate(skip, steps, every(1, [&](const Sim& s) { b.push_back(s.pair_contacts() * 1000 + s.wall_contacts()); }));
  CHECK(a == b);
  real worst = 0;
  for (std::size_t i = 0; i < step.particles().size(); ++i) {
    vec3 d = step.particles().position[i] - skip.particles().position[i];
    step.boundary().minimum_image(d);
    worst = std::max(worst, d.norm());
  }
  INFO("largest position difference after " << steps << " steps: " << worst << " m");
  CHECK(worst < 1e-9);
}
