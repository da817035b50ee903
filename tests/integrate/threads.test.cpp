// OpenMP: the trajectory is bit-identical for any thread count (contacts are evaluated per
// thread and applied in neighbour-list order), and a fault names the same sphere.
#include <catch2/catch.hpp>

#include <granular/granular.hpp>
#include <granular/setup/slab_packing.hpp>

#include <string>

using namespace granular;

namespace {
using sc = scene<hertz_mindlin, slab_walls<sinusoidal_motion>, periodic_xy, verlet_list>;
simulation<sc> make(int threads, const particle_store<true>& p) {
  const std::vector<material> m{material{}, material{}};
  periodic_xy box;
  box.length = vec3(0.02, 0.02, 0);
  run_settings rs;
  rs.threads = threads;
  return simulation<sc>(p, material_pair_table<hertz_mindlin>(m, convention::lammps_2021),
                        material_wall_table<hertz_mindlin>(m, m[0], convention::lammps_2021),
                        make_slab(3.5e-3, sinusoidal_motion::paper(0.31e-3, 890)), box, verlet_list(2e-4), rs);
}

/// The fault that stops 200 steps from p on `threads` threads (kind -1: none was raised).
struct fault_seen {
  std::int64_t particle = -1, step = -1;
  int kind = -1;
  std::string what;
};
fault_seen fault_of(int threads, const particle_store<true>& p) {
  auto s = make(threads, p);
  try {
    s.run(200);
  } catch (const simulation_error& e) {
    return {e.particle, e.step, static_cast<int>(e.kind), e.what()};
  }
  return {};
}
} // namespace

TEST_CASE("bit-identical trajectories for 1, 2 and 3 threads", "[integrate][threads]") {
  particle_store<true> p;
  pack_slab(p, {{12, 3e-3, 0}, {450, 1e-3, 0}}, 0.02, 3.5e-3, 1000, initial_layout::random, 4);
  auto a = make(1, p);
  a.run(8000);
  REQUIRE(a.neighbor_builds() > 3);
  REQUIRE(a.pair_contacts() + a.wall_contacts() > 0);
  for (int t : {2, 3}) {
    auto b = make(t, p);
    for (int k = 0; k < 4; ++k) b.run(2000); // split runs give the same result too
    INFO("threads = " << t);
    CHECK(a.particles().position == b.particles().position);
    CHECK(a.particles().velocity == b.particles().velocity);
    CHECK(a.particles().rotation.omega == b.particles().rotation.omega);
    CHECK(a.pair_histories() == b.pair_histories());
    CHECK(a.pairs().partner == b.pairs().partner);
    CHECK(a.neighbor_builds() == b.neighbor_builds());
  }
}

TEST_CASE("a fault found by several threads names the same sphere as the serial loop", "[integrate][threads][sentinel]") {
  // A grid of small spheres; three of them driven into the floor fail at the same step.
  particle_store<true> p;
  for (int k = 0; k < 64; ++k)
    p.add(vec3(1e-3 + 2.5e-3 * (k % 8), 1e-3 + 2.5e-3 * (k / 8), 1.5e-3), vec3::Zero(), 0.5e-3, 1000, 1);
  for (std::size_t i : {50u, 40u, 61u}) {
    p.position[i].z() = 0.6e-3;
    p.velocity[i] = vec3(0, 0, -400);
  }
  const fault_seen one = fault_of(1, p), two = fault_of(2, p);
  CHECK(one.particle == 40); // the lowest index among simultaneous faults
  CHECK(two.particle == one.particle);
  CHECK(two.step == one.step);
}

TEST_CASE("a pair overlap fault seen by several threads is the serial loop's fault", "[integrate][threads][sentinel]") {
  // Two head-on pairs at 300 m/s, one in each thread's block, plus a sphere driven into the
  // floor in the same step: every thread count reports the same pair fault (pairs are checked
  // before walls, as in the serial loop) at the same step, with the same message.
  particle_store<true> p;
  for (int k = 0; k < 64; ++k)
    p.add(vec3(1e-3 + 2.5e-3 * (k % 8), 1e-3 + 2.5e-3 * (k / 8), 1.75e-3), vec3::Zero(), 0.5e-3, 1000, 1);
  for (std::size_t i : {9u, 49u}) {
    p.position[i].x() = p.position[i - 1].x() + 1.05e-3;
    p.velocity[i] = vec3(-300, 0, 0);
    p.velocity[i - 1] = vec3(300, 0, 0);
  }
  p.position[30].z() = 0.6e-3;
  p.velocity[30] = vec3(0, 0, -300);
  const fault_seen one = fault_of(1, p);
  CHECK(one.kind == static_cast<int>(fault::overlap));
  CHECK(one.what.find("with sphere") != std::string::npos);
  for (int t : {2, 3}) {
    INFO("threads = " << t);
    const fault_seen f = fault_of(t, p);
    CHECK(f.particle == one.particle);
    CHECK(f.step == one.step);
    CHECK(f.what == one.what);
    CHECK(f.kind == one.kind);
  }
}
