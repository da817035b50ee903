// structure_analysis: structure of the large spheres in LAMMPS text dump files.
//
//   structure_analysis --out DIR [--type T | --min-radius R] [--from t0] [--to t1] dump...
//
// For every selected frame the large spheres (type T, or radius >= R) are projected on the xy
// plane of the periodic box and analysed with the granular/analysis headers:
//   rdf.csv        r_over_d, g, g_err        g(R) (docs/model.md section 4), block-average errors
//   sk.csv         kx, ky, S                 S(k) map, k in units of 1/d_l, frame average
//   sk_radial.csv  k_d, S, S_err, modes      radial average of S over rings of width 2 pi / L
//   psi6.csv       time, psi6                global hexatic order per frame (Voronoi neighbours)
//   summary.json   {"psi6": {"mean", "stderr", "floor", "null", "ordered_vs_null", "patch_null",
//                  "ordered_vs_patch_null"}, "frames", "particles", ...}
// Psi6 is judged against random-phase nulls of each frame (hexatic.hpp, docs/analysis.md):
// "ordered_vs_null" is mean > the frame-averaged 95th percentile of the particle null,
// "ordered_vs_patch_null" the same against the patch null (--psi6-null-patches per side).
// Exit status: 0 on success, 2 for bad input (usage, missing or truncated file, a frame with a
// different number of selected spheres, no sphere selected, no frame in range), 1 otherwise.
#include <granular/analysis/hexatic.hpp>
#include <granular/analysis/rdf.hpp>
#include <granular/analysis/structure_factor.hpp>
#include <granular/io/lammps_dump_reader.hpp>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <limits>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

namespace {

namespace fs = std::filesystem;

/// Bad input: reported with exit status 2.
struct input_error : std::runtime_error {
  using std::runtime_error::runtime_error;
};

struct settings {
  std::vector<std::string> dumps;
  std::string out;
  std::optional<int> type;
  std::optional<double> min_radius;
  std::optional<double> diameter;
  std::optional<std::int64_t> from, to;
  std::optional<double> dt;
  int every = 1;
  std::string pair = "ll";
  double rdf_bin = 0.02;
  double rdf_max = 0.0;
  double k_max = 20.0;
  int spread = 12;
  bool local_psi6 = false;
  std::size_t psi6_null_draws = 64;
  std::size_t psi6_null_patches = 4;
  bool quiet = false;
  bool timing = false;
};

std::string num(double v) {
  if (std::isnan(v)) return "nan";
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.10g", v);
  return buf;
}

std::ofstream open_out(const fs::path& p) {
  std::ofstream out(p);
  if (!out) throw input_error("cannot write " + p.string());
  return out;
}

double json_number(double v) { return std::isfinite(v) ? v : std::numeric_limits<double>::quiet_NaN(); }

/// The random-phase nulls of Psi6 (hexatic.hpp) and the verdicts against them, into j["psi6"].
void add_psi6_nulls(nlohmann::ordered_json& psi6, const granular::hexatic_order& hex) {
  const bool on = hex.null_draws() > 0;
  const auto verdict = [&](double p95) {
    return on ? nlohmann::ordered_json(hex.mean() > p95) : nlohmann::ordered_json();  // null when off
  };
  psi6["null"] = {
      {"mean", json_number(hex.null_mean())},
      {"p95", json_number(hex.null_p95())},
      {"fraction_frames_above_p95", json_number(hex.fraction_above_null())},
      {"draws_per_frame", hex.null_draws()},
      {"seed", granular::hexatic_options{}.null_seed},
      {"method", on ? "per frame, |(1/N) sum_i psi6_i exp(i phi_i)| with the measured psi6_i and independent phi_i "
                      "uniform in [0, 2 pi), draws_per_frame draws; mean and p95 (95th percentile) are frame "
                      "averages; ordered_vs_null = psi6.mean > p95. Too narrow for real disorder (neighbours' "
                      "psi6_i are correlated): uniform random points exceed it in 10-30 % of frames, and hard-disk "
                      "fluids from packing fraction 0.55 on average (docs/analysis.md); read it beside patch_null"
                    : "off (--psi6-null-draws 0)"}};
  psi6["ordered_vs_null"] = verdict(hex.null_p95());
  const bool patches = hex.null_patches() > 0;
  psi6["patch_null"] = {
      {"mean", json_number(hex.patch_null_mean())},
      {"p95", json_number(hex.patch_null_p95())},
      {"fraction_frames_above_p95", json_number(hex.fraction_above_patch_null())},
      {"draws_per_frame", patches ? hex.null_draws() : 0},
      {"patches_per_side", hex.null_patches()},
      {"method", patches ? "as null, but one random phase per patch of a patches_per_side^2 grid of the box, "
                           "|(1/N) sum_c exp(i phi_c) sum_{i in c} psi6_i| (patches oriented independently, "
                           "correlations inside a patch kept); ordered_vs_patch_null = psi6.mean > p95"
                         : "off (--psi6-null-draws 0 or --psi6-null-patches 0)"}};
  psi6["ordered_vs_patch_null"] = patches ? verdict(hex.patch_null_p95()) : nlohmann::ordered_json();
}

int run(const settings& s) {
  if (!s.type && !s.min_radius) throw input_error("select the large spheres with --type T or --min-radius R");
  if (s.every < 1) throw input_error("--every must be >= 1");
  if (s.from && s.to && *s.from > *s.to) throw input_error("--from is after --to");
  for (const auto& d : s.dumps)
    if (!fs::exists(d)) throw input_error(d + ": no such dump file");
  const auto t_start = std::chrono::steady_clock::now();
  const auto seconds_since = [](std::chrono::steady_clock::time_point t) {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t).count();
  };

