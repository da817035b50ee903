// expect: satisfaction of [^ ]*PairForceList<.*pair_forces<undeclared_cohesion>
// A pair force acts beyond contact and must say so (acts_beyond_contact = true), or the skip
// engine would put to sleep spheres that it still pulls. This one states its reach but not
// that, so the scene rejects its pair-force list, naming the concept.
#include <granular/contact/laws.hpp>
#include <granular/core/pair_forces.hpp>
#include <granular/integrate/velocity_verlet.hpp>
#include <granular/neighbor/verlet_list.hpp>
#include <granular/scene.hpp>

struct undeclared_cohesion {
  static constexpr granular::real reach = 1e-4;
  template <class P>
  granular::vec3 force(const P&, const granular::pair_separation& s, granular::real) const { return -s.d; }
};

using not_a_scene =
    granular::scene<granular::hertz_mindlin, granular::no_walls, granular::open_boundary, granular::verlet_list,
                    granular::velocity_verlet, granular::body_forces<>, granular::pair_forces<undeclared_cohesion>>;

int main() {
  not_a_scene::law::params p{};
  (void)p;
}
