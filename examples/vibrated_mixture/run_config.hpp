#pragma once
// Parameters of one vibrated_mixture run: docs/model.md section 1 with the paper's values as
// defaults (except the default scene size and duration, which make a one-minute demo).
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <set>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include <granular/core/errors.hpp>
#include <granular/observe/phase_spread_sampling.hpp>

struct run_config {
  // Box and spheres
  double L = 0.025, H = 3.5e-3;
  double d_large = 3e-3, d_small = 1e-3;
  double phi_large = 0.2, phi_small = 1.0;
  double size_spread = 0.0;
  // Material
  double rho = 1000, E = 3e9, nu = 0.34, e = 0.7, mu = 0.38;
  // Drive
  double amplitude = 0.31e-3, omega = 890;
  std::string wall_motion = "sin";
  double g = 9.8;
  // Time
  double dt = 3e-7, t_end = 0.3, t_sample = 0.1;
  bool dt_auto = false;        ///< dt chosen by choose_time_step (--dt auto)
  double dt_tolerance = 0.01;  ///< error allowed by --dt auto
  std::string dt_reason;       ///< what --dt auto chose and why
  std::int64_t sample_every = 10000;
  std::int64_t dump_every = 0;        ///< 0: same as sample_every
  std::string sample_phases = "given"; ///< spread: sample_every and dump_every moved to intervals that spread the drive's phases (phase_spread_interval)
  std::int64_t checkpoint_every = 1000000;
  double skin = 2e-4;
  std::uint64_t seed = 1;
  std::string convention = "lammps-2021";
  int threads = 1;
  std::string free_flight = "skip"; ///< skip: sleep on free flights (the default, docs/free-flight.md); step: integrate every sphere
  bool audit = false;               ///< with skip: check every sleeper at every step
  std::int64_t thread_probe_steps = 2000; ///< steps of the probe that decides whether the threads pay (0: trust --threads)
  std::int64_t spatial_order = -1;  ///< renumber the spheres in cell order every n-th list rebuild (0: never; -1: auto, resolved by resolve_spatial_order)
  std::string init = "random";
  double init_speed = 0;            ///< rms of each initial velocity component [m/s] (0: at rest)
  std::string init_from;
  std::string out = "run";
  std::int64_t outputs_from_step = 0; ///< series.csv and the dump start here (--resume --fresh-outputs)
  /// (step, mode) of each change of --free-flight on resume: the physics is the same on both
  /// paths (docs/free-flight.md), so a long run may go on with the faster one.
  std::vector<std::pair<std::int64_t, std::string>> free_flight_switches;
};

inline void to_json(nlohmann::json& j, const run_config& c) {
  j = nlohmann::json{{"L", c.L}, {"H", c.H}, {"d_large", c.d_large}, {"d_small", c.d_small},
                     {"phi_large", c.phi_large}, {"phi_small", c.phi_small}, {"size_spread", c.size_spread},
                     {"rho", c.rho}, {"E", c.E}, {"nu", c.nu}, {"e", c.e}, {"mu", c.mu},
                     {"amplitude", c.amplitude}, {"omega", c.omega}, {"wall_motion", c.wall_motion}, {"g", c.g},
                     {"dt", c.dt}, {"dt_auto", c.dt_auto}, {"dt_tolerance", c.dt_tolerance}, {"dt_reason", c.dt_reason}, {"t_end", c.t_end}, {"t_sample", c.t_sample}, {"sample_every", c.sample_every},
                     {"dump_every", c.dump_every}, {"sample_phases", c.sample_phases}, {"checkpoint_every", c.checkpoint_every}, {"skin", c.skin},
                     {"seed", c.seed}, {"convention", c.convention}, {"threads", c.threads}, {"thread_probe_steps", c.thread_probe_steps}, {"free_flight", c.free_flight}, {"audit", c.audit}, {"spatial_order", c.spatial_order}, {"init", c.init},
                     {"init_speed", c.init_speed}, {"init_from", c.init_from}, {"out", c.out},
                     {"outputs_from_step", c.outputs_from_step}, {"free_flight_switches", c.free_flight_switches}};
}

