// vibrated_mixture: the paper's scene (Nakai & Yoshii; physics.md section 1). A binary (or
// +-spread polydisperse) mixture of frictional spheres between two flat walls that vibrate as
// A sin(Omega t), periodic in x and y, with Hertz/Mindlin/Tsuji contacts and gravity.
//
// Outputs in --out DIR: summary.json, series.csv, dump.lammpstrj, initial.data (LAMMPS data
// file of the starting state), snapshot_start.png, snapshot_end.png, checkpoint.bin.
#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include <sys/resource.h>
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include <granular/calibration/choose_time_step.hpp>
#include <granular/granular.hpp>
#include <granular/io/checkpoint.hpp>
#include <granular/io/lammps_data.hpp>
#include <granular/io/lammps_dump_writer.hpp>
#include <granular/io/png_snapshot.hpp>
#include <granular/observe/granular_temperature.hpp>
#include <granular/setup/slab_packing.hpp>
#include <granular/setup/state_point.hpp>

#include "run_config.hpp"

namespace fs = std::filesystem;
using namespace granular;
using json = nlohmann::ordered_json;

using law = hertz_mindlin;
using walls_t = slab_walls<sinusoidal_motion>;
using scene_t = scene<law, walls_t, periodic_xy, verlet_list>;
using sim_t = simulation<scene_t>;

