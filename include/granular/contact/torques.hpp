#pragma once
// Several torque sub-models in contact_law's one torque slot, e.g. rolling and twisting
// resistance together:
//   contact_law<hertz, tsuji_damping, mindlin, torques<spring_dashpot_rolling, my_twisting>>
// Each part is a RollingModel (a torque on i from the kinematics, the normal response and the
// contact force). The torque on i is the sum of the parts' torques, each from the same inputs
// and with its own history part. A part whose history is empty stores nothing, a part with
// has_torque = false is never called, and torques<> of parts that store nothing stores nothing.
// A part that is not a RollingModel is rejected by name: the diagnostic reads
// "In instantiation of detail::torques_part<the part>".
#include <cstddef>
#include <tuple>
#include <type_traits>
#include <utility>

#include <granular/contact/contact_kinematics.hpp>
#include <granular/contact/history.hpp>
#include <granular/contact/mixing.hpp>
#include <granular/core/concepts.hpp>

namespace granular {

namespace detail {

/// The check of one part of torques<...>: instantiated per part, so a failure names it.
template <class Part>
struct torques_part {
  static_assert(RollingModel<Part>, "granular::torques: every part must be a RollingModel (params, history_type, "
                                    "has_torque, torque(params, kinematics, normal_response, contact_force, history&, dt))");
  using type = Part;
};

/// Value K of a part list: an empty V is no storage at all, any other a member. An empty V is
/// not a base either: two parts with the same empty type would be two bases of one type, which
/// may not share an address, and would grow the list next to a part that has data.
template <std::size_t K, class V, bool = std::is_empty_v<V>>
struct part_slot {
  V value;
  V& get() { return value; }
  const V& get() const { return value; }
};
template <std::size_t K, class V>
struct part_slot<K, V, true> {
  static V& get() { // an empty value has no state: one instance serves every list
    static V none{};
    return none;
  }
};

template <std::size_t K, class V>
part_slot<K, V>& slot_at(part_slot<K, V>& s) { return s; }
template <std::size_t K, class V>
const part_slot<K, V>& slot_at(const part_slot<K, V>& s) { return s; }

/// One value per part (the parts' params, or their histories), trivially copyable when they are.
/// As a history: zero at first touch, zero when every part is, reversed part by part.
template <class Seq, class... V>
struct part_values;
template <std::size_t... K, class... V>
struct part_values<std::index_sequence<K...>, V...> : part_slot<K, V>... {
  template <std::size_t I> auto& get() { return slot_at<I>(*this).get(); }
  template <std::size_t I> const auto& get() const { return slot_at<I>(*this).get(); }

  static part_values zero() {
    part_values h;
    ((h.template get<K>() = zero_history<V>()), ...);
    return h;
  }
  bool is_zero() const { return (history_is_zero(get<K>()) && ...); }
  part_values reversed() const
    requires(ReversibleHistory<V> && ...)
  {
    part_values h;
    ((h.template get<K>() = reversed_history(get<K>())), ...);
    return h;
  }
};

} // namespace detail

template <class... Parts>
struct torques {
  using parts = std::tuple<typename detail::torques_part<Parts>::type...>;
  template <std::size_t K>
  using part = std::tuple_element_t<K, parts>;
  static constexpr bool has_torque = (bool(Parts::has_torque) || ...);
  using history_type = detail::part_values<std::index_sequence_for<Parts...>, typename Parts::history_type...>;

  /// Each part's parameters: `p.template get<K>()` is part K's (in the law: p.rolling.get<K>()).
  struct params : detail::part_values<std::index_sequence_for<Parts...>, typename Parts::params...> {
    static params from(const contact_coefficients& c) {
      params p;
      set_from(p, c, std::index_sequence_for<Parts...>{});
      return p;
    }

  private:
    template <std::size_t... K>
    static void set_from(params& p, const contact_coefficients& c, std::index_sequence<K...>) {
      ((p.template get<K>() = part<K>::params::from(c)), ...);
    }
  };

  /// The sum of the parts' torques on i, in the order of the list.
  static vec3 torque(const params& p, const contact_kinematics& c, const normal_response& nr, const contact_force& f,
                     history_type& h, real dt) {
    vec3 m = vec3::Zero();
    add_torques(m, p, c, nr, f, h, dt, std::index_sequence_for<Parts...>{});
    return m;
  }

private:
  template <std::size_t... K>
  static void add_torques(vec3& m, const params& p, const contact_kinematics& c, const normal_response& nr,
                          const contact_force& f, history_type& h, real dt, std::index_sequence<K...>) {
    const auto add = [&]<std::size_t I>(std::integral_constant<std::size_t, I>) {
      if constexpr (bool(part<I>::has_torque)) m += part<I>::torque(p.template get<I>(), c, nr, f, h.template get<I>(), dt);
    };
    (add(std::integral_constant<std::size_t, K>{}), ...);
  }
};

} // namespace granular
