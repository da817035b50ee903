#pragma once
// The bookkeeping of free-flight skipping (docs/free-flight.md): which spheres sleep, their
// flights, and the wake events, ordered by (step, kind, sphere) so that runs are
// deterministic. A sleeping sphere is not integrated: its state at any step is its flight
// (integrate/free_flight.hpp), which is what velocity Verlet gives under gravity alone, to
// rounding. An event carries the sphere's sleep count: one whose sphere woke meanwhile is stale
// and dropped when it comes up. The awake spheres are also held as a list, in the order they
// woke (a woken sphere goes last, a sleeper's place is taken by the last): the passes of a step
// walk it, so their cost follows the awake spheres, not all of them.
#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <vector>

#include <granular/core/types.hpp>
#include <granular/integrate/free_flight.hpp>

namespace granular {

/// Why a sleeper is due at a step (the order of simultaneous events): a pair or wall contact
/// wakes it; a skin exit refreshes its row, and it sleeps on.
enum class wake_reason : std::uint8_t { pair = 0, wall = 1, skin = 2 };

struct wake_event {
  std::int64_t step;
  wake_reason kind;
  index_t sphere;
  std::uint32_t sleep_count;
  /// The order of the events of one step: by kind, then sphere.
  friend bool operator<(const wake_event& a, const wake_event& b) {
    if (a.kind != b.kind) return a.kind < b.kind;
    return a.sphere < b.sphere;
  }
};

/// A wake_event as a checkpoint stores it: the same fields at the same offsets, with the
/// padding bytes written as zeros, so that a checkpoint's bytes depend on the state alone
/// (a wake_event's own padding holds whatever the stack held). Checkpoints written before
/// this record existed load unchanged.
struct wake_event_record {
  std::int64_t step;
  wake_reason kind;
  std::uint8_t padding_after_kind[3];
  index_t sphere;
  std::uint32_t sleep_count;
  std::uint32_t padding_at_end;
  static wake_event_record of(const wake_event& e) { return {e.step, e.kind, {0, 0, 0}, e.sphere, e.sleep_count, 0}; }
  wake_event event() const { return {step, kind, sphere, sleep_count}; }
};
static_assert(sizeof(wake_event_record) == sizeof(wake_event) && offsetof(wake_event_record, kind) == offsetof(wake_event, kind) &&
                  offsetof(wake_event_record, sphere) == offsetof(wake_event, sphere) &&
                  offsetof(wake_event_record, sleep_count) == offsetof(wake_event, sleep_count),
              "wake_event_record must have wake_event's layout (the checkpoint format)");

/// An awake sphere's clearance from its sleeping partners (skip_engine::pair_pass): with
/// L = |x - position| + speed tau + |g| tau^2 / 2, tau the time since `step`, none of them can
/// touch it while L < gap, and none but the nearest while L < rest (the nearest is kept apart:
/// its gap is often far smaller, and when only it runs out it is checked alone). A dropped
/// clearance has gaps of -infinity (no L is below them). Not part of a checkpoint: it only
/// saves checks that cannot find a contact.
struct free_flight_clearance {
  vec3 position = vec3::Zero();
  real gap = -std::numeric_limits<real>::infinity(), rest = -std::numeric_limits<real>::infinity(), speed = 0;
  std::int64_t step = 0;

  void drop() { gap = rest = -std::numeric_limits<real>::infinity(); }
};

/// What the schedule counts (summary.json's free_flight block).
struct free_flight_counters {
  std::uint64_t sphere_steps = 0, awake_sphere_steps = 0, events = 0, wakes_by_contact = 0;
  std::uint64_t row_refreshes = 0; ///< rows refreshed one sphere at a time (awake or asleep)
  /// Audit: steps checked; contacts missed (a sleeper touching a wall or a partner, a pair in
  /// range that no row holds); refreshes late (a sphere beyond its skin).
  std::uint64_t audit_steps = 0, audit_missed = 0, audit_late = 0;
};

class free_flight_schedule {
public:
  /// Steps the wheel spans: every event lies less than this far ahead of the step firing.
  static constexpr std::int64_t wheel_size = 65536;

  void resize(std::size_t n) {
    awake_.assign(n, 1);
    awake_list_.resize(n);
    place_.resize(n);
    for (std::size_t i = 0; i < n; ++i) awake_list_[i] = place_[i] = static_cast<index_t>(i);
    quiet_.assign(n, 0);
    sleeps_.assign(n, 0);
    flight_.assign(n, free_flight{});
    wall_due_.assign(n, 0);
    retry_.assign(n, 0);
    clear_wheel();
  }
  bool awake(std::size_t i) const { return awake_[i] != 0; }
  /// The awake spheres, in the order they woke (grows while a pass wakes sleepers).
  const std::vector<index_t>& awake_list() const { return awake_list_; }
  const free_flight& flight(std::size_t i) const { return flight_[i]; }
  std::size_t size() const { return awake_.size(); }

  /// Counts a contact-free step of awake sphere i (or resets the count after a contact).
  std::uint32_t quiet_steps(std::size_t i, bool in_contact) { return quiet_[i] = in_contact ? 0 : quiet_[i] + 1; }

