#pragma once
// Motion of a wall along its normal. A motion that also states its flight bounds (the range of
// its displacement, its largest speed and acceleration) lets the skip engine predict when a
// free flight first reaches the wall (integrate/free_flight.hpp; FlightBoundedMotion in
// core/concepts.hpp); one without them runs on the step engine.
#include <cmath>

#include <granular/core/types.hpp>

namespace granular {

/// The range [lo, hi] of a motion's displacement over all time: a flight outside the envelope
/// of a wall's positions cannot touch it (the first filter of the skip engine's wall search).
struct displacement_range {
  real lo, hi;
};

/// A wall that does not move.
struct static_motion {
  real displacement(real) const { return 0.0; }
  real velocity(real) const { return 0.0; }
  // Flight bounds.
  displacement_range envelope() const { return {0, 0}; }
  real max_speed() const { return 0; }
  real max_acceleration() const { return 0; }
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
  // Flight bounds: |A| about the offset, |A| Omega, |A| Omega^2.
  displacement_range envelope() const { return {offset - std::abs(amplitude), offset + std::abs(amplitude)}; }
  real max_speed() const { return std::abs(amplitude * omega); }
  real max_acceleration() const { return std::abs(amplitude) * omega * omega; }
};

} // namespace granular
