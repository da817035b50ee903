// Every neighbour search gives the forces of the all-pairs reference, on random
// polydisperse configurations with size ratio 4 in periodic boxes, some only three large
// diameters wide so that contacts through periodic images are common; at construction and
// after many steps with rebuilds; and tangential histories survive the rebuilds.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

#include <granular/boundary/periodic.hpp>
#include <granular/contact/laws.hpp>
#include <granular/contact/pair_table.hpp>
#include <granular/neighbor/all_pairs.hpp>
#include <granular/neighbor/verlet_list.hpp>
#include <granular/scene.hpp>
#include <granular/simulation.hpp>

#include "random_config.hpp"

using namespace granular;
using granular::test::config_spec;

namespace {

// --- parameters per law ---------------------------------------------------------------------
template <class Law>
pair_table<typename Law::params> table_for() {
  material a{}, b{};
  b.youngs_modulus = 5e9; // unequal species: the table's mixing is exercised too
  b.friction = 0.5;
  return material_pair_table<Law>({a, b}, convention::lammps_2021);
}
template <>
pair_table<hooke_coulomb::params> table_for<hooke_coulomb>() {
  return pair_table<hooke_coulomb::params>(2, [](std::size_t a, std::size_t b) {
    const real kn = 2e4 * (1.0 + 0.5 * static_cast<real>(a + b));
    return hooke_coulomb::params{{kn}, linear_damping::params::from_restitution(0.7), {0.3 * kn, 0.4, 1.0}};
  });
}

template <unsigned Mask>
periodic<Mask> box_of(const vec3& L) {
  periodic<Mask> b;
  b.length = L;
  return b;
}

run_settings settings(real dt = 2e-7) {
  run_settings rs;
  rs.dt = dt;
  rs.gravity.setZero();
  rs.overlap_limit = 0.9;
  return rs;
}

/// The all-pairs list, rebuilt (and the positions wrapped) whenever a Verlet list with the
/// same skin would rebuild. With it, reference and Verlet runs wrap positions at the same
/// steps and follow the same floating-point trajectory, so their forces can be compared after
/// any number of steps at rounding level. It inherits the Verlet list's rebuild criterion and
/// only replaces the list it hands to the simulation by all pairs.
struct all_pairs_synced : verlet_list {
  using verlet_list::verlet_list;
  template <class P, class B>
  void build(const P& p, const B& b, pair_list& out) {
    verlet_list::build(p, b, scratch); // records the reference positions
    all_pairs{}.build(p, b, out);
  }
  pair_list scratch;
};

struct deviation {
  real force = 0, torque = 0;
};

/// max_i |F_a,i - F_b,i| / max_i |F_a,i| (and the same for torques).
template <class SimA, class SimB>
deviation compare(const SimA& a, const SimB& b) {
  const auto& p = a.particles();
  const auto& q = b.particles();
  REQUIRE(p.size() == q.size());
  real fmax = 0, df = 0, tmax = 0, dtq = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    fmax = std::max(fmax, p.force[i].norm());
    df = std::max(df, (p.force[i] - q.force[i]).norm());
    if constexpr (SimA::has_friction) {
      tmax = std::max(tmax, p.rotation.torque[i].norm());
      dtq = std::max(dtq, (p.rotation.torque[i] - q.rotation.torque[i]).norm());
    }
  }
  deviation d;
  d.force = fmax > 0 ? df / fmax : df;
  d.torque = tmax > 0 ? dtq / tmax : dtq;
  return d;
}

struct geometry {
  std::string name;
  config_spec spec;
};

std::vector<geometry> xyz_geometries(real max_overlap) {
  std::vector<geometry> g;
  config_spec tiny; // 3 large diameters wide: most large spheres touch an image
  tiny.box = vec3::Constant(9e-3);
  tiny.n_large = 6;
  tiny.n_small = 150;
  tiny.max_overlap = max_overlap;
  tiny.seed = 11;
  g.push_back({"cube 9 mm (3 large diameters)", tiny});
  config_spec mid; // wide enough that the cell stencils do not cover the whole axis
  mid.box = vec3(22e-3, 20e-3, 8e-3);
  mid.n_large = 12;
  mid.n_small = 300;
  mid.max_overlap = max_overlap;
  mid.seed = 12;
  g.push_back({"box 22 x 20 x 8 mm", mid});
  config_spec poly = tiny; // one species, radii spread continuously over the same range
  poly.box = vec3::Constant(12e-3);
  poly.continuous = true;
  poly.n_large = 0;
  poly.n_small = 80;
  poly.seed = 13;
  g.push_back({"cube 12 mm, continuous radii 0.375-1.5 mm", poly});
  return g;
}