inline void from_json(const nlohmann::json& j, run_config& c) {
  auto get = [&](const char* k, auto& v) { if (j.contains(k)) j.at(k).get_to(v); };
  get("L", c.L); get("H", c.H); get("d_large", c.d_large); get("d_small", c.d_small);
  get("phi_large", c.phi_large); get("phi_small", c.phi_small); get("size_spread", c.size_spread);
  get("rho", c.rho); get("E", c.E); get("nu", c.nu); get("e", c.e); get("mu", c.mu);
  get("amplitude", c.amplitude); get("omega", c.omega); get("wall_motion", c.wall_motion); get("g", c.g);
  get("dt", c.dt); get("dt_auto", c.dt_auto); get("dt_tolerance", c.dt_tolerance); get("dt_reason", c.dt_reason);
  get("t_end", c.t_end); get("t_sample", c.t_sample); get("sample_every", c.sample_every);
  get("dump_every", c.dump_every); get("sample_phases", c.sample_phases); get("checkpoint_every", c.checkpoint_every); get("skin", c.skin);
  get("seed", c.seed); get("convention", c.convention); get("threads", c.threads); get("thread_probe_steps", c.thread_probe_steps); get("free_flight", c.free_flight); get("audit", c.audit);
  c.spatial_order = 0; // a run recorded before renumbering existed was never renumbered
  get("spatial_order", c.spatial_order); get("init", c.init);
  get("init_speed", c.init_speed); get("init_from", c.init_from); get("out", c.out);
  get("outputs_from_step", c.outputs_from_step); get("free_flight_switches", c.free_flight_switches);
}

/// The command-line options of a run (every one also settable from --config FILE).
inline void add_options(CLI::App& app, run_config& c, std::string& dt_text) {
  app.set_config("--config", "", "read options from an INI/TOML file");
  auto opt = [&](const char* name, auto& v, const char* help) { app.add_option(name, v, help)->capture_default_str(); };
  opt("--L", c.L, "box side in x and y [m] (paper: 0.05 or 0.1)");
  opt("--H", c.H, "slab height [m]");
  opt("--d-large", c.d_large, "large diameter [m]");
  opt("--d-small", c.d_small, "small diameter [m]");
  opt("--phi-large", c.phi_large, "2D packing fraction of large spheres");
  opt("--phi-small", c.phi_small, "2D packing fraction of small spheres");
  opt("--size-spread", c.size_spread, "diameters uniform in d(1 +- spread); 0 = binary");
  opt("--rho", c.rho, "density [kg/m^3]");
  opt("--E", c.E, "Young's modulus [Pa]");
  opt("--nu", c.nu, "Poisson's ratio");
  opt("--e", c.e, "restitution coefficient (as entered; see --convention)");
  opt("--mu", c.mu, "Coulomb friction");
  opt("--amplitude", c.amplitude, "wall amplitude A [m]");
  opt("--omega", c.omega, "wall angular frequency Omega [rad/s]");
  opt("--wall-motion", c.wall_motion, "sin: A sin(Omega t); lammps-wiggle: A(1 - cos Omega t)");
  opt("--g", c.g, "gravity [m/s^2]");
  opt("--dt", dt_text, "time step [s], or 'auto': the largest dt whose shortest collisions are within --dt-tolerance");
  opt("--dt-tolerance", c.dt_tolerance, "relative error allowed by --dt auto");
  opt("--t-end", c.t_end, "simulated time [s] (with --resume: extend the run to this time)");
  opt("--t-sample", c.t_sample, "start of the sampling window [s]");
  opt("--sample-every", c.sample_every, "steps between samples in the window");
  opt("--dump-every", c.dump_every, "steps between dump frames in the window (0: sample-every)");
  opt("--sample-phases", c.sample_phases, "given: sample and dump every --sample-every / --dump-every steps; spread: move both, within a period, to intervals whose drive phases fill the cycle evenly (m + 0.618 periods for m to m + 1; 1 / (m + 0.618) below one; without it an interval near a whole number of periods samples a few phases of the vibration only)");
  opt("--checkpoint-every", c.checkpoint_every, "steps between checkpoints");
  opt("--skin", c.skin, "neighbour-list skin [m]");
  opt("--seed", c.seed, "random seed");
  opt("--convention", c.convention, "physical | lammps-2021 | as-printed");
  opt("--threads", c.threads, "OpenMP threads (results are bit-identical for any count)");
  opt("--free-flight", c.free_flight, "skip: spheres in free flight sleep on their exact parabola until a predicted contact (one thread; docs/free-flight.md); step: integrate every sphere every step (threads, --spatial-order)");
  opt("--spatial-order", c.spatial_order, "renumber the spheres in cell order at set-up and every n-th neighbour-list rebuild, for memory locality and threads (0: never; -1: 10 on the step path, 0 with --free-flight skip; outputs keep the ids)");
  app.add_flag("--audit", c.audit, "with --free-flight skip: check at every step that no sleeper touches anything or leaves its skin");
  opt("--thread-probe-steps", c.thread_probe_steps, "with --threads > 1: steps of a probe on 1 and N threads; the run keeps N only if clearly faster (0: no probe)");
  opt("--init", c.init, "random | separated");
  opt("--init-speed", c.init_speed, "rms of each initial velocity component [m/s], normal draws from the seed, no net drift (0: at rest)");
  app.add_option("--init-from", c.init_from, "start from a LAMMPS data file (atom_style sphere); contacts closed in it start with empty tangential histories, as in a LAMMPS run (docs/model.md, The set-up evaluation)");
  opt("--out", c.out, "output directory");
}

