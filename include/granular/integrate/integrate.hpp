#pragma once
// integrate(sim, steps, observer): Boost.Odeint's integrate_n_steps, for a simulation.
// The observer is called after every step; without one, the loop is the bare stepper.
#include <cstdint>
#include <type_traits>

#include <granular/observe/observer.hpp>

namespace granular {

template <class Sim, class Obs = null_observer>
  requires Observer<std::remove_reference_t<Obs>, Sim>
void integrate(Sim& sim, std::int64_t steps, Obs&& obs = {}) {
  if constexpr (std::is_same_v<std::remove_cvref_t<Obs>, null_observer>) {
    sim.run(steps);
  } else {
    for (std::int64_t k = 0; k < steps; ++k) {
      sim.step();
      obs(std::as_const(sim));
    }
  }
}

} // namespace granular
