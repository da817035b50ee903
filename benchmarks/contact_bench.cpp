// One contact-kernel evaluation per sphere pair (kinematics + law: Hertz normal, damping,
// tangential spring with its history, torques), in ns per pair, over a batch of 4096 pairs
// with random overlaps, velocities and spins (so that nothing is constant-folded and both the
// sticking and the Coulomb-sliding branches occur).
#include <benchmark/benchmark.h>

#include <cstddef>
#include <random>
#include <vector>

#include <granular/contact/interaction.hpp>
#include <granular/contact/laws.hpp>
#include <granular/contact/pair_table.hpp>
#include <granular/core/particles.hpp>

using namespace granular;

namespace {

constexpr std::size_t n_pairs = 4096;

template <class Law>
typename Law::params params_of() {
  return Law::params::from(pair_coefficients(material{}, material{}, convention::lammps_2021));
}
template <>
hooke_coulomb::params params_of<hooke_coulomb>() {
  return {{2e4}, linear_damping::params::from_restitution(0.7), {6e3, 0.38, 1.0}};
}
template <>
hooke_frictionless::params params_of<hooke_frictionless>() {
  return {{2e4}, linear_damping::params::from_restitution(0.7), {}};
}

struct batch {
  particle_store<true> p; // spheres 2k and 2k+1 form pair k
  std::vector<vec3> d;
  std::vector<real> r2;
};

batch make_batch() {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<real> u(-1.0, 1.0);
  batch b;
  for (std::size_t k = 0; k < n_pairs; ++k) {
    const real ri = (k % 3 == 0) ? 1.5e-3 : 5e-4, rj = (k % 2 == 0) ? 5e-4 : 1.5e-3;
    vec3 n(u(rng), u(rng), u(rng));
    n.normalize();
    const real delta = 1e-6 * (1.05 + u(rng)); // 0.05 .. 2 um
    const vec3 xj = vec3::Zero(), xi = (ri + rj - delta) * n;
    b.p.add(xi, vec3(u(rng), u(rng), u(rng)) * 0.3, ri, 1000.0);
    b.p.add(xj, vec3(u(rng), u(rng), u(rng)) * 0.3, rj, 1000.0);
    b.p.rotation.omega[2 * k] = vec3(u(rng), u(rng), u(rng)) * 300.0;
    b.p.rotation.omega[2 * k + 1] = vec3(u(rng), u(rng), u(rng)) * 300.0;
    b.d.push_back(xi - xj);
    b.r2.push_back((xi - xj).squaredNorm());
  }
  return b;
}

template <class Law>
void BM_contact_kernel(benchmark::State& state) {
  const batch b = make_batch();
  const typename Law::params prm = params_of<Law>();
  std::vector<typename Law::history_type> hist(n_pairs);
  if constexpr (Law::has_friction)
    for (auto& h : hist) h.setZero();
  const real dt = 3e-7;
  vec3 acc = vec3::Zero();
  for (auto _ : state) {
    for (std::size_t k = 0; k < n_pairs; ++k) {
      const contact_result c = sphere_contact<Law>(b.p, static_cast<index_t>(2 * k), static_cast<index_t>(2 * k + 1),
                                                   b.d[k], b.r2[k], prm, hist[k], dt);
      acc += c.force_i;
      if constexpr (Law::has_friction) acc += c.torque_i + c.torque_j;
    }
    benchmark::DoNotOptimize(acc);
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations() * n_pairs));
  state.counters["per_pair"] = benchmark::Counter(static_cast<double>(n_pairs),
                                                  benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
}

} // namespace

BENCHMARK_TEMPLATE(BM_contact_kernel, hertz_mindlin);
BENCHMARK_TEMPLATE(BM_contact_kernel, hertz_frictionless);
BENCHMARK_TEMPLATE(BM_contact_kernel, hooke_coulomb);
BENCHMARK_TEMPLATE(BM_contact_kernel, hooke_frictionless);
