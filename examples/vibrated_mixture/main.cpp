// vibrated_mixture: the paper's scene (Nakai & Yoshii; docs/model.md section 1), composed from
// the library's parts: a binary (or +-spread polydisperse) mixture of frictional spheres
// between two flat walls that vibrate as A sin(Omega t), periodic in x and y, Hertz/Mindlin/
// Tsuji contacts and gravity, run through integrate() with observers for the series, the
// dump, the checkpoints and the progress, in a resumable run directory.
//
// Outputs in --out DIR: config.json, summary.json, series.csv, dump.lammpstrj, initial.data,
// snapshot_start.png, snapshot_end.png, checkpoint.bin (and fault.json after a sentinel).
#include <atomic>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <iostream>
#include <limits>
#include <optional>
#include <tuple>

#include <sys/resource.h>
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include <granular/calibration/choose_time_step.hpp>
#include <granular/calibration/time_step_bound.hpp>
#include <granular/granular.hpp>
#include <granular/integrate/thread_probe.hpp>
#include <granular/io/lammps_data.hpp>
#include <granular/io/lammps_dump_writer.hpp>
#include <granular/io/png_snapshot.hpp>
#include <granular/io/run_directory.hpp>
#include <granular/observe/granular_temperature.hpp>
#include <granular/observe/progress_report.hpp>
#include <granular/setup/initial_velocities.hpp>
#include <granular/setup/slab_packing.hpp>

#include "run_config.hpp"
#include "summary.hpp"

using namespace granular;
using json = nlohmann::ordered_json;
using law = hertz_mindlin;
using sim_t = simulation<scene<law, slab_walls<sinusoidal_motion>, periodic_xy, verlet_list>>;

