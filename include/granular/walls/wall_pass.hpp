#pragma once
// The wall pass of the step: every sphere's height against every wall inline, the forces of
// the few that touch out of line, after the pairs (LAMMPS's order). It owns the wall contact
// histories (one per sphere per wall) and their touch bits. A sphere that would fault (centre
// beyond a wall, runaway overlap, NaN height) is not evaluated: the first such sphere of the
// thread's block is recorded as a numeric_fault, which the run raises once.
#include <array>
#include <cstddef>
#include <cstdint>
#include <vector>

#include <granular/contact/force_call.hpp>
#include <granular/contact/history.hpp>
#include <granular/contact/interaction.hpp>
#include <granular/core/sentinel.hpp>
#include <granular/core/types.hpp>
#include <granular/neighbor/spatial_order.hpp>

namespace granular {

/// What one thread's share of a wall pass found.
struct wall_tally {
  std::size_t contacts = 0;
  numeric_fault fault;
};

/// Settings of the wall pass that are not policies.
struct wall_settings {
  real dt = 0;
  real overlap_limit = 0.5;
  bool full_radius_lever = false; ///< torque lever R (LAMMPS) instead of R - delta/2
};

template <class Law, class Walls>
class wall_pass {
public:
  static constexpr std::size_t count = Walls::count;
  static_assert(count <= 8, "granular::wall_pass: at most 8 walls (one touch bit each)");
  using params_type = typename Law::params;
  using history_type = typename Law::history_type;

  /// Wall heights and velocities at time t (one sin/cos per wall per step).
  struct wall_now {
    real z, v;
    int side;
    real s; ///< side as a real (no int-to-real conversion in the per-sphere check)
  };
  static std::array<wall_now, count> state(const Walls& walls, real t) {
    std::array<wall_now, count> ws{};
    if constexpr (count > 0)
      for (std::size_t w = 0; w < count; ++w)
        ws[w] = {walls.height(w, t), walls.velocity(w, t), walls.side(w), real(walls.side(w))};
    return ws;
  }

  void resize(std::size_t n) {
    if constexpr (Law::has_friction) {
      for (auto& h : hist_) h.resize(n, zero_history<history_type>());
      touch_.resize(n, 0);
    }
  }
  const std::array<std::vector<history_type>, count>& histories() const { return hist_; }
  /// Sphere i touched some wall at the last evaluation (laws with friction keep the flags).
  bool touching(std::size_t i) const { return touch_[i] != 0; }

  /// Called by every thread of the team, after the pair pass (no barrier needed between:
  /// each thread adds only to the spheres it owns). With force_call::set_up no history is
  /// written (contact/force_call.hpp).
  template <class Team, class Particles>
  wall_tally run(Team tm, Particles& p, const std::vector<params_type>& prm, const std::array<wall_now, count>& ws,
                 const wall_settings& s, std::int64_t step, force_call call = force_call::step) {
    wall_tally t;
    const real* __restrict x = p.position.data()->data();
    const real* __restrict r = p.radius.data();
    tm.for_owned_nowait(p.size(), [&](std::size_t i) { visit(t, p, i, i, x[3 * i + 2], r[i], prm, ws, s, step, call); });
    return t;
  }

  /// The same for the listed spheres only, on one thread, whose fields `p` holds in list
  /// order: slot a of `p` is sphere spheres[a] (free-flight skipping: the block of the awake
  /// spheres, integrate/awake_block.hpp; the histories stay the sphere's).
  template <class Particles>
  wall_tally run_listed(Particles& p, const std::vector<params_type>& prm, const std::array<wall_now, count>& ws,
                        const wall_settings& s, std::int64_t step, const std::vector<index_t>& spheres) {
    wall_tally t;
    for (std::size_t a = 0; a < spheres.size(); ++a)
      visit(t, p, a, static_cast<std::size_t>(spheres[a]), p.position[a][2], p.radius[a], prm, ws, s, step);
    return t;
  }

  /// The spheres were renumbered: slot k now holds the sphere of old slot order[k]
  /// (neighbor/spatial_order.hpp). A wall history belongs to its sphere alone.
  void renumber(const std::vector<index_t>& order) {
    if constexpr (Law::has_friction) {
      for (auto& h : hist_) apply_order(h, order);
      apply_order(touch_, order);
    }
  }

