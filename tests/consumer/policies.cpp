// The other extensions of docs/architecture.md, checked against what they claim: a neighbour
// search (the same list as verlet_list, so the same trajectory bit for bit, on 1 and 2
// threads), a stepper (symplectic Euler's free fall), a listed force (Stokes drag: the terminal
// velocity), a listed pair force (a linear cohesion: its pull at a gap, equal and opposite), the body of a phase (Stokes drag: the same forces, tally and fault on one thread
// and on a team), and the observer in a set, by std::ref. Non-zero exit: a failure.
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <functional>
#include <utility>
#include <vector>

#include <granular/granular.hpp>

#include "brute_force_verlet.hpp"
#include "contact_log.hpp"
#include "linear_cohesion.hpp"
#include "stokes_drag.hpp"
#include "stokes_drag_force.hpp"
#include "symplectic_euler.hpp"
#include "two_sine_motion.hpp"

using namespace granular;

static_assert(ParallelNeighborSearch<brute_force_verlet, particle_store<true>, periodic_xy>);
static_assert(Stepper<symplectic_euler, particle_view<true>>);

using floor_t = flat_walls<static_motion, 1>;

template <class Search, class Integrator = velocity_verlet>
auto make(const particle_store<true>& p, Search search, int threads) {
  using sim_t = simulation<scene<hertz_mindlin, floor_t, periodic_xy, Search, Integrator>>;
  const std::vector<material> mats{material{}, material{}};
  periodic_xy box;
  box.length = vec3(4.4e-3, 4e-3, 1);
  run_settings rs;
  rs.threads = threads;
  return sim_t(p, material_pair_table<hertz_mindlin>(mats, convention::physical),
               material_wall_table<hertz_mindlin>(mats, material{}, convention::physical),
               floor_t{{wall_plane{0.0, +1}}, static_motion{}}, box, std::move(search), rs);
}

/// Twelve spheres of two sizes thrown at the floor: they collide with it and with each other.
particle_store<true> heap() {
  particle_store<true> p;
  for (int k = 0; k < 12; ++k)
    p.add(vec3(1.1e-3 * (k % 4) + 6e-4, 1.3e-3 * (k / 4) + 6e-4, 6e-4 + 1.2e-3 * (k % 3)),
          vec3(0.2 * ((k * 7) % 5 - 2), 0.2 * ((k * 3) % 4 - 1.5), -0.3), k % 2 ? 5e-4 : 4e-4, 1000.0,
          static_cast<species_t>(k % 2));
  return p;
}

template <class A, class B>
bool same_state(const A& a, const B& b) {
  const auto &p = a.particles(), &q = b.particles();
  for (std::size_t i = 0; i < p.size(); ++i)
    if (p.position[i] != q.position[i] || p.velocity[i] != q.velocity[i] || p.rotation.omega[i] != q.rotation.omega[i])
      return false;
  return a.neighbor_builds() == b.neighbor_builds();
}

