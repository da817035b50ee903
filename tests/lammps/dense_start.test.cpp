// The lammps-2021 convention against Debian's LAMMPS on a dense shaken state that starts with
// contacts, pairs and walls (tests/data/lammps_dense_start.json, written by
// tests/lammps/dense_start.py from tests/data/lammps_dense_start.data): from the same data
// file, every sphere's force at the set-up call (LAMMPS's step 0, before the first step) and
// its velocity, spin and force after 1, 10 and 200 steps equal LAMMPS's to round-off, on the
// step engine and on the skip engine. Before the
// set-up evaluation wrote no history, the spheres in contact at t = 0 were off by up to
// 1e-3 m/s from step 1 on.
#include <catch2/catch.hpp>

#include <algorithm>
#include <fstream>
#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include <granular/boundary/periodic.hpp>
#include <granular/contact/laws.hpp>
#include <granular/contact/pair_table.hpp>
#include <granular/io/lammps_data.hpp>
#include <granular/neighbor/verlet_list.hpp>
#include <granular/scene.hpp>
#include <granular/simulation.hpp>
#include <granular/walls/flat_walls.hpp>

using namespace granular;
using json = nlohmann::json;

namespace {

using sim_t = simulation<scene<hertz_mindlin, slab_walls<sinusoidal_motion>, periodic_xy, verlet_list>>;

const json& reference() {
  static const json j = [] {
    std::ifstream f(GRANULAR_TEST_DATA_DIR "/lammps_dense_start.json");
    REQUIRE(f.good());
    return json::parse(f);
  }();
  return j;
}

real num(const char* key) { return reference()["scene"][key].get<real>(); }

/// The scene of `vibrated_mixture --init-from DATA --convention lammps-2021 --wall-motion
/// lammps-wiggle` (benchmarks/lammps_scene/common.py, Scene.vm_args), built by the library.
sim_t make(bool skip) {
  const std::string data = GRANULAR_TEST_DATA_DIR "/" + reference()["data"].get<std::string>();
  slab_state_point sp;
  sp.H = num("H");
  particle_store<true> p = slab_from_lammps_data(read_lammps_data(data), data, sp);
  const material m{num("E"), num("nu"), num("e"), num("mu"), num("rho")};
  const std::vector<material> species{m, m};
  run_settings rs;
  rs.dt = num("dt");
  rs.gravity = vec3(0, 0, -num("g"));
  rs.wall_lever_full_radius = true;
  rs.skip_free_flight = skip;
  periodic_xy box;
  box.length = vec3(sp.L, sp.L, 0);
  return sim_t(std::move(p), material_pair_table<hertz_mindlin>(species, convention::lammps_2021),
               material_wall_table<hertz_mindlin>(species, m, convention::lammps_2021),
               make_slab(num("H"), sinusoidal_motion::lammps_wiggle(num("A"), num("omega"))), box, verlet_list(num("skin")), rs);
}

/// Largest |ours - LAMMPS| over all spheres and components, and the largest |LAMMPS| value.
struct deviation {
  real worst = 0, scale = 0;
};
deviation compare(const std::vector<vec3>& ours, const json& theirs) {
  REQUIRE(theirs.size() == ours.size());
  deviation d;
  for (std::size_t i = 0; i < ours.size(); ++i)
    for (int a = 0; a < 3; ++a) {
      const real t = theirs[i][a].get<real>();
      d.worst = std::max(d.worst, std::abs(ours[i][a] - t));
      d.scale = std::max(d.scale, std::abs(t));
    }
  return d;
}

/// Velocities, spins and forces of frame `step` equal LAMMPS's within `rel` of the largest value.
void check_frame(const sim_t& s, int step, real rel) {
  const json& f = reference()["frames"][std::to_string(step)];
  const auto& p = s.particles();
  const deviation v = compare(p.velocity, f["v"]), w = compare(p.rotation.omega, f["omega"]), F = compare(p.force, f["f"]);
  INFO("step " << step << ": max |dv| = " << v.worst << " m/s (max |v| " << v.scale << "), max |dw| = " << w.worst
               << " rad/s (max |w| " << w.scale << "), max |dF| = " << F.worst << " N (max |F| " << F.scale << ")");
  CHECK(v.worst <= rel * v.scale);
  CHECK(w.worst <= rel * w.scale);
  CHECK(F.worst <= rel * F.scale);
}

} // namespace

TEST_CASE("lammps-2021: the reference state starts with pair and wall contacts, some sliding", "[lammps][setup]") {
  const json& st = reference()["start"];
  CHECK(st["pair_contacts"].get<int>() >= 10);
  CHECK(st["wall_contacts"].get<int>() >= 3);
  // contacts whose dashpot force is above the Coulomb limit at set-up: LAMMPS gives them F_t = 0
  CHECK(st["pairs_above_coulomb_at_setup"].get<int>() > 0);
  CHECK(st["walls_above_coulomb_at_setup"].get<int>() > 0);
  const sim_t s = make(false);
  CHECK(s.pair_contacts() == st["pair_contacts"].get<std::size_t>());
  CHECK(s.wall_contacts() == st["wall_contacts"].get<std::size_t>());
}

TEST_CASE("lammps-2021: a dense start with contacts follows LAMMPS for 200 steps, both engines", "[lammps][setup][skip]") {
  // Round-off only: the two codes sum forces in different orders (and the skip engine moves a
  // sleeper on its exact parabola, not by Verlet's drift), and the contacts amplify those last
  // bits step by step. Measured, relative to the largest value: 2e-15 at set-up, 3e-15 at
  // step 1, 1.4e-12 at step 10, 2.3e-10 at step 200 (skip engine; the step engine 10-100 times
  // less). A set-up call that caps an empty spring is off by 0.013 N at set-up (5% of the
  // largest force); one that writes the history, or caps, by 4.8e-3 m/s from step 1 on.
  const std::pair<int, real> frames[] = {{1, 1e-13}, {10, 1e-11}, {200, 1e-9}};
  for (const bool skip : {false, true}) {
    INFO((skip ? "skip engine" : "step engine"));
    sim_t s = make(skip);
    check_frame(s, 0, 1e-13); // the set-up call: no step yet
    int done = 0;
    for (const auto& [step, rel] : frames) {
      s.run(step - done);
      done = step;
      check_frame(s, step, rel);
    }
  }
}
