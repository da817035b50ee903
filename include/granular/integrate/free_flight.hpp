#pragma once
// Free flight of a sphere under uniform gravity, and the predictors a stepping policy needs
// to let such a sphere sleep: the first step at which it might touch another free flight,
// touch a wall, or leave its neighbour-list skin. Time is discrete: step n is at
// t_n = t_origin + n dt (simulation::time(), never accumulated), and contacts are detected
// on the positions at t_n, so every predictor answers with a step, not a time.
//
// Contract shared by the three predictors: the answer is a step in (n_now, n_horizon], or
// no_contact_step when nothing can happen up to n_horizon. It is NEVER LATE: no step before
// it can show the event, even with the rounding of the stepper's own arithmetic. Each one
// decides by evaluating the event's own condition at the step times, widened by a margin
// (below), and uses the closed-form or worst-case motion only to skip the steps that are
// provably clear; so it is early only at a step where the condition misses by less than the
// margin (a few parts in 1e9 of the contact distance), or at a step where it must stop for
// another reason (periodic image validity, see first_pair_contact_step).
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>

#include <granular/core/concepts.hpp>
#include <granular/core/types.hpp>
#include <granular/walls/flat_walls.hpp>
#include <granular/walls/motion.hpp>

namespace granular {

/// "Nothing before the horizon".
inline constexpr std::int64_t no_contact_step = std::numeric_limits<std::int64_t>::max();

/// Relative widening of every contact distance (pair sum of radii, wall radius, half skin)
/// against rounding: 1e-9 of 1 mm is 1 pm, far below any physical scale and far above the
/// rounding (~1e-18 m) of coordinates of a few cm.
inline constexpr real flight_relative_margin = 1e-9;
/// Absolute widening, in units of eps times the magnitudes that enter the positions (the
/// terms of the parabola, box lengths, and time times speed for the rounding of t_n).
inline constexpr real flight_rounding_ulps = 32;

/// t_n as simulation::time() computes it.
inline real flight_step_time(real t_origin, std::int64_t n, real dt) { return t_origin + static_cast<real>(n) * dt; }

/// A sphere in free flight since t0: x(t) = x0 + v0 (t - t0) + g (t - t0)^2 / 2, constant
/// spin w0. Velocity Verlet with the constant force m g gives this parabola to rounding: the
/// half kicks sum to v_n = v0 + n dt g and the drift x_{n+1} = x_n + dt (v_n + dt g / 2) is
/// the exact Taylor step of a quadratic (tests/integrate/free_flight.test.cpp measures it).
struct free_flight {
  vec3 x0 = vec3::Zero();
  vec3 v0 = vec3::Zero();
  vec3 w0 = vec3::Zero();
  real t0 = 0;

  vec3 position(real t, const vec3& g) const {
    const real s = t - t0;
    return x0 + s * v0 + (0.5 * s * s) * g;
  }
  vec3 velocity(real t, const vec3& g) const { return v0 + (t - t0) * g; }
  vec3 spin(real) const { return w0; }

  /// An upper bound of rounding_scale(t) for both t = t_a and t = t_b, in one evaluation.
  /// (The largest of three magnitudes is exact in any order: written out, it stays inline.)
  [[gnu::always_inline]] real rounding_bound(real t_a, real t_b, const vec3& g) const {
    const real s = std::max(std::abs(t_a - t0), std::abs(t_b - t0)), t = std::max(std::abs(t_a), std::abs(t_b));
    const real v = largest_magnitude(v0), a = largest_magnitude(g);
    return largest_magnitude(x0) + s * v + 0.5 * s * s * a + t * (v + s * a);
  }
  static real largest_magnitude(const vec3& x) { return std::max(std::max(std::abs(x[0]), std::abs(x[1])), std::abs(x[2])); }