namespace {

std::atomic<int> g_signal{0};
extern "C" void on_signal(int s) { g_signal = s; }

slab_state_point state_point(const run_config& c) {
  return {c.L, c.H, c.d_large, c.d_small, c.phi_large, c.phi_small, c.size_spread};
}
material material_of(const run_config& c) { return {c.E, c.nu, c.e, c.mu, c.rho}; }
convention convention_of(const run_config& c) { return parse_convention(c.convention).value_or(convention::lammps_2021); }

/// The fastest impact the time step must resolve: the walls' peak relative speed 2 A Omega, or
/// what --init-speed V gives two spheres (relative velocity normal with sigma sqrt(2) V per
/// component: its magnitude exceeds 6 V with probability below 1e-3).
double impact_speed(const run_config& c) { return std::max(2 * c.amplitude * c.omega, 6 * c.init_speed); }

/// The checks of the run's own options; the state point and the time step go to the library.
slab_counts validate(const run_config& c, std::vector<std::string>& warnings, bool unsafe_dt) {
  auto fail = [](const std::string& m) { throw invalid_parameter(m); };
  for (auto [name, v] : {std::pair{"rho", c.rho}, {"E", c.E}, {"dt", c.dt}, {"t-end", c.t_end}, {"omega", c.omega}, {"skin", c.skin}})
    detail::require_positive(name, v);
  if (!(c.amplitude >= 0)) fail("amplitude = " + detail::num(c.amplitude) + " must be >= 0");
  if (!(c.t_sample >= 0 && c.t_sample < c.t_end))
    fail("t-sample = " + detail::num(c.t_sample) + " must be in [0, t-end = " + detail::num(c.t_end) + ")");
  if (c.sample_every < 1 || c.checkpoint_every < 1 || c.dump_every < 0) fail("sample-every and checkpoint-every must be >= 1, dump-every >= 0");
  if (!(c.nu > -1 && c.nu < 0.5)) fail("nu = " + detail::num(c.nu) + " outside (-1, 0.5)");
  if (!(c.e > 0 && c.e <= 1)) fail("e = " + detail::num(c.e) + " outside (0, 1]");
  if (!(c.mu >= 0)) fail("mu = " + detail::num(c.mu) + " must be >= 0");
  if (c.threads < 1 || c.thread_probe_steps < 0) fail("threads = " + std::to_string(c.threads) + " must be >= 1 and thread-probe-steps >= 0");
  if (!parse_convention(c.convention)) fail("convention '" + c.convention + "' is not physical|lammps-2021|as-printed");
  if (c.wall_motion != "sin" && c.wall_motion != "lammps-wiggle") fail("wall-motion '" + c.wall_motion + "' is not sin|lammps-wiggle");
  if (c.init != "random" && c.init != "separated") fail("init '" + c.init + "' is not random|separated");
  if (c.sample_phases != "given" && c.sample_phases != "spread") fail("sample-phases '" + c.sample_phases + "' is not given|spread");
  if (c.free_flight != "step" && c.free_flight != "skip") fail("free-flight '" + c.free_flight + "' is not step|skip");
  if (c.spatial_order < 0) fail("spatial-order = " + std::to_string(c.spatial_order) + " must be >= 0 (0: never) or -1 (the default: 10 on the step path, 0 with --free-flight skip)");
  if (c.spatial_order > 0 && c.free_flight == "skip") fail("spatial-order = " + std::to_string(c.spatial_order) + " needs --free-flight step (allowed with skip: 0)");
  if (!(c.init_speed >= 0 && c.init_speed < 10)) fail("init-speed = " + detail::num(c.init_speed) + " outside [0, 10) m/s");
  if (c.init_speed > 0 && !c.init_from.empty()) fail("init-speed = " + detail::num(c.init_speed) + " with --init-from: the data file gives the velocities (allowed: 0)");
  const slab_counts n = validate_state_point(state_point(c), warnings);
  check_time_step(c.dt, material_of(c), convention_of(c), c.d_small * (1 - c.size_spread), impact_speed(c), warnings, unsafe_dt);
  return n;
}

sim_t make_simulation(const run_config& c, particle_store<true> p, bool for_restore) {
  const std::vector<material> species{material_of(c), material_of(c)};
  auto motion = c.wall_motion == "sin" ? sinusoidal_motion::paper(c.amplitude, c.omega) : sinusoidal_motion::lammps_wiggle(c.amplitude, c.omega);
  periodic_xy box;
  box.length = vec3(c.L, c.L, 0);
  run_settings rs;
  rs.dt = c.dt;
  rs.gravity = vec3(0, 0, -c.g);
  rs.wall_lever_full_radius = convention_of(c) == convention::lammps_2021;
  rs.threads = c.threads;
  rs.skip_free_flight = c.free_flight == "skip";
  rs.audit_free_flight = c.audit;
  rs.spatial_order_every = c.spatial_order;
  rs.profile = true; // a few clock reads per step: under 0.5% of a step
  auto pairs = material_pair_table<law>(species, convention_of(c));
  auto walls = material_wall_table<law>(species, material_of(c), convention_of(c));
  if (for_restore) return sim_t(restore_from_checkpoint, std::move(p), pairs, walls, make_slab(c.H, motion), box, verlet_list(c.skin), rs);
  return sim_t(std::move(p), pairs, walls, make_slab(c.H, motion), box, verlet_list(c.skin), rs);
}

/// The starting spheres: from a LAMMPS data file (which then defines the state point), a
/// random packing, or placeholders of the right count that a checkpoint will overwrite.
particle_store<true> initial_particles(run_config& c, const slab_counts& n, bool resuming) {
  particle_store<true> p;
  if (resuming) {
    for (std::size_t i = 0; i < n.total(); ++i) p.add(vec3(0, 0, c.H / 2), vec3::Zero(), 0.5 * c.d_small, c.rho, i < n.large ? 0 : 1);
  } else if (!c.init_from.empty()) {
    slab_state_point sp = state_point(c);
    p = slab_from_lammps_data(read_lammps_data(c.init_from), c.init_from, sp);
    std::tie(c.L, c.d_large, c.d_small, c.phi_large, c.phi_small) = std::tuple(sp.L, sp.d_large, sp.d_small, sp.phi_large, sp.phi_small);
  } else {
    pack_slab(p, {{n.large, c.d_large, c.size_spread}, {n.small, c.d_small, c.size_spread}}, c.L, c.H, c.rho,
              c.init == "separated" ? initial_layout::separated : initial_layout::random, c.seed);
    draw_initial_velocities(p, c.init_speed, c.seed);
  }
  return p;
}

constexpr const char* series_header = "time,kinetic_energy,T_h_large,T_z_large,T_h_small,T_z_small,contacts_per_particle,wall_contacts\n";

} // namespace

