#pragma once
// One vibrated_mixture run: the paper's scene (Nakai & Yoshii; docs/model.md section 1) composed
// from the library's parts, in a resumable run directory. Shared by the program (main.cpp) and
// the Python module (granular.VibratedMixture), so that both parse the same options, refuse the
// same input with the same messages and write the same outputs byte for byte.
//
// A run is set up once (mixture_run's constructor: a fresh run, or one resumed from its
// checkpoint) and then stepped in invocations: begin() ... advance() ... end(). The program
// makes one invocation; Python one per run() call. Each invocation ends with a checkpoint and
// summary.json (summary.partial.json while the run is short of t-end).
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <optional>
#include <string>
#include <tuple>
#include <utility>
#include <vector>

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

namespace mixture {

using namespace granular;
using json = nlohmann::ordered_json;
using law = hertz_mindlin;
using sim_t = simulation<scene<law, slab_walls<sinusoidal_motion>, periodic_xy, verlet_list>>;

inline slab_state_point state_point(const run_config& c) {
  return {c.L, c.H, c.d_large, c.d_small, c.phi_large, c.phi_small, c.size_spread};
}
inline material material_of(const run_config& c) { return {c.E, c.nu, c.e, c.mu, c.rho}; }
inline convention convention_of(const run_config& c) { return parse_convention(c.convention).value_or(convention::lammps_2021); }

/// The fastest impact the time step must resolve: the walls' peak relative speed 2 A Omega, or
/// what --init-speed V gives two spheres (relative velocity normal with sigma sqrt(2) V per
/// component: its magnitude exceeds 6 V with probability below 1e-3).
inline double impact_speed(const run_config& c) { return std::max(2 * c.amplitude * c.omega, 6 * c.init_speed); }

/// The checks of the run's own options; the state point and the time step go to the library.
inline slab_counts validate(const run_config& c, std::vector<std::string>& warnings, bool unsafe_dt) {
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

inline sim_t make_simulation(const run_config& c, particle_store<true> p, bool for_restore) {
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
inline particle_store<true> initial_particles(run_config& c, const slab_counts& n, bool resuming) {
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

inline constexpr const char* series_header = "time,kinetic_energy,T_h_large,T_z_large,T_h_small,T_z_small,contacts_per_particle,wall_contacts\n";

/// What one invocation of the program asks: the run's options and how to treat its folder.
struct invocation {
  run_config c;
  std::string dt_text = "3e-7", resume_dir;
  bool overwrite = false, unsafe_dt = false, fresh_outputs = false;
  std::int64_t stop_after = 0;
};

/// The program's command line: every option of run_config and those of one invocation.
inline void add_invocation_options(CLI::App& app, invocation& v) {
  add_options(app, v.c, v.dt_text);
  app.add_option("--resume", v.resume_dir, "continue the run in this directory from its checkpoint (with --t-end: extend it)");
  app.add_flag("--overwrite", v.overwrite, "replace an existing run in --out");
  app.add_flag("--fresh-outputs", v.fresh_outputs,
               "with --resume: continue from checkpoint.bin and config.json alone (a run moved to another machine); "
               "series.csv and the dump start empty at the checkpoint's step, the averages in summary.json still cover the whole run");
  app.add_option("--stop-after-steps", v.stop_after, "pause after this many steps of this invocation (checkpoint, exit 0; continue with --resume)");
  app.add_flag("--unsafe-dt", v.unsafe_dt, "skip the time-step stability refusal (for sentinel tests and experts)");
}

class mixture_run {
public:
  /// Sets the run up from a parsed command line (`app` tells which options were given, for a
  /// resume): validates, packs or restores the spheres, opens the run directory, writes
  /// config.json. Throws (a refusal) before anything is run; messages go to `log`.
  mixture_run(const CLI::App& app, const invocation& v, std::FILE* log)
      : c_(v.c), resuming_(!v.resume_dir.empty()), fresh_outputs_(v.fresh_outputs), dir_(resuming_ ? v.resume_dir : c_.out), log_(log) {
    if (fresh_outputs_ && !resuming_) throw invalid_parameter("--fresh-outputs continues a run: it needs --resume DIR");
    configure(app, v);
    auto p = initial_particles(c_, n_, resuming_);
    if (!c_.init_from.empty() && !resuming_) { // the file set L, sizes and counts: check again
      warnings_.clear();
      n_ = validate(c_, warnings_, v.unsafe_dt);
    }
    sim_.emplace(make_simulation(c_, std::move(p), resuming_));
    if (resuming_) open_resumed(v.resume_dir);
    else open_fresh();
    write_config();
  }

  [[nodiscard]] const run_config& config() const noexcept { return c_; }
  [[nodiscard]] const sim_t& simulation() const noexcept { return *sim_; }
  [[nodiscard]] const slab_counts& counts() const noexcept { return n_; }
  [[nodiscard]] const std::vector<std::string>& warnings() const noexcept { return warnings_; }
  [[nodiscard]] const run_directory& directory() const noexcept { return dir_; }
  [[nodiscard]] std::int64_t total_steps() const noexcept { return std::llround(c_.t_end / c_.dt); }

  /// A later end of the run (--resume --t-end): t_end no earlier than the state's time.
  void extend_to(double t_end) {
    if (!(t_end > sim_->time() - 0.5 * c_.dt) || !std::isfinite(t_end))
      throw invalid_parameter("t-end = " + detail::num(t_end) + " s is before the run's time t = " + detail::num(sim_->time()) + " s");
    run_config extended = c_;
    extended.t_end = t_end;
    std::vector<std::string> w;
    validate(extended, w, true);  // t-sample < t-end; the time step was judged at set-up
    c_ = extended;
    write_config();
  }

  /// Opens an invocation of at most `stop_after` steps (0: up to t-end): prints what runs and,
  /// the first time, checkpoints the state it starts from.
  void begin(std::int64_t stop_after) {
    first_step_ = sim_->step_count();
    const std::int64_t total = total_steps();
    steps_ = stop_after > 0 ? std::min(stop_after, total - first_step_) : total - first_step_;
    std::fprintf(log_, "vibrated_mixture: %zu large + %zu small spheres, L = %g m, convention %s, %lld steps%s\n", n_.large, n_.small, c_.L,
                 c_.convention.c_str(), static_cast<long long>(total),
                 resuming_ || started_ ? (" (resuming at step " + std::to_string(first_step_) + ")").c_str() : "");
    t_start_ = std::chrono::steady_clock::now();
    wall_before_ = st_.wall_seconds;
    // the state at step 0 (a sentinel always has a good state to point to); for fresh outputs,
    // the checkpoint's recorded lengths become those of the new outputs at once
    if (!started_ && (!resuming_ || fresh_outputs_)) checkpoint();
    if (started_) std::filesystem::remove(dir_.file("summary.json")); // as a resume does: this invocation writes it again
    started_ = true;
    last_good_step_ = sim_->step_count();
    progress_.emplace(log_, ::isatty(::fileno(log_)), first_step_, total, c_.t_end);
  }

  /// Steps the invocation with the program's observers (series, dump, checkpoints, progress)
  /// and `extra` after them (an observer: false stops). Returns the error of a sentinel that
  /// stopped the run (fault.json written; the last periodic checkpoint stays), if one did.
  template <class Extra>
  std::optional<simulation_error> advance(Extra&& extra) {
    try {
      choose_threads_once();
      const real window = c_.t_sample - 0.5 * c_.dt, forever = std::numeric_limits<real>::infinity();
      auto sample = [this](const sim_t& s) { sample_series(s); };
      auto dump = [this](const sim_t& s) { write_dump_frame(dir_.output(1), s.step_count(), s.particles(), lo(), hi(), s.slot_by_id(), s.time()); };
      auto keep = [this](const sim_t& s) { checkpoint(); last_good_step_ = s.step_count(); };
      integrate(*sim_, steps_,
                observers(every(c_.sample_every, sample), every(c_.dump_every > 0 ? c_.dump_every : c_.sample_every, window, forever, dump),
                          every(c_.checkpoint_every, keep), std::ref(*progress_), std::forward<Extra>(extra)));
      progress_->finish();
      return std::nullopt;
    } catch (const simulation_error& e) {
      record_fault(e);
      return e;
    }
  }

  /// Closes the invocation: checkpoint (unless a fault), message, end snapshot, summary.
  /// `signal` is the signal that stopped it (0: none); returns the program's exit status.
  int end(bool faulted, int signal) {
    int rc = faulted ? 3 : 0;
    const bool finished = !faulted && sim_->step_count() >= total_steps();
    if (!faulted) checkpoint();
    else st_.wall_seconds = wall_before_ + elapsed();
    if (!faulted && signal != 0) {
      std::fprintf(log_, "vibrated_mixture: interrupted at step %lld; checkpoint written, continue with --resume %s\n",
                   static_cast<long long>(sim_->step_count()), dir_.path().c_str());
      rc = 128 + signal;
    } else if (!faulted && !finished) {
      std::fprintf(log_, "vibrated_mixture: paused at step %lld; continue with --resume %s\n", static_cast<long long>(sim_->step_count()), dir_.path().c_str());
    }
    if (finished) write_png_snapshot(dir_.file("snapshot_end.png").string(), sim_->particles(), c_.L, c_.L, 1000, "t = " + detail::num(sim_->time()) + " s");
    dir_.write_atomic(finished ? "summary.json" : "summary.partial.json",
                      summary_json(c_, *sim_, st_, n_, elapsed(), sim_->step_count() - first_step_, finished, dir_.path()).dump(2) + "\n");
    if (finished) std::fprintf(log_, "vibrated_mixture: done in %.1f s; outputs in %s/\n", elapsed(), dir_.path().c_str());
    return rc;
  }

  /// Writes checkpoint.bin (with the outputs' lengths) in the run directory.
  void checkpoint() {
    st_.wall_seconds = wall_before_ + elapsed();
    dir_.checkpoint(*sim_, st_);
  }

private:
  // The options of the run: its config.json on resume, else the command line's with --dt,
  // --spatial-order, --dt auto and --sample-phases resolved; then validated.
  void configure(const CLI::App& app, const invocation& v) {
    if (resuming_) {
      c_ = resumed_config(app, v.resume_dir, v.c);
    } else {
      parse_dt(c_, v.dt_text);
      resolve_spatial_order(c_);
    }
    if (c_.dt_auto && !resuming_) {
      const auto choice = choose_time_step(material_of(c_), convention_of(c_), c_.d_small * (1 - c_.size_spread),
                                           std::max(impact_speed(c_), 0.5), c_.dt_tolerance);
      std::tie(c_.dt, c_.dt_reason) = std::pair(choice.dt, choice.reason);
      std::fprintf(log_, "vibrated_mixture: --dt auto: %s\n", choice.reason.c_str());
    }
    n_ = validate(c_, warnings_, v.unsafe_dt);
    if (!resuming_)
      if (const std::string spread = resolve_sample_phases(c_); !spread.empty()) std::fprintf(log_, "vibrated_mixture: %s\n", spread.c_str());
    if (!resuming_ && dir_.holds("config.json") && !v.overwrite)
      throw invalid_parameter("--out " + c_.out + " already holds a run (config.json); use --resume " + c_.out + " to continue it or --overwrite to replace it");
  }

  // A resumed run: state and averages from the checkpoint, outputs reopened at its lengths
  // (or started anew with --fresh-outputs). Nothing is opened before the checks pass.
  void open_resumed(const std::string& resume_dir) {
    if (fresh_outputs_)
      for (const auto& f : outputs)
        if (std::filesystem::exists(dir_.file(f)) && std::filesystem::file_size(dir_.file(f)) > 0)
          throw invalid_parameter("--fresh-outputs: " + dir_.file(f).string() +
                                  " exists and is not empty; it would be replaced (move it away first, or resume without --fresh-outputs)");
    const auto sizes = dir_.load(outputs, *sim_, st_);
    if (!c_.free_flight_switches.empty() && c_.free_flight_switches.back().first < 0) {
      c_.free_flight_switches.back().first = sim_->step_count();
      std::fprintf(log_, "vibrated_mixture: --free-flight %s from step %lld on (the checkpoint's state continued on the other path)\n",
                   c_.free_flight.c_str(), static_cast<long long>(sim_->step_count()));
    }
    if (sim_->time() > c_.t_end + 0.5 * c_.dt)
      throw invalid_parameter("t-end = " + detail::num(c_.t_end) + " s is before the checkpoint at t = " + detail::num(sim_->time()) + " s");
    if (fresh_outputs_) {
      dir_.open_new_outputs(outputs);
      c_.outputs_from_step = sim_->step_count();
      std::fputs(series_header, dir_.output(0));
    } else {
      if (const auto gone = dir_.missing(outputs); !gone.empty())
        throw invalid_parameter("--resume " + resume_dir + ": " + gone.front() +
                                " is missing; to continue from checkpoint.bin and config.json alone, move the other outputs away and add --fresh-outputs (the outputs then start at the checkpoint's step)");
      dir_.reopen_outputs(outputs, sizes);
    }
    std::filesystem::remove(dir_.file("summary.json"));
  }

  void open_fresh() {
    dir_.start(outputs, {"summary.json", "summary.partial.json", "checkpoint.bin", "snapshot_end.png", "fault.json"});
    write_lammps_data(dir_.file("initial.data").string(), sim_->particles(), vec3(0, 0, 0), vec3(c_.L, c_.L, c_.H), "granular initial state", sim_->slot_by_id());
    write_png_snapshot(dir_.file("snapshot_start.png").string(), sim_->particles(), c_.L, c_.L, 1000, "t = 0 s");
    std::fputs(series_header, dir_.output(0));
  }

  void write_config() const { dir_.write_atomic("config.json", json(nlohmann::json(c_)).dump(2) + "\n"); }

  // With --threads N on the step path, a probe on copies of the run keeps N only if it pays.
  void choose_threads_once() {
    if (threads_chosen_) return;
    threads_chosen_ = true;
    if (c_.threads > 1 && c_.free_flight == "skip") {
      sim_->set_threads(1);
      std::fprintf(log_, "vibrated_mixture: the skip path runs on one thread (--threads %d applies to --free-flight step)\n", c_.threads);
    }
    if (c_.threads > 1 && c_.thread_probe_steps > 0 && c_.free_flight == "step") { // copies of the run: the run itself does not move
      const auto choice = choose_threads(*sim_, c_.threads, c_.thread_probe_steps);
      sim_->set_threads(choice.threads);
      std::fprintf(log_, "vibrated_mixture: %s\n", choice.reason.c_str());
    }
  }

  // One row of series.csv; inside the sampling window also the summary's averages.
  void sample_series(const sim_t& s) {
    const auto T = temperatures(s.particles(), 2);
    const double np = static_cast<double>(s.particles().size()), cpp = 2.0 * static_cast<double>(s.pair_contacts()) / np;
    std::fprintf(dir_.output(0), "%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.6g,%zu\n", s.time(), kinetic_energy(s.particles()), T[0].horizontal,
                 T[0].vertical, T[1].horizontal, T[1].vertical, cpp, s.wall_contacts());
    if (s.time() < c_.t_sample - 0.5 * c_.dt) return;
    st_.temperature.add(T);
    st_.contact_sum += cpp;
    st_.wall_contact_sum += static_cast<double>(s.wall_contacts()) / np;
    ++st_.frames;
  }

  // The dump's box: the slab with room for the walls' travel.
  vec3 lo() const { return vec3(0, 0, -c_.amplitude * 2); }
  vec3 hi() const { return vec3(c_.L, c_.L, c_.H + 2 * c_.amplitude); }

  void record_fault(const simulation_error& e) {
    progress_->finish();
    std::fprintf(log_, "vibrated_mixture: stopped: %s\n", e.what());
    dir_.write_atomic("fault.json", json{{"error", e.what()}, {"step", e.step}, {"particle", e.particle},
                                         {"last_good_checkpoint", run_directory::checkpoint_name}, {"last_good_step", last_good_step_}}.dump(2));
    std::fprintf(log_, "vibrated_mixture: the last good state (step %lld) is in %s/%s\n", static_cast<long long>(last_good_step_),
                 dir_.path().c_str(), run_directory::checkpoint_name);
  }

  double elapsed() const { return std::chrono::duration<double>(std::chrono::steady_clock::now() - t_start_).count(); }

  run_config c_;
  bool resuming_, fresh_outputs_, started_ = false, threads_chosen_ = false;
  run_directory dir_;
  std::FILE* log_;
  std::vector<std::string> warnings_;
  slab_counts n_;
  std::optional<sim_t> sim_;
  window_averages st_;
  std::optional<progress_report> progress_;
  std::int64_t first_step_ = 0, steps_ = 0, last_good_step_ = 0;
  std::chrono::steady_clock::time_point t_start_ = std::chrono::steady_clock::now();
  double wall_before_ = 0;
};

} // namespace mixture
