#pragma once
// Observer hooks (Boost.Odeint's observer idea): a callable obs(const simulation&) invoked
// after a step. A schedule (every n steps, inside a time window) wraps any callable, several
// observers combine into one, and null_observer compiles to nothing.
#include <concepts>
#include <cstdint>
#include <limits>
#include <tuple>
#include <type_traits>
#include <utility>

#include <granular/core/types.hpp>

namespace granular {

template <class O, class Sim>
concept Observer = std::invocable<O&, const Sim&>;

/// Observes nothing; integrate() skips the per-step call entirely.
struct null_observer {
  template <class Sim>
  void operator()(const Sim&) const {}
};

/// Calls f every n steps (step_count % n == 0) while begin <= t <= end.
template <class F>
struct scheduled {
  std::int64_t every = 1;
  F f;
  real begin = -std::numeric_limits<real>::infinity();
  real end = std::numeric_limits<real>::infinity();

  template <class Sim>
  void operator()(const Sim& s) {
    if (s.step_count() % every != 0) return;
    const real t = s.time();
    if (t >= begin && t <= end) f(s);
  }
};

template <class F>
scheduled<std::decay_t<F>> every(std::int64_t n, F&& f) {
  return {n, std::forward<F>(f)};
}
template <class F>
scheduled<std::decay_t<F>> every(std::int64_t n, real begin, real end, F&& f) {
  return {n, std::forward<F>(f), begin, end};
}

/// Several observers called in order.
template <class... O>
struct observer_set {
  std::tuple<O...> members;
  template <class Sim>
  void operator()(const Sim& s) {
    std::apply([&](auto&... o) { (o(s), ...); }, members);
  }
};
template <class... O>
observer_set<std::decay_t<O>...> observers(O&&... o) {
  return {{std::forward<O>(o)...}};
}

} // namespace granular
