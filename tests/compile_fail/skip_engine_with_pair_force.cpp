// expect: satisfaction of [^ ]*PairForcesOnlyInContact<.*pair_forces<linear_cohesion>
// The skip engine, chosen by type, exists only for a scene whose forces act only in contact.
// This scene lists a cohesion that pulls spheres that do not touch, so asking for its skip
// engine is rejected, naming the concept and the force (the same scene runs on the step engine).
#include <vector>

#include <granular/contact/laws.hpp>
#include <granular/contact/pair_table.hpp>
#include <granular/neighbor/verlet_list.hpp>
#include <granular/scene.hpp>
#include <granular/simulation.hpp>
#include <granular/walls/flat_walls.hpp>

#include "../consumer/linear_cohesion.hpp"

using cohesive_scene = granular::scene<granular::hertz_mindlin, granular::slab_walls<granular::sinusoidal_motion>,
                                       granular::periodic_xy, granular::verlet_list, granular::velocity_verlet,
                                       granular::body_forces<>, granular::pair_forces<linear_cohesion>>;

int main() {
  granular::particle_store<true> p;
  p.add(granular::vec3(0, 0, 1e-3), granular::vec3::Zero(), 5e-4, 1000.0);
  granular::pair_table<granular::hertz_mindlin::params> pairs(1, [](auto, auto) { return granular::hertz_mindlin::params{}; });
  granular::simulation<cohesive_scene> s(granular::with_skip_engine, p, pairs, {granular::hertz_mindlin::params{}},
                                         granular::make_slab(3e-3, granular::sinusoidal_motion{}), {},
                                         granular::verlet_list(2e-4), granular::run_settings{});
  (void)s;
}
