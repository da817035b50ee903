#pragma once
// Which force evaluation a pass makes. A step's advances every contact history over the step
// (Mindlin: xi += v_t dt). The set-up evaluation, made once when a simulation is built, gives
// the forces of the state as it is: no time passes, so no history is written (as LAMMPS's
// setup call of a `run`; docs/model.md, "The set-up evaluation"). The passes hand the law a
// scratch copy of the history and dt = 0, so every law, a user's own included, gets this
// without knowing of it.
#include <granular/core/types.hpp>

namespace granular {

enum class force_call : unsigned char {
  step,  ///< the histories advance by one time step
  set_up ///< the forces of the state as it is; no history is written
};

/// f(history, dt) as the call needs: the contact's own history and the step's dt, or for the
/// set-up a copy of the history and dt = 0 (the copy, and what the law wrote to it, dropped).
template <class History, class F>
auto with_history(force_call call, History& h, real dt, F&& f) {
  if (call == force_call::set_up) {
    History scratch = h;
    return f(scratch, real(0));
  }
  return f(h, dt);
}

} // namespace granular
