#pragma once
// The pair forces of a scene that reach beyond contact, as a compile-time list:
// scene<..., body_forces<...>, pair_forces<F...>>. A pair force acts between two spheres
// whose surfaces are closer than its reach (a cohesive bridge, an attraction), touching or not:
//   static constexpr bool acts_beyond_contact = true;   // so the scene never skips free flight
//   static constexpr real reach = ...;                  // [m], > 0: beyond gap = reach it is zero
//   vec3 force(const Particles& p, const pair_separation& s, real t) const   // the force on s.i
// The step engine calls it once per pair of its neighbour list whose centres are closer than
// R_i + R_j + reach, with the pair's lower slot first; s.j takes the opposite force (Newton's
// third law holds by construction). It is summed after the contacts and walls, before the
// body forces, in list order (bit-identical for any thread count). The neighbour list must
// hold every such pair: a list with a skin below the reach is refused (check_pair_reach), and
// the list is rebuilt when a sphere has moved (skin - reach)/2, so that a pair outside the
// list stays beyond R_i + R_j + reach (Verlet 1967's argument with the cut-off R_i + R_j + reach).
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <concepts>
#include <cstddef>
#include <limits>
#include <string>
#include <tuple>
#include <type_traits>
#include <vector>

#include <granular/core/body_forces.hpp>
#include <granular/core/concepts.hpp>
#include <granular/core/errors.hpp>
#include <granular/core/type_name.hpp>
#include <granular/core/types.hpp>
#include <granular/neighbor/pair_list.hpp>

namespace granular {

/// Where two spheres are, as a pair force sees them.
struct pair_separation {
  index_t i, j;  ///< the slots, i < j; the force returned acts on i, its opposite on j
  vec3 d;        ///< x_i - x_j, minimum image [m]
  real distance; ///< |d| [m]
  real gap;      ///< distance - R_i - R_j, the surface gap [m] (negative while they overlap)
};

/// A pair force states that it acts beyond contact and how far, as constants: the reach is
/// what the neighbour list must cover, so it may not change during a run. A reach that is not a
/// constant expression, not positive and finite, or a force that does not declare
/// `acts_beyond_contact = true`, is rejected: read as "undeclared" it would let the skip
/// engine put to sleep spheres that the force still pulls, or the list miss pairs in reach.
template <class F>
concept DeclaresPairReach =
    DeclaresReach<F> && requires { requires bool(F::acts_beyond_contact); } &&
    requires { typename std::bool_constant<(F::reach > 0)>; } && (F::reach > 0) &&
    (F::reach < std::numeric_limits<real>::infinity());

/// A force between two spheres within its reach, for particles P (see the top of this file).
template <class F, class P>
concept PairForce = DeclaresPairReach<F> && std::copy_constructible<F> && std::default_initializable<F> &&
                    requires(const F& f, const P& p, const pair_separation& s, real t) {
                      { f.force(p, s, t) } -> std::convertible_to<vec3>;
                    };

/// The list of a scene's pair forces (empty: nothing is compiled).
template <class... F>
struct pair_forces {
  using tuple_type = std::tuple<F...>;
  static constexpr std::size_t count = sizeof...(F);
  /// The largest reach of the list [m] (0 for none): the distance beyond contact it needs.
  static constexpr real reach = std::max<real>({real(0), real(F::reach)...});
};

namespace detail {
template <class L, class P>
struct pair_force_list : std::false_type {};
template <class... F, class P>
struct pair_force_list<pair_forces<F...>, P> : std::bool_constant<(PairForce<F, P> && ...)> {};

template <class L>
struct pair_forces_contact_only : std::false_type {};
template <class... F>
struct pair_forces_contact_only<pair_forces<F...>> : std::bool_constant<(ContactOnlyForce<F> && ...)> {};

template <class Scene>
using pair_forces_member = typename Scene::pair_forces;
} // namespace detail

/// A pair_forces<F...> list whose every force is a PairForce for particles P.
template <class L, class P>
concept PairForceList = detail::pair_force_list<L, P>::value;

/// A list of pair forces none of which acts beyond contact: only the empty list, since every
/// PairForce does (the skip engine needs this, integrate/skip_eligibility.hpp).
template <class L>
concept PairForcesOnlyInContact = detail::pair_forces_contact_only<L>::value;

/// A scene's pair forces: Scene::pair_forces, or none for a scene type that names none.
template <class Scene>
using pair_forces_of_t = typename detail::member_or<Scene, pair_forces<>, detail::pair_forces_member>::type;

namespace detail {
template <class... F>
std::string pair_force_names() {
  std::string s;
  ((s += (s.empty() ? "" : ", ") + std::string(type_name<F>())), ...);
  return s;
}
template <class... F>
std::string pair_force_names(const pair_forces<F...>*) {
  return pair_force_names<F...>();
}
} // namespace detail

/// A length for a message, as %g writes it, with its unit ("5e-05 m").
inline std::string length_text(real x) {
  char b[32];
  std::snprintf(b, sizeof b, "%g m", static_cast<double>(x));
  return b;
}

/// The names of the listed pair forces, comma-separated (for messages).
template <class List>
std::string pair_force_names() {
  return detail::pair_force_names(static_cast<const List*>(nullptr));
}

/// The neighbour list must hold every pair within R_i + R_j + reach between its builds: refused
/// unless reach < skin (the list is then rebuilt when a sphere moved (skin - reach)/2).
template <class List>
void check_pair_reach(real skin) {
  if constexpr (List::count > 0)
    if (!(List::reach < skin))
      throw invalid_parameter("pair force " + pair_force_names<List>() + ": reach = " + length_text(List::reach) +
                              " must be below the neighbour list's skin = " + length_text(skin) +
                              " (the list holds the pairs within R_i + R_j + skin)");
}

/// The pair-force pass over a neighbour list (see the top of this file). On a team each thread
/// evaluates the rows it owns into its own buffer, then adds to the spheres it owns, walking
/// every buffer in list order, as the contact pass does (contact/pair_pass.hpp).
template <class List>
class pair_force_pass;

template <class... F>
class pair_force_pass<pair_forces<F...>> {
public:
  static constexpr real reach = pair_forces<F...>::reach;

