// Several torque sub-models in one law (contact/torques.hpp): rolling (Ai et al. 2011, type C)
// and the twisting resistance of docs/architecture.md (tests/consumer/twisting_resistance.hpp)
// together give, on a two-sphere contact, the sum of the torques of each alone, with each
// part's history as it would be alone; the twisting torque matches its formula with the twist
// inertia (1/I_i + 1/I_j)^-1, I = 2/5 m R^2; parts without history store nothing. (On a floor,
// rolling and spinning at once: tests/consumer/torques.cpp.)
#include <catch2/catch.hpp>

#include <cmath>
#include <type_traits>

#include <granular/contact/interaction.hpp>
#include <granular/contact/laws.hpp>
#include <granular/contact/no_rolling.hpp>
#include <granular/contact/torques.hpp>

#include "../consumer/twisting_resistance.hpp"
#include "spinning_pair.hpp"

using namespace granular;

namespace {

using rolling_only = hertz_mindlin_rolling_c;
using twisting_only = contact_law<hertz, tsuji_damping, mindlin, twisting_resistance>;
using both = hertz_mindlin_rolling_twisting;

constexpr real kappa = 0.5, mu_t = 0.3, mu_r = 0.2, dt = 1e-7;

/// The law's parameters from one material, with the twisting part's set.
template <class Law>
typename Law::params parameters(real Fn_scale = 1) {
  material m;
  m.rolling_friction = mu_r;
  auto p = Law::params::from(pair_coefficients(m, m, convention::physical));
  const auto set = [&](twisting_resistance::params& t) { t = {kappa, mu_t * Fn_scale, 0.3}; };
  if constexpr (std::is_same_v<typename Law::rolling_model, twisting_resistance>) set(p.rolling);
  if constexpr (std::is_same_v<Law, both>) set(p.rolling.template get<1>());
  return p;
}

/// The contact evaluated `steps` times in a row (spheres held still), history carried.
template <class Law>
struct evaluated {
  contact_result r;
  typename Law::history_type h = zero_history<typename Law::history_type>();
};
template <class Law>
evaluated<Law> evaluate(const particle_store<true>& p, int steps, const typename Law::params& prm) {
  evaluated<Law> e;
  const vec3 d = p.position[0] - p.position[1];
  for (int k = 0; k < steps; ++k) e.r = sphere_contact<Law>(p, 0, 1, d, d.squaredNorm(), prm, e.h, dt);
  return e;
}

} // namespace

TEST_CASE("torques: rolling and twisting together are the sum of each alone", "[contact][torques]") {
  const auto p = spinning_pair(10);
  for (int steps : {1, 20}) {
    for (real cap : {1.0, 1e-3}) { // below the twisting cap, and sliding at it
      INFO("steps " << steps << ", twisting cap x" << cap);
      const auto plain = evaluate<hertz_mindlin>(p, steps, parameters<hertz_mindlin>());
      const auto r = evaluate<rolling_only>(p, steps, parameters<rolling_only>(cap));
      const auto t = evaluate<twisting_only>(p, steps, parameters<twisting_only>(cap));
      const auto rt = evaluate<both>(p, steps, parameters<both>(cap));
      CHECK(rt.r.force_i == plain.r.force_i); // the torque parts leave the force alone
      const vec3 sum_i = (r.r.torque_i - plain.r.torque_i) + (t.r.torque_i - plain.r.torque_i);
      const vec3 sum_j = (r.r.torque_j - plain.r.torque_j) + (t.r.torque_j - plain.r.torque_j);
      CHECK((rt.r.torque_i - plain.r.torque_i - sum_i).norm() <= 1e-12 * sum_i.norm());
      CHECK((rt.r.torque_j - plain.r.torque_j - sum_j).norm() <= 1e-12 * sum_j.norm());
      CHECK((t.r.torque_i - plain.r.torque_i).norm() > 1e-3 * sum_i.norm()); // both parts count
      CHECK((r.r.torque_i - plain.r.torque_i).norm() > 1e-3 * sum_i.norm());
      // Each part's history is the one it has alone, and the tangential one is unchanged.
      CHECK(rt.h.tangential == plain.h);
      CHECK(rt.h.rolling.get<0>() == r.h.rolling);
      CHECK(rt.h.rolling.get<1>() == t.h.rolling);
    }
  }
}

