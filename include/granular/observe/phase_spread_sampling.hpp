#pragma once
// A sampling interval that does not strobe a periodic drive. Samples every n steps of a system
// driven at angular frequency Omega see the drive at the phases k x (n dt / T) mod 1, T = 2 pi /
// Omega: when n dt / T is near a ratio p/q of small integers, only about q phases are ever seen,
// and a time average of anything that varies over the cycle (the granular temperature does,
// several-fold in a jammed slab) is the average over those phases, not over the cycle. Made of
// an interval whose length in periods has a continued fraction ending in ones (the golden ratio's
// tail), the phases fill the cycle as evenly as any sequence can: by the three-distance theorem
// (Sos 1958) the first N of them cut the cycle into gaps of at most three lengths, and for the
// golden ratio, the worst approximable number (Hurwitz 1891), the largest gap stays below 2 / N.
// Rounded to whole steps the ratio is golden only to about dt / T, which is enough for windows of
// hundreds of samples: ten equal phase bins then hold N / 10 +- 3 samples each, for N from 25 to
// 400 and intervals of a thirtieth of a period and longer (fewer samples would not go round the
// cycle; tests/observe/phase_spread_sampling.test.cpp), where 100 samples of the workflow's 10^5
// steps of 4e-7 s at Omega = 890 rad/s leave bins 23 above or below 10.
#include <cmath>
#include <cstdint>
#include <numbers>
#include <string>

#include <granular/core/errors.hpp>
#include <granular/core/types.hpp>

namespace granular {

/// (sqrt 5 - 1) / 2 = [0; 1, 1, 1, ...].
inline constexpr double golden_fraction = std::numbers::phi - 1;

/// The period 2 pi / Omega of a drive of angular frequency omega [s].
inline constexpr double drive_period(double omega) { return 2 * pi / omega; }

/// The step count near `steps` whose length in drive periods is [m; 1, 1, ...] = m + golden for
/// an interval of m >= 1 periods and more (at most 0.62 periods longer or 0.39 shorter), or
/// 1 / (m + golden) for one of 1/(m + 1) to 1/m periods (0.62 to 1.24 times as long for m = 1,
/// within a few per cent for many samples a period). At least one step.
inline std::int64_t phase_spread_interval(std::int64_t steps, double dt, double omega) {
  if (steps < 1) throw invalid_parameter("sample interval = " + std::to_string(steps) + " steps must be >= 1");
  if (!(dt > 0) || !(omega > 0)) throw invalid_parameter("phase-spread sampling needs dt > 0 and omega > 0");
  const double period = drive_period(omega);
  const double periods = static_cast<double>(steps) * dt / period;
  const double spread = periods >= 1 ? std::floor(periods) + golden_fraction : 1 / (std::floor(1 / periods) + golden_fraction);
  const auto n = static_cast<std::int64_t>(std::llround(spread * period / dt));
  return n < 1 ? 1 : n;
}

} // namespace granular