int main() {
  int failures = 0;
  const auto check = [&](bool ok, const char* what) {
    std::printf("%s: %s\n", ok ? "ok  " : "FAIL", what);
    failures += !ok;
  };

  // The search: the verlet_list's list (same cutoff, same sorted rows, same rebuild test).
  auto ref = make(heap(), verlet_list(1e-4), 1);
  auto one = make(heap(), brute_force_verlet{1e-4, {}}, 1);
  auto two = make(heap(), brute_force_verlet{1e-4, {}}, 2);
  std::size_t pair_contacts = 0, wall_contacts = 0;
  const auto count = [&](const auto& s) {
    pair_contacts += s.pair_contacts();
    wall_contacts += s.wall_contacts();
  };
  contact_log log{.interval = 500};
  integrate(two, 4000, observers(std::ref(log), every(10, count))); // 1.2 ms: 2 threads are slow on a busy machine
  integrate(one, 4000);
  check(pair_contacts > 0 && wall_contacts > 0 && two.neighbor_builds() > 1, "the heap collides and rebuilds");
  check(log.records.size() == 8 && log.records.back().step == 4000,
        "std::ref(contact_log) in a set: its own schedule, its records kept outside");
  check(same_state(one, two), "brute_force_verlet on 2 threads: the trajectory of 1 thread, bit for bit");
  integrate(ref, 40000);
  integrate(one, 36000);
  check(same_state(ref, one), "brute_force_verlet: the trajectory of verlet_list, bit for bit");

  // The stepper: free fall, v_n = -g n dt and z_n = z_0 - g dt^2 n (n + 1) / 2.
  particle_store<true> drop;
  drop.add(vec3(1e-3, 1e-3, 0.01), vec3::Zero(), 5e-4, 1000.0);
  auto euler = make<brute_force_verlet, symplectic_euler>(drop, brute_force_verlet{}, 1);
  const std::int64_t n = 1000;
  euler.run(n);
  const real dt = euler.dt(), z = euler.particles().position[0].z(), vz = euler.particles().velocity[0].z();
  check(std::abs(vz + 9.8 * n * dt) < 1e-12 && std::abs(z - (0.01 - 9.8 * dt * dt * n * (n + 1) / 2)) < 1e-14,
        "symplectic_euler: free fall as the recursion says (not Verlet's z_0 - g t^2/2)");

  // The listed force: a sphere falling through a fluid of mu_f = 0.1 Pa s reaches the terminal
  // velocity m g / (6 pi mu_f R) after 40 relaxation times tau = m / (6 pi mu_f R).
  using drag_scene = scene<hertz_mindlin, floor_t, periodic_xy, verlet_list, velocity_verlet, body_forces<stokes_drag_force>>;
  static_assert(!simulation<drag_scene>::can_skip_free_flight);
  {
    const std::vector<material> mats{material{}, material{}};
    periodic_xy box;
    box.length = vec3(4.4e-3, 4e-3, 1);
    simulation<drag_scene> fall(drop, material_pair_table<hertz_mindlin>(mats, convention::physical),
                                material_wall_table<hertz_mindlin>(mats, material{}, convention::physical),
                                floor_t{{wall_plane{0.0, +1}}, static_motion{}}, box, verlet_list(1e-4), run_settings{},
                                {stokes_drag_force{0.1}});
    const real tau = fall.particles().mass[0] / (6 * pi * 0.1 * 5e-4);
    fall.run(static_cast<std::int64_t>(40 * tau / fall.dt()));
    check(std::abs(fall.particles().velocity[0].z() / (-9.8 * tau) - 1) < 1e-9, "stokes_drag_force: the terminal velocity");
  }

  // The listed pair force: two spheres 50 um apart, 5 mm above the floor, pull each other with
  // F_c (1 - gap / range), equal and opposite, and are pulled into contact as they fall.
  {
    using cohesive_scene = scene<hertz_mindlin, floor_t, periodic_xy, verlet_list, velocity_verlet, body_forces<>,
                                 pair_forces<linear_cohesion>>;
    static_assert(!simulation<cohesive_scene>::can_skip_free_flight);
    const std::vector<material> mats{material{}, material{}};
    periodic_xy box;
    box.length = vec3(4.4e-3, 4e-3, 1);
    particle_store<true> two;
    two.add(vec3(1e-3, 2e-3, 5e-3), vec3::Zero(), 5e-4, 1000.0);
    two.add(vec3(2.05e-3, 2e-3, 5e-3), vec3::Zero(), 5e-4, 1000.0);
    simulation<cohesive_scene> pulled(two, material_pair_table<hertz_mindlin>(mats, convention::physical),
                                      material_wall_table<hertz_mindlin>(mats, material{}, convention::physical),
                                      floor_t{{wall_plane{0.0, +1}}, static_motion{}}, box, verlet_list(2e-4), run_settings{},
                                      {}, {linear_cohesion{1e-4, 1e-4}});
    const vec3 f0 = pulled.particles().force[0] - pulled.particles().mass[0] * pulled.settings().gravity;
    check(std::abs(f0.x() / (1e-4 * (1 - 0.5)) - 1) < 1e-12 && f0.y() == 0 && f0.z() == 0, "linear_cohesion: F_c (1 - gap / range)");
    check(pulled.particles().force[0].x() == -pulled.particles().force[1].x(), "linear_cohesion: equal and opposite");
    bool touched = false;
    for (int k = 0; k < 50 && !touched; ++k) {
      pulled.run(100);
      touched = pulled.pair_contacts() > 0;
    }
    check(touched, "linear_cohesion: pulled into contact");
  }

  // The wall motion: two superposed sines under the heap, on the skip engine with the audit on
  // (no sleeper ever touches the floor or a sphere unseen), and on the step engine.
  {
    using sines_scene = scene<hertz_mindlin, flat_walls<two_sine_motion, 1>, periodic_xy, verlet_list>;
    static_assert(FlightBoundedMotion<two_sine_motion> && simulation<sines_scene>::can_skip_free_flight);
    const std::vector<material> mats{material{}, material{}};
    periodic_xy box;
    box.length = vec3(4.4e-3, 4e-3, 1);
    run_settings rs;
    rs.skip_free_flight = rs.audit_free_flight = true;
    const flat_walls<two_sine_motion, 1> floor{{wall_plane{0.0, +1}}, two_sine_motion{1e-4, 600, 3e-5, 1700}};
    simulation<sines_scene> shaken(heap(), material_pair_table<hertz_mindlin>(mats, convention::physical),
                                   material_wall_table<hertz_mindlin>(mats, material{}, convention::physical), floor, box,
                                   verlet_list(1e-4), rs);
    shaken.run(20000);
    const auto& c = shaken.free_flight();
    check(c.audit_steps == 20000 && c.audit_missed == 0 && c.audit_late == 0 && c.events > 0,
          "two_sine_motion: the skip engine's audit finds no missed or late event");
  }

  // The phase: Stokes drag on one thread and on a team of two; a NaN velocity is a fault.
  particle_store<false> serial;
  for (int k = 0; k < 1000; ++k)
    serial.add(vec3(k * 1e-3, 0, 0), vec3(std::sin(k), std::cos(3.0 * k), 0.1), 5e-4 + 1e-7 * k, 1000.0);
  serial.velocity[700].y() = std::nan("");
  serial.velocity[900].x() = std::nan("");
  particle_store<false> team_copy = serial;
  const drag_tally t1 = stokes_drag(team<false>{}, serial, 1.8e-5, 42); // air: mu_f = 1.8e-5 Pa s
  thread_slots<drag_tally> slots;
  slots.resize(2);
  int ran = 0;
  in_team(2, [&](auto tm) {
    slots[static_cast<std::size_t>(tm.rank())] = stokes_drag(tm, team_copy, 1.8e-5, 42);
    tm.master([&] { ran = tm.size(); });
  });
  const drag_tally t2 = slots.reduce(static_cast<std::size_t>(ran), drag_tally{}, drag_tally::combine);
  bool same_forces = true;
  for (std::size_t i = 0; i < serial.size(); ++i) same_forces = same_forces && serial.force[i] == team_copy.force[i];
  check(same_forces && t1.max_force == t2.max_force && t1.max_force > 0, "stokes_drag: the same forces and tally on a team");
  check(t1.fault && t2.fault && t1.fault.particle == 700 && t2.fault.particle == 700 && t2.fault.step == 42,
        "stokes_drag: the first NaN velocity is the fault, whatever the thread count");
  std::printf("(the team had %d threads)\n", ran);
  return failures == 0 ? 0 : 1;
}
