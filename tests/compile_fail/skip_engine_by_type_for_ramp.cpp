// expect: satisfaction of [^ ]*FlightBoundedWalls<
// A simulation on the skip engine, chosen by type (with_skip_engine), exists only for a scene
// whose policies allow it. This floor rises by a user's law without flight bounds, so the
// skip engine cannot predict when a flight reaches it: the call does not compile, naming the
// walls' concept (the same scene runs on the step engine).
#include <vector>

#include <granular/contact/laws.hpp>
#include <granular/contact/pair_table.hpp>
#include <granular/neighbor/verlet_list.hpp>
#include <granular/scene.hpp>
#include <granular/simulation.hpp>
#include <granular/walls/flat_walls.hpp>

struct ramp_motion {
  granular::real speed = 0;
  granular::real displacement(granular::real t) const { return speed * t; }
  granular::real velocity(granular::real) const { return speed; }
};

using ramp_floor = granular::flat_walls<ramp_motion, 1>;
using ramp_scene = granular::scene<granular::hertz_mindlin, ramp_floor>;

int main() {
  granular::particle_store<true> p;
  p.add(granular::vec3(0, 0, 1e-3), granular::vec3::Zero(), 5e-4, 1000.0);
  granular::pair_table<granular::hertz_mindlin::params> pairs(1, [](auto, auto) { return granular::hertz_mindlin::params{}; });
  granular::simulation<ramp_scene> s(granular::with_skip_engine, p, pairs, {granular::hertz_mindlin::params{}},
                                     ramp_floor{{granular::wall_plane{0.0, +1}}, ramp_motion{0.01}}, {},
                                     granular::verlet_list(1e-4), granular::run_settings{});
  s.run(10);
}