  void reserve_threads(std::size_t threads) {
    if (buffers_.size() < threads) buffers_.resize(threads);
  }

  /// Called by every thread of the team, after the contacts.
  template <class Team, class Particles, class Bnd>
  void run(Team tm, Particles& p, const Bnd& bnd, const pair_list& list, const std::tuple<F...>& forces, real t) {
    auto& buf = buffers_[static_cast<std::size_t>(tm.rank())];
    buf.clear();
    tm.for_owned(p.size(), [&](std::size_t i) {
      for (index_t k = list.begin(i); k < list.end(i); ++k) {
        const index_t j = list.partner[k];
        vec3 d = p.position[i] - p.position[j];
        bnd.minimum_image(d);
        const real rs = p.radius[i] + p.radius[j], r2 = d.squaredNorm();
        if (!(r2 < (rs + reach) * (rs + reach))) continue;
        const real r = std::sqrt(r2);
        const pair_separation s{static_cast<index_t>(i), j, d, r, r - rs};
        vec3 f = vec3::Zero();
        std::apply([&](const auto&... fk) { ((in_reach(fk, r2, rs) ? void(f += fk.force(p, s, t)) : void()), ...); }, forces);
        if constexpr (Team::parallel) buf.push_back({s.i, j, f});
        else apply(p, s.i, j, f);
      }
    });
    if constexpr (Team::parallel) gather_owned(tm, p);
  }

private:
  struct record {
    index_t i, j;
    vec3 f;
  };

  template <class G>
  static bool in_reach(const G&, real r2, real rs) {
    return r2 < (rs + G::reach) * (rs + G::reach);
  }

  template <class Particles>
  static void apply(Particles& p, index_t i, index_t j, const vec3& f) {
    p.force[i] += f;
    p.force[j] -= f;
  }

  template <class Team, class Particles>
  void gather_owned(Team tm, Particles& p) const {
    const auto [b, e] = tm.owned(p.size());
    for (std::size_t th = 0; th < static_cast<std::size_t>(tm.size()); ++th)
      for (const auto& c : buffers_[th]) {
        if (static_cast<std::size_t>(c.i) >= b && static_cast<std::size_t>(c.i) < e) p.force[c.i] += c.f;
        if (static_cast<std::size_t>(c.j) >= b && static_cast<std::size_t>(c.j) < e) p.force[c.j] -= c.f;
      }
  }

  std::vector<std::vector<record>> buffers_;
};

/// No pair forces: nothing to hold or run.
template <>
class pair_force_pass<pair_forces<>> {};

} // namespace granular
