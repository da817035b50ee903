#pragma once
// Motion of a wall along its normal.
#include <cmath>

#include <granular/core/types.hpp>

namespace granular {

/// A wall that does not move.
struct static_motion {
  real displacement(real) const { return 0.0; }
  real velocity(real) const { return 0.0; }
};

/// z(t) = offset + A sin(Omega t + phase). The paper's V(t) = A sin(Omega t) is phase = 0,
/// offset = 0; LAMMPS's `wiggle` A (1 - cos Omega t) is offset = A, phase = -pi/2.
struct sinusoidal_motion {
  real amplitude = 0;
  real omega = 0;
  real phase = 0;
  real offset = 0;

  static sinusoidal_motion paper(real A, real Omega) { return {A, Omega, 0.0, 0.0}; }
  static sinusoidal_motion lammps_wiggle(real A, real Omega) { return {A, Omega, -pi / 2, A}; }

  real displacement(real t) const { return offset + amplitude * std::sin(omega * t + phase); }
  real velocity(real t) const { return amplitude * omega * std::cos(omega * t + phase); }
};

} // namespace granular
