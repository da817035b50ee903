#pragma once
// The neighbour list of a simulation as one object: a search policy and the half list it builds
// (pair_list). One rebuild serves set-up, checkpoints and the step, on one thread or on a team:
// the search's rows are built in parallel when it can (ParallelNeighborSearch). The contacts of
// the list's pairs (histories, touch flags) live in the simulation's one store
// (contact/pair_contact_store.hpp), whose ids are the list's entries: each rebuild carries the
// histories of the pairs that stay.
#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <type_traits>
#include <utility>
#include <vector>

#include <granular/contact/history.hpp>
#include <granular/contact/pair_contact_store.hpp>
#include <granular/core/concepts.hpp>
#include <granular/core/types.hpp>
#include <granular/core/work_sharing.hpp>
#include <granular/neighbor/pair_list.hpp>

namespace granular {

/// Squared displacements since the last build, tallied in the per-sphere pass: the largest
/// decides a rebuild; the sum is there only because a NaN coordinate poisons it (a max skips
/// NaN), and a non-finite tally forces the rebuild whose position check names the sphere.
struct displacement_tally {
  real max_d2 = 0, sum_d2 = 0;
  void add(real d2) {
    max_d2 = d2 > max_d2 ? d2 : max_d2;
    sum_d2 += d2;
  }
  bool finite() const { return sum_d2 == sum_d2; }
  /// Combines two threads' tallies (the max is order-free; the sum only carries NaN).
  static displacement_tally combine(displacement_tally a, const displacement_tally& b) {
    a.max_d2 = std::max(a.max_d2, b.max_d2);
    a.sum_d2 += b.sum_d2;
    return a;
  }
};

template <class Search, class History>
class neighbor_list {
public:
  static constexpr bool has_history = !std::is_empty_v<History>;
  static constexpr bool tracks_displacement = Search::tracks_displacement;

  explicit neighbor_list(Search s = {}) : search_(std::move(s)) {}

  const Search& search() const { return search_; }
  const pair_list& pairs() const { return list_; }
  std::size_t builds() const { return builds_; }
  /// Positions at the last build, 3N reals (searches that track displacement).
  const real* reference_data() const { return search_.reference_data(); }

  template <class Particles>
  bool needs_rebuild(const Particles& p, const displacement_tally& d) const {
    return search_.needs_rebuild(p, d.max_d2) || !d.finite();
  }

  /// Rebuilds the list from the current (wrapped) positions and carries the histories of the
  /// pairs that stay (the store is in the order of the list before). Called by every thread of
  /// the team.
  template <class Team, class Particles, class Bnd>
  void rebuild(Team tm, const Particles& p, const Bnd& b, pair_contact_store<History>& contacts) {
    rebuild_pairs(tm, p, b);
    tm.single([&] { finish_rebuild(contacts); });
  }
  /// The same on one thread, the contacts laid out anew in the list's order: the entry of pair
  /// (i, j) takes source(i, j), a contact_source (the skip engine hands over its rows' ids).
  template <class Particles, class Bnd, class Source>
  void rebuild_laid_out(const Particles& p, const Bnd& b, pair_contact_store<History>& contacts, Source&& source) {
    rebuild_pairs(team<false>{}, p, b);
    old_list_ = pair_list{};
    std::size_t i = 0;
    contacts.lay_out(list_.pairs(), [&](std::size_t k) { // k = 0, 1, ...: the row i advances with it
      while (k >= static_cast<std::size_t>(list_.end(i))) ++i;
      return source(static_cast<index_t>(i), list_.partner[k]);
    });
  }

  /// Entry k of the list's row i (its partner is j), or contact_source::none (also for a sphere
  /// the list does not hold: an empty list before a checkpoint is loaded).
  index_t find(std::size_t i, index_t j) const {
    if (i >= list_.particles()) return contact_source::none;
    for (index_t k = list_.begin(i); k < list_.end(i); ++k)
      if (list_.partner[k] == j) return k;
    return contact_source::none;
  }

