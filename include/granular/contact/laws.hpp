#pragma once
// The named laws users compose most often.
#include <granular/contact/constant_torque_rolling.hpp>
#include <granular/contact/contact_law.hpp>
#include <granular/contact/hertz.hpp>
#include <granular/contact/hooke.hpp>
#include <granular/contact/linear_damping.hpp>
#include <granular/contact/linear_friction.hpp>
#include <granular/contact/mindlin.hpp>
#include <granular/contact/no_friction.hpp>
#include <granular/contact/spring_dashpot_rolling.hpp>
#include <granular/contact/torques.hpp> // several torque sub-models in one law
#include <granular/contact/tsuji_damping.hpp>

namespace granular {

/// The paper's law: Hertz + Tsuji damping + Mindlin with Coulomb limit.
using hertz_mindlin = contact_law<hertz, tsuji_damping, mindlin>;
/// The paper's law with rolling resistance: constant directional torque (Ai et al. 2011, type A).
using hertz_mindlin_rolling_a = contact_law<hertz, tsuji_damping, mindlin, constant_torque_rolling>;
/// The paper's law with elastic-plastic spring-dashpot rolling resistance (Ai et al. 2011, type C).
using hertz_mindlin_rolling_c = contact_law<hertz, tsuji_damping, mindlin, spring_dashpot_rolling>;
/// Hertz + Tsuji, frictionless.
using hertz_frictionless = contact_law<hertz, tsuji_damping, no_friction>;
/// Linear spring-dashpot with Coulomb friction.
using hooke_coulomb = contact_law<hooke, linear_damping, linear_friction>;
/// Linear spring-dashpot, frictionless.
using hooke_frictionless = contact_law<hooke, linear_damping, no_friction>;

} // namespace granular
