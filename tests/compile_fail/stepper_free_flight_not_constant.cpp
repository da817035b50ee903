// expect: satisfaction of [^ ]*DeclaresFreeFlight<
// A stepper declares that a free sphere moves on the exact parabola as a constant bool
// (ExactFreeFlightStepper). A declaration in a variable cannot be read at compile time, so the
// scene rejects the stepper, naming the concept, rather than guess which engine it allows.
#include <cstddef>

#include <granular/contact/laws.hpp>
#include <granular/integrate/velocity_verlet.hpp>
#include <granular/neighbor/verlet_list.hpp>
#include <granular/scene.hpp>

struct verlet_of_mine : granular::velocity_verlet {
  static inline bool exact_free_flight = true; // not constexpr
};

using not_a_scene =
    granular::scene<granular::hertz_mindlin, granular::no_walls, granular::open_boundary, granular::verlet_list, verlet_of_mine>;

int main() {
  not_a_scene::law::params p{};
  (void)p;
}