  /// The spheres were renumbered (slot i is now new_of_old[i]): the list and its contacts
  /// move to the new numbers, each row sorted again; a pair whose order turns over gets the
  /// reversed history (contact/history.hpp). The next rebuild then carries them as usual.
  void renumber(const std::vector<index_t>& new_of_old, pair_contact_store<History>& contacts) {
    static_assert(ReversibleHistory<History>, "renumbering turns pairs over: the law's history must say how it reverses "
                                              "(ReversibleHistory, contact/history.hpp)");
    struct entry {
      index_t i, j, k;
      bool reversed;
    };
    std::vector<entry> e;
    e.reserve(list_.pairs());
    for (std::size_t i = 0; i < list_.particles(); ++i)
      for (index_t k = list_.begin(i); k < list_.end(i); ++k) {
        const index_t a = new_of_old[i], b = new_of_old[list_.partner[k]];
        e.push_back({std::min(a, b), std::max(a, b), k, b < a});
      }
    std::sort(e.begin(), e.end(), [](const entry& x, const entry& y) { return x.i != y.i ? x.i < y.i : x.j < y.j; });
    const std::size_t n = list_.particles();
    list_.clear(n);
    std::size_t k = 0;
    for (std::size_t i = 0; i < n; ++i) {
      while (k < e.size() && static_cast<std::size_t>(e[k].i) == i) list_.partner.push_back(e[k++].j);
      list_.offset.push_back(static_cast<index_t>(list_.partner.size()));
    }
    contacts.lay_out(e.size(), [&](std::size_t q) { return contact_source{e[q].k, e[q].reversed}; });
  }

  template <class Archive>
  void save(Archive& a, const pair_contact_store<History>& contacts) const {
    a.put(list_.offset); a.put(list_.partner);
    contacts.save_entries(a, list_.pairs());
    search_.save_state(a);
    a.put(std::uint64_t{builds_});
  }
  template <class Archive>
  void load(Archive& a, pair_contact_store<History>& contacts) {
    a.get(list_.offset); a.get(list_.partner);
    contacts.load_entries(a);
    search_.load_state(a);
    std::uint64_t builds;
    a.get(builds);
    builds_ = builds;
  }

  std::size_t memory_bytes() const {
    std::size_t b = list_.memory_bytes() + old_list_.memory_bytes();
    if constexpr (requires { search_.memory_bytes(); }) b += search_.memory_bytes();
    return b;
  }

private:
  /// The pairs from the current positions; the list before is kept for the histories' carry.
  template <class Team, class Particles, class Bnd>
  void rebuild_pairs(Team tm, const Particles& p, const Bnd& b) {
    if constexpr (ParallelNeighborSearch<Search, Particles, Bnd>) {
      tm.single([&] {
        begin_rebuild();
        search_.prepare(p, b);
        row_count_.assign(p.size(), 0);
        rows_.resize(static_cast<std::size_t>(tm.size()));
      });
      build_rows(tm, p, b);
    } else {
      tm.single([&] {
        begin_rebuild();
        search_.build(p, b, list_);
      });
    }
  }
  void begin_rebuild() {
    std::swap(list_, old_list_);
    ++builds_;
  }
  /// Rows searched by their owners into per-thread buffers, assembled in sphere order.
  template <class Team, class Particles, class Bnd>
  void build_rows(Team tm, const Particles& p, const Bnd& b) {
    const std::size_t n = p.size();
    auto& rows = rows_[static_cast<std::size_t>(tm.rank())];
    rows.clear();
    const std::size_t first = tm.owned(n).first; // blocks are contiguous and in thread order
    tm.for_owned(n, [&](std::size_t i) {
      const std::size_t before = rows.size();
      search_.search_row(p, b, i, rows);
      row_count_[i] = static_cast<index_t>(rows.size() - before);
    });
    tm.single([&] {
      list_.clear(n);
      for (std::size_t i = 0; i < n; ++i) list_.offset.push_back(list_.offset.back() + row_count_[i]);
      list_.partner.resize(list_.offset.back());
    });
    if (!rows.empty()) std::copy(rows.begin(), rows.end(), list_.partner.begin() + list_.offset[first]);
    tm.barrier();
  }
  /// Carries the histories, then frees the previous list (memory per sphere matters at
  /// L = 100 mm; a rebuild every few hundred steps may allocate).
  void finish_rebuild(pair_contact_store<History>& contacts) {
    contacts.carry(old_list_, list_);
    old_list_ = pair_list{};
  }

  Search search_;
  pair_list list_, old_list_;
  std::size_t builds_ = 0;
  std::vector<std::vector<index_t>> rows_; ///< per-thread rows of a parallel build
  std::vector<index_t> row_count_;
};

} // namespace granular
