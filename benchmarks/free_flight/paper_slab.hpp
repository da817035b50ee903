#pragma once
// The paper's slab for the free-flight benchmarks: a binary mixture (3 mm and 1 mm spheres) at
// (phi_l, phi_s) in an L x L periodic box, 3.5 mm between walls that move as A sin(Omega t)
// (A = 0.31 mm, Omega = 890 rad/s), Hertz-Mindlin-Tsuji, dt = 4e-7 s, skin 0.2 mm.
#include <vector>

#include <granular/granular.hpp>
#include <granular/setup/slab_packing.hpp>
#include <granular/setup/state_point.hpp>

namespace paper_slab {

using namespace granular;
using sim_t = simulation<scene<hertz_mindlin, slab_walls<sinusoidal_motion>, periodic_xy, verlet_list>>;

/// A random packing of the mixture (seed `seed`).
inline particle_store<true> mixture(real L, real phi_l, real phi_s, unsigned seed) {
  particle_store<true> p;
  pack_slab(p, {{count_from_fraction(phi_l, L, 3e-3), 3e-3, 0.0}, {count_from_fraction(phi_s, L, 1e-3), 1e-3, 0.0}}, L, 3.5e-3,
            1000.0, initial_layout::random, seed);
  return p;
}

/// The simulation of state p; `settings` gives the path (skip_free_flight), dt is set here.
inline sim_t make(const particle_store<true>& p, real L, run_settings settings, convention cv = convention::lammps_2021) {
  settings.dt = 4e-7;
  settings.wall_lever_full_radius = true;
  periodic_xy slab_box;
  slab_box.length = vec3(L, L, 0);
  const std::vector<material> glass(2);
  return sim_t(p, material_pair_table<hertz_mindlin>(glass, cv), material_wall_table<hertz_mindlin>(glass, material{}, cv),
               make_slab(3.5e-3, sinusoidal_motion::paper(0.31e-3, 890)), slab_box, verlet_list(2e-4), settings);
}

} // namespace paper_slab
