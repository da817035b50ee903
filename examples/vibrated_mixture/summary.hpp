#pragma once
// What vibrated_mixture reports: the averages over the sampling window (checkpointed with the
// simulation, so a resumed run reports what an uninterrupted one would) and summary.json.
#include <algorithm>
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include <sys/resource.h>

#include <nlohmann/json.hpp>

#include <granular/io/run_directory.hpp>
#include <granular/observe/granular_temperature.hpp>
#include <granular/setup/state_point.hpp>

#include "run_config.hpp"

/// The append-only outputs of a run, in the order the run directory keeps them.
inline const std::vector<std::string> outputs{"series.csv", "dump.lammpstrj"};

/// What the summary averages over the sampling window; checkpointed with the simulation.
struct window_averages {
  granular::temperature_average temperature;
  double contact_sum = 0, wall_contact_sum = 0, wall_seconds = 0;
  std::uint64_t frames = 0;
  template <class A> void save(A& a) const {
    a.put(temperature.sum); a.put(std::uint64_t{temperature.frames});
    a.put(contact_sum); a.put(wall_contact_sum); a.put(frames); a.put(wall_seconds);
  }
  template <class A> void load(A& a) {
    std::uint64_t f;
    a.get(temperature.sum); a.get(f); temperature.frames = f;
    a.get(contact_sum); a.get(wall_contact_sum); a.get(frames); a.get(wall_seconds);
  }
};

/// How much free flight was skipped (all zero on the step path), and the audit's verdict.
template <class Sim>
nlohmann::ordered_json free_flight_json(const run_config& c, const Sim& sim) {
  const auto& f = sim.free_flight();
  const double n = static_cast<double>(std::max<std::uint64_t>(f.sphere_steps, 1));
  nlohmann::ordered_json j{{"mode", c.free_flight},
                           {"awake_fraction", c.free_flight == "skip" ? static_cast<double>(f.awake_sphere_steps) / n : 1.0},
                           {"events_per_sphere_step", static_cast<double>(f.events) / n},
                           {"wakes_by_contact_per_sphere_step", static_cast<double>(f.wakes_by_contact) / n},
                           {"row_refreshes_per_sphere_step", static_cast<double>(f.row_refreshes) / n}};
  if (!c.free_flight_switches.empty()) { // the counts above are those since the last switch
    nlohmann::ordered_json sw = nlohmann::ordered_json::array();
    for (const auto& [step, mode] : c.free_flight_switches) sw.push_back({{"step", step}, {"mode", mode}});
    j["switches"] = sw;
  }
  if (c.audit) j["audit"] = {{"checked_steps", f.audit_steps}, {"missed", f.audit_missed}, {"late", f.audit_late}};
  return j;
}

/// summary.json. `dir` is the run directory: the files block names only the files it holds
/// (a run continued elsewhere with --fresh-outputs has no initial.data or start snapshot).
template <class Sim>
nlohmann::ordered_json summary_json(const run_config& c, const Sim& sim, const window_averages& st, const granular::slab_counts& n, double wall_s,
                  std::int64_t steps_run, bool finished, const std::filesystem::path& dir) {
  const auto present = [&](const char* name) { return std::filesystem::exists(dir / name) ? nlohmann::ordered_json(name) : nlohmann::ordered_json(nullptr); };
  const double np = static_cast<double>(sim.particles().size()), frames = static_cast<double>(std::max<std::uint64_t>(st.frames, 1));
  const double per = steps_run > 0 ? 1e9 / (np * static_cast<double>(steps_run)) : 0.0;
  auto T = [&](std::size_t s) { const auto t = st.temperature.mean(s); using json = nlohmann::ordered_json;
  using granular::run_directory;
  return json{{"horizontal", t.horizontal}, {"vertical", t.vertical}}; };
  struct rusage ru {};
  getrusage(RUSAGE_SELF, &ru);
  const auto& pr = sim.profile();
  using json = nlohmann::ordered_json;
  using granular::run_directory;
  return json{{"program", "vibrated_mixture"}, {"finished", finished}, {"parameters", json(nlohmann::json(c))},
              {"convention", c.convention}, {"particles", {{"large", n.large}, {"small", n.small}}},
              {"steps", sim.step_count()}, {"time", sim.time()}, {"wall_seconds", st.wall_seconds},
              {"ns_per_particle_step", wall_s * per}, {"threads", sim.settings().threads}, {"threads_requested", c.threads}, {"frames", st.frames},
              {"temperature", {{"large", T(0)}, {"small", T(1)}, {"units", "m^2/s^2 (velocity variance)"}}},
              {"contacts_per_particle", st.contact_sum / frames}, {"wall_contacts_per_particle", st.wall_contact_sum / frames},
              {"neighbor_builds", sim.neighbor_builds()}, {"renumberings", sim.renumberings()}, {"free_flight", free_flight_json(c, sim)},
              {"performance", {{"memory_bytes_per_particle", static_cast<double>(sim.memory_bytes()) / np},
                               {"peak_rss_bytes", static_cast<double>(ru.ru_maxrss) * 1024.0},
                               {"profile_ns_per_particle_step", {{"integrate", pr.integrate * per}, {"neighbor", pr.neighbor * per},
                                 {"pairs", pr.pairs * per}, {"walls", pr.walls * per}, {"total_in_run", pr.total() * per}}}}},
              {"files", {{"series", outputs[0]}, {"dump", outputs[1]}, {"initial_data", present("initial.data")}, {"snapshot_start", present("snapshot_start.png")},
                         {"snapshot_end", present("snapshot_end.png")}, {"checkpoint", run_directory::checkpoint_name},
                         {"outputs_from", {{"step", c.outputs_from_step}, {"time", sim.settings().t0 + static_cast<double>(c.outputs_from_step) * c.dt}}}}}};
}