namespace {

std::atomic<int> g_signal{0};
extern "C" void on_signal(int s) { g_signal = s; }

struct refusal : std::runtime_error {
  using std::runtime_error::runtime_error;
};

[[noreturn]] void refuse(const std::string& what) { throw refusal(what); }

std::string num(double v) {
  std::ostringstream s;
  s << v;
  return s.str();
}

void require_positive(const char* name, double v) {
  if (!(v > 0) || !std::isfinite(v)) refuse(std::string("--") + name + " = " + num(v) + " must be > 0");
}

/// Hertz contact time of a pair at impact speed v (physics.md section 3):
/// t_c = 2.94 delta_max / v, delta_max = (15 m_eff v^2 / (16 E* sqrt(R_eff)))^(2/5), kn = 4/3 E*.
double hertz_contact_time(double kn, double R_eff, double m_eff, double v) {
  const double E_star = 0.75 * kn;
  const double dm = std::pow(15.0 * m_eff * v * v / (16.0 * E_star * std::sqrt(R_eff)), 0.4);
  return 2.94 * dm / v;
}

struct counts {
  std::size_t large = 0, small = 0;
};

/// Every check of physics.md section 1 and issue 3 that can refuse a run before it starts.
counts validate(const run_config& c, std::vector<std::string>& warnings, bool unsafe_dt = false) {
  require_positive("L", c.L);
  require_positive("H", c.H);
  require_positive("d-large", c.d_large);
  require_positive("d-small", c.d_small);
  require_positive("rho", c.rho);
  require_positive("E", c.E);
  require_positive("dt", c.dt);
  require_positive("t-end", c.t_end);
  require_positive("omega", c.omega);
  require_positive("skin", c.skin);
  if (!(c.amplitude >= 0)) refuse("--amplitude = " + num(c.amplitude) + " must be >= 0");
  if (!(c.t_sample >= 0 && c.t_sample < c.t_end))
    refuse("--t-sample = " + num(c.t_sample) + " must be in [0, t-end = " + num(c.t_end) + ")");
  if (c.sample_every < 1) refuse("--sample-every = " + std::to_string(c.sample_every) + " must be >= 1");
  if (c.checkpoint_every < 1) refuse("--checkpoint-every must be >= 1");
  if (c.phi_large < 0 || c.phi_small < 0) refuse("packing fractions must be >= 0");
  if (!(c.nu > -1 && c.nu < 0.5)) refuse("--nu = " + num(c.nu) + " outside (-1, 0.5)");
  if (!(c.e > 0 && c.e <= 1)) refuse("--e = " + num(c.e) + " outside (0, 1]");
  if (!(c.mu >= 0)) refuse("--mu = " + num(c.mu) + " must be >= 0");
  if (!(c.size_spread >= 0 && c.size_spread < 0.5)) refuse("--size-spread = " + num(c.size_spread) + " outside [0, 0.5)");
  if (c.threads < 1) refuse("--threads = " + std::to_string(c.threads) + " must be >= 1");
  if (!parse_convention(c.convention)) refuse("--convention '" + c.convention + "' is not physical|lammps-2021|as-printed");
  if (c.wall_motion != "sin" && c.wall_motion != "lammps-wiggle")
    refuse("--wall-motion '" + c.wall_motion + "' is not sin|lammps-wiggle");
  if (c.init != "random" && c.init != "separated") refuse("--init '" + c.init + "' is not random|separated");
  if (c.d_small > c.d_large) refuse("--d-small = " + num(c.d_small) + " is larger than --d-large = " + num(c.d_large));
  const double d_max = c.d_large * (1 + c.size_spread);
  if (!(c.H > d_max))
    refuse("--H = " + num(c.H) + " m must be larger than the largest diameter " + num(d_max) + " m");

  counts n{count_from_fraction(c.phi_large, c.L, c.d_large), count_from_fraction(c.phi_small, c.L, c.d_small)};
  if (n.large + n.small == 0) refuse("no spheres: both packing fractions give zero spheres");
  const double phi3 = fraction_3d(n.large, c.L, c.H, c.d_large) + fraction_3d(n.small, c.L, c.H, c.d_small);
  if (phi3 > 0.64)
    refuse("3D packing fraction " + num(phi3) + " is above random close packing (allowed < 0.64)");
  if (phi3 >= 0.5) warnings.push_back("phi3D = " + num(phi3) + " >= 0.5: outside the paper's regime (collective drift)");
  if (c.phi_large + c.phi_small < 1)
    warnings.push_back("phi_l + phi_s = " + num(c.phi_large + c.phi_small) +
                       " < 1: outside the paper's regime (horizontal absorbing state)");

  // Stability: dt against the Hertz contact time of the smallest pair at twice the wall speed.
  const material m{c.E, c.nu, c.e, c.mu, c.rho};
  const auto k = pair_coefficients(m, m, *parse_convention(c.convention));
  const double ds = c.d_small * (1 - c.size_spread), ms = c.rho * pi * ds * ds * ds / 6;
  const double v = std::max(2 * c.amplitude * c.omega, 0.5);
  const double tc = hertz_contact_time(k.kn, ds / 4, ms / 2, v);
  if (c.dt > tc / 5 && !unsafe_dt)
    refuse("--dt = " + num(c.dt) + " s is above the stability bound t_c/5 = " + num(tc / 5) +
           " s (Hertz contact time of the smallest pair at " + num(v) + " m/s is " + num(tc) + " s)");
  if (c.dt > tc / 15)
    warnings.push_back("dt = " + num(c.dt) + " s resolves the shortest contact with only " + num(tc / c.dt) + " steps");
  return n;
}

struct output_files {
  fs::path dir;
  std::FILE* dump = nullptr;
  std::FILE* series = nullptr;
  ~output_files() {
    if (dump) std::fclose(dump);
    if (series) std::fclose(series);
  }
};

/// State of the run beyond the simulation: what the summary averages and where the outputs stand.
struct run_state {
  temperature_average temperature;
  double contact_sum = 0, wall_contact_sum = 0;
  std::uint64_t frames = 0;
  std::int64_t dump_bytes = 0, series_bytes = 0;
  double wall_seconds = 0;

