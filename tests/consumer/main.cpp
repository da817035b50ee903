// A downstream program: two spheres collide head-on; prints the restitution.
#include <cstdio>
#include <granular/calibration/binary_collision.hpp>
#include <granular/granular.hpp>

int main() {
  granular::collision_spec s; // the paper's material, physical convention
  const auto r = granular::measure_collision(s);
  std::printf("restitution %.4f (asked for %.2f)\n", r.restitution, s.mat.restitution);
  return (r.restitution > 0.69 && r.restitution < 0.71) ? 0 : 1;
}
