// expect: satisfaction of [^ ]*BodyForceList<
// A listed force declares what it does beyond contact as a constant bool. This uniform field
// says it changes the free motion, but in a variable: read as "undeclared", it would let the
// skip engine put spheres to sleep that it still pushes, so the scene rejects its force list.
#include <cstddef>

#include <granular/contact/laws.hpp>
#include <granular/core/body_forces.hpp>
#include <granular/integrate/velocity_verlet.hpp>
#include <granular/neighbor/verlet_list.hpp>
#include <granular/scene.hpp>

struct uniform_field {
  static inline bool changes_free_motion = true; // not constexpr
  granular::vec3 f = granular::vec3::Zero();
  template <class P>
  void add(P& p, std::size_t i, granular::real) const { p.force[i] += f; }
};

using not_a_scene = granular::scene<granular::hertz_mindlin, granular::no_walls, granular::open_boundary,
                                    granular::verlet_list, granular::velocity_verlet, granular::body_forces<uniform_field>>;

int main() {
  not_a_scene::law::params p{};
  (void)p;
}
