// Skip against step in pairs: from each of many states of one long shaken run, both paths run
// the same span, and the difference of their time averages is taken within the pair. The two
// trajectories part by chaos within a few milliseconds, but the slow state of the scene (the
// clusters of large spheres) is shared for much longer, so the paired differences carry far
// less noise than differences between independent seeds: a bias of the skip path that acts
// per collision shows within one span. Prints the mean paired difference and its standard
// error for the temperatures per species, the kinetic energy and the contact counts, and the
// difference of T_h small against the time since the start of the span.
//   free_flight_paired [replicas=24] [span=125000] [spacing=50000] [warm=1250000] [phi_l=0.2]
//                      [phi_s=0.8] [L=0.05] [physical 1|0 = 1] [seed=1]
// (steps of dt = 4e-7 s; the defaults are 0.05 s spans 0.02 s apart after 0.5 s of shaking:
// about 30 minutes on one core at L = 50 mm). spacing = -1: each pair starts where the step
// run of the previous pair ended (consecutive spans, no extra chain steps: for long spans).
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <vector>

#include <granular/observe/granular_temperature.hpp>

#include "paper_slab.hpp"

using namespace granular;
using paper_slab::sim_t;

namespace {

constexpr int nq = 6;
const char* names[nq] = {"T_h small [m^2/s^2]", "T_z small", "T_h large", "T_z large", "pair contacts", "wall contacts"};
constexpr long sample_every = 100;

struct running {
  double sum = 0, sum2 = 0;
  long n = 0;
  void add(double x) { sum += x; sum2 += x * x; ++n; }
  double mean() const { return n ? sum / static_cast<double>(n) : NAN; }
  double error() const {
    if (n < 2) return NAN;
    const double m = mean();
    return std::sqrt(std::max(0.0, (sum2 / static_cast<double>(n) - m * m) / static_cast<double>(n - 1)));
  }
};

/// Samples of the quantities every sample_every steps over `span` steps.
std::vector<std::array<double, nq>> follow(sim_t& s, long span) {
  std::vector<std::array<double, nq>> out;
  for (long k = 0; k < span; k += sample_every) {
    s.run(sample_every);
    const auto T = temperatures(s.particles(), 2);
    out.push_back({T[1].horizontal, T[1].vertical, T[0].horizontal, T[0].vertical, static_cast<double>(s.pair_contacts()),
                   static_cast<double>(s.wall_contacts())});
  }
  return out;
}

} // namespace

int main(int argc, char** argv) {
  const int replicas = argc > 1 ? std::atoi(argv[1]) : 24;
  const long span = argc > 2 ? std::atol(argv[2]) : 125000, spacing = argc > 3 ? std::atol(argv[3]) : 50000;
  const long warm_steps = argc > 4 ? std::atol(argv[4]) : 1250000;
  const real phil = argc > 5 ? std::atof(argv[5]) : 0.2, phis = argc > 6 ? std::atof(argv[6]) : 0.8;
  const real L = argc > 7 ? std::atof(argv[7]) : 0.05;
  const convention cv = argc > 8 && std::atoi(argv[8]) == 0 ? convention::lammps_2021 : convention::physical;
  const unsigned seed = argc > 9 ? static_cast<unsigned>(std::atoi(argv[9])) : 1;
  if (replicas < 2 || span < sample_every || spacing < -1 || warm_steps < 0) {
    std::fprintf(stderr, "free_flight_paired: need replicas >= 2, span >= %ld, spacing >= 0 (or -1: consecutive), warm >= 0\n", sample_every);
    return 2;
  }
  auto chain = paper_slab::make(paper_slab::mixture(L, phil, phis, seed), L, run_settings{}, cv);
  chain.run(warm_steps);
  std::printf("%zu spheres, (%.2f, %.2f), L = %g m, %s, seed %u: %d replicas of %ld steps, %ld apart, after %ld steps\n",
              chain.particles().size(), phil, phis, L, cv == convention::physical ? "physical" : "lammps-2021", seed, replicas, span,
              spacing, warm_steps);
  running diff[nq], rel[nq], base[nq];
  const std::size_t bins = 10;
  const std::size_t per_bin = std::max<std::size_t>(1, static_cast<std::size_t>(span / sample_every) / bins);
  std::vector<running> by_time(bins);
  for (int r = 0; r < replicas; ++r) {
    // both paths from the chain's particles at the chain's time (the walls' phase), without
    // the contact histories (the same for both)
    auto step = paper_slab::make(chain.particles(), L, run_settings{.t0 = chain.time()}, cv);
    auto skip = paper_slab::make(chain.particles(), L, run_settings{.t0 = chain.time(), .skip_free_flight = true}, cv);
    const auto a = follow(step, span), b = follow(skip, span);
    double ma[nq] = {}, mb[nq] = {};
    for (std::size_t k = 0; k < a.size(); ++k)
      for (int q = 0; q < nq; ++q) {
        ma[q] += a[k][q] / static_cast<double>(a.size());
        mb[q] += b[k][q] / static_cast<double>(b.size());
      }
    for (int q = 0; q < nq; ++q) {
      diff[q].add(mb[q] - ma[q]);
      rel[q].add(mb[q] / ma[q] - 1);
      base[q].add(ma[q]);
    }
    for (std::size_t c = 0; c < bins; ++c) {
      double da = 0, db = 0;
      std::size_t m = 0;
      for (std::size_t k = c * per_bin; k < (c + 1) * per_bin && k < a.size(); ++k, ++m) {
        da += a[k][0];
        db += b[k][0];
      }
      if (m) by_time[c].add(db / da - 1);
    }
    std::printf("replica %d (t = %.3f s): T_h small step %.6g skip %.6g (%+.3f%%), T_h large %+.2f%%, pair contacts %+.2f%%, T_z large %+.2f%%, T_z small %+.3f%%\n", r,
                chain.time(), ma[0], mb[0], 100 * (mb[0] / ma[0] - 1), 100 * (mb[2] / ma[2] - 1), 100 * (mb[4] / ma[4] - 1), 100 * (mb[3] / ma[3] - 1),
                100 * (mb[1] / ma[1] - 1));
    std::fflush(stdout);
    if (spacing < 0) chain = step; // the next pair starts where this step run ended
    else chain.run(spacing);
  }
  std::printf("\npaired differences skip - step over %d replicas (mean +- standard error):\n", replicas);
  for (int q = 0; q < nq; ++q)
    std::printf("%-22s step %.6g: skip/step - 1 = %+.3f%% +- %.3f%%, z %+.2f\n", names[q], base[q].mean(), 100 * rel[q].mean(),
                100 * rel[q].error(), rel[q].mean() / rel[q].error());
  std::printf("\nT_h small, skip/step - 1 against time since the start of the span:\n");
  for (std::size_t c = 0; c < bins; ++c)
    std::printf("  %6.4f-%6.4f s: %+.3f%% +- %.3f%%\n", static_cast<double>(c * per_bin * sample_every) * chain.dt(),
                static_cast<double>((c + 1) * per_bin * sample_every) * chain.dt(), 100 * by_time[c].mean(), 100 * by_time[c].error());
}
