// expect: satisfaction of [^ ]*ExactFreeFlightStepper<
// The skip engine, chosen by type, exists only for a scene whose policies allow it
// (SkipEligibleScene). This scene steps with semi-implicit Euler, whose free flight is not the
// exact parabola, so asking for its skip engine is rejected, naming the stepper's concept.
#include <cstddef>

#include <granular/contact/laws.hpp>
#include <granular/integrate/skip_engine.hpp>
#include <granular/neighbor/verlet_list.hpp>
#include <granular/scene.hpp>
#include <granular/walls/flat_walls.hpp>

struct semi_implicit_euler {
  template <class View>
  static void begin_step(View& p, std::size_t i, granular::real, granular::real dt) {
    for (int k = 0; k < 3; ++k) {
      p.v[3 * i + k] += dt * p.inv_m[i] * p.f[3 * i + k];
      p.x[3 * i + k] += dt * p.v[3 * i + k];
    }
  }
  template <class View>
  static void end_step(View&, std::size_t, granular::real) {}
};

using euler_scene = granular::scene<granular::hertz_mindlin, granular::slab_walls<granular::sinusoidal_motion>,
                                    granular::periodic_xy, granular::verlet_list, semi_implicit_euler>;

int main() {
  granular::skip_engine<euler_scene> engine;
  (void)engine;
}