  template <class Archive>
  void save(Archive& a) const {
    for (const auto& h : hist_) a.put(h);
  }
  template <class Archive>
  void load(Archive& a) {
    for (auto& h : hist_) a.get(h);
    if constexpr (Law::has_friction && count > 0) {
      touch_.assign(hist_[0].size(), 0);
      for (std::size_t w = 0; w < count; ++w)
        for (std::size_t i = 0; i < hist_[w].size(); ++i)
          if (!history_is_zero(hist_[w][i])) touch_[i] |= static_cast<std::uint8_t>(1u << w);
    }
  }
  std::size_t memory_bytes() const {
    std::size_t b = touch_.capacity();
    for (const auto& h : hist_) b += h.capacity() * sizeof(history_type);
    return b;
  }

private:
  /// Sphere i (slot a of p) against every wall inline; evaluated out of line when it touches one.
  template <class Particles>
  void visit(wall_tally& t, Particles& p, std::size_t a, std::size_t i, real zi, real ri, const std::vector<params_type>& prm,
             const std::array<wall_now, count>& ws, const wall_settings& s, std::int64_t step,
             force_call call = force_call::step) {
    bool touching = false;
    for (std::size_t w = 0; w < count; ++w) touching |= ri > ws[w].s * (zi - ws[w].z);
    if constexpr (Law::has_friction) touching |= touch_[i] != 0;
    if (touching || sentinel::not_a_number(zi)) [[unlikely]] {
      const numeric_fault f = judge(i, zi, ri, ws, s, step);
      if (f) {
        if (!t.fault) t.fault = f;
      } else {
        t.contacts += evaluate(p, a, i, prm, ws, s, call);
      }
    }
  }

  /// The sentinels of one sphere against the walls, in wall order: NaN height, then for the
  /// first wall it touches, a centre beyond it or a runaway overlap.
  static numeric_fault judge(std::size_t i, real zi, real ri, const std::array<wall_now, count>& ws,
                             const wall_settings& s, std::int64_t step) {
    const auto id = static_cast<std::int64_t>(i);
    for (std::size_t w = 0; w < count; ++w) {
      const real dist = ws[w].s * (zi - ws[w].z), delta = ri - dist;
      if (!(delta > 0)) continue;
      if (sentinel::escaped(dist)) return numeric_fault::escaped(step, id, w, zi, ws[w].z);
      if (sentinel::runaway_overlap(delta, ri, s.overlap_limit))
        return numeric_fault::overlap(step, id, -1, delta, ri, s.overlap_limit);
    }
    if (sentinel::not_a_number(zi)) return numeric_fault::not_finite_height(step, id);
    return {};
  }

  /// Forces of every wall on sphere i, slot a of p (known not to fault); returns its wall contacts.
  template <class Particles>
  [[gnu::noinline]] std::size_t evaluate(Particles& p, std::size_t a, std::size_t i, const std::vector<params_type>& prm,
                                         const std::array<wall_now, count>& ws, const wall_settings& s, force_call call) {
    std::size_t contacts = 0;
    [[maybe_unused]] history_type none{};
    const real zi = p.position[a].z(), ri = p.radius[a];
    for (std::size_t w = 0; w < count; ++w) {
      const real delta = ri - ws[w].side * (zi - ws[w].z);
      history_type& h = [&]() -> history_type& {
        if constexpr (Law::has_friction) return hist_[w][i]; else return none;
      }();
      if (!(delta > 0)) {
        if constexpr (Law::has_friction)
          if (touch_[i] & (1u << w)) {
            clear_history(h);
            touch_[i] &= static_cast<std::uint8_t>(~(1u << w));
          }
        continue;
      }
      if constexpr (Law::has_friction) touch_[i] |= static_cast<std::uint8_t>(1u << w);
      const contact_result c = with_history(call, h, s.dt, [&](history_type& hh, real tau) {
        return wall_contact<Law>(p, static_cast<index_t>(a), delta, ws[w].side, ws[w].v, prm[p.species[a]], hh, tau, s.full_radius_lever);
      });
      ++contacts;
      p.force[a] += c.force_i;
      if constexpr (Law::has_friction) p.rotation.torque[a] += c.torque_i;
    }
    return contacts;
  }

  std::array<std::vector<history_type>, count> hist_;
  std::vector<std::uint8_t> touch_;
};

} // namespace granular
