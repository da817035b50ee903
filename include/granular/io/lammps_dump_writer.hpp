#pragma once
// Trajectory frames in LAMMPS text dump format (read by OVITO, LAMMPS read_dump and our
// structure_analysis): ITEM: ATOMS id type radius x y z vx vy vz. Species s is type s + 1.
// With a time, the frame opens with ITEM: TIME (seconds, %.16g), as LAMMPS writes it with
// dump_modify time yes (before ITEM: TIMESTEP), so that readers need no time step to know it.
#include <cstdint>
#include <cstdio>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include <granular/core/particles.hpp>

namespace granular {

/// One frame, rows in id order: row k is the sphere in slot slot_by_id[k] (simulation::
/// slot_by_id after a renumbering; empty: slot k), written with id k + 1; `time` (if given)
/// as ITEM: TIME.
template <bool Rot>
void write_dump_frame(std::FILE* f, std::int64_t step, const particle_store<Rot>& p, const vec3& lo, const vec3& hi,
                      const std::vector<index_t>& slot_by_id = {}, std::optional<real> time = std::nullopt) {
  if (time) std::fprintf(f, "ITEM: TIME\n%.16g\n", *time);
  std::fprintf(f, "ITEM: TIMESTEP\n%lld\nITEM: NUMBER OF ATOMS\n%zu\nITEM: BOX BOUNDS pp pp ff\n",
               static_cast<long long>(step), p.size());
  for (int a = 0; a < 3; ++a) std::fprintf(f, "%.10g %.10g\n", lo[a], hi[a]);
  std::fputs("ITEM: ATOMS id type radius x y z vx vy vz\n", f);
  for (std::size_t k = 0; k < p.size(); ++k) {
    const std::size_t i = slot_by_id.empty() ? k : static_cast<std::size_t>(slot_by_id[k]);
    const vec3& x = p.position[i];
    const vec3& v = p.velocity[i];
    std::fprintf(f, "%zu %d %.9g %.9g %.9g %.9g %.9g %.9g %.9g\n", k + 1, int(p.species[i]) + 1, p.radius[i], x.x(),
                 x.y(), x.z(), v.x(), v.y(), v.z());
  }
  if (std::ferror(f)) throw std::runtime_error("error writing a dump frame");
}

} // namespace granular
