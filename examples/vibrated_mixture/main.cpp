// vibrated_mixture: the paper's scene (Nakai & Yoshii; docs/model.md section 1), composed from
// the library's parts: a binary (or +-spread polydisperse) mixture of frictional spheres
// between two flat walls that vibrate as A sin(Omega t), periodic in x and y, Hertz/Mindlin/
// Tsuji contacts and gravity, run through integrate() with observers for the series, the
// dump, the checkpoints and the progress, in a resumable run directory (mixture_run.hpp, which
// the Python module granular.VibratedMixture shares).
//
// Outputs in --out DIR: config.json, summary.json, series.csv, dump.lammpstrj, initial.data,
// snapshot_start.png, snapshot_end.png, checkpoint.bin (and fault.json after a sentinel).
#include <atomic>
#include <csignal>
#include <cstdio>
#include <exception>
#include <optional>

#include "mixture_run.hpp"

namespace {

std::atomic<int> g_signal{0};
extern "C" void on_signal(int s) { g_signal = s; }

} // namespace

int main(int argc, char** argv) {
  mixture::invocation v;
  CLI::App app{"Vibrated, confined binary granular mixture (Nakai & Yoshii). Defaults: a small demo scene; paper values otherwise (docs/model.md)."};
  mixture::add_invocation_options(app, v);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : 2;
  }
  std::optional<mixture::mixture_run> run;
  try {
    run.emplace(app, v, stderr);
  } catch (const std::exception& e) { // bad input, unreadable data file or checkpoint: nothing was run
    std::fprintf(stderr, "vibrated_mixture: refused: %s\n", e.what());
    return 2;
  }
  for (const auto& w : run->warnings()) std::fprintf(stderr, "vibrated_mixture: warning: %s\n", w.c_str());

  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
  run->begin(v.stop_after);
  const auto fault = run->advance(granular::every(1024, [](const mixture::sim_t&) { return g_signal == 0; }));
  try {
    return run->end(fault.has_value(), g_signal);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "vibrated_mixture: %s\n", e.what());
    return 1;
  }
}
