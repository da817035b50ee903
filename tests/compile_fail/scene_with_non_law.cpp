// expect: satisfaction of [^ ]*ContactLaw<Law>
// A scene's first policy must be a ContactLaw. This near miss has params, a history type and
// has_friction, but its force() returns a bare vector instead of a contact_force (normal
// magnitude + tangential vector), so the scene rejects it, naming the concept.
#include <granular/contact/contact_kinematics.hpp>
#include <granular/core/types.hpp>
#include <granular/scene.hpp>

struct almost_a_law {
  struct params {
    granular::real k;
  };
  using history_type = granular::vec3;
  static constexpr bool has_friction = false;
  static granular::vec3 force(const params& p, const granular::contact_kinematics& c, history_type&,
                              granular::real) {
    return p.k * c.delta * c.n;
  }
};

using not_a_scene = granular::scene<almost_a_law>;

int main() {
  not_a_scene::law::params p{1.0};
  (void)p;
}
