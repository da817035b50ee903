// Skip against step over many seeds on a small shaken mixture: per seed and path, the means of
// the kinetic energy per small and per large sphere and of the pair and wall contact counts
// over [from, steps) (sampled every 100 steps); printed as mean +- standard error over seeds
// and the difference in units of the combined error. A statistical check that sleeping changes
// no physics (docs/free-flight.md); the default takes about 8 minutes on one core.
//   free_flight_seeds [seeds=48] [steps=750000] [from=250000] [L=0.02] [physical 1|0 = 1]
#include <cmath>
#include <cstdio>
#include <cstdlib>

#include "paper_slab.hpp"

using namespace granular;

int main(int argc, char** argv) {
  const int seeds = argc > 1 ? std::atoi(argv[1]) : 48;
  const long steps = argc > 2 ? std::atol(argv[2]) : 750000, from = argc > 3 ? std::atol(argv[3]) : 250000;
  const real L = argc > 4 ? std::atof(argv[4]) : 0.02;
  const convention cv = argc > 5 && std::atoi(argv[5]) == 0 ? convention::lammps_2021 : convention::physical;
  if (seeds < 2 || from < 0 || steps <= from) {
    std::fprintf(stderr, "free_flight_seeds: need seeds >= 2 and 0 <= from < steps\n");
    return 2;
  }
  double sum[2][4] = {}, sum2[2][4] = {};
  for (int seed = 1; seed <= seeds; ++seed) {
    const auto p = paper_slab::mixture(L, 0.2, 0.8, static_cast<unsigned>(seed));
    for (int path = 0; path < 2; ++path) {
      auto s = paper_slab::make(p, L, run_settings{.skip_free_flight = path == 1}, cv);
      s.run(from);
      double acc[4] = {};
      long samples = 0;
      for (long k = from; k < steps; k += 100, ++samples) {
        s.run(100);
        const auto& q = s.particles();
        double ke[2] = {0, 0}, count[2] = {0, 0};
        for (std::size_t i = 0; i < q.size(); ++i) {
          const int large = q.radius[i] > 1e-3;
          ke[large] += 0.5 * q.mass[i] * q.velocity[i].squaredNorm();
          count[large] += 1;
        }
        acc[0] += ke[0] / count[0];
        acc[1] += ke[1] / count[1];
        acc[2] += static_cast<double>(s.pair_contacts());
        acc[3] += static_cast<double>(s.wall_contacts());
      }
      for (int j = 0; j < 4; ++j) {
        const double v = acc[j] / static_cast<double>(samples);
        sum[path][j] += v;
        sum2[path][j] += v * v;
      }
    }
  }
  const char* names[4] = {"KE per small sphere [J]", "KE per large sphere [J]", "pair contacts", "wall contacts"};
  std::printf("%d seeds, L = %g m, (0.2, 0.8), steps %ld-%ld, %s\n", seeds, L, from, steps,
              cv == convention::physical ? "physical" : "lammps-2021");
  for (int j = 0; j < 4; ++j) {
    double m[2], e[2];
    for (int path = 0; path < 2; ++path) {
      m[path] = sum[path][j] / seeds;
      e[path] = std::sqrt(std::max(0.0, sum2[path][j] / seeds - m[path] * m[path]) * seeds / (seeds - 1) / seeds);
    }
    std::printf("%-24s step %.6g +- %.2g, skip %.6g +- %.2g: skip/step - 1 = %+.3f%% +- %.3f%%, z %+.2f\n", names[j], m[0], e[0], m[1],
                e[1], 100 * (m[1] / m[0] - 1), 100 * std::hypot(e[0], e[1]) / m[0], (m[1] - m[0]) / std::hypot(e[0], e[1]));
  }
}
