#pragma once
// A scene type: the compile-time composition of the policies a simulation is built from.
//   scene<Law, Walls = no_walls, Boundary = open_boundary, Search = verlet_list,
//         Integrator = velocity_verlet, Forces = body_forces<>, PairForces = pair_forces<>>
// Forces act on each sphere alone (core/body_forces.hpp); PairForces between two spheres within
// a reach beyond contact (core/pair_forces.hpp).
#include <granular/boundary/periodic.hpp>
#include <granular/core/body_forces.hpp>
#include <granular/core/concepts.hpp>
#include <granular/core/pair_forces.hpp>
#include <granular/core/particles.hpp>
#include <granular/integrate/velocity_verlet.hpp>
#include <granular/neighbor/verlet_list.hpp>
#include <granular/walls/flat_walls.hpp>

namespace granular {

template <ContactLaw Law, WallSet Walls = no_walls, Boundary Bnd = open_boundary,
          class Search = verlet_list, class Integrator = velocity_verlet, class Forces = body_forces<>,
          class PairForces = pair_forces<>>
  requires NeighborSearch<Search, particle_store<Law::has_friction>, Bnd> &&
           Stepper<Integrator, particle_view<Law::has_friction>> &&
           BodyForceList<Forces, particle_store<Law::has_friction>> &&
           PairForceList<PairForces, particle_store<Law::has_friction>>
struct scene {
  using law = Law;
  using walls = Walls;
  using boundary = Bnd;
  using search = Search;
  using integrator = Integrator;
  using forces = Forces;
  using pair_forces = PairForces;
};

} // namespace granular