  template <class A>
  void save(A& a) const {
    a.put(temperature.sum);
    a.put(std::uint64_t{temperature.frames});
    a.put(contact_sum); a.put(wall_contact_sum); a.put(frames);
    a.put(dump_bytes); a.put(series_bytes); a.put(wall_seconds);
  }
  template <class A>
  void load(A& a) {
    a.get(temperature.sum);
    std::uint64_t f;
    a.get(f);
    temperature.frames = f;
    a.get(contact_sum); a.get(wall_contact_sum); a.get(frames);
    a.get(dump_bytes); a.get(series_bytes); a.get(wall_seconds);
  }
};

sim_t make_simulation(const run_config& c, particle_store<true> p, bool for_restore) {
  const convention conv = *parse_convention(c.convention);
  const material m{c.E, c.nu, c.e, c.mu, c.rho};
  const std::vector<material> species{m, m};
  auto motion = c.wall_motion == "sin" ? sinusoidal_motion::paper(c.amplitude, c.omega)
                                       : sinusoidal_motion::lammps_wiggle(c.amplitude, c.omega);
  periodic_xy box;
  box.length = vec3(c.L, c.L, 0);
  run_settings rs;
  rs.dt = c.dt;
  rs.gravity = vec3(0, 0, -c.g);
  rs.wall_lever_full_radius = conv == convention::lammps_2021;
  rs.threads = c.threads;
  rs.profile = true; // a few clock reads per step: under 0.5% of a step
  auto pairs = material_pair_table<law>(species, conv);
  auto walls = material_wall_table<law>(species, m, conv);
  if (for_restore)
    return sim_t(restore_from_checkpoint, std::move(p), pairs, walls, make_slab(c.H, motion), box, verlet_list(c.skin), rs);
  return sim_t(std::move(p), pairs, walls, make_slab(c.H, motion), box, verlet_list(c.skin), rs);
}

particle_store<true> initial_particles(run_config& c, const counts& n) {
  particle_store<true> p;
  if (!c.init_from.empty()) {
    lammps_data d;
    try {
      d = read_lammps_data(c.init_from);
    } catch (const data_file_error& e) {
      refuse(e.what());
    }
    const double Lx = d.hi.x() - d.lo.x(), Ly = d.hi.y() - d.lo.y();
    if (!(Lx > 0) || std::abs(Lx - Ly) > 1e-9 * Lx)
      refuse(c.init_from + ": the box must be square in x and y (got " + num(Lx) + " x " + num(Ly) + ")");
    c.L = Lx;
    double d_max = 0;
    for (const auto& a : d.atoms) d_max = std::max(d_max, a.diameter);
    // The larger type is the large species (species 0).
    int large_type = -1;
    for (const auto& a : d.atoms)
      if (a.diameter == d_max) large_type = a.type;
    for (const auto& a : d.atoms) {
      vec3 x = a.x - vec3(d.lo.x(), d.lo.y(), 0);
      // A state taken from a running simulation has spheres in contact with a wall: allow
      // overlaps up to 10% of the radius, refuse anything deeper or outside.
      const double r = 0.5 * a.diameter;
      if (a.x.z() - r < -0.1 * r || a.x.z() + r > c.H + 0.1 * r)
        refuse(c.init_from + ": atom " + std::to_string(a.id) + " at z = " + num(a.x.z()) + " (radius " + num(r) +
               ") does not fit in the slab 0 < z < H = " + num(c.H) + " (wall overlap allowed up to 10% of the radius)");
      const index_t i = p.add(x, a.v, r, a.density, a.type == large_type ? 0 : 1);
      p.rotation.omega[i] = a.omega;
    }
    // The file defines the state point: record it so that checks and summary agree.
    double sum_d[2] = {0, 0};
    std::size_t cnt[2] = {0, 0};
    for (std::size_t i = 0; i < p.size(); ++i) {
      sum_d[p.species[i]] += 2 * p.radius[i];
      ++cnt[p.species[i]];
    }
    c.d_large = sum_d[0] / static_cast<double>(cnt[0]);
    if (cnt[1]) c.d_small = sum_d[1] / static_cast<double>(cnt[1]);
    c.phi_large = fraction_2d(cnt[0], c.L, c.d_large);
    c.phi_small = cnt[1] ? fraction_2d(cnt[1], c.L, c.d_small) : 0.0;
    return p;
  }
  const std::vector<species_spec> sp{{n.large, c.d_large, c.size_spread}, {n.small, c.d_small, c.size_spread}};
  try {
    pack_slab(p, sp, c.L, c.H, c.rho, c.init == "separated" ? initial_layout::separated : initial_layout::random,
              c.seed);
  } catch (const invalid_parameter& e) {
    refuse(e.what());
  }
  return p;
}

void write_series_header(std::FILE* f) {
  std::fputs("time,kinetic_energy,T_h_large,T_z_large,T_h_small,T_z_small,contacts_per_particle,wall_contacts\n", f);
}

json summary_json(const run_config& c, const sim_t& sim, const run_state& st, std::size_t nl, std::size_t ns,
                  double wall_s, std::int64_t steps_this_run, bool finished) {
  json j;
  j["program"] = "vibrated_mixture";
  j["finished"] = finished;
  j["parameters"] = json(nlohmann::json(c));
  j["convention"] = c.convention;
  j["particles"] = {{"large", nl}, {"small", ns}};
  j["steps"] = sim.step_count();
  j["time"] = sim.time();
  j["wall_seconds"] = st.wall_seconds;
  const double n = static_cast<double>(sim.particles().size());
  j["ns_per_particle_step"] = steps_this_run > 0 ? wall_s * 1e9 / (n * static_cast<double>(steps_this_run)) : 0.0;
  j["threads"] = c.threads;
  j["frames"] = st.frames;
  auto T = [&](std::size_t s) {
    const auto t = st.temperature.mean(s);
    return json{{"horizontal", t.horizontal}, {"vertical", t.vertical}};
  };
  j["temperature"] = {{"large", T(0)}, {"small", T(1)}, {"units", "m^2/s^2 (velocity variance)"}};
  j["contacts_per_particle"] = st.frames ? st.contact_sum / static_cast<double>(st.frames) : 0.0;
  j["wall_contacts_per_particle"] = st.frames ? st.wall_contact_sum / static_cast<double>(st.frames) : 0.0;
  j["neighbor_builds"] = sim.neighbor_builds();
  // Machine-dependent figures of this invocation (not part of the physics results).
  struct rusage ru {};
  getrusage(RUSAGE_SELF, &ru);
  const auto& pr = sim.profile();
  const double per = steps_this_run > 0 ? 1e9 / (n * static_cast<double>(steps_this_run)) : 0.0;
  j["performance"] = {
      {"memory_bytes_per_particle", static_cast<double>(sim.memory_bytes()) / n}, // arrays, lists, histories, grids
      {"peak_rss_bytes", static_cast<double>(ru.ru_maxrss) * 1024.0},
      {"profile_ns_per_particle_step",
       {{"integrate", pr.integrate * per}, {"neighbor", pr.neighbor * per}, {"pairs", pr.pairs * per},
        {"walls", pr.walls * per}, {"total_in_run", pr.total() * per}}}};
  j["files"] = {{"series", "series.csv"}, {"dump", "dump.lammpstrj"}, {"initial_data", "initial.data"},
                {"snapshot_start", "snapshot_start.png"}, {"snapshot_end", "snapshot_end.png"},
                {"checkpoint", "checkpoint.bin"}};
  return j;
}

void write_json_atomic(const fs::path& p, const json& j) {
  const fs::path tmp = p.string() + ".tmp";
  {
    std::ofstream f(tmp);
    f << j.dump(2) << '\n';
    if (!f) throw std::runtime_error("cannot write " + tmp.string());
  }
  fs::rename(tmp, p);
}

} // namespace