/// --spatial-order -1 (the default): every 10th rebuild on the step path (docs/performance.md,
/// "Spatial order"), never on the skip path, which keeps the spheres' order.
inline void resolve_spatial_order(run_config& c) {
  if (c.spatial_order == -1) c.spatial_order = c.free_flight == "step" ? 10 : 0;
}

/// --sample-phases spread: the sample and dump intervals moved to ones that do not strobe the
/// drive (granular/observe/phase_spread_sampling.hpp), once, when a run starts and after its
/// options are validated: config.json keeps the intervals used. Returns what it did, for the log
/// ("" for given).
inline std::string resolve_sample_phases(run_config& c) {
  if (c.sample_phases != "spread") return ""; // validate() has refused anything but given|spread
  const std::int64_t sample = c.sample_every, dump = c.dump_every;
  c.sample_every = granular::phase_spread_interval(sample, c.dt, c.omega);
  if (dump > 0) c.dump_every = granular::phase_spread_interval(dump, c.dt, c.omega);
  const double period = granular::drive_period(c.omega);
  auto text = [&](std::int64_t from, std::int64_t to) {
    return std::to_string(from) + " -> " + std::to_string(to) + " steps (" + std::to_string(static_cast<double>(to) * c.dt / period) + " drive periods)";
  };
  return "--sample-phases spread: sample-every " + text(sample, c.sample_every) + (dump > 0 ? ", dump-every " + text(dump, c.dump_every) : "");
}

/// --dt as a number, or 'auto'.
inline void parse_dt(run_config& c, const std::string& text) {
  if (text == "auto") {
    c.dt_auto = true;
    if (!(c.dt_tolerance > 0 && c.dt_tolerance < 0.5))
      throw granular::invalid_parameter("dt-tolerance = " + std::to_string(c.dt_tolerance) + " outside (0, 0.5)");
    return;
  }
  std::size_t used = 0;
  try {
    c.dt = std::stod(text, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used == 0 || used != text.size())
    throw granular::invalid_parameter("--dt '" + text + "' is neither a number nor 'auto'");
}

/// The configuration of the run in `dir`, with what may change on resume taken from the
/// command line: --t-end (extend the run), --threads, --stop-after-steps, --unsafe-dt. Any
/// other option given would silently disagree with the run, so it is refused, by name.
inline run_config resumed_config(const CLI::App& app, const std::string& dir, const run_config& given) {
  const std::set<std::string> may_change{"--resume", "--t-end", "--threads", "--thread-probe-steps", "--stop-after-steps", "--unsafe-dt",
                                         "--fresh-outputs", "--free-flight"};
  std::string fixed;
  for (const CLI::Option* o : app.get_options())
    if (o->count() > 0 && !may_change.count(o->get_name())) fixed += (fixed.empty() ? "" : ", ") + o->get_name();
  if (!fixed.empty())
    throw granular::invalid_parameter("--resume " + dir + ": " + fixed +
                                      " cannot change on resume (fixed by its config.json); allowed: --t-end, --threads, --thread-probe-steps, --stop-after-steps, --fresh-outputs, --free-flight");
  std::ifstream f(std::filesystem::path(dir) / "config.json");
  if (!f) throw granular::invalid_parameter("--resume " + dir + ": no config.json (not a vibrated_mixture run directory)");
  run_config c = nlohmann::json::parse(f).get<run_config>();
  c.out = dir;
  if (app.get_option("--t-end")->count() > 0) c.t_end = given.t_end;
  if (app.get_option("--threads")->count() > 0) c.threads = given.threads;
  if (app.get_option("--thread-probe-steps")->count() > 0) c.thread_probe_steps = given.thread_probe_steps;
  if (app.get_option("--free-flight")->count() > 0 && given.free_flight != c.free_flight) {
    c.free_flight = given.free_flight;
    if (c.free_flight == "skip") c.spatial_order = 0; // the spheres keep the order (and ids) they have
    c.free_flight_switches.emplace_back(-1, c.free_flight); // the step is the checkpoint's, set once it is read
  }
  return c;
}
