// phase_spread_interval: the drive phases seen by samples every n steps fill the cycle evenly,
// where the paper's workflow interval (10^5 steps of 4e-7 s at Omega = 890 rad/s, 5.666 periods)
// sees three.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <numbers>
#include <vector>

#include <granular/observe/phase_spread_sampling.hpp>

using namespace granular;

namespace {

constexpr double two_pi = 2 * std::numbers::pi;

/// Drive phases in [0, 1) of the first n samples every `steps` steps of dt at omega.
std::vector<double> phases(std::int64_t steps, double dt, double omega, int n) {
  std::vector<double> out;
  for (int k = 0; k < n; ++k) {
    const double cycles = static_cast<double>(k) * static_cast<double>(steps) * dt * omega / two_pi;
    out.push_back(cycles - std::floor(cycles));
  }
  return out;
}

/// The largest departure from n / 10 of the counts in ten equal bins of the drive cycle.
double bin_departure(const std::vector<double>& ph) {
  std::vector<int> count(10, 0);
  for (double x : ph) ++count[std::min(9, static_cast<int>(x * 10))];
  double worst = 0;
  for (int c : count) worst = std::max(worst, std::abs(c - static_cast<double>(ph.size()) / 10));
  return worst;
}

} // namespace

TEST_CASE("phase_spread_interval: the workflow's interval, spread", "[observe][sampling]") {
  const double dt = 4e-7, omega = 890, period = two_pi / omega;
  const std::int64_t given = 100000, spread = phase_spread_interval(given, dt, omega);
  // 5.666 periods become 5 + 0.618: 99,155 steps
  CHECK(static_cast<double>(spread) * dt / period == Approx(5 + golden_fraction).epsilon(1e-5));
  CHECK(std::abs(spread - given) < period / dt);
  for (int n : {25, 100, 400}) {
    INFO("samples " << n);
    CHECK(bin_departure(phases(spread, dt, omega, n)) <= 3);
  }
  // the interval as given is a stroboscope: 100 samples (4 s) fall in three clusters of phases
  // that have drifted over a quarter of the cycle, leaving bins 23 away from 10
  CHECK(bin_departure(phases(given, dt, omega, 100)) > 15);
}

TEST_CASE("phase_spread_interval: intervals below a period and other drives", "[observe][sampling]") {
  const double dt = 3e-7;
  for (double omega : {890.0, 2810.0, 1234.5}) {
    const double period_steps = two_pi / omega / dt;
    for (std::int64_t given : {std::int64_t{1000}, std::int64_t{10000}, std::int64_t{std::llround(period_steps / 2)},
                               std::int64_t{std::llround(3 * period_steps)}, std::int64_t{250000}}) {
      INFO("omega " << omega << ", " << given << " steps");
      const std::int64_t spread = phase_spread_interval(given, dt, omega);
      // half a period (two phases) and three periods (one) as given; spread, the bins are even
      for (int n : {25, 100, 400}) CHECK(bin_departure(phases(spread, dt, omega, n)) <= 3);
      const double ratio = static_cast<double>(spread) / static_cast<double>(given);
      if (given > period_steps) CHECK(std::abs(spread - given) < period_steps);
      else CHECK((ratio > 0.6 && ratio < 1.3));
      CHECK(phase_spread_interval(spread, dt, omega) == spread); // spreading twice changes nothing
    }
  }
  CHECK(bin_departure(phases(std::llround(two_pi / 890 / dt / 2), dt, 890, 100)) > 30);
}

TEST_CASE("phase_spread_interval: refuses what it cannot spread", "[observe][sampling]") {
  CHECK_THROWS_AS(phase_spread_interval(0, 4e-7, 890), invalid_parameter);
  CHECK_THROWS_AS(phase_spread_interval(1000, 0, 890), invalid_parameter);
  CHECK_THROWS_AS(phase_spread_interval(1000, 4e-7, 0), invalid_parameter);
  CHECK(phase_spread_interval(1, 1e-3, 890) >= 1);
}
