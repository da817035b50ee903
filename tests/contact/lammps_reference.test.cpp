// The lammps-2021 convention against Debian's LAMMPS (tests/data/lammps_reference.json,
// produced by tests/lammps/run_references.py): the same initial states, run for the same
// number of steps, give the same rebound velocities and spins, contact steps and peak values.
#include <catch2/catch.hpp>
#include <fstream>
#include <nlohmann/json.hpp>

#include <granular/contact/laws.hpp>
#include <granular/neighbor/all_pairs.hpp>
#include <granular/simulation.hpp>

using namespace granular;
using json = nlohmann::json;

namespace {
const json& reference() {
  static const json j = [] {
    std::ifstream f(GRANULAR_TEST_DATA_DIR "/lammps_reference.json");
    REQUIRE(f.good());
    return json::parse(f);
  }();
  return j;
}
vec3 v3(const json& a) { return vec3(a[0].get<double>(), a[1].get<double>(), a[2].get<double>()); }

using law = hertz_mindlin;
const std::vector<material> paper{material{3e9, 0.34, 0.7, 0.38, 1000}};

run_settings lammps_settings() {
  run_settings rs;
  rs.dt = 3e-7;
  rs.gravity.setZero();
  rs.overlap_limit = 0.9;
  rs.wall_lever_full_radius = true;
  return rs;
}

struct outcome {
  std::int64_t contact_steps = 0;
  real max_overlap = 0, max_force = 0;
};

void check_vec(const vec3& ours, const json& theirs, double scale) {
  for (int a = 0; a < 3; ++a) CHECK(ours[a] == Approx(theirs[a].get<double>()).margin(1e-9 * scale));
}
} // namespace

TEST_CASE("lammps-2021: sphere-sphere impacts match LAMMPS step for step", "[contact][lammps]") {
  for (const char* group : {"head_on_pair", "pair_oblique", "pair_oblique_unequal"})
    for (const auto& c : reference()[group]) {
      const auto& in = c["initial"];
      particle_store<true> p;
      p.add(v3(in["x1"]), v3(in["v1"]), 0.5 * c["d1"].get<double>(), 1000);
      p.add(v3(in["x2"]), v3(in["v2"]), 0.5 * c["d2"].get<double>(), 1000);
      simulation<scene<law, no_walls, open_boundary, all_pairs>> sim(
          p, material_pair_table<law>(paper, convention::lammps_2021), {}, {}, {}, {}, lammps_settings());
      outcome o;
      const auto& q = sim.particles();
      for (int k = 0; k < c["nsteps"].get<int>(); ++k) {
        sim.step();
        const real d = q.radius[0] + q.radius[1] - (q.position[0] - q.position[1]).norm();
        if (d > 0) {
          ++o.contact_steps;
          o.max_overlap = std::max(o.max_overlap, d);
          o.max_force = std::max(o.max_force, q.force[1].dot((q.position[1] - q.position[0]).normalized()));
        }
      }
      INFO(group << " d1 = " << c["d1"] << " d2 = " << c["d2"] << " theta = " << c["theta_deg"]);
      CHECK(o.contact_steps == c["contact_steps"].get<int>());
      CHECK(o.max_overlap == Approx(c["max_overlap"].get<double>()).epsilon(1e-8));
      CHECK(o.max_force == Approx(c["max_normal_force"].get<double>()).epsilon(1e-8));
      const auto& f = c["final"];
      check_vec(q.velocity[0], f["atom1"]["v"], 0.3);
      check_vec(q.velocity[1], f["atom2"]["v"], 0.3);
      check_vec(q.rotation.omega[0], f["atom1"]["omega"], 1000);
      check_vec(q.rotation.omega[1], f["atom2"]["omega"], 1000);
      if (std::string(group) == "head_on_pair") {
        const real vn = (q.velocity[1] - q.velocity[0]).x();
        CHECK(vn / 0.3 == Approx(c["restitution"].get<double>()).margin(5e-4)); // 3 decimals
      }
    }
}

TEST_CASE("lammps-2021: sphere-wall impacts match LAMMPS step for step", "[contact][lammps][wall]") {
  for (const char* group : {"wall_normal", "wall_oblique"})
    for (const auto& c : reference()[group]) {
      const auto& in = c["initial"];
      particle_store<true> p;
      p.add(v3(in["x"]), v3(in["v"]), 0.5 * c["d"].get<double>(), 1000);
      using walls = flat_walls<static_motion, 1>;
      simulation<scene<law, walls, open_boundary, all_pairs>> sim(
          p, material_pair_table<law>(paper, convention::lammps_2021),
          material_wall_table<law>(paper, paper[0], convention::lammps_2021), walls{{wall_plane{0.0, +1}}, {}}, {},
          {}, lammps_settings());
      outcome o;
      const auto& q = sim.particles();
      for (int k = 0; k < c["nsteps"].get<int>(); ++k) {
        sim.step();
        const real d = q.radius[0] - q.position[0].z();
        if (d > 0) {
          ++o.contact_steps;
          o.max_overlap = std::max(o.max_overlap, d);
          o.max_force = std::max(o.max_force, q.force[0].z());
        }
      }
      INFO(group << " d = " << c["d"] << " theta = " << c["theta_deg"]);
      CHECK(o.contact_steps == c["contact_steps"].get<int>());
      CHECK(o.max_overlap == Approx(c["max_overlap"].get<double>()).epsilon(1e-8));
      CHECK(o.max_force == Approx(c["max_normal_force"].get<double>()).epsilon(1e-8));
      check_vec(q.velocity[0], c["final"]["v"], 0.3);
      check_vec(q.rotation.omega[0], c["final"]["omega"], 1000);
      CHECK(q.velocity[0].z() / (0.3 * std::cos(c["theta_deg"].get<double>() * pi / 180)) ==
            Approx(c["restitution"].get<double>()).margin(5e-4));
    }
}

TEST_CASE("lammps-2021: static force probes to 4 digits", "[contact][lammps]") {
  const auto pp = law::params::from(pair_coefficients(paper[0], paper[0], convention::lammps_2021));
  const auto pw = law::params::from(wall_coefficients(paper[0], paper[0], convention::lammps_2021));
  CHECK(hertz::evaluate(pp.normal, 1e-6, 0.25e-3).force == Approx(0.035756).epsilon(5e-5));
  CHECK(hertz::evaluate(pw.normal, 1e-6, 0.5e-3).force == Approx(0.067760).epsilon(5e-5));
  const auto& probe = reference()["probes"]["pair"];
  CHECK(hertz::evaluate(pp.normal, 1e-6, 0.25e-3).force == Approx(probe["normal_force_static"].get<double>()).epsilon(1e-6));
  CHECK(pp.tangential.kt == Approx(probe["k_t"].get<double>()).epsilon(1e-6));
  CHECK(pw.tangential.kt == Approx(reference()["probes"]["wall"]["k_t"].get<double>()).epsilon(1e-6));
}