  std::optional<granular::radial_distribution> rdf;
  std::optional<granular::structure_factor> sk;
  granular::hexatic_order hex(
      granular::hexatic_options{.null_draws = s.psi6_null_draws, .null_patches = s.psi6_null_patches});
  std::vector<Eigen::Vector2d> large, small;
  std::vector<std::int64_t> large_ids;
  std::optional<granular::periodic_box> box;
  std::size_t n_large = 0, frames = 0, in_range = 0;
  double diameter = 0.0;
  std::int64_t first_step = 0, last_step = 0;
  std::string first_where;
  std::string time_unit = s.dt ? "s (timestep * dt)" : "timestep";

  granular::dump_frame f;
  for (const auto& file : s.dumps) {
    granular::lammps_dump_reader reader(file);
    while (reader.next(f)) {
      if (s.from && f.timestep < *s.from) continue;
      if (s.to && f.timestep > *s.to) continue;
      if (in_range++ % static_cast<std::size_t>(s.every) != 0) continue;
      const std::string where = file + " (frame at timestep " + std::to_string(f.timestep) + ", ending line " +
                                std::to_string(reader.line()) + ")";
      if (f.position.empty()) throw input_error(where + ": no x y (or xu yu, xs ys) columns in ITEM: ATOMS");
      if (s.type && !f.has_type()) throw input_error(where + ": --type needs a 'type' column");
      if (s.min_radius && !f.has_radius())
        throw input_error(where + ": --min-radius needs a 'radius' or 'diameter' column");
      if (f.triclinic && (f.tilt[0] != 0.0 || f.tilt[1] != 0.0 || f.tilt[2] != 0.0))
        throw input_error(where + ": tilted (triclinic) boxes are not supported");
      if ((!f.boundary[0].empty() && f.boundary[0] != "pp") || (!f.boundary[1].empty() && f.boundary[1] != "pp"))
        std::cerr << "warning: " << where << ": x or y is not periodic ('" << f.boundary[0] << " " << f.boundary[1]
                  << "'); analysing it as periodic\n";
      const granular::periodic_box b{f.length(0), f.length(1)};
      if (!(b.lx > 0.0) || !(b.ly > 0.0)) throw input_error(where + ": box has zero or negative size");

      large.clear();
      small.clear();
      large_ids.clear();
      double dsum = 0.0;
      for (std::size_t i = 0; i < f.atoms; ++i) {
        const bool is_large = s.type ? f.type[i] == *s.type : f.radius[i] >= *s.min_radius;
        const Eigen::Vector2d p(f.position[i].x() - f.lo[0], f.position[i].y() - f.lo[1]);
        if (is_large) {
          large.push_back(p);
          if (f.has_radius()) dsum += 2.0 * f.radius[i];
          if (f.has_id()) large_ids.push_back(f.id[i]);
        } else {
          small.push_back(p);
        }
      }
      if (large.empty())
        throw input_error(where + ": no particle of the selected " +
                          (s.type ? "type " + std::to_string(*s.type) : "radius >= " + num(*s.min_radius)));
      if (frames == 0) {
        n_large = large.size();
        box = b;
        first_step = f.timestep;
        first_where = where;
        if (s.diameter) diameter = *s.diameter;
        else if (f.has_radius()) diameter = dsum / static_cast<double>(large.size());
        else throw input_error(where + ": no radius or diameter column: give the large diameter with --diameter");
        if (!(diameter > 0.0)) throw input_error("the large-sphere diameter must be positive");
        if (s.pair != "ll" && small.empty()) throw input_error(where + ": --pair " + s.pair + " but no small sphere");
        rdf.emplace(granular::rdf_options{.diameter = diameter, .bin_width = s.rdf_bin, .r_max = s.rdf_max});
        sk.emplace(granular::structure_factor_options{.diameter = diameter, .k_max = s.k_max, .spread = s.spread});
      } else {
        if (large.size() != n_large)
          throw input_error(where + ": " + std::to_string(large.size()) + " selected particles, but the first frame (" +
                            first_where + ") has " + std::to_string(n_large));
        if (!b.same_as(*box, 1e-9))
          throw input_error(where + ": the box changed (" + num(b.lx) + " x " + num(b.ly) + ", first frame " +
                            num(box->lx) + " x " + num(box->ly) + ")");
      }
      const double t = s.dt ? static_cast<double>(f.timestep) * *s.dt
                            : (f.time ? *f.time : static_cast<double>(f.timestep));
      if (frames == 0 && !s.dt && f.time) time_unit = "ITEM: TIME";
      if (s.pair == "ll") rdf->sample(large, *box, t);
      else if (s.pair == "ls") rdf->sample(large, small, *box, t);
      else rdf->sample(small, *box, t);
      sk->sample(large, *box, t);
      hex.sample(large, *box, t);
      last_step = f.timestep;
      ++frames;
    }
  }
  if (frames == 0) throw input_error("no frame in the selected timestep range");
  const double analysis_seconds = seconds_since(t_start);
  const auto t_outputs = std::chrono::steady_clock::now();

