#pragma once
// The pair contacts of a simulation: one store of contact histories and touch flags that both
// stepping engines use (simulation_state::contacts). A contact is named by an id:
//   - the step engine's ids are the entries of its neighbour list: the store is laid out in list
//     order, so its pair pass reads histories in the order it walks the list, and each rebuild
//     carries the pairs that stay (carry);
//   - the skip engine's rows take the list's ids for the pairs they share when it starts (no
//     history moves), and give out and take back ids one pair at a time (add, release);
//   - when the step engine takes over, its first rebuild lays the store out in list order again
//     (lay_out), as every rebuild does.
// A touch flag says that the contact was touching at the last evaluation, so that the pass
// knows when it opened and forgets its history (a zero history is not written again). A law
// without history keeps nothing here.
#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <type_traits>
#include <utility>
#include <vector>

#include <granular/contact/history.hpp>
#include <granular/core/types.hpp>
#include <granular/neighbor/pair_list.hpp>

namespace granular {

/// Where entry q of a new layout takes its values: a contact id (none: a zero history), and
/// whether its pair turned over (renumbered spheres: contact/history.hpp, reversed_history).
struct contact_source {
  static constexpr index_t none = static_cast<index_t>(-1);
  index_t id = none;
  bool reversed = false;
};

template <class History>
class pair_contact_store {
public:
  static constexpr bool has_history = !std::is_empty_v<History>;

  /// Ids in use or free (the step engine: its list's entries); 0 for a law without history.
  std::size_t size() const { return touch_.size(); }
  /// Whether the ids are the step engine's list entries (else the skip engine's rows hold them).
  bool listed() const { return listed_; }
  /// The skip engine's rows hold the ids from now on (they take the list's ids as they are).
  void give_to_rows() { listed_ = false; }
  History& history(index_t k) { return hist_[k]; }
  const History& history(index_t k) const { return hist_[k]; }
  const std::vector<History>& histories() const { return hist_; }
  bool touching(index_t k) const { return touch_[k] != 0; }
  void mark_touching(index_t k) { touch_[k] = 1; }
  /// The contact of id k opened: forget its history.
  void forget(index_t k) {
    clear_history(hist_[k]);
    touch_[k] = 0;
  }

  // --- ids one at a time (the skip engine's rows) ---------------------------------------------
  /// A new contact with a zero history: the id released last, else a new one at the end.
  index_t add() {
    static_assert(has_history, "ids one at a time are the skip engine's, which needs a law with history");
    if (!free_.empty()) {
      const index_t k = free_.back();
      free_.pop_back();
      forget(k);
      return k;
    }
    hist_.push_back(zero_history<History>());
    touch_.push_back(0);
    return static_cast<index_t>(touch_.size() - 1);
  }
  /// Id k is no longer used; add() gives it out again.
  void release(index_t k) { free_.push_back(k); }

  // --- ids as list entries (the step engine) ----------------------------------------------------
  /// The step engine's list was rebuilt from `from` (the store in its order) to `to`: a pair in
  /// both keeps its history, a new pair starts at zero; touch flags from the histories.
  void carry(const pair_list& from, const pair_list& to) {
    if (!listed_) throw std::logic_error("pair_contact_store::carry: the ids are not the list's (the rows hold them)");
    if constexpr (has_history) {
      const std::vector<History> old = std::move(hist_); // freed here: memory matters at L = 100 mm
      carry_pair_values(from, old, to, hist_, zero_history<History>());
      derive_touch_flags();
      free_.clear();
    }
    listed_ = true;
  }
  /// A new layout of `entries` contacts: entry q takes the values of source(q) (a
  /// contact_source), called for q = 0, 1, ... in order; all other ids are gone.
  template <class Source>
  void lay_out(std::size_t entries, Source&& source) {
    if constexpr (has_history) {
      std::vector<History> h(entries, zero_history<History>());
      std::vector<std::uint8_t> t(entries, 0);
      for (std::size_t q = 0; q < entries; ++q) {
        const contact_source s = source(q);
        if (s.id == contact_source::none) continue;
        h[q] = hist_[s.id];
        if constexpr (ReversibleHistory<History>) {
          if (s.reversed) h[q] = reversed_history(h[q]);
        } else if (s.reversed) {
          throw std::logic_error("pair_contact_store: a history that cannot be reversed turned over");
        }
        t[q] = touch_[s.id];
      }
      hist_ = std::move(h);
      touch_ = std::move(t);
      free_.clear();
    }
    listed_ = true;
  }

  /// The histories of the list's `entries`, as the step engine's checkpoint holds them (zero
  /// while the rows hold the ids: the skip engine's part of the checkpoint has them); on load,
  /// touch flags from the histories (a flag only decides whether a zero history is written again).
  template <class Archive>
  void save_entries(Archive& a, std::size_t entries) const {
    if (listed_) a.put(hist_);
    else a.put(std::vector<History>(has_history ? entries : 0, zero_history<History>()));
  }
  template <class Archive>
  void load_entries(Archive& a) {
    a.get(hist_);
    free_.clear();
    derive_touch_flags();
    listed_ = true;
  }
  /// Every id with its flag and the free ids, as the skip engine's checkpoint holds them;
  /// `held`: whether the rows hold the ids (else the part is empty, and its load keeps the
  /// store as the list left it).
  template <class Archive>
  void save_pool(Archive& a, bool held) const {
    if (held) {
      a.put(hist_); a.put(touch_); a.put(free_);
    } else {
      a.put(std::vector<History>{}); a.put(std::vector<std::uint8_t>{}); a.put(std::vector<index_t>{});
    }
  }
  template <class Archive>
  void load_pool(Archive& a, bool held) {
    if (!held) {
      pair_contact_store unused;
      unused.load_pool(a, true);
      return;
    }
    a.get(hist_); a.get(touch_); a.get(free_);
    listed_ = false;
  }

  std::size_t memory_bytes() const {
    return hist_.capacity() * sizeof(History) + touch_.capacity() + free_.capacity() * sizeof(index_t);
  }

private:
  void derive_touch_flags() {
    if constexpr (has_history) {
      touch_.resize(hist_.size());
      for (std::size_t k = 0; k < hist_.size(); ++k) touch_[k] = !history_is_zero(hist_[k]);
    }
  }

  std::vector<History> hist_;
  std::vector<std::uint8_t> touch_;
  std::vector<index_t> free_;
  bool listed_ = true;
};

} // namespace granular
