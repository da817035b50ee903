#pragma once
// A wall motion of one's own: two superposed sines, z(t) = A1 sin(w1 t) + A2 sin(w2 t). The
// first two members make it a WallMotion, enough for the step engine. The three bounds make it
// a FlightBoundedMotion, so the skip engine can predict when a free flight reaches the wall:
// |z| <= |A1| + |A2|, |z'| <= |A1| w1 + |A2| w2, |z''| <= |A1| w1^2 + |A2| w2^2.
#include <cmath>

#include <granular/core/types.hpp>
#include <granular/walls/motion.hpp>

struct two_sine_motion {
  granular::real a1 = 0, w1 = 0, a2 = 0, w2 = 0; // amplitudes [m], angular frequencies [rad/s]

  granular::real displacement(granular::real t) const { return a1 * std::sin(w1 * t) + a2 * std::sin(w2 * t); }
  granular::real velocity(granular::real t) const { return a1 * w1 * std::cos(w1 * t) + a2 * w2 * std::cos(w2 * t); }

  // Flight bounds (bounds, not extrema: they need not be reached, only never exceeded).
  granular::displacement_range envelope() const {
    const granular::real a = std::abs(a1) + std::abs(a2);
    return {-a, a};
  }
  granular::real max_speed() const { return std::abs(a1 * w1) + std::abs(a2 * w2); }
  granular::real max_acceleration() const { return std::abs(a1) * w1 * w1 + std::abs(a2) * w2 * w2; }
};