  /// Magnitude of the terms that round in position(t) (the rounding is a few eps of it).
  real rounding_scale(real t, const vec3& g) const {
    const real s = std::abs(t - t0);
    return largest_magnitude(x0) + s * largest_magnitude(v0) + 0.5 * s * s * largest_magnitude(g) +
           std::abs(t) * largest_magnitude(velocity(t, g));
  }
};

/// A flight with what its pair predictions over one window [t_now, t_horizon] share: its
/// rounding bound (free_flight::rounding_bound(t_now, t_horizon, g)), its position and its
/// velocity at t_now (a sphere predicted against each of its partners computes them once).
struct bounded_flight {
  const free_flight& flight;
  real bound;
  vec3 position, velocity;

  static bounded_flight over(const free_flight& f, real t_now, real t_horizon, const vec3& g) {
    return {f, f.rounding_bound(t_now, t_horizon, g), f.position(t_now, g), f.velocity(t_now, g)};
  }
};

/// The flight bounds of a wall motion (FlightBoundedMotion: the motion's own members), as the
/// wall search reads them.
template <FlightBoundedMotion Motion>
displacement_range envelope(const Motion& m) {
  return m.envelope();
}
template <FlightBoundedMotion Motion>
real max_acceleration(const Motion& m) {
  return m.max_acceleration();
}
template <FlightBoundedMotion Motion>
real max_speed(const Motion& m) {
  return m.max_speed();
}

namespace detail {

/// Steps to jump when the event is excluded for tau in [0, tau_clear): the steps with
/// k dt < tau_clear are clear, so the next candidate is k = ceil(tau_clear / dt), at least 1
/// (tau_clear is shrunk by 1e-12 against its own rounding). -1 when k passes `left`.
inline std::int64_t clear_steps(real tau_clear, real dt, std::int64_t left) {
  if (!(tau_clear > 0)) return left >= 1 ? 1 : -1; // also NaN: no information, next step
  const real k = std::max<real>(1, std::ceil(tau_clear * (1 - 1e-12) / dt));
  if (!(k < 9e18)) return -1; // infinite or beyond any horizon
  const auto j = static_cast<std::int64_t>(k);
  return j <= left ? j : -1;
}

/// Earliest tau >= 0 at which g0 + g1 tau - M tau^2 / 2 reaches 0, for g0 > 0, M >= 0: the
/// worst-case step of DynamO's Frenkel root search (magnet/math/frenkelroot.hpp,
/// quadRootHunter; Frenkel & Maguire, Mol. Phys. 49, 503 (1983); Bannerman et al.,
/// J. Comput. Chem. 32, 3329 (2011)). The root (g1 + sqrt(g1^2 + 2 M g0)) / M cancels for
/// g1 < 0; there it is written 2 g0 / (sqrt(g1^2 + 2 M g0) - g1) (Numerical Recipes 5.6),
/// which also covers M = 0. Infinity when M = 0 and g1 >= 0.
inline real worst_case_time(real g0, real g1, real M) {
  const real root = std::sqrt(g1 * g1 + 2 * M * g0);
  if (g1 < 0) return 2 * g0 / (root - g1);
  if (M > 0) return (g1 + root) / M;
  return std::numeric_limits<real>::infinity();
}

/// Smallest tau >= 0 with c + b tau + a tau^2 <= 0, for c > 0 (infinity when never): the
/// time a parabola takes to reach a level.
inline real first_crossing_time(real c, real b, real a) {
  if (a < 0) return worst_case_time(c, b, -2 * a);
  if (a == 0) return b < 0 ? c / -b : std::numeric_limits<real>::infinity();
  const real disc = b * b - 4 * a * c;
  if (b >= 0 || disc < 0) return std::numeric_limits<real>::infinity();
  return 2 * c / (std::sqrt(disc) - b);
}

} // namespace detail

namespace detail {
/// The window [lo, hi] of tau in which |d0 + u tau| < s, from the roots of the quadratic in the
/// cancellation-free form above; false when there is none now or later (apart and at rest,
/// closest approach beyond s, or receding).
inline bool contact_window(const vec3& d0, const vec3& u, real s, real& lo, real& hi) {
  const real A = u.squaredNorm(), B = d0.dot(u);
  lo = hi = 0;
  if (A == 0) {
    if (!((d0.norm() - s) * (d0.norm() + s) < 0)) return false; // no relative motion, apart
    hi = std::numeric_limits<real>::infinity();
    return true;
  }
  const real disc = A * (s * s) - d0.cross(u).squaredNorm();
  if (!(disc >= 0)) return false; // closest approach beyond s (most pairs: C is not needed)
  const real C = (d0.norm() - s) * (d0.norm() + s);
  const real q = -(B + std::copysign(std::sqrt(disc), B));
  if (q != 0) { // q = 0: B = 0 and disc = 0, tangent at tau = 0
    const real r1 = q / A, r2 = C / q;
    lo = std::min(r1, r2);
    hi = std::max(r1, r2);
  }
  return !(hi < 0); // receding: the window is in the past
}
} // namespace detail

namespace detail {
/// The envelope of a wall's positions as a bound on a flight's gap: the wall stays within
/// z0 + envelope(motion), so the gap is at least side z(t) - (side z0 + R + the envelope's far
/// side), a parabola in t, reduced by the largest margin of the window [t_now, t_horizon] (a
/// bound of the margin of each of its steps).
struct wall_envelope_bound {
  const free_flight& f;
  const vec3& g;
  real dt, t_origin, side, level;