  const fs::path out(s.out);
  std::error_code ec;
  fs::create_directories(out, ec);
  if (ec) throw input_error("cannot create output folder " + s.out + ": " + ec.message());

  {
    auto o = open_out(out / "rdf.csv");
    o << "r_over_d,g,g_err\n";
    const auto r = rdf->r_over_d(), g = rdf->g(), e = rdf->g_err();
    for (std::size_t b = 0; b < r.size(); ++b) o << num(r[b]) << ',' << num(g[b]) << ',' << num(e[b]) << '\n';
  }
  const auto map = sk->map();
  double peak_s = -1.0;
  int peak_nx = 0, peak_ny = 0;
  {
    auto o = open_out(out / "sk.csv");
    o << "kx,ky,S\n";
    for (int nx = -sk->n_max_x(); nx <= sk->n_max_x(); ++nx)
      for (int ny = -sk->n_max_y(); ny <= sk->n_max_y(); ++ny) {
        const double v = map[sk->index(nx, ny)];
        o << num(sk->kx(nx)) << ',' << num(sk->ky(ny)) << ',' << num(v) << '\n';
        if ((nx != 0 || ny != 0) && v > peak_s) {
          peak_s = v;
          peak_nx = nx;
          peak_ny = ny;
        }
      }
  }
  {
    auto o = open_out(out / "sk_radial.csv");
    o << "k_d,S,S_err,modes\n";
    const auto k = sk->radial_k();
    const auto v = sk->radial_s(), e = sk->radial_err();
    const auto m = sk->radial_modes();
    for (std::size_t b = 0; b < k.size(); ++b) o << num(k[b]) << ',' << num(v[b]) << ',' << num(e[b]) << ',' << m[b] << '\n';
  }
  {
    auto o = open_out(out / "psi6.csv");
    o << "time,psi6\n";
    for (std::size_t i = 0; i < hex.frames(); ++i) o << num(hex.times()[i]) << ',' << num(hex.values()[i]) << '\n';
  }
  if (s.local_psi6) {
    auto o = open_out(out / "psi6_local.csv");
    o << "id,x,y,psi6_re,psi6_im,psi6_abs,neighbors\n";
    const auto loc = hex.local();
    for (std::size_t i = 0; i < loc.size(); ++i)
      o << (large_ids.size() == loc.size() ? std::to_string(large_ids[i]) : std::to_string(i)) << ','
        << num(large[i].x()) << ',' << num(large[i].y()) << ',' << num(loc[i].real()) << ',' << num(loc[i].imag())
        << ',' << num(std::abs(loc[i])) << ',' << hex.tessellation().count(i) << '\n';
  }

