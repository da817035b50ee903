#pragma once
// The pairs an engine holds, as one view type for both engines: a half list in compressed rows
// (pair_list: partners j > i, each row sorted) with one contact history per entry. The step
// engine's neighbour list is such a view already; the skip engine keeps its pairs in rows
// refreshed per sphere, so simulation::pairs() and pair_histories() copy them into a snapshot
// when asked, once per state (the copy is O(pairs log pairs), and only made when read).
#include <algorithm>
#include <cstddef>
#include <vector>

#include <granular/core/types.hpp>
#include <granular/neighbor/pair_list.hpp>

namespace granular {

template <class History>
class pair_snapshot {
public:
  /// Whether the snapshot shows the current state (set by assign, cleared by stale).
  bool current() const { return current_; }
  /// The state changed (a run, a load): the next read assigns again.
  void stale() { current_ = false; }

  const pair_list& pairs() const { return list_; }
  const std::vector<History>& histories() const { return histories_; }

  /// The pairs of n spheres that `visit(f)` gives as f(i, j, history), i < j, once each, in
  /// any order.
  template <class Visit>
  void assign(std::size_t n, Visit&& visit) {
    entries_.clear();
    visit([&](index_t i, index_t j, const History& h) { entries_.push_back({i, j, h}); });
    std::sort(entries_.begin(), entries_.end(), [](const entry& a, const entry& b) { return a.i != b.i ? a.i < b.i : a.j < b.j; });
    list_.clear(n);
    histories_.clear();
    auto e = entries_.begin();
    for (std::size_t i = 0; i < n; ++i) {
      for (; e != entries_.end() && static_cast<std::size_t>(e->i) == i; ++e) {
        list_.partner.push_back(e->j);
        histories_.push_back(e->h);
      }
      list_.offset.push_back(static_cast<index_t>(list_.partner.size()));
    }
    current_ = true;
  }

private:
  struct entry {
    index_t i, j;
    History h;
  };
  pair_list list_;
  std::vector<History> histories_;
  std::vector<entry> entries_;
  bool current_ = false;
};

} // namespace granular