  /// Sphere i sleeps on flight f; its wall contact is predicted at step `wall_due`.
  void sleep(std::size_t i, const free_flight& f, std::int64_t wall_due) {
    awake_[i] = 0;
    const index_t last = awake_list_.back();
    awake_list_[place_[i]] = last;
    place_[last] = place_[i];
    awake_list_.pop_back();
    ++sleeps_[i];
    flight_[i] = f;
    wall_due_[i] = wall_due;
  }
  std::int64_t wall_due(std::size_t i) const { return wall_due_[i]; }
  void set_wall_due(std::size_t i, std::int64_t step) { wall_due_[i] = step; }
  /// A refresh wrapped sleeper i by a whole box: its flight moves with it.
  void shift(std::size_t i, const vec3& by) { flight_[i].x0 += by; }
  /// A try to sleep failed on a contact predicted at `step`: the next try waits for it.
  void retry_at(std::size_t i, std::int64_t step) { retry_[i] = step; }
  bool may_try(std::size_t i, std::int64_t step) const { return step >= retry_[i]; }
  /// Wakes sleeper i (it goes last in the awake list); its count of quiet steps restarts.
  void wake(std::size_t i) {
    awake_[i] = 1;
    quiet_[i] = 0;
    place_[i] = static_cast<index_t>(awake_list_.size());
    awake_list_.push_back(static_cast<index_t>(i));
  }
  /// An event at `step`, which must lie within the horizon the wheel was made for; a step
  /// already passed is due at once.
  void schedule(std::int64_t step, wake_reason why, index_t i) {
    step = std::max(step, next_);
    push({step, why, i, sleeps_[i]});
  }
  /// Fires the events of `step` (the steps are fired in order, one call each): calls due(i,
  /// reason) for each live one, ordered by (kind, sphere). due may schedule more events at
  /// `step`: they are fired in a further round of the same call.
  template <class F>
  std::uint64_t fire_due(std::int64_t step, F&& due) {
    next_ = step;
    if (window_of(step) != window_) open_window(window_of(step));
    auto& bucket = fine_[fine_of(step)];
    std::uint64_t fired = 0;
    const auto live = [&](const wake_event& e) { return !awake_[e.sphere] && e.sleep_count == sleeps_[e.sphere]; };
    while (!bucket.empty()) {
      round_.clear();
      // A stale event stays stale within the step (a sphere falls asleep only in the sleep
      // phase), so it is dropped before the sort; a live one may go stale when an earlier
      // event of the round wakes its sphere, so it is tested again when it comes up.
      for (const wake_event& e : bucket)
        if (live(e)) round_.push_back(e);
      bucket.clear();
      std::sort(round_.begin(), round_.end());
      for (const wake_event& e : round_)
        if (live(e)) {
          due(e.sphere, e.kind);
          ++fired;
        }
    }
    next_ = step + 1;
    return fired;
  }

  template <class Archive>
  void save(Archive& a) const {
    a.put(awake_); a.put(awake_list_); a.put(place_); a.put(quiet_); a.put(sleeps_); a.put(flight_); a.put(wall_due_); a.put(retry_); a.put(next_);
    std::vector<wake_event_record> pending;
    for (const auto& b : fine_)
      for (const auto& e : b) pending.push_back(wake_event_record::of(e));
    for (const auto& b : coarse_)
      for (const auto& e : b) pending.push_back(wake_event_record::of(e));
    a.put(pending);
    a.put(counters);
  }
  template <class Archive>
  void load(Archive& a) {
    a.get(awake_); a.get(awake_list_); a.get(place_); a.get(quiet_); a.get(sleeps_); a.get(flight_); a.get(wall_due_); a.get(retry_); a.get(next_);
    std::vector<wake_event_record> pending;
    a.get(pending);
    clear_wheel();
    for (const auto& e : pending) push(e.event());
    a.get(counters);
  }

  free_flight_counters counters;

private:
  std::vector<std::uint8_t> awake_;
  std::vector<index_t> awake_list_, place_;
  std::vector<std::uint32_t> quiet_, sleeps_;
  std::vector<free_flight> flight_;
  std::vector<std::int64_t> wall_due_, retry_;
  /// Events by step on a hierarchical timing wheel (Varghese & Lauck, SOSP 1987; a calendar
  /// queue, Brown, Commun. ACM 31, 1220 (1988)): the steps of the current window of
  /// `window_steps` have one fine bucket each; later events wait in the coarse bucket of
  /// their window and move to the fine buckets when it opens. Every push appends to one of
  /// 512 vectors, whose ends stay in cache, and each bucket is read in order; a wheel of
  /// 65,536 separate per-step buckets (or lists) missed the cache on nearly every event
  /// (9-13% of the skip path at (0.55, 0.8)).
  static constexpr std::int64_t window_steps = 256, windows = wheel_size / window_steps;
  static std::int64_t window_of(std::int64_t step) { return step / window_steps; }
  static std::size_t fine_of(std::int64_t step) { return static_cast<std::size_t>(step % window_steps); }
  void clear_wheel() {
    for (auto& b : fine_) b.clear();
    for (auto& b : coarse_) b.clear();
    window_ = -1;
  }
  void push(const wake_event& e) {
    const std::int64_t w = window_of(e.step);
    if (w == window_) fine_[fine_of(e.step)].push_back(e);
    else coarse_[static_cast<std::size_t>(w % windows)].push_back(e);
  }
  /// The steps of window w come up: its coarse bucket is spread over the fine buckets.
  void open_window(std::int64_t w) {
    window_ = w;
    auto& from = coarse_[static_cast<std::size_t>(w % windows)];
    for (const wake_event& e : from) fine_[fine_of(e.step)].push_back(e);
    from.clear();
  }

  std::vector<std::vector<wake_event>> fine_ = std::vector<std::vector<wake_event>>(window_steps);
  std::vector<std::vector<wake_event>> coarse_ = std::vector<std::vector<wake_event>>(windows);
  std::int64_t window_ = -1; ///< the window whose steps the fine buckets hold (-1: none yet)
  std::vector<wake_event> round_;
  std::int64_t next_ = 0; ///< the step whose events fire next
};

} // namespace granular