  template <class Motion, std::size_t N>
  wall_envelope_bound(const free_flight& flight, real radius, const flat_walls<Motion, N>& walls, std::size_t k,
                      const vec3& gravity, real step, real origin, std::int64_t n_now, std::int64_t n_horizon)
      : f(flight), g(gravity), dt(step), t_origin(origin), side(static_cast<real>(walls.side(k))) {
    const real eps = std::numeric_limits<real>::epsilon();
    const auto env = envelope(walls.motion);
    const real z0 = walls.planes[k].z0;
    const real t_a = flight_step_time(origin, n_now, step), t_b = flight_step_time(origin, n_horizon, step);
    const real err_max = flight_relative_margin * radius +
                         flight_rounding_ulps * eps *
                             (std::abs(z0) + radius + f.rounding_bound(t_a, t_b, g) + std::abs(z0) +
                              std::max(std::abs(env.lo), std::abs(env.hi)) +
                              std::max(std::abs(t_a), std::abs(t_b)) * max_speed(walls.motion));
    level = side * z0 + radius + (side > 0 ? env.hi : -env.lo) + err_max;
  }

  /// From step n (at most `left` steps before the horizon) on: how many steps the envelope
  /// clears before the one to evaluate (0 when the flight is within the envelope's reach; the
  /// last clear step is evaluated, against rounding), or -1 when it clears them all.
  std::int64_t clear_steps(std::int64_t n, std::int64_t left) const {
    const real s = flight_step_time(t_origin, n, dt) - f.t0;
    const real c = side * (f.x0[2] + s * f.v0[2] + 0.5 * s * s * g[2]) - level;
    if (!(c > 0)) return 0;
    const std::int64_t j = detail::clear_steps(first_crossing_time(c, side * (f.v0[2] + s * g[2]), 0.5 * side * g[2]), dt, left);
    return j < 0 ? -1 : j - 1;
  }
};
} // namespace detail

/// First step n in (n_now, n_horizon] at which two free flights a and b might overlap,
/// |d(t_n)| < sum_of_radii with d = x_a - x_b (minimum image), or no_contact_step.
///
/// Both feel the same g, so d(t) = d0 + u tau, tau = t - t_now, is linear: d0 and u are taken
/// at t_now = t_{n_now}. The contact window [tau_lo, tau_hi] solves |d0 + u tau| = s' with
///   a = u.u, b = d0.u, c = |d0|^2 - s'^2, disc = b^2 - a c = a s'^2 - |d0 x u|^2
/// (Lagrange's identity: no cancellation between the large b^2 and a |d0|^2 of a distant
/// pair), and the roots q / a, c / q with q = -(b + sign(b) sqrt(disc)) (Numerical Recipes
/// 5.6). The steps before the window are skipped; from the step just before it on, the
/// condition |d0 + u (t_n - t_now)| < s' is evaluated at each step until it holds or the
/// window is over. s' = sum_of_radii (1 + 1e-9) + 32 eps (magnitudes of the positions),
/// so the answer is early only at a step where the spheres miss by less than ~1e-9 s.
///
/// Periodic boundaries (Boundary = periodic<Mask>): d0 is the minimum image at t_now, and
/// the linear d(t) is the nearest image only while the relative travel along each periodic
/// axis stays below L/2 - s'. Beyond that another image could touch first, so the search
/// stops there: when nothing is found before, the answer is the first step past that travel
/// (at most n_horizon), at which the caller must predict again; this is the only case where
/// the answer can be early by more than the margin. Assumes L > 2 s'. n_horizon must be a
/// real step (not no_contact_step): the rounding margin is sized from the positions there.
template <class Boundary>
std::int64_t first_pair_contact_step(const free_flight& a, const free_flight& b, real sum_of_radii, const vec3& g,
                                     real dt, real t_origin, std::int64_t n_now, std::int64_t n_horizon,
                                     const Boundary& boundary) {
  if (n_horizon <= n_now) return no_contact_step;
  const auto bounded = bounded_flight::over(a, flight_step_time(t_origin, n_now, dt), flight_step_time(t_origin, n_horizon, dt), g);
  return first_pair_contact_step(bounded, b, sum_of_radii, g, dt, t_origin, n_now, n_horizon, boundary);
}

/// The same, with a's bound, position and velocity over [t_{n_now}, t_{n_horizon}] given
/// (bounded_flight::over): the same answer.
template <class Boundary>
std::int64_t first_pair_contact_step(const bounded_flight& bounded, const free_flight& b, real sum_of_radii,
                                     const vec3& g, real dt, real t_origin, std::int64_t n_now,
                                     std::int64_t n_horizon, const Boundary& boundary) {
  if (n_horizon <= n_now) return no_contact_step;
  const real t_now = flight_step_time(t_origin, n_now, dt);
  const real t_end = flight_step_time(t_origin, n_horizon, dt);
  vec3 d0 = bounded.position - b.position(t_now, g);
  boundary.minimum_image(d0);
  const vec3 u = bounded.velocity - b.velocity(t_now, g);

  real box = 0;
  for (int k = 0; k < 3; ++k)
    if (Boundary::is_periodic(k)) box = std::max(box, boundary.length[k]);
  const real scale = bounded.bound + b.rounding_bound(t_now, t_end, g) + box;
  const real s = sum_of_radii * (1 + flight_relative_margin) +
                 flight_rounding_ulps * std::numeric_limits<real>::epsilon() * scale;
  const real s2 = s * s;

  // Last step of image validity: relative travel |u_k| tau <= L_k / 2 - s on periodic axes.
  std::int64_t last = n_horizon;
  bool clipped = false;
  for (int k = 0; k < 3; ++k) {
    if (!Boundary::is_periodic(k) || u[k] == 0) continue;
    const real travel = 0.5 * boundary.length[k] - s;
    if (!(travel > 0)) return n_now + 1;
    // Most pairs travel far less than L/2 in the window: travel > p span (1 + 1e-9), p = |u_k| dt,
    // puts travel / p above span despite the rounding, so floor(travel / p) >= span and the
    // division is not needed (the answer is the same).
    const real per_step = std::abs(u[k]) * dt;
    if (travel > per_step * static_cast<real>(last - n_now) * (1 + 1e-9)) continue;
    const real steps = std::floor(travel / per_step);
    if (steps < static_cast<real>(last - n_now)) {
      last = n_now + static_cast<std::int64_t>(steps);
      clipped = true;
    }
  }
  const std::int64_t stop = clipped ? std::min(last + 1, n_horizon) : no_contact_step;
  if (last <= n_now) return stop;

  real tau_lo = 0, tau_hi = 0;
  if (!detail::contact_window(d0, u, s, tau_lo, tau_hi)) return stop;

  // Candidate steps: from the step before the window on, checked directly.
  const std::int64_t span = last - n_now;
  const std::int64_t j0 = detail::clear_steps(tau_lo, dt, span);
  if (j0 < 0) return stop;
  const std::int64_t k0 = std::max<std::int64_t>(1, j0 - 1);
  const real k_hi = std::ceil(tau_hi / dt) + 1; // the step after the window
  for (std::int64_t k = k0; k <= span && static_cast<real>(k) <= k_hi; ++k) {
    const real tau = flight_step_time(t_origin, n_now + k, dt) - t_now;
    if ((d0 + tau * u).squaredNorm() < s2) return n_now + k;
  }
  return stop;
}

/// First step n in (n_now, n_horizon] at which a free flight of radius `radius` might touch
/// wall `k` of `walls`, gap(t_n) = side (z(t_n) - z_w(t_n)) - R < 0 (wall_pass: delta > 0),
/// or no_contact_step.
///
/// Search over whole steps with the worst-case bound of DynamO's Frenkel root search: with
/// M >= |gap''| (|g_z| + max_acceleration(motion)), a gap g0 > 0 with slope g1 at t_n cannot
/// vanish before tau* = (g1 + sqrt(g1^2 + 2 M g0)) / M (detail::worst_case_time), so the
/// steps before t_n + tau* are skipped and the gap is evaluated at the next one. The gap is
/// reduced by a margin 1e-9 R + 32 eps (magnitudes of z, z_w, t |v|) before each bound; the
/// answer is early only at a step where the gap is positive but below that margin. At the
/// start of every round, a flight beyond the envelope of the wall's positions skips the steps
/// before it reaches it (exact parabola against the margin of the whole window, which is at
/// least the margin of each step), without evaluating the wall's motion: a flight that rises
/// out of the envelope after a bounce is not followed with the wall's worst-case acceleration.
/// Every step skipped is one where the gap less its margin is positive, so the answer is the
/// first step where it is not, whichever steps the rounds visit. Each round advances at
/// least one step; grazing flights (the gap nearly touches zero and recovers) take more
/// rounds, far fewer than the steps they skip.
template <FlightBoundedMotion Motion, std::size_t N>
std::int64_t first_wall_contact_step(const free_flight& f, real radius, const flat_walls<Motion, N>& walls,
                                     std::size_t k, const vec3& g, real dt, real t_origin, std::int64_t n_now,
                                     std::int64_t n_horizon) {
  if (n_horizon <= n_now) return no_contact_step;
  const real side = static_cast<real>(walls.side(k));
  const real eps = std::numeric_limits<real>::epsilon();
  const real M = (std::abs(g[2]) + max_acceleration(walls.motion)) * (1 + 1e-12);
  const real wall_speed = max_speed(walls.motion);
  const real z_scale = std::abs(walls.planes[k].z0) + radius;
  const detail::wall_envelope_bound envelope{f, radius, walls, k, g, dt, t_origin, n_now, n_horizon};
  std::int64_t n = n_now;
  while (true) {
    const std::int64_t skip = envelope.clear_steps(n, n_horizon - n);
    if (skip < 0) return no_contact_step;
    n += skip;
    const real t = flight_step_time(t_origin, n, dt);
    const real s = t - f.t0;
    const real z = f.x0[2] + s * f.v0[2] + 0.5 * s * s * g[2];
    const real vz = f.v0[2] + s * g[2];
    const real zw = walls.height(k, t);
    const real vw = walls.velocity(k, t);
    const real gap = side * (z - zw) - radius;
    const real err = flight_relative_margin * radius +
                     flight_rounding_ulps * eps *
                         (z_scale + std::abs(f.x0[2]) + std::abs(s * f.v0[2]) + std::abs(0.5 * s * s * g[2]) +
                          std::abs(zw) + std::abs(t) * (std::abs(vz) + wall_speed));
    const real g0 = gap - err;
    if (!(g0 > 0)) {
      if (n > n_now) return n;
      if (n == n_horizon) return no_contact_step;
      ++n; // touching now: the next step is the first that might
    } else {
      const real g1 = side * (vz - vw) - flight_rounding_ulps * eps * (std::abs(vz) + wall_speed + std::abs(s * g[2]));
      const std::int64_t j = detail::clear_steps(detail::worst_case_time(g0, g1, M), dt, n_horizon - n);
      if (j < 0) return no_contact_step;
      n += j;
    }
  }
}

/// First step n in (n_now, n_horizon] at which a free flight might have moved more than
/// half_skin from reference_position, |x(t_n) - x_ref| > half_skin (the Verlet list's rebuild
/// test), or no_contact_step.
///
/// With e = x - x_ref, |e(t + tau)| <= |e(t)| + |v(t)| tau + |g| tau^2 / 2, so the distance
/// left, r = half_skin' - |e(t)|, cannot be used up before tau* = 2 r / (|v| + sqrt(|v|^2 +
/// 2 |g| r)) (the cancellation-free root, Numerical Recipes 5.6); the steps before are
/// skipped and |e| is evaluated at the next one. half_skin' = half_skin (1 - 1e-9) minus
/// 32 eps (magnitudes of the positions): the answer is early only at a step where the
/// sphere is within that margin of the skin. The bound ignores the direction of v, so a
/// flight tangent to the skin sphere takes more rounds (never fewer than one step each).
inline std::int64_t first_skin_exit_step(const free_flight& f, const vec3& reference_position, real half_skin,
                                         const vec3& g, real dt, real t_origin, std::int64_t n_now,
                                         std::int64_t n_horizon) {
  if (n_horizon <= n_now) return no_contact_step;
  const real eps = std::numeric_limits<real>::epsilon();
  const real G = g.norm();
  const real ref_scale = free_flight::largest_magnitude(reference_position);
  std::int64_t n = n_now;
  while (true) {
    const real t = flight_step_time(t_origin, n, dt);
    const real limit = half_skin * (1 - flight_relative_margin) -
                       flight_rounding_ulps * eps * (f.rounding_scale(t, g) + ref_scale);
    const real e = (f.position(t, g) - reference_position).norm();
    const real r = limit - e;
    if (!(r > 0)) {
      if (n > n_now) return n;
      if (n == n_horizon) return no_contact_step;
      ++n; // already outside: the next step is the first that might be
    } else {
      const real V = f.velocity(t, g).norm();
      const real tau = 2 * r / (V + std::sqrt(V * V + 2 * G * r));
      const std::int64_t j = detail::clear_steps(tau, dt, n_horizon - n);
      if (j < 0) return no_contact_step;
      n += j;
    }
  }
}

/// A wall set whose first contact with a free flight can be predicted: no walls, or an overload
/// first_wall_contact_step(flight, radius, walls, k, g, dt, t_origin, n_now, n_horizon) (found
/// by argument-dependent lookup; the one above serves flat_walls of a FlightBoundedMotion) that
/// keeps the contract of the predictors: never late.
template <class W>
concept FlightBoundedWalls = W::count == 0 || requires(const free_flight& f, const W& w, real r, std::size_t k, const vec3& g,
                                                       real dt, real t0, std::int64_t n) {
  { first_wall_contact_step(f, r, w, k, g, dt, t0, n, n) } -> std::same_as<std::int64_t>;
};

} // namespace granular