TEST_CASE("torques: the twisting torque uses the pair's twist inertia (1/I_i + 1/I_j)^-1", "[contact][torques]") {
  const auto p = spinning_pair(10);
  const auto prm = parameters<twisting_only>();
  const auto plain = evaluate<hertz_mindlin>(p, 1, parameters<hertz_mindlin>());
  const auto t = evaluate<twisting_only>(p, 1, prm);
  const vec3 d = p.position[0] - p.position[1], n = d.normalized();
  const real Ri = p.radius[0], Rj = p.radius[1], R_eff = Ri * Rj / (Ri + Rj);
  const real delta = Ri + Rj - d.norm(), a = std::sqrt(R_eff * delta);
  const real Ii = 0.4 * p.mass[0] * Ri * Ri, Ij = 0.4 * p.mass[1] * Rj * Rj; // solid spheres
  const real k_t = kappa * prm.normal.kn * a * a * a;                         // k_n = kn a (Hertz)
  const vec3 w_t = (p.rotation.omega[0] - p.rotation.omega[1]).dot(n) * n;
  const vec3 expected = -k_t * dt * w_t - 0.3 * 2 * std::sqrt(Ii * Ij / (Ii + Ij) * k_t) * w_t;
  const vec3 got = t.r.torque_i - plain.r.torque_i;
  INFO("torque " << got.transpose() << ", expected " << expected.transpose());
  CHECK((got - expected).norm() <= 1e-9 * expected.norm());
  CHECK((t.r.torque_j - plain.r.torque_j + got).norm() <= 1e-12 * got.norm()); // -M on j
}

TEST_CASE("torques: parts without history store nothing, a lone part is the model itself", "[contact][torques]") {
  using stateless = torques<constant_torque_rolling, no_rolling>;
  STATIC_REQUIRE(std::is_empty_v<stateless::history_type>);
  STATIC_REQUIRE(std::is_same_v<contact_law<hertz, tsuji_damping, mindlin, stateless>::history_type, vec3>);
  STATIC_REQUIRE(sizeof(both::history_type) == 3 * sizeof(vec3));
  STATIC_REQUIRE(!torques<no_rolling>::has_torque);
  // Two parts of one empty history type store nothing either, next to a part with data.
  using repeated = torques<spring_dashpot_rolling, no_rolling, no_rolling>;
  STATIC_REQUIRE(sizeof(repeated::history_type) == sizeof(spring_dashpot_rolling::history_type));
  STATIC_REQUIRE(sizeof(torques<no_rolling, no_rolling>::history_type) == 1);
  using lone = contact_law<hertz, tsuji_damping, mindlin, torques<constant_torque_rolling>>;
  const auto p = spinning_pair(10);
  material m;
  m.rolling_friction = mu_r;
  const auto c = pair_coefficients(m, m, convention::physical);
  const auto a = evaluate<hertz_mindlin_rolling_a>(p, 3, hertz_mindlin_rolling_a::params::from(c));
  const auto b = evaluate<lone>(p, 3, lone::params::from(c));
  CHECK(a.r.torque_i == b.r.torque_i);
  CHECK(a.r.torque_j == b.r.torque_j);
  // Turning the pair over reverses every part.
  const auto rt = evaluate<both>(p, 5, parameters<both>());
  const auto rev = reversed_history(rt.h);
  CHECK(rev.rolling.get<0>() == -rt.h.rolling.get<0>());
  CHECK(rev.rolling.get<1>() == -rt.h.rolling.get<1>());
  CHECK(rev.tangential == -rt.h.tangential);
}
