// expect: satisfaction of [^ ]*DeclaresReach<
// A force declares its reach as a constant bool. This cohesive Hertz-Mindlin says it acts
// beyond contact, but in a variable: read as "undeclared", it would let the skip engine put to
// sleep spheres that it still pulls, so the scene rejects the law, naming the concept.
#include <granular/contact/laws.hpp>
#include <granular/neighbor/verlet_list.hpp>
#include <granular/scene.hpp>

struct cohesive_hertz_mindlin : granular::hertz_mindlin {
  static inline bool acts_beyond_contact = true; // not constexpr
};

using not_a_scene = granular::scene<cohesive_hertz_mindlin>;

int main() {
  not_a_scene::law::params p{};
  (void)p;
}
