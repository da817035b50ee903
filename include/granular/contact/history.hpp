#pragma once
// Per-contact history (the state a law carries from step to step while a contact lasts):
// a vec3 (an elastic tangential displacement), an empty struct (no history), or a struct of
// several parts. What the force loop needs of it: a zero value, a test for zero, and a reset,
// because a history is created zero at first touch and zeroed when the contact opens.
#include <concepts>
#include <type_traits>

#include <granular/core/types.hpp>

namespace granular {

/// A history made of parts provides `static H zero()` and `bool is_zero() const`.
template <class H>
concept CompositeHistory = requires(const H& h) {
  { H::zero() } -> std::same_as<H>;
  { h.is_zero() } -> std::convertible_to<bool>;
};

template <class H>
H zero_history() {
  if constexpr (std::is_same_v<H, vec3>) return vec3::Zero();
  else if constexpr (CompositeHistory<H>) return H::zero();
  else return H{};
}

template <class H>
bool history_is_zero(const H& h) {
  if constexpr (std::is_same_v<H, vec3>) return h.isZero(0.0);
  else if constexpr (CompositeHistory<H>) return h.is_zero();
  else return true;
}

template <class H>
void clear_history(H& h) {
  if constexpr (std::is_same_v<H, vec3>) h.setZero();
  else h = zero_history<H>();
}

/// A history belongs to the ordered pair (i, j) of its list entry. When spheres are renumbered
/// (neighbor/spatial_order.hpp) a pair can turn into (j, i), and its history must be the one
/// that pair would have accumulated. The library's histories are odd under the swap: the
/// elastic tangential displacement of i relative to j (Mindlin & Deresiewicz 1953; xi_ji =
/// -xi_ij, since the relative tangential velocity changes sign) and the rolling spring torque
/// on i (Ai et al. 2011, type C; the torque on j is its negative). A composite history says how
/// it reverses with `H reversed() const`; one that does not cannot be renumbered.
template <class H>
concept ReversibleHistory = std::is_empty_v<H> || std::is_same_v<H, vec3> || requires(const H& h) {
  { h.reversed() } -> std::same_as<H>;
};

template <ReversibleHistory H>
H reversed_history(const H& h) {
  if constexpr (std::is_same_v<H, vec3>) return -h;
  else if constexpr (std::is_empty_v<H>) return h;
  else return h.reversed();
}

/// The history of a law with a tangential spring and a rolling spring (Ai et al. 2011, type C).
template <class Tangential, class Rolling>
struct paired_history {
  Tangential tangential;
  Rolling rolling;
  static paired_history zero() { return {zero_history<Tangential>(), zero_history<Rolling>()}; }
  bool is_zero() const { return history_is_zero(tangential) && history_is_zero(rolling); }
  paired_history reversed() const { return {reversed_history(tangential), reversed_history(rolling)}; }
};

} // namespace granular
