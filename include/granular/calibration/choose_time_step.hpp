#pragma once
// Choose the time step against a measured error: the largest dt whose binary collisions of the
// stiffest, lightest pair (two smallest spheres, and the smallest sphere on a wall) rebound
// with restitution and peak overlap within `tolerance` of a reference at dt = t_c / 2000,
// for the worst of several contact phases (where in a step the contact begins changes the
// rebound by up to +-0.4% at ~30 steps per contact).
#include <algorithm>
#include <cmath>
#include <sstream>
#include <string>
#include <vector>

#include <granular/calibration/binary_collision.hpp>

namespace granular {

struct time_step_choice {
  real dt = 0;                 ///< chosen time step [s]
  real contact_time = 0;       ///< Hertz contact time of the smallest pair at the impact speed [s]
  real steps_per_contact = 0;  ///< contact_time / dt
  real error = 0;              ///< worst relative error at the chosen dt
  std::string reason;          ///< a sentence for the log
};

inline time_step_choice choose_time_step(const material& m, convention c, real d_min, real speed,
                                         real tolerance = 0.01) {
  if (!(tolerance > 0)) throw invalid_parameter("dt tolerance must be > 0");
  collision_spec base;
  base.d1 = base.d2 = d_min;
  base.speed = speed;
  base.mat = m;
  base.conv = c;
  // Contact time from a fine probe (the Hertz estimate would need the convention's stiffness).
  base.dt = 1e-9;
  const real tc_probe = measure_collision(base).contact_time;
  const real phases[] = {0.1, 0.3, 0.5, 0.7, 0.9};
  struct ref_case { bool wall; collision_result ref; };
  std::vector<ref_case> refs;
  for (bool wall : {false, true}) {
    collision_spec s = base;
    s.wall = wall;
    s.dt = tc_probe / 2000;
    refs.push_back({wall, measure_collision(s)});
  }
  time_step_choice out;
  out.contact_time = tc_probe;
  const int ladder[] = {8, 10, 12, 15, 20, 25, 30, 40, 50, 60, 80, 100, 150, 200, 300, 500};
  for (int steps : ladder) {
    const real dt = tc_probe / steps;
    real worst = 0;
    for (const auto& r : refs)
      for (real ph : phases) {
        collision_spec s = base;
        s.wall = r.wall;
        s.dt = dt;
        s.gap_steps = ph;
        const auto got = measure_collision(s);
        worst = std::max({worst, std::abs(got.restitution / r.ref.restitution - 1),
                          std::abs(got.max_overlap / r.ref.max_overlap - 1)});
      }
    if (worst <= tolerance || steps == ladder[std::size(ladder) - 1]) {
      out.dt = dt;
      out.steps_per_contact = steps;
      out.error = worst;
      std::ostringstream why;
      why << "dt = " << dt << " s: the shortest contact (" << d_min * 1e3 << " mm spheres at " << speed
          << " m/s, convention " << to_string(c) << ") lasts " << tc_probe << " s = " << steps
          << " steps; restitution and peak overlap of pair and wall impacts are then within "
          << worst * 100 << "% of the dt -> 0 limit (requested " << tolerance * 100 << "%)";
      out.reason = why.str();
      return out;
    }
  }
  return out;
}

} // namespace granular