std::vector<geometry> xy_geometries(real max_overlap) {
  std::vector<geometry> g;
  config_spec slab; // periodic in x, y; open in z
  slab.box = vec3(9.5e-3, 12e-3, 7e-3);
  slab.n_large = 6;
  slab.n_small = 160;
  slab.max_overlap = max_overlap;
  slab.seed = 21;
  g.push_back({"slab 9.5 x 12 mm, open z", slab});
  return g;
}

const std::vector<real> skins{0.0, 2e-5, 2e-4, 1e-3};

template <class Law, unsigned Mask>
void check_fresh(const geometry& g) {
  using P = particle_store<Law::has_friction>;
  const P p = test::random_config<Law::has_friction>(g.spec, Mask);
  const auto box = box_of<Mask>(g.spec.box);
  const auto c = test::census(p, g.spec.box, Mask);
  INFO(g.name << ": " << p.size() << " spheres, " << c.contacts << " contacts, " << c.through_image
              << " through a periodic image");
  REQUIRE(c.contacts >= 25);
  REQUIRE(c.through_image >= 3);

  simulation<scene<Law, no_walls, periodic<Mask>, all_pairs>> ref(p, table_for<Law>(), {}, {}, box, {},
                                                                   settings());
  REQUIRE(ref.pair_contacts() == c.contacts);
  for (real skin : skins) {
    INFO("skin " << skin);
    simulation<scene<Law, no_walls, periodic<Mask>, verlet_list>> v(p, table_for<Law>(), {}, {}, box,
                                                                    verlet_list(skin), settings());
    CHECK(v.pair_contacts() == ref.pair_contacts());
    const deviation d = compare(ref, v);
    CHECK(d.force <= 1e-12);
    CHECK(d.torque <= 1e-12);
    // The Verlet list holds every pair within contact + skin, and (much) fewer than N^2/2.
    CHECK(v.pairs().pairs() >= c.contacts);
    CHECK(v.pairs().pairs() < ref.pairs().pairs());
  }
}

} // namespace

TEMPLATE_TEST_CASE("every neighbour search gives the all-pairs forces on a fresh configuration",
                   "[neighbor][equivalence]", hertz_mindlin, hertz_frictionless, hooke_coulomb) {
  // Overlaps up to 5% of the small radius: forces of all magnitudes.
  for (const auto& g : xyz_geometries(0.05 * 3.75e-4)) check_fresh<TestType, periodic_xyz::periodic_mask>(g);
  for (const auto& g : xy_geometries(0.05 * 3.75e-4)) check_fresh<TestType, periodic_xy::periodic_mask>(g);
}

namespace {

template <class Law, unsigned Mask>
void check_after_steps(const geometry& g, std::int64_t steps) {
  using P = particle_store<Law::has_friction>;
  const P p = test::random_config<Law::has_friction>(g.spec, Mask);
  const auto box = box_of<Mask>(g.spec.box);
  for (real skin : {2e-5, 2e-4}) {
    INFO(g.name << ", skin " << skin);
    simulation<scene<Law, no_walls, periodic<Mask>, all_pairs_synced>> ref(
        p, table_for<Law>(), {}, {}, box, all_pairs_synced(skin), settings());
    simulation<scene<Law, no_walls, periodic<Mask>, verlet_list>> v(p, table_for<Law>(), {}, {}, box,
                                                                    verlet_list(skin), settings());
    real worst_f = 0, worst_t = 0;
    std::size_t contacts_seen = 0;
    for (std::int64_t k = 0; k < steps; k += 50) {
      ref.run(50);
      v.run(50);
      const deviation d = compare(ref, v);
      worst_f = std::max(worst_f, d.force);
      worst_t = std::max(worst_t, d.torque);
      REQUIRE(v.pair_contacts() == ref.pair_contacts());
      contacts_seen += v.pair_contacts();
    }
    INFO("Verlet builds: " << v.neighbor_builds() << ", reference builds: " << ref.neighbor_builds());
    CHECK(v.neighbor_builds() > 2);
    CHECK(v.neighbor_builds() == ref.neighbor_builds());
    CHECK(contacts_seen > 0);
    CHECK(worst_f <= 1e-12);
    CHECK(worst_t <= 1e-12);

    // The Verlet run's list, built many steps ago, still holds every touching pair: a fresh
    // plain all-pairs simulation of its current positions counts the same contacts.
    simulation<scene<Law, no_walls, periodic<Mask>, all_pairs>> fresh(v.particles(), table_for<Law>(), {}, {},
                                                                       box, {}, settings());
    CHECK(fresh.pair_contacts() == v.pair_contacts());
  }
}

} // namespace

