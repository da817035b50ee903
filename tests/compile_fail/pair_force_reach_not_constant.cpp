// expect: satisfaction of [^ ]*PairForceList<.*pair_forces<variable_reach_cohesion>
// A pair force declares its reach as a constant: the neighbour list must cover it, and the
// skip engine must know that the scene has a force beyond contact. This cohesion keeps its
// reach in a variable, so the scene rejects its pair-force list, naming the concept.
#include <granular/contact/laws.hpp>
#include <granular/core/pair_forces.hpp>
#include <granular/integrate/velocity_verlet.hpp>
#include <granular/neighbor/verlet_list.hpp>
#include <granular/scene.hpp>

struct variable_reach_cohesion {
  static constexpr bool acts_beyond_contact = true;
  static inline granular::real reach = 1e-4; // not constexpr
  template <class P>
  granular::vec3 force(const P&, const granular::pair_separation& s, granular::real) const { return -s.d; }
};

using not_a_scene =
    granular::scene<granular::hertz_mindlin, granular::no_walls, granular::open_boundary, granular::verlet_list,
                    granular::velocity_verlet, granular::body_forces<>, granular::pair_forces<variable_reach_cohesion>>;

int main() {
  not_a_scene::law::params p{};
  (void)p;
}
