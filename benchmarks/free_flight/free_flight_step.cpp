// Skipping free flight against the step path on the paper's scene: one shaken state, then the
// same number of steps on each path, one thread; prints ns per particle-step per path and
// phase, the awake fraction, events per sphere-step, and the ratio skip/step.
//   free_flight_step [phi_l] [phi_s] [steps] [audit 0|1]   (defaults 0.2 1.0 50000 0; L = 50 mm)
// Run it on an idle machine; a run times both paths from the same state, so the ratio is
// measured within one run (docs/free-flight.md).
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <vector>

#include "paper_slab.hpp"

using namespace granular;
using paper_slab::sim_t;

namespace {
/// A simulation of state p at time t0 (the walls' phase of the run the state comes from).
sim_t make(const particle_store<true>& p, real L, real t0, bool skip, bool audit) {
  return paper_slab::make(p, L, run_settings{.t0 = t0, .profile = true, .skip_free_flight = skip, .audit_free_flight = audit});
}
} // namespace

int main(int argc, char** argv) {
  const real L = 0.05, phil = argc > 1 ? std::atof(argv[1]) : 0.2, phis = argc > 2 ? std::atof(argv[2]) : 1.0;
  const long steps = argc > 3 ? std::atol(argv[3]) : 50000;
  const bool audit = argc > 4 && std::atoi(argv[4]) == 1;
  const auto p = paper_slab::mixture(L, phil, phis, 1);
  auto warm = make(p, L, 0, false, false);
  warm.run(125000); // 0.05 s of shaking on the step path
  double ns[2] = {0, 0};
  for (int mode = 0; mode < 2; ++mode) {
    auto s = make(warm.particles(), L, warm.time(), mode == 1, audit);
    const auto t0 = std::chrono::steady_clock::now();
    s.run(steps);
    const double per = 1e9 / (static_cast<double>(steps) * static_cast<double>(s.particles().size()));
    ns[mode] = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count() * per;
    const auto& c = s.free_flight();
    const auto& pr = s.profile();
    const double sphere_steps = c.sphere_steps ? static_cast<double>(c.sphere_steps) : 1.0;
    std::printf("%s: %.2f ns/particle-step (integrate+sleep %.2f, neighbour %.2f, pairs %.2f, walls %.2f); awake %.4f; "
                "events/sphere-step %.5f; row refreshes/sphere-step %.5f; audit missed %llu, late %llu in %llu steps; "
                "list builds %zu\n",
                mode ? "skip" : "step", ns[mode], pr.integrate * per, pr.neighbor * per, pr.pairs * per, pr.walls * per,
                mode ? static_cast<double>(c.awake_sphere_steps) / sphere_steps : 1.0, static_cast<double>(c.events) / sphere_steps,
                static_cast<double>(c.row_refreshes) / sphere_steps, static_cast<unsigned long long>(c.audit_missed),
                static_cast<unsigned long long>(c.audit_late), static_cast<unsigned long long>(c.audit_steps), s.neighbor_builds());
  }
  std::printf("skip/step: %.3f (%zu spheres, phi_l %.2f, phi_s %.2f, %ld steps)\n", ns[1] / ns[0], warm.particles().size(), phil, phis,
              steps);
}