  nlohmann::ordered_json j;
  j["psi6"] = {{"mean", json_number(hex.mean())}, {"stderr", json_number(hex.standard_error())}, {"floor", hex.floor()}};
  add_psi6_nulls(j["psi6"], hex);
  j["psi6_local"] = {{"mean", json_number(hex.mean_local())}, {"stderr", json_number(hex.standard_error_local())},
                     {"definition", "<(1/N) sum_i |psi6_i|> (orientation-blind local order)"}};
  j["frames"] = frames;
  j["particles"] = n_large;
  j["timesteps"] = {{"first", first_step}, {"last", last_step}};
  j["time_unit"] = time_unit;
  j["box"] = {{"lx", box->lx}, {"ly", box->ly}};
  j["diameter"] = diameter;
  if (s.type) j["selection"] = {{"type", *s.type}};
  else j["selection"] = {{"min_radius", *s.min_radius}};
  j["inputs"] = s.dumps;
  j["rdf"] = {{"pair", s.pair}, {"bin_width_over_d", rdf->bin_width()}, {"r_max_over_d", rdf->r_max()}};
  j["sk"] = {{"k_unit", "1/diameter"},
             {"k_max", s.k_max},
             {"n_max_x", sk->n_max_x()},
             {"n_max_y", sk->n_max_y()},
             {"method", "Gaussian-gridding NUFFT with FFTW (structure_factor.hpp)"},
             {"spread", s.spread},
             {"relative_tolerance", 2.0 * std::exp(-2.0 * 3.14159265358979 * s.spread / 3.0)},
             {"peak", {{"kx", sk->kx(peak_nx)}, {"ky", sk->ky(peak_ny)}, {"S", peak_s}}}};
  j["voronoi"] = {{"mean_neighbors_last_frame", hex.tessellation().mean_neighbors()}};
  {
    auto o = open_out(out / "summary.json");
    o << j.dump(2) << '\n';
  }
  if (s.timing)  // on stderr: the outputs stay the same from run to run
    std::fprintf(stderr, "structure_analysis: timing: read and analysed %zu frames in %.6f s, wrote the outputs in %.6f s\n",
                 frames, analysis_seconds, seconds_since(t_outputs));
  if (!s.quiet)
    std::cout << "structure_analysis: " << frames << " frames, " << n_large << " particles, Psi6 = " << num(hex.mean())
              << " +- " << num(hex.standard_error()) << " (floor " << num(hex.floor()) << ", null p95 "
              << num(hex.null_p95()) << ", patch null p95 " << num(hex.patch_null_p95()) << "), outputs in " << s.out
              << '\n';
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"g(R), S(k) and Psi6 of the large spheres in LAMMPS text dump files (granular)"};
  settings s;
  app.add_option("dumps", s.dumps, "LAMMPS text dump files, read in the order given")->required();
  app.add_option("--out,-o", s.out, "output folder (created if needed)")->required();
  auto* type = app.add_option("--type,-t", s.type, "large spheres are the atoms of this type");
  auto* minr = app.add_option("--min-radius", s.min_radius, "large spheres are the atoms with radius >= R (dump units)");
  type->excludes(minr);
  minr->excludes(type);
  app.add_option("--diameter,-d", s.diameter,
                 "large-sphere diameter, the length unit of R and k (default: mean diameter of the selection)")
      ->check(CLI::PositiveNumber);
  app.add_option("--from", s.from, "first timestep to analyse (inclusive)");
  app.add_option("--to", s.to, "last timestep to analyse (inclusive)");
  app.add_option("--every", s.every, "use every n-th frame of the range")->check(CLI::PositiveNumber);
  app.add_option("--dt", s.dt, "seconds per timestep: psi6.csv time = timestep * dt (default: ITEM: TIME if written, else timestep)")
      ->check(CLI::PositiveNumber);
  app.add_option("--pair", s.pair, "species pair for g(R): ll (large-large), ls, ss (ss/ls: the non-selected atoms)")
      ->check(CLI::IsMember({"ll", "ls", "ss"}));
  app.add_option("--rdf-bin", s.rdf_bin, "g(R) bin width in units of d_l")->check(CLI::PositiveNumber);
  app.add_option("--rdf-max", s.rdf_max, "g(R) range in units of d_l (default: half the box side)")
      ->check(CLI::NonNegativeNumber);
  app.add_option("--k-max", s.k_max, "S(k) map extent |k_x|, |k_y| <= k_max, in units of 1/d_l")->check(CLI::PositiveNumber);
  app.add_option("--spread", s.spread, "NUFFT Gaussian half-width in grid cells (accuracy ~ 2 exp(-2 pi spread / 3))")
      ->check(CLI::Range(4, 16));
  app.add_option("--psi6-null-draws", s.psi6_null_draws,
                 "random-phase draws per frame for the nulls of Psi6 in summary.json (0: no null)")
      ->check(CLI::Range(0, 100000));
  app.add_option("--psi6-null-patches", s.psi6_null_patches,
                 "patches per box side for the patch null of Psi6 (0: particle null only)")
      ->check(CLI::Range(0, 64));
  app.add_flag("--local-psi6", s.local_psi6, "also write psi6_local.csv (per-particle psi6 of the last frame)");
  app.add_flag("--quiet,-q", s.quiet, "no summary line on stdout");
  app.add_flag("--timing", s.timing, "print on stderr the seconds spent reading and analysing, and writing the outputs");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int rc = app.exit(e);
    return rc == 0 ? 0 : 2;
  }
  try {
    return run(s);
  } catch (const input_error& e) {
    std::cerr << "structure_analysis: error: " << e.what() << '\n';
    return 2;
  } catch (const granular::dump_error& e) {
    std::cerr << "structure_analysis: error: " << e.what() << '\n';
    return 2;
  } catch (const std::invalid_argument& e) {
    std::cerr << "structure_analysis: error: " << e.what() << '\n';
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "structure_analysis: internal error: " << e.what() << '\n';
    return 1;
  }
}
