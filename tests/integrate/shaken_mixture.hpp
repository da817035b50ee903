#pragma once
// The small shaken mixture that the stepping tests share: spheres of 3 mm and 1 mm in a 12 mm
// periodic box between the paper's walls (3.5 mm apart, A = 0.31 mm, Omega = 890 rad/s),
// Hertz-Mindlin-Tsuji (lammps-2021), dt = 4e-7 s, skin 0.2 mm, started as a gas.
#include <cmath>
#include <cstddef>
#include <vector>

#include <granular/boundary/periodic.hpp>
#include <granular/contact/laws.hpp>
#include <granular/contact/pair_table.hpp>
#include <granular/io/binary_archive.hpp>
#include <granular/neighbor/verlet_list.hpp>
#include <granular/scene.hpp>
#include <granular/setup/slab_packing.hpp>
#include <granular/simulation.hpp>
#include <granular/walls/flat_walls.hpp>

namespace shaken_mixture {

using namespace granular;
using sim_t = simulation<scene<hertz_mindlin, slab_walls<sinusoidal_motion>, periodic_xy, verlet_list>>;
constexpr real L = 0.012, H = 3.5e-3;

/// `large` + `small` spheres placed at random (seed), with velocities of 0.1-0.3 m/s.
inline particle_store<true> gas(std::size_t large, std::size_t small, unsigned seed) {
  particle_store<true> p;
  pack_slab(p, {{large, 3e-3, 0.0}, {small, 1e-3, 0.0}}, L, H, 1000.0, initial_layout::random, seed);
  for (std::size_t i = 0; i < p.size(); ++i)
    p.velocity[i] = vec3(0.2 * std::sin(1.7 * i), 0.2 * std::cos(2.3 * i), 0.15 * std::sin(0.9 * i + 1));
  return p;
}

/// The simulation of p with the given settings (dt and the wall lever are set here); restore:
/// built for load() from a checkpoint.
inline sim_t make(const particle_store<true>& p, run_settings rs, bool restore = false) {
  const std::vector<material> mats{material{}, material{}};
  periodic_xy box;
  box.length = vec3(L, L, 0);
  rs.dt = 4e-7;
  rs.wall_lever_full_radius = true;
  auto pairs = material_pair_table<hertz_mindlin>(mats, convention::lammps_2021);
  auto walls = material_wall_table<hertz_mindlin>(mats, material{}, convention::lammps_2021);
  auto slab = make_slab(H, sinusoidal_motion::paper(0.31e-3, 890));
  if (restore) return sim_t(restore_from_checkpoint, p, pairs, walls, slab, box, verlet_list(2e-4), rs);
  return sim_t(p, pairs, walls, slab, box, verlet_list(2e-4), rs);
}

/// A simulation built for restoring, loaded from a checkpoint of s.
inline sim_t restored(const sim_t& s, const particle_store<true>& like, run_settings rs) {
  binary_writer w;
  s.save(w);
  auto out = make(like, rs, true);
  binary_reader r(w.bytes());
  out.load(r);
  return out;
}

} // namespace shaken_mixture
