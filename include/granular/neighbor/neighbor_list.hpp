#pragma once
// The neighbour list of a simulation as one object: a search policy, the half list it builds
// (pair_list), one contact history per list entry, and the "in contact at the last
// evaluation" flags. One rebuild serves set-up, checkpoints and the step, on one thread or on
// a team: the search's rows are built in parallel when it can (ParallelNeighborSearch), and
// the histories of pairs that stay in the list are carried across (carry_pair_values).
#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <type_traits>
#include <utility>
#include <vector>

#include <granular/contact/history.hpp>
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
  const std::vector<History>& histories() const { return hist_; }
  std::size_t builds() const { return builds_; }
  /// Positions at the last build, 3N reals (searches that track displacement).
  const real* reference_data() const { return search_.reference_data(); }

  template <class Particles>
  bool needs_rebuild(const Particles& p, const displacement_tally& d) const {
    return search_.needs_rebuild(p, d.max_d2) || !d.finite();
  }

  /// Rebuilds the list from the current (wrapped) positions and carries the histories of the
  /// pairs that stay. Called by every thread of the team.
  template <class Team, class Particles, class Bnd>
  void rebuild(Team tm, const Particles& p, const Bnd& b) {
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
    tm.single([&] { finish_rebuild(); });
  }

  /// History of entry k, and whether the contact was touching at the last evaluation.
  History& history(index_t k) { return hist_[k]; }
  bool touching(index_t k) const { return touch_[k] != 0; }
  void mark_touching(index_t k) { touch_[k] = 1; }
  /// The contact of entry k opened: forget its history.
  void forget(index_t k) {
    clear_history(hist_[k]);
    touch_[k] = 0;
  }

  /// The spheres were renumbered (slot i is now new_of_old[i]): the list and its histories
  /// move to the new numbers, each row sorted again; a pair whose order turns over gets the
  /// reversed history (contact/history.hpp). The next rebuild then carries them as usual.
  void renumber(const std::vector<index_t>& new_of_old) {
    struct entry {
      index_t i, j;
      History h;
      std::uint8_t touching;
    };
    std::vector<entry> e;
    e.reserve(list_.pairs());
    for (std::size_t i = 0; i < list_.particles(); ++i)
      for (index_t k = list_.begin(i); k < list_.end(i); ++k) {
        const index_t a = new_of_old[i], b = new_of_old[list_.partner[k]];
        History h{};
        std::uint8_t t = 0;
        if constexpr (has_history) {
          h = a < b ? hist_[k] : reversed_history(hist_[k]);
          t = touch_[k];
        }
        e.push_back({std::min(a, b), std::max(a, b), h, t});
      }
    std::sort(e.begin(), e.end(), [](const entry& x, const entry& y) { return x.i != y.i ? x.i < y.i : x.j < y.j; });
    const std::size_t n = list_.particles();
    list_.clear(n);
    std::size_t k = 0;
    for (std::size_t i = 0; i < n; ++i) {
      while (k < e.size() && static_cast<std::size_t>(e[k].i) == i) list_.partner.push_back(e[k++].j);
      list_.offset.push_back(static_cast<index_t>(list_.partner.size()));
    }
    if constexpr (has_history) {
      for (std::size_t m = 0; m < e.size(); ++m) {
        hist_[m] = e[m].h;
        touch_[m] = e[m].touching;
      }
    }
  }

  template <class Archive>
  void save(Archive& a) const {
    a.put(list_.offset); a.put(list_.partner);
    a.put(hist_);
    search_.save_state(a);
    a.put(std::uint64_t{builds_});
  }
  template <class Archive>
  void load(Archive& a) {
    a.get(list_.offset); a.get(list_.partner);
    a.get(hist_);
    search_.load_state(a);
    std::uint64_t builds;
    a.get(builds);
    builds_ = builds;
    derive_touch_flags();
  }

  std::size_t memory_bytes() const {
    std::size_t b = list_.memory_bytes() + old_list_.memory_bytes() + touch_.capacity();
    if constexpr (has_history) b += (hist_.capacity() + old_hist_.capacity()) * sizeof(History);
    if constexpr (requires { search_.memory_bytes(); }) b += search_.memory_bytes();
    return b;
  }

private:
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
  void finish_rebuild() {
    if constexpr (has_history) {
      std::swap(hist_, old_hist_);
      carry_pair_values(old_list_, old_hist_, list_, hist_, zero_history<History>());
      derive_touch_flags();
    }
    old_list_ = pair_list{};
    old_hist_ = std::vector<History>{};
  }
  /// Flags from the histories (after a rebuild or a restart). A flag only decides whether a
  /// zero history is written again: it has no numerical effect.
  void derive_touch_flags() {
    if constexpr (has_history) {
      touch_.resize(hist_.size());
      for (std::size_t k = 0; k < hist_.size(); ++k) touch_[k] = !history_is_zero(hist_[k]);
    }
  }

  Search search_;
  pair_list list_, old_list_;
  std::vector<History> hist_, old_hist_;
  std::vector<std::uint8_t> touch_;
  std::size_t builds_ = 0;
  std::vector<std::vector<index_t>> rows_; ///< per-thread rows of a parallel build
  std::vector<index_t> row_count_;
};

} // namespace granular
