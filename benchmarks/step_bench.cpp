// One whole simulation step (kick, drift, rebuild check/rebuild, pair and wall forces, kick) of
// the paper's scene at L = 50 mm, (phi_l, phi_s) = (0.2, 1.0): 71 large + 3183 small spheres,
// after 20000 steps of warm-up; reported as time per particle-step. Frictional (the paper's
// Hertz-Mindlin) vs frictionless (Hertz + Tsuji): what rotation, histories and torques cost.
// Then the growth with N at fixed density, via the box side L.
#include <benchmark/benchmark.h>

#include <cstdint>

#include "bench_scene.hpp"

using namespace granular;

namespace {

template <class Law>
void run_steps(benchmark::State& state, const bench::paper_scene& s) {
  auto sim = bench::warmed<Law>(s); // a copy: every run starts from the same warmed state
  const auto builds0 = sim.neighbor_builds();
  const auto n = static_cast<double>(sim.particles().size());
  for (auto _ : state) {
    sim.step();
  }
  benchmark::DoNotOptimize(sim.particles().position.data());
  state.SetComplexityN(static_cast<std::int64_t>(n));
  // Seconds per particle-step (kInvert of a rate): printed with an SI prefix, e.g. "30n" = 30 ns.
  state.counters["per_particle_step"] =
      benchmark::Counter(n, benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
  state.counters["N"] = n;
  state.counters["pair_contacts"] = static_cast<double>(sim.pair_contacts());
  state.counters["rebuild_every"] =
      static_cast<double>(state.iterations()) / static_cast<double>(std::max<std::size_t>(1, sim.neighbor_builds() - builds0));
}

template <class Law>
void BM_step_paper_L50(benchmark::State& state) {
  run_steps<Law>(state, bench::paper_scene{});
}

template <class Law>
void BM_step_scaling(benchmark::State& state) {
  bench::paper_scene s;
  s.L = static_cast<real>(state.range(0)) * 1e-3;
  run_steps<Law>(state, s);
}

} // namespace

BENCHMARK_TEMPLATE(BM_step_paper_L50, hertz_mindlin)->Unit(benchmark::kMicrosecond)->MinTime(2.0);
BENCHMARK_TEMPLATE(BM_step_paper_L50, hertz_frictionless)->Unit(benchmark::kMicrosecond)->MinTime(2.0);
// L = 25 ... 100 mm: N = 814 ... 13015 at (0.2, 1.0).
BENCHMARK_TEMPLATE(BM_step_scaling, hertz_mindlin)
    ->Arg(25)->Arg(35)->Arg(50)->Arg(70)->Arg(100)
    ->Unit(benchmark::kMicrosecond)->MinTime(1.0)->Complexity(benchmark::oN);