int main(int argc, char** argv) {
  run_config c;
  std::string resume_dir, dt_text = "3e-7";
  bool overwrite = false, unsafe_dt = false, fresh_outputs = false;
  std::int64_t stop_after = 0;
  CLI::App app{"Vibrated, confined binary granular mixture (Nakai & Yoshii). Defaults: a small demo scene; paper values otherwise (docs/model.md)."};
  add_options(app, c, dt_text);
  app.add_option("--resume", resume_dir, "continue the run in this directory from its checkpoint (with --t-end: extend it)");
  app.add_flag("--overwrite", overwrite, "replace an existing run in --out");
  app.add_flag("--fresh-outputs", fresh_outputs,
               "with --resume: continue from checkpoint.bin and config.json alone (a run moved to another machine); "
               "series.csv and the dump start empty at the checkpoint's step, the averages in summary.json still cover the whole run");
  app.add_option("--stop-after-steps", stop_after, "pause after this many steps of this invocation (checkpoint, exit 0; continue with --resume)");
  app.add_flag("--unsafe-dt", unsafe_dt, "skip the time-step stability refusal (for sentinel tests and experts)");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : 2;
  }
  const bool resuming = !resume_dir.empty();
  if (fresh_outputs && !resuming) {
    std::cerr << "vibrated_mixture: refused: --fresh-outputs continues a run: it needs --resume DIR\n";
    return 2;
  }
  std::vector<std::string> warnings;
  slab_counts n;
  std::optional<sim_t> sim;
  window_averages st;
  run_directory dir(resuming ? resume_dir : c.out);
  try {
    if (resuming) {
      c = resumed_config(app, resume_dir, c);
    } else {
      parse_dt(c, dt_text);
      resolve_spatial_order(c);
    }
    if (c.dt_auto && !resuming) {
      const auto choice = choose_time_step(material_of(c), convention_of(c), c.d_small * (1 - c.size_spread),
                                           std::max(impact_speed(c), 0.5), c.dt_tolerance);
      std::tie(c.dt, c.dt_reason) = std::pair(choice.dt, choice.reason);
      std::cerr << "vibrated_mixture: --dt auto: " << choice.reason << '\n';
    }
    n = validate(c, warnings, unsafe_dt);
    if (!resuming)
      if (const std::string spread = resolve_sample_phases(c); !spread.empty()) std::cerr << "vibrated_mixture: " << spread << '\n';
    if (!resuming && dir.holds("config.json") && !overwrite)
      throw invalid_parameter("--out " + c.out + " already holds a run (config.json); use --resume " + c.out + " to continue it or --overwrite to replace it");
    auto p = initial_particles(c, n, resuming);
    if (!c.init_from.empty() && !resuming) { // the file set L, sizes and counts: check again
      warnings.clear();
      n = validate(c, warnings, unsafe_dt);
    }
    sim.emplace(make_simulation(c, std::move(p), resuming));
    if (resuming) {
      if (fresh_outputs)
        for (const auto& f : outputs)
          if (std::filesystem::exists(dir.file(f)) && std::filesystem::file_size(dir.file(f)) > 0)
            throw invalid_parameter("--fresh-outputs: " + dir.file(f).string() +
                                    " exists and is not empty; it would be replaced (move it away first, or resume without --fresh-outputs)");
      const auto sizes = dir.load(outputs, *sim, st); // nothing opened yet: a refusal below leaves the directory as it was
      if (!c.free_flight_switches.empty() && c.free_flight_switches.back().first < 0) {
        c.free_flight_switches.back().first = sim->step_count();
        std::fprintf(stderr, "vibrated_mixture: --free-flight %s from step %lld on (the checkpoint's state continued on the other path)\n",
                     c.free_flight.c_str(), static_cast<long long>(sim->step_count()));
      }
      if (sim->time() > c.t_end + 0.5 * c.dt)
        throw invalid_parameter("t-end = " + detail::num(c.t_end) + " s is before the checkpoint at t = " + detail::num(sim->time()) + " s");
      if (fresh_outputs) {
        dir.open_new_outputs(outputs);
        c.outputs_from_step = sim->step_count();
        std::fputs(series_header, dir.output(0));
      } else {
        if (const auto gone = dir.missing(outputs); !gone.empty())
          throw invalid_parameter("--resume " + resume_dir + ": " + gone.front() +
                                  " is missing; to continue from checkpoint.bin and config.json alone, move the other outputs away and add --fresh-outputs (the outputs then start at the checkpoint's step)");
        dir.reopen_outputs(outputs, sizes);
      }
      std::filesystem::remove(dir.file("summary.json"));
    } else {
      dir.start(outputs, {"summary.json", "summary.partial.json", "checkpoint.bin", "snapshot_end.png", "fault.json"});
      write_lammps_data(dir.file("initial.data").string(), sim->particles(), vec3(0, 0, 0), vec3(c.L, c.L, c.H), "granular initial state", sim->slot_by_id());
      write_png_snapshot(dir.file("snapshot_start.png").string(), sim->particles(), c.L, c.L, 1000, "t = 0 s");
      std::fputs(series_header, dir.output(0));
    }
    dir.write_atomic("config.json", json(nlohmann::json(c)).dump(2) + "\n");
  } catch (const std::exception& e) { // bad input, unreadable data file or checkpoint: nothing was run
    std::cerr << "vibrated_mixture: refused: " << e.what() << '\n';
    return 2;
  }
  for (const auto& w : warnings) std::cerr << "vibrated_mixture: warning: " << w << '\n';

  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
  const std::int64_t total_steps = std::llround(c.t_end / c.dt), first_step = sim->step_count();
  std::fprintf(stderr, "vibrated_mixture: %zu large + %zu small spheres, L = %g m, convention %s, %lld steps%s\n", n.large, n.small, c.L,
               c.convention.c_str(), static_cast<long long>(total_steps), resuming ? (" (resuming at step " + std::to_string(first_step) + ")").c_str() : "");
  const auto t_start = std::chrono::steady_clock::now();
  const double wall_before = st.wall_seconds;
  auto elapsed = [&] { return std::chrono::duration<double>(std::chrono::steady_clock::now() - t_start).count(); };
  auto checkpoint = [&] { st.wall_seconds = wall_before + elapsed(); dir.checkpoint(*sim, st); };
  // the state at step 0 (a sentinel always has a good state to point to); for fresh outputs,
  // the checkpoint's recorded lengths become those of the new outputs at once
  if (!resuming || fresh_outputs) checkpoint();
  std::int64_t last_good_step = sim->step_count();
  const real window = c.t_sample - 0.5 * c.dt, forever = std::numeric_limits<real>::infinity();
  auto sample = [&](const sim_t& s) {
    const auto T = temperatures(s.particles(), 2);
    const double np = static_cast<double>(s.particles().size()), cpp = 2.0 * static_cast<double>(s.pair_contacts()) / np;
    std::fprintf(dir.output(0), "%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.6g,%zu\n", s.time(), kinetic_energy(s.particles()), T[0].horizontal,
                 T[0].vertical, T[1].horizontal, T[1].vertical, cpp, s.wall_contacts());
    if (s.time() < window) return;
    st.temperature.add(T);
    st.contact_sum += cpp;
    st.wall_contact_sum += static_cast<double>(s.wall_contacts()) / np;
    ++st.frames;
  };
  const vec3 lo(0, 0, -c.amplitude * 2), hi(c.L, c.L, c.H + 2 * c.amplitude);
  auto dump = [&](const sim_t& s) { write_dump_frame(dir.output(1), s.step_count(), s.particles(), lo, hi, s.slot_by_id()); };
  progress_report progress(stderr, ::isatty(STDERR_FILENO), first_step, total_steps, c.t_end);
  const std::int64_t steps = stop_after > 0 ? std::min(stop_after, total_steps - first_step) : total_steps - first_step;
  int rc = 0;
  try {
    if (c.threads > 1 && c.free_flight == "skip") {
      sim->set_threads(1);
      std::fprintf(stderr, "vibrated_mixture: the skip path runs on one thread (--threads %d applies to --free-flight step)\n", c.threads);
    }
    if (c.threads > 1 && c.thread_probe_steps > 0 && c.free_flight == "step") { // copies of the run: the run itself does not move
      const auto choice = choose_threads(*sim, c.threads, c.thread_probe_steps);
      sim->set_threads(choice.threads);
      std::fprintf(stderr, "vibrated_mixture: %s\n", choice.reason.c_str());
    }
    integrate(*sim, steps,
              observers(every(c.sample_every, sample), every(c.dump_every > 0 ? c.dump_every : c.sample_every, window, forever, dump),
                        every(c.checkpoint_every, [&](const sim_t& s) { checkpoint(); last_good_step = s.step_count(); }),
                        std::ref(progress), every(1024, [](const sim_t&) { return g_signal == 0; })));
  } catch (const simulation_error& e) {
    progress.finish();
    std::fprintf(stderr, "vibrated_mixture: stopped: %s\n", e.what());
    // The last periodic checkpoint is the last good state: it stays, and the fault is recorded.
    dir.write_atomic("fault.json", json{{"error", e.what()}, {"step", e.step}, {"particle", e.particle},
                                        {"last_good_checkpoint", run_directory::checkpoint_name}, {"last_good_step", last_good_step}}.dump(2));
    std::fprintf(stderr, "vibrated_mixture: the last good state (step %lld) is in %s/%s\n", static_cast<long long>(last_good_step),
                 dir.path().c_str(), run_directory::checkpoint_name);
    rc = 3;
  }
  if (rc == 0) progress.finish();
  const bool finished = rc == 0 && sim->step_count() >= total_steps;
  try {
    // The summary's cumulative wall time is the one this checkpoint carries on to a --resume, so that
    // a continued run's cost (long_runs.py's ledger) never falls below its first part's; the end
    // snapshot below is output, not stepping, and stays out of it, as set-up does.
    if (rc == 0) checkpoint();
    else st.wall_seconds = wall_before + elapsed();
    if (rc == 0 && g_signal != 0) {
      std::fprintf(stderr, "vibrated_mixture: interrupted at step %lld; checkpoint written, continue with --resume %s\n",
                   static_cast<long long>(sim->step_count()), dir.path().c_str());
      rc = 128 + g_signal;
    } else if (rc == 0 && !finished) {
      std::fprintf(stderr, "vibrated_mixture: paused at step %lld; continue with --resume %s\n", static_cast<long long>(sim->step_count()), dir.path().c_str());
    }
    if (finished) write_png_snapshot(dir.file("snapshot_end.png").string(), sim->particles(), c.L, c.L, 1000, "t = " + detail::num(sim->time()) + " s");
    dir.write_atomic(finished ? "summary.json" : "summary.partial.json",
                     summary_json(c, *sim, st, n, elapsed(), sim->step_count() - first_step, finished, dir.path()).dump(2) + "\n");
  } catch (const std::exception& e) {
    std::cerr << "vibrated_mixture: " << e.what() << '\n';
    return 1;
  }
  if (finished) std::fprintf(stderr, "vibrated_mixture: done in %.1f s; outputs in %s/\n", elapsed(), dir.path().c_str());
  return rc;
}
