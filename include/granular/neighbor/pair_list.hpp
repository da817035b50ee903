#pragma once
// A half neighbour list in compressed rows (Cabana/Aboria style): the partners of particle i
// are partner[offset[i] .. offset[i+1]), all with index > i, sorted. Each unordered pair
// appears once, so pair forces are computed once and applied to both spheres.
#include <cstddef>
#include <vector>

#include <granular/core/types.hpp>

namespace granular {

struct pair_list {
  std::vector<index_t> offset{0}; ///< size N + 1
  std::vector<index_t> partner;

  std::size_t particles() const { return offset.size() - 1; }
  std::size_t pairs() const { return partner.size(); }
  index_t begin(std::size_t i) const { return offset[i]; }
  index_t end(std::size_t i) const { return offset[i + 1]; }
  void clear(std::size_t n) {
    offset.assign(1, 0);
    offset.reserve(n + 1);
    partner.clear();
  }
  std::size_t memory_bytes() const {
    return offset.capacity() * sizeof(index_t) + partner.capacity() * sizeof(index_t);
  }
};

/// Carry per-pair values (tangential histories) from an old list to a new one: a pair present
/// in both keeps its value, a new pair gets `fresh`. Both lists are sorted per row, so this is
/// a merge of each row, O(pairs).
template <class T>
void carry_pair_values(const pair_list& old_list, const std::vector<T>& old_values,
                       const pair_list& new_list, std::vector<T>& new_values, const T& fresh) {
  new_values.assign(new_list.pairs(), fresh);
  const std::size_t n = new_list.particles();
  if (old_list.particles() != n) return;
  for (std::size_t i = 0; i < n; ++i) {
    index_t a = old_list.begin(i);
    const index_t a_end = old_list.end(i);
    for (index_t b = new_list.begin(i); b < new_list.end(i) && a < a_end; ++b) {
      const index_t j = new_list.partner[b];
      while (a < a_end && old_list.partner[a] < j) ++a;
      if (a < a_end && old_list.partner[a] == j) new_values[b] = old_values[a];
    }
  }
}

} // namespace granular
