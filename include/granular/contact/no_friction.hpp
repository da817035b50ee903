#pragma once
// Frictionless contacts: no tangential force, no history, and therefore no rotation.
#include <granular/contact/contact_kinematics.hpp>
#include <granular/contact/mixing.hpp>

namespace granular {

struct no_friction {
  static constexpr bool has_history = false;
  struct history_type {}; ///< empty: stores nothing
  struct params {
    static params from(const contact_coefficients&) { return {}; }
  };
};

} // namespace granular
