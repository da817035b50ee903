#pragma once
// The named laws users compose most often.
#include <granular/contact/contact_law.hpp>
#include <granular/contact/hertz.hpp>
#include <granular/contact/hooke.hpp>
#include <granular/contact/linear_damping.hpp>
#include <granular/contact/linear_friction.hpp>
#include <granular/contact/mindlin.hpp>
#include <granular/contact/no_friction.hpp>
#include <granular/contact/tsuji_damping.hpp>

namespace granular {

/// The paper's law: Hertz + Tsuji damping + Mindlin with Coulomb limit.
using hertz_mindlin = contact_law<hertz, tsuji_damping, mindlin>;
/// Hertz + Tsuji, frictionless.
using hertz_frictionless = contact_law<hertz, tsuji_damping, no_friction>;
/// Linear spring-dashpot with Coulomb friction.
using hooke_coulomb = contact_law<hooke, linear_damping, linear_friction>;
/// Linear spring-dashpot, frictionless.
using hooke_frictionless = contact_law<hooke, linear_damping, no_friction>;

} // namespace granular
