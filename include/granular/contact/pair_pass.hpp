#pragma once
// The pair pass of the step: distance checks over the neighbour list inline, touching pairs
// evaluated out of line (the paper's scene is dilute: about 1% of the entries touch), their
// forces and torques added to the spheres in list order; the contacts (histories, touch flags)
// are the store's entries of the same index (contact/pair_contact_store.hpp). On a team each
// thread checks the rows it owns into its own buffer (a pair's history belongs to its row, so
// to one thread), then adds to the spheres it owns, walking every buffer in list order: each
// sphere sums its contacts in the serial order, so the result is bit-identical for any thread
// count.
#include <algorithm>
#include <cstddef>
#include <vector>

#include <granular/contact/force_call.hpp>
#include <granular/contact/interaction.hpp>
#include <granular/contact/pair_table.hpp>
#include <granular/core/sentinel.hpp>
#include <granular/core/types.hpp>
#include <granular/neighbor/pair_list.hpp>

namespace granular {

/// What one thread's share of a pair pass found: touching pairs and the deepest overlap.
struct pair_tally {
  std::size_t contacts = 0;
  deepest_overlap worst;
};

template <class Law>
class pair_pass {
public:
  using params_type = typename Law::params;
  using history_type = typename Law::history_type;

  void reserve_threads(std::size_t threads) {
    if (buffers_.size() < threads) buffers_.resize(threads);
  }

  /// Called by every thread of the team; forces must hold their reset values on entry.
  /// With force_call::set_up no history is written (contact/force_call.hpp).
  template <class Team, class Particles, class Bnd, class Contacts>
  pair_tally run(Team tm, Particles& p, const pair_table<params_type>& prm, const Bnd& bnd, const pair_list& list,
                 Contacts& contacts, real dt, force_call call = force_call::step) {
    auto& buf = buffers_[static_cast<std::size_t>(tm.rank())];
    buf.clear();
    check_rows(tm, p, prm, bnd, list, contacts, dt, call, buf);
    if constexpr (Team::parallel) gather_owned(tm, p);
    pair_tally t;
    const real* __restrict r = p.radius.data();
    for (const auto& c : buf) {
      ++t.contacts;
      t.worst.add(c.i, c.j, c.c.delta, std::min(r[c.i], r[c.j]));
      if constexpr (!Team::parallel) apply(p, c);
    }
    return t;
  }

  /// A touching pair evaluated but not yet applied.
  struct contact_record {
    index_t i, j;
    contact_result c;
  };

  /// One touching pair (contact k of the store): its history marked and the law evaluated.
  template <class Particles, class Contacts>
  [[gnu::noinline]] static contact_record evaluate(const Particles& p, const pair_table<params_type>& prm,
                                                   Contacts& contacts, index_t i, index_t j, index_t k, const vec3& d,
                                                   real r2, real dt, force_call call = force_call::step) {
    [[maybe_unused]] history_type none{};
    history_type& h = [&]() -> history_type& {
      if constexpr (Law::has_friction) return contacts.history(k); else return none;
    }();
    if constexpr (Law::has_friction) contacts.mark_touching(k);
    const auto& pij = prm(p.species[i], p.species[j]);
    return {i, j, with_history(call, h, dt, [&](history_type& hh, real tau) {
              return sphere_contact<Law>(p, i, j, d, r2, pij, hh, tau);
            })};
  }

  template <class Particles>
  static void apply(Particles& p, const contact_record& r) {
    p.force[r.i] += r.c.force_i;
    p.force[r.j] -= r.c.force_i;
    if constexpr (Law::has_friction) {
      p.rotation.torque[r.i] += r.c.torque_i;
      p.rotation.torque[r.j] += r.c.torque_j;
    }
  }

private:

  template <class Team, class Particles, class Bnd, class Contacts>
  void check_rows(Team tm, Particles& p, const pair_table<params_type>& prm, const Bnd& bnd, const pair_list& list,
                  Contacts& contacts, real dt, force_call call, std::vector<contact_record>& buf) {
    const real* __restrict x = p.position.data()->data();
    const real* __restrict r = p.radius.data();
    const index_t* __restrict partner = list.partner.data();
    const index_t* __restrict offset = list.offset.data();
    tm.for_owned(p.size(), [&](std::size_t i) {
      const real xi = x[3 * i], yi = x[3 * i + 1], zi = x[3 * i + 2], ri = r[i];
      const index_t end = offset[i + 1];
      for (index_t k = offset[i]; k < end; ++k) {
        const index_t j = partner[k];
        vec3 d(xi - x[3 * j], yi - x[3 * j + 1], zi - x[3 * j + 2]);
        bnd.minimum_image(d);
        const real r2 = d[0] * d[0] + d[1] * d[1] + d[2] * d[2];
        const real rs = ri + r[j];
        if (r2 < rs * rs) [[unlikely]] {
          buf.push_back(evaluate(p, prm, contacts, static_cast<index_t>(i), j, k, d, r2, dt, call));
        } else if constexpr (Law::has_friction) {
          if (contacts.touching(k)) [[unlikely]] contacts.forget(k); // the contact opened
        }
      }
    });
  }

  /// Each thread adds the contacts of all buffers, in list order, to the spheres it owns.
  template <class Team, class Particles>
  void gather_owned(Team tm, Particles& p) const {
    const auto [b, e] = tm.owned(p.size());
    for (std::size_t t = 0; t < static_cast<std::size_t>(tm.size()); ++t)
      for (const auto& c : buffers_[t]) {
        if (c.i >= b && c.i < e) {
          p.force[c.i] += c.c.force_i;
          if constexpr (Law::has_friction) p.rotation.torque[c.i] += c.c.torque_i;
        }
        if (c.j >= b && c.j < e) {
          p.force[c.j] -= c.c.force_i;
          if constexpr (Law::has_friction) p.rotation.torque[c.j] += c.c.torque_j;
        }
      }
  }

  std::vector<std::vector<contact_record>> buffers_;
};

} // namespace granular
