// Verlet-list build (cell grids per size class, stencil search, sorted half list) for the
// paper's binary scene: 3 mm and 1 mm spheres in a 3.5 mm slab, periodic in x and y,
// (phi_l, phi_s) = (0.2, 1.0), skin 0.2 mm; N from 814 to 13015 via the box side L.
// The build should grow as O(N).
#include <benchmark/benchmark.h>

#include <cstdint>

#include <granular/neighbor/all_pairs.hpp>

#include "bench_scene.hpp"

using namespace granular;

namespace {

bench::paper_scene scene_of(const benchmark::State& state) {
  bench::paper_scene s;
  s.L = static_cast<real>(state.range(0)) * 1e-3;
  return s;
}

void BM_verlet_build(benchmark::State& state) {
  const bench::paper_scene s = scene_of(state);
  const auto p = bench::place<false>(s);
  periodic_xy box;
  box.length = vec3(s.L, s.L, 1.0);
  verlet_list v(s.skin);
  pair_list out;
  for (auto _ : state) {
    v.build(p, box, out);
    benchmark::DoNotOptimize(out.partner.data());
    benchmark::ClobberMemory();
  }
  const auto n = static_cast<double>(p.size());
  state.SetComplexityN(static_cast<std::int64_t>(p.size()));
  state.counters["N"] = n;
  state.counters["pairs_per_particle"] = static_cast<double>(out.pairs()) / n;
  state.counters["per_particle"] =
      benchmark::Counter(n, benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
}

// The reference: all pairs, for comparison at the smallest sizes (O(N^2) memory).
void BM_all_pairs_build(benchmark::State& state) {
  const bench::paper_scene s = scene_of(state);
  const auto p = bench::place<false>(s);
  periodic_xy box;
  box.length = vec3(s.L, s.L, 1.0);
  all_pairs a;
  pair_list out;
  for (auto _ : state) {
    a.build(p, box, out);
    benchmark::DoNotOptimize(out.partner.data());
    benchmark::ClobberMemory();
  }
  state.SetComplexityN(static_cast<std::int64_t>(p.size()));
  state.counters["N"] = static_cast<double>(p.size());
}

} // namespace

BENCHMARK(BM_verlet_build)->Arg(25)->Arg(35)->Arg(50)->Arg(70)->Arg(100)
    ->Unit(benchmark::kMicrosecond)->Complexity(benchmark::oN);
BENCHMARK(BM_all_pairs_build)->Arg(25)->Arg(35)->Unit(benchmark::kMicrosecond)->Complexity(benchmark::oNSquared);
