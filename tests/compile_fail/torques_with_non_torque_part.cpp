// expect: torques_part<granular::mindlin>
// A tangential model (mindlin) in a list of torque sub-models: torques<...> names the part that
// is not a RollingModel instead of failing somewhere inside the law.
#include <granular/contact/contact_law.hpp>
#include <granular/contact/hertz.hpp>
#include <granular/contact/mindlin.hpp>
#include <granular/contact/spring_dashpot_rolling.hpp>
#include <granular/contact/torques.hpp>
#include <granular/contact/tsuji_damping.hpp>

using namespace granular;

using bad_law = contact_law<hertz, tsuji_damping, mindlin, torques<spring_dashpot_rolling, mindlin>>;

int main() {
  bad_law::params p{};
  (void)p;
}
