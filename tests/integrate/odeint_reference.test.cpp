// Velocity Verlet against a Boost.Odeint Dormand-Prince reference at tight tolerance, for a
// head-on Hertz collision: elastic (second order expected) and Tsuji-damped (first order
// expected, since damping sees half-step velocities as in LAMMPS).
#include <catch2/catch.hpp>
#include <boost/numeric/odeint.hpp>
#include <cmath>
#include <vector>

#include <granular/contact/laws.hpp>
#include <granular/integrate/odeint_adapter.hpp>
#include <granular/neighbor/all_pairs.hpp>
#include <granular/simulation.hpp>

using namespace granular;
namespace odeint = boost::numeric::odeint;

namespace {
using law = hertz_frictionless;

particle_store<false> two_spheres() {
  particle_store<false> p;
  p.add(vec3(-0.5e-3, 0, 0), vec3(0.15, 0, 0), 0.5e-3, 1000);
  p.add(vec3(0.5e-3 + 1e-9, 0, 0), vec3(-0.15, 0, 0), 0.5e-3, 1000);
  return p;
}

pair_table<law::params> table(real e) {
  material m;
  m.restitution = e;
  return material_pair_table<law>({m}, convention::physical);
}

constexpr real t_end = 2.0e-5; // contact lasts ~9.3 us, starts at ~3 ns

// Relative velocity of sphere 0 w.r.t. 1 at t_end, from the odeint reference.
real reference(real e) {
  odeint_system<law> sys(two_spheres(), table(e));
  auto s = sys.initial_state();
  auto stepper = odeint::make_controlled<odeint::runge_kutta_dopri5<std::vector<double>>>(1e-14, 1e-14);
  odeint::integrate_adaptive(stepper, std::ref(sys), s, 0.0, t_end, 1e-9);
  return s[6] - s[9];
}

real verlet(real e, real dt) {
  using sc = scene<law, no_walls, open_boundary, all_pairs>;
  run_settings rs;
  rs.dt = dt;
  rs.gravity.setZero();
  simulation<sc> sim(two_spheres(), table(e), {}, {}, {}, {}, rs);
  sim.run(static_cast<std::int64_t>(std::llround(t_end / dt)));
  return sim.particles().velocity[0].x() - sim.particles().velocity[1].x();
}

// Observed order p from errors at dt and dt/2 (and dt/4), averaged: the collision's start and
// end inside a step add a noisy part, so we fit over a ladder.
double observed_order(real e, std::vector<double> dts, double ref, std::vector<double>& errs) {
  errs.clear();
  for (double dt : dts) errs.push_back(std::abs(verlet(e, dt) - ref));
  const double p = std::log(errs.front() / errs.back()) / std::log(dts.front() / dts.back());
  return p;
}
} // namespace

TEST_CASE("odeint reference: the elastic collision is second order in dt", "[integrate][odeint]") {
  const double ref = reference(1.0);
  CHECK(ref == Approx(-0.3).epsilon(1e-6)); // elastic: the rebound velocity is exact
  std::vector<double> errs;
  const double p = observed_order(1.0, {4e-7, 2e-7, 1e-7, 5e-8, 2.5e-8}, ref, errs);
  INFO("errors " << errs[0] << " ... " << errs.back() << ", order " << p);
  CHECK(errs.back() < errs.front());
  CHECK(p > 1.6);
}

TEST_CASE("odeint reference: the damped collision converges at first order", "[integrate][odeint]") {
  const double ref = reference(0.7);
  CHECK(-ref / 0.3 == Approx(0.7).epsilon(0.005)); // the physical convention, exact integration
  std::vector<double> errs;
  const double p = observed_order(0.7, {4e-7, 2e-7, 1e-7, 5e-8, 2.5e-8}, ref, errs);
  INFO("errors " << errs[0] << " ... " << errs.back() << ", order " << p);
  CHECK(errs.back() < 0.1 * errs.front());
  CHECK(p > 0.8);
  CHECK(p < 1.6);
}