int main(int argc, char** argv) {
  run_config c;
  std::string resume_dir;
  bool overwrite = false, unsafe_dt = false;
  std::int64_t stop_after = 0;
  CLI::App app{"Vibrated, confined binary granular mixture (Nakai & Yoshii). Defaults: a small demo scene; "
               "paper values otherwise (docs/physics.md)."};
  app.set_config("--config", "", "read options from an INI/TOML file");
  app.add_option("--L", c.L, "box side in x and y [m] (paper: 0.05 or 0.1)")->capture_default_str();
  app.add_option("--H", c.H, "slab height [m]")->capture_default_str();
  app.add_option("--d-large", c.d_large, "large diameter [m]")->capture_default_str();
  app.add_option("--d-small", c.d_small, "small diameter [m]")->capture_default_str();
  app.add_option("--phi-large", c.phi_large, "2D packing fraction of large spheres")->capture_default_str();
  app.add_option("--phi-small", c.phi_small, "2D packing fraction of small spheres")->capture_default_str();
  app.add_option("--size-spread", c.size_spread, "diameters uniform in d(1 +- spread); 0 = binary")->capture_default_str();
  app.add_option("--rho", c.rho, "density [kg/m^3]")->capture_default_str();
  app.add_option("--E", c.E, "Young's modulus [Pa]")->capture_default_str();
  app.add_option("--nu", c.nu, "Poisson's ratio")->capture_default_str();
  app.add_option("--e", c.e, "restitution coefficient (as entered; see --convention)")->capture_default_str();
  app.add_option("--mu", c.mu, "Coulomb friction")->capture_default_str();
  app.add_option("--amplitude", c.amplitude, "wall amplitude A [m]")->capture_default_str();
  app.add_option("--omega", c.omega, "wall angular frequency Omega [rad/s]")->capture_default_str();
  app.add_option("--wall-motion", c.wall_motion, "sin: A sin(Omega t); lammps-wiggle: A(1 - cos Omega t)")->capture_default_str();
  app.add_option("--g", c.g, "gravity [m/s^2]")->capture_default_str();
  std::string dt_text = "3e-7";
  app.add_option("--dt", dt_text, "time step [s], or 'auto': the largest dt whose shortest collisions are within --dt-tolerance")
      ->capture_default_str();
  app.add_option("--dt-tolerance", c.dt_tolerance, "relative error allowed by --dt auto")->capture_default_str();
  app.add_option("--t-end", c.t_end, "simulated time [s]")->capture_default_str();
  app.add_option("--t-sample", c.t_sample, "start of the sampling window [s]")->capture_default_str();
  app.add_option("--sample-every", c.sample_every, "steps between samples in the window")->capture_default_str();
  app.add_option("--dump-every", c.dump_every, "steps between dump frames in the window (0: sample-every)")->capture_default_str();
  app.add_option("--checkpoint-every", c.checkpoint_every, "steps between checkpoints")->capture_default_str();
  app.add_option("--skin", c.skin, "neighbour-list skin [m]")->capture_default_str();
  app.add_option("--seed", c.seed, "random seed")->capture_default_str();
  app.add_option("--convention", c.convention, "physical | lammps-2021 | as-printed")->capture_default_str();
  app.add_option("--threads", c.threads, "OpenMP threads (results are bit-identical for any count)")->capture_default_str();
  app.add_option("--init", c.init, "random | separated")->capture_default_str();
  app.add_option("--init-from", c.init_from, "start from a LAMMPS data file (atom_style sphere)");
  app.add_option("--out", c.out, "output directory")->capture_default_str();
  app.add_option("--resume", resume_dir, "continue the run in this directory from its checkpoint");
  app.add_flag("--overwrite", overwrite, "replace an existing run in --out");
  app.add_option("--stop-after-steps", stop_after,
                 "pause after this many steps of this invocation (checkpoint, exit 0; continue with --resume)");
  app.add_flag("--unsafe-dt", unsafe_dt, "skip the time-step stability refusal (for sentinel tests and experts)");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int rc = app.exit(e);
    return rc == 0 ? 0 : 2;
  }

  if (dt_text == "auto") {
    c.dt_auto = true;
  } else {
    try {
      std::size_t used = 0;
      c.dt = std::stod(dt_text, &used);
      if (used != dt_text.size()) throw std::invalid_argument(dt_text);
    } catch (const std::exception&) {
      std::cerr << "vibrated_mixture: refused: --dt '" << dt_text << "' is neither a number nor 'auto'\n";
      return 2;
    }
  }
  const bool resuming = !resume_dir.empty();
  std::vector<std::string> warnings;
  counts n;
  std::optional<sim_t> sim;
  run_state st;
  output_files out;
  try {
    if (resuming) {
      const fs::path cfg = fs::path(resume_dir) / "config.json";
      std::ifstream f(cfg);
      if (!f) refuse("--resume " + resume_dir + ": no config.json (not a vibrated_mixture run directory)");
      c = nlohmann::json::parse(f).get<run_config>();
      c.out = resume_dir;
    }
    if (c.dt_auto && !resuming) {
      if (!(c.dt_tolerance > 0 && c.dt_tolerance < 0.5))
        refuse("--dt-tolerance = " + num(c.dt_tolerance) + " outside (0, 0.5)");
      const double ds = c.d_small * (1 - c.size_spread);
      const auto choice = choose_time_step(material{c.E, c.nu, c.e, c.mu, c.rho},
                                           parse_convention(c.convention).value_or(convention::lammps_2021), ds,
                                           std::max(2 * c.amplitude * c.omega, 0.5), c.dt_tolerance);
      c.dt = choice.dt;
      c.dt_reason = choice.reason;
      std::cerr << "vibrated_mixture: --dt auto: " << choice.reason << '\n';
    }
    n = validate(c, warnings, unsafe_dt);
    out.dir = c.out;
    if (!resuming && fs::exists(out.dir / "config.json") && !overwrite)
      refuse("--out " + c.out + " already holds a run (config.json); use --resume " + c.out +
             " to continue it or --overwrite to replace it");
    particle_store<true> p;
    if (resuming) { // placeholders of the right count; the checkpoint holds the state
      for (std::size_t i = 0; i < n.large + n.small; ++i)
        p.add(vec3(0, 0, c.H / 2), vec3::Zero(), 0.5 * c.d_small, c.rho, i < n.large ? 0 : 1);
    } else {
      p = initial_particles(c, n);
    }
    if (!c.init_from.empty() && !resuming) { // the file set L, sizes and counts: check again
      warnings.clear();
      n = validate(c, warnings, unsafe_dt);
    }
    sim.emplace(make_simulation(c, std::move(p), resuming));
    if (resuming) {
      checkpoint_reader r((out.dir / "checkpoint.bin").string());
      sim->load(r);
      st.load(r);
    }
  } catch (const refusal& e) {
    std::cerr << "vibrated_mixture: refused: " << e.what() << '\n';
    return 2;
  } catch (const checkpoint_error& e) {
    std::cerr << "vibrated_mixture: " << e.what() << '\n';
    return 2;
  } catch (const invalid_parameter& e) {
    std::cerr << "vibrated_mixture: refused: " << e.what() << '\n';
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "vibrated_mixture: " << e.what() << '\n';
    return 2;
  }
  for (const auto& w : warnings) std::cerr << "vibrated_mixture: warning: " << w << '\n';

  const vec3 lo(0, 0, -c.amplitude * 2), hi(c.L, c.L, c.H + 2 * c.amplitude);
  const std::int64_t dump_every = c.dump_every > 0 ? c.dump_every : c.sample_every;
  const std::int64_t total_steps = static_cast<std::int64_t>(std::llround(c.t_end / c.dt));
  try {
    fs::create_directories(out.dir);
    if (!resuming) {
      for (const char* f : {"summary.json", "series.csv", "dump.lammpstrj", "checkpoint.bin", "snapshot_end.png", "fault.json"})
        fs::remove(out.dir / f);
      write_json_atomic(out.dir / "config.json", json(nlohmann::json(c)));
      write_lammps_data((out.dir / "initial.data").string(), sim->particles(), vec3(0, 0, 0), vec3(c.L, c.L, c.H));
      write_png_snapshot((out.dir / "snapshot_start.png").string(), sim->particles(), c.L, c.L, 1000, "t = 0 s");
      out.series = std::fopen((out.dir / "series.csv").c_str(), "w");
      out.dump = std::fopen((out.dir / "dump.lammpstrj").c_str(), "w");
      if (out.series) write_series_header(out.series);
    } else {
      // Cut the outputs back to where the checkpoint was taken, then append.
      fs::resize_file(out.dir / "series.csv", static_cast<std::uintmax_t>(st.series_bytes));
      fs::resize_file(out.dir / "dump.lammpstrj", static_cast<std::uintmax_t>(st.dump_bytes));
      fs::remove(out.dir / "summary.json");
      out.series = std::fopen((out.dir / "series.csv").c_str(), "a");
      out.dump = std::fopen((out.dir / "dump.lammpstrj").c_str(), "a");
    }
    if (!out.series || !out.dump) throw std::runtime_error("cannot open output files in " + c.out);
  } catch (const std::exception& e) {
    std::cerr << "vibrated_mixture: " << e.what() << '\n';
    return 1;
  }

  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
  const bool tty = ::isatty(STDERR_FILENO);
  std::fprintf(stderr, "vibrated_mixture: %zu large + %zu small spheres, L = %g m, convention %s, %lld steps%s\n",
               n.large, n.small, c.L, c.convention.c_str(), static_cast<long long>(total_steps),
               resuming ? (" (resuming at step " + std::to_string(sim->step_count()) + ")").c_str() : "");

  auto checkpoint = [&] {
    std::fflush(out.dump);
    std::fflush(out.series);
    st.dump_bytes = std::ftell(out.dump);
    st.series_bytes = std::ftell(out.series);
    checkpoint_writer w((out.dir / "checkpoint.bin").string());
    sim->save(w);
    st.save(w);
    w.commit();
  };

  using clock = std::chrono::steady_clock;
  const auto t_start = clock::now();
  auto t_last_report = t_start;
  const std::int64_t first_step = sim->step_count();
  const double wall_before = st.wall_seconds;
  if (!resuming) checkpoint(); // the state at step 0: a sentinel always has a good state to point to
  std::int64_t last_good_step = sim->step_count();
  int rc = 0;
  try {
    // Run in chunks up to the next step at which something happens (sample, dump, checkpoint,
    // last-good copy, signal/progress check, pause): inside a chunk the step loop is fused.
    auto next_multiple = [](std::int64_t s, std::int64_t m) { return (s / m + 1) * m; };
    while (sim->step_count() < total_steps) {
      const std::int64_t s0 = sim->step_count();
      std::int64_t target = std::min({total_steps, next_multiple(s0, c.sample_every), next_multiple(s0, dump_every),
                                      next_multiple(s0, c.checkpoint_every), next_multiple(s0, 1024)});
      if (stop_after > 0) target = std::min(target, first_step + stop_after);
      sim->run(target - s0);
      const std::int64_t s = sim->step_count();
      const bool in_window = sim->time() >= c.t_sample - 0.5 * c.dt;
      if (s % c.sample_every == 0) {
        const auto T = temperatures(sim->particles(), 2);
        const double np = static_cast<double>(sim->particles().size());
        const double cpp = 2.0 * static_cast<double>(sim->pair_contacts()) / np;
        std::fprintf(out.series, "%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.6g,%zu\n", sim->time(), kinetic_energy(sim->particles()),
                     T[0].horizontal, T[0].vertical, T[1].horizontal, T[1].vertical, cpp, sim->wall_contacts());
        if (in_window) {
          st.temperature.add(T);
          st.contact_sum += cpp;
          st.wall_contact_sum += static_cast<double>(sim->wall_contacts()) / np;
          ++st.frames;
        }
      }
      if (in_window && s % dump_every == 0) write_dump_frame(out.dump, s, sim->particles(), lo, hi);
      if (s % c.checkpoint_every == 0) {
        st.wall_seconds = wall_before + std::chrono::duration<double>(clock::now() - t_start).count();
        checkpoint();
        last_good_step = s;
      }
      if (stop_after > 0 && s - first_step >= stop_after) break;
      if ((s & 1023) == 0) {
        if (g_signal != 0) break;
        const auto now = clock::now();
        const double since = std::chrono::duration<double>(now - t_last_report).count();
        if (since > (tty ? 0.5 : 30.0)) {
          t_last_report = now;
          const double el = std::chrono::duration<double>(now - t_start).count();
          const double done = static_cast<double>(s - first_step);
          const double rate = done / el;
          const double ns = el * 1e9 / (done * static_cast<double>(sim->particles().size()));
          const double eta = static_cast<double>(total_steps - s) / rate;
          std::fprintf(stderr, "%st = %.4f / %.4f s  %.0f steps/s  %.1f ns/particle-step  ETA %.0f s%s",
                       tty ? "\r" : "", sim->time(), c.t_end, rate, ns, eta, tty ? "   " : "\n");
        }
      }
    }
  } catch (const simulation_error& e) {
    std::fprintf(stderr, "%svibrated_mixture: stopped: %s\n", tty ? "\n" : "", e.what());
    // The last periodic checkpoint is the last good state: it stays, and the fault is recorded.
    write_json_atomic(out.dir / "fault.json", json{{"error", e.what()}, {"step", e.step}, {"particle", e.particle},
                                                    {"last_good_checkpoint", "checkpoint.bin"},
                                                    {"last_good_step", last_good_step}});
    std::fprintf(stderr, "vibrated_mixture: the last good state (step %lld) is in %s/checkpoint.bin\n",
                 static_cast<long long>(last_good_step), c.out.c_str());
    rc = 3;
  }
  if (tty) std::fputc('\n', stderr);
  const double wall_s = std::chrono::duration<double>(clock::now() - t_start).count();
  st.wall_seconds = wall_before + wall_s;
  const bool finished = rc == 0 && sim->step_count() >= total_steps;
  if (rc == 0) {
    checkpoint();
    if (!finished && g_signal == 0)
      std::fprintf(stderr, "vibrated_mixture: paused at step %lld; continue with --resume %s\n",
                   static_cast<long long>(sim->step_count()), c.out.c_str());
    if (g_signal != 0) {
      std::fprintf(stderr, "vibrated_mixture: interrupted at step %lld; checkpoint written, continue with --resume %s\n",
                   static_cast<long long>(sim->step_count()), c.out.c_str());
      rc = 128 + g_signal;
    }
  }
  try {
    if (finished) write_png_snapshot((out.dir / "snapshot_end.png").string(), sim->particles(), c.L, c.L, 1000,
                                     "t = " + num(sim->time()) + " s");
    write_json_atomic(out.dir / (finished ? "summary.json" : "summary.partial.json"),
                      summary_json(c, *sim, st, n.large, n.small, wall_s, sim->step_count() - first_step, finished));
  } catch (const std::exception& e) {
    std::cerr << "vibrated_mixture: " << e.what() << '\n';
    return 1;
  }
  if (finished) std::fprintf(stderr, "vibrated_mixture: done in %.1f s; outputs in %s/\n", wall_s, c.out.c_str());
  return rc;
}