TEMPLATE_TEST_CASE("neighbour searches agree after many steps with rebuilds", "[neighbor][equivalence]",
                   hertz_mindlin, hertz_frictionless, hooke_coulomb) {
  auto xyz = xyz_geometries(1e-6);
  check_after_steps<TestType, periodic_xyz::periodic_mask>(xyz[0], 2000);
  check_after_steps<TestType, periodic_xyz::periodic_mask>(xyz[2], 2000);
  check_after_steps<TestType, periodic_xy::periodic_mask>(xy_geometries(1e-6)[0], 2000);
}

TEST_CASE("tangential histories survive Verlet-list rebuilds: same trajectory as all-pairs",
          "[neighbor][equivalence][history]") {
  using law = hertz_mindlin;
  config_spec s = xyz_geometries(1e-6)[0].spec;
  s.n_small = 300; // dense: many contacts last across a rebuild
  s.touch_fraction = 0.8;
  s.seed = 31;
  const auto p = test::random_config<true>(s, periodic_xyz::periodic_mask);
  const auto box = box_of<periodic_xyz::periodic_mask>(s.box);
  simulation<scene<law, no_walls, periodic_xyz, all_pairs>> ref(p, table_for<law>(), {}, {}, box, {}, settings());
  simulation<scene<law, no_walls, periodic_xyz, verlet_list>> v(p, table_for<law>(), {}, {}, box,
                                                                 verlet_list(1e-5), settings());
  // Count contacts that are carried through a rebuild with a non-zero history, so that the
  // test is known to exercise the carry.
  std::size_t carried = 0, rebuild_steps = 0;
  const std::int64_t steps = 3000;
  for (std::int64_t k = 0; k < steps; ++k) {
    const std::size_t before = v.neighbor_builds();
    v.step();
    // The Verlet run wrapped its positions at this step's rebuild: wrap the reference's too
    // (its all-pairs list needs no rebuild), so that a contact that begins with a tiny
    // overlap does not amplify the rounding of two different wraps.
    if (v.neighbor_builds() != before)
      for (auto& x : ref.particles().position) box.wrap(x);
    ref.step();
    if (v.neighbor_builds() != before) {
      ++rebuild_steps;
      for (const auto& h : v.pair_histories())
        if (h.squaredNorm() > 0) ++carried;
    }
  }
  // Positions (unwrapped by the minimum image), velocities and spins after `steps`.
  real dx = 0, dv = 0, dw = 0, vmax = 0, wmax = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    vec3 d = ref.particles().position[i] - v.particles().position[i];
    box.minimum_image(d);
    dx = std::max(dx, d.norm());
    dv = std::max(dv, (ref.particles().velocity[i] - v.particles().velocity[i]).norm());
    dw = std::max(dw, (ref.particles().rotation.omega[i] - v.particles().rotation.omega[i]).norm());
    vmax = std::max(vmax, ref.particles().velocity[i].norm());
    wmax = std::max(wmax, ref.particles().rotation.omega[i].norm());
  }
  INFO("rebuilds " << rebuild_steps << ", histories carried " << carried << ", |dx| " << dx << " m, |dv|/v "
                   << dv / vmax << ", |dw|/w " << dw / wmax);
  CHECK(rebuild_steps > 20);
  CHECK(carried > 40);
  // The all-pairs run never rebuilds; its positions are wrapped when the Verlet run's are, but
  // before its own drift rather than after it: the two differ by rounding (~1e-19 m) that the
  // collisions amplify (measured: |dv|/v ~ 1e-13), and a lost or misassigned history would
  // change the trajectory by orders of magnitude more.
  CHECK(dx <= 1e-13);
  CHECK(dv <= 1e-9 * vmax);
  CHECK(dw <= 1e-9 * wmax);
}
