// expect: only frictionless contact laws form a smooth ODE
// The Boost.Odeint adapter refuses a frictional law (a Coulomb-limited history spring is not
// a smooth ODE) with a static_assert that says so.
#include <granular/contact/laws.hpp>
#include <granular/integrate/odeint_adapter.hpp>

int main() {
  granular::odeint_system<granular::hertz_mindlin> sys({}, {});
  (void)sys;
}
