// Would spatial order pay on the skip path? The skip path cannot renumber yet (its sleep
// states, events and rows are indexed by slot), but its speed from a state whose spheres are
// in cell order against the same state in set-up order shows what renumbering could buy while
// the order lasts. From one shaken step-path state, both skip runs start without contact
// histories at the state's wall phase; the step path is timed from the same states as a
// reference. Interleaved repeats, medians, ratios within each repeat.
//   skip_order [steps=50000] [repeats=3] [phi_l=0.2] [phi_s=1.0] [L=0.05] [warm=125000]
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <vector>

#include <granular/neighbor/spatial_order.hpp>

#include "paper_slab.hpp"

using namespace granular;
using paper_slab::sim_t;

namespace {

double ns_per_particle_step(const particle_store<true>& p, real L, real t0, bool skip, long steps) {
  auto s = paper_slab::make(p, L, run_settings{.t0 = t0, .skip_free_flight = skip});
  const auto a = std::chrono::steady_clock::now();
  s.run(steps);
  const auto b = std::chrono::steady_clock::now();
  return std::chrono::duration<double, std::nano>(b - a).count() / (static_cast<double>(steps) * static_cast<double>(p.size()));
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

} // namespace

int main(int argc, char** argv) {
  const long steps = argc > 1 ? std::atol(argv[1]) : 50000;
  const int repeats = argc > 2 ? std::atoi(argv[2]) : 3;
  const real phil = argc > 3 ? std::atof(argv[3]) : 0.2, phis = argc > 4 ? std::atof(argv[4]) : 1.0;
  const real L = argc > 5 ? std::atof(argv[5]) : 0.05;
  const long warm = argc > 6 ? std::atol(argv[6]) : 125000;
  if (steps < 1 || repeats < 1 || warm < 0) {
    std::fprintf(stderr, "skip_order: need steps >= 1, repeats >= 1, warm >= 0\n");
    return 2;
  }
  auto chain = paper_slab::make(paper_slab::mixture(L, phil, phis, 1), L, run_settings{});
  chain.run(warm);
  const particle_store<true> plain = chain.particles();
  particle_store<true> sorted = plain;
  apply_order(sorted, cell_order(sorted)); // as simulation::renumber does
  std::printf("%zu spheres, (%.2f, %.2f), L = %g m, %ld steps per run from t = %.3f s, %d repeats\n", plain.size(), phil, phis, L,
              steps, chain.time(), repeats);
  std::vector<double> skip_plain, skip_sorted, step_plain, step_sorted, r_skip, r_step;
  for (int r = 0; r < repeats; ++r) {
    skip_plain.push_back(ns_per_particle_step(plain, L, chain.time(), true, steps));
    skip_sorted.push_back(ns_per_particle_step(sorted, L, chain.time(), true, steps));
    step_plain.push_back(ns_per_particle_step(plain, L, chain.time(), false, steps));
    step_sorted.push_back(ns_per_particle_step(sorted, L, chain.time(), false, steps));
    r_skip.push_back(skip_plain.back() / skip_sorted.back());
    r_step.push_back(step_plain.back() / step_sorted.back());
    std::printf("repeat %d: skip %.2f (set-up order) %.2f (cell order), step %.2f / %.2f ns per particle-step\n", r, skip_plain.back(),
                skip_sorted.back(), step_plain.back(), step_sorted.back());
  }
  std::printf("medians: skip %.2f -> %.2f ns (cell order %.2fx faster), step %.2f -> %.2f ns (%.2fx)\n", median(skip_plain),
              median(skip_sorted), median(r_skip), median(step_plain), median(step_sorted), median(r_step));
}
