// granular.VibratedMixture: the program vibrated_mixture's run (examples/vibrated_mixture/
// mixture_run.hpp) from Python. Options are the program's, written name=value with '-' as '_',
// and go through the program's own command-line parser, so that names, defaults, --config FILE
// and every refusal (ValueError with the program's message) are the program's; the outputs in
// `out` are the program's, byte for byte. Each run() is one invocation of the program (it ends
// with a checkpoint and summary.json); stepping releases the GIL, and every 1024 steps the run
// looks for signals: Ctrl-C stops it as it stops the program (checkpoint written) and raises
// KeyboardInterrupt.
#include "arrays.hpp"

#include "mixture_run.hpp"

#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>

#include <csignal>
#include <filesystem>
#include <memory>
#include <optional>
#include <map>

namespace granular::python {

namespace {

namespace fs = std::filesystem;

/// A fault of a numerical sentinel (the program's exit status 3).
PyObject* simulation_error_type = nullptr;

/// The program's arguments for keyword options: name=value -> --name value ('_' -> '-'),
/// name=True -> --name, name=False -> nothing (for the flags).
std::vector<std::string> command_line(const py::kwargs& options) {
  static const std::map<std::string, std::string> elsewhere{{"resume", "continue a run with VibratedMixture.resume(dir)"},
                                                            {"stop_after_steps", "pause after n steps with run(steps=n)"}};
  std::vector<std::string> args;
  for (const auto& [key, value] : options) {
    std::string name = key.cast<std::string>();
    if (const auto e = elsewhere.find(name); e != elsewhere.end())
      throw py::value_error("VibratedMixture: " + name + " is not an option of the scene: " + e->second);
    std::replace(name.begin(), name.end(), '_', '-');
    if (py::isinstance<py::bool_>(value)) {
      if (value.cast<bool>()) args.push_back("--" + name);
      continue;
    }
    args.push_back("--" + name);
    args.push_back(py::str(value).cast<std::string>());
  }
  return args;
}

struct mixture_scene {
  std::unique_ptr<mixture::mixture_run> run;

  /// Sets the run up as the program would with these arguments (GIL released while packing).
  explicit mixture_scene(const std::vector<std::string>& args) {
    mixture::invocation v;
    CLI::App app{"granular.VibratedMixture"};
    mixture::add_invocation_options(app, v);
    std::vector<std::string> reversed(args.rbegin(), args.rend());  // CLI11 takes them last first
    try {
      app.parse(reversed);
    } catch (const CLI::ParseError& e) {
      throw py::value_error(std::string("VibratedMixture: ") + e.what());
    }
    try {
      py::gil_scoped_release release;
      run = std::make_unique<mixture::mixture_run>(app, v, stderr);
    } catch (const std::exception& e) {  // the program's refusals (exit status 2)
      throw py::value_error(e.what());
    }
    for (const auto& w : run->warnings())
      if (PyErr_WarnEx(PyExc_UserWarning, ("vibrated_mixture: " + w).c_str(), 1) != 0) throw py::error_already_set();
  }

  const mixture::sim_t& sim() const { return run->simulation(); }

  /// A per-sphere quantity in id order (the dump's rows).
  template <class T>
  std::vector<T> by_id(const std::vector<T>& v) const {
    const auto& slot = sim().slot_by_id();
    if (slot.empty()) return v;
    std::vector<T> out(v.size());
    for (std::size_t k = 0; k < v.size(); ++k) out[k] = v[static_cast<std::size_t>(slot[k])];
    return out;
  }

  /// checkpoint.bin in the run folder; with `dir`, also a copy of the run's files there, which
  /// VibratedMixture.resume(dir) continues.
  void checkpoint(const std::optional<fs::path>& dir) {
    run->checkpoint();
    if (!dir) return;
    const fs::path from = run->directory().path();
    fs::create_directories(*dir);
    if (fs::equivalent(from, *dir)) return;
    for (const char* f : {"config.json", run_directory::checkpoint_name, "series.csv", "dump.lammpstrj", "initial.data", "snapshot_start.png"})
      if (fs::exists(from / f)) fs::copy_file(from / f, *dir / f, fs::copy_options::overwrite_existing);
  }
};

/// One invocation: up to t_end (extending the run) or `steps` steps, with `callback(self)` every
/// callback_every steps (returning False pauses the run). Ctrl-C and a callback's exception stop
/// it with a checkpoint and are raised again; a sentinel raises granular.SimulationError.
py::object run_scene(py::object self, std::optional<double> t_end, std::optional<std::int64_t> steps, py::object callback,
                     std::int64_t callback_every) {
  auto& s = self.cast<mixture_scene&>();
  if (t_end && steps) throw py::value_error("run: give t_end or steps, not both");
  if (steps && *steps < 1) throw py::value_error("run: steps = " + std::to_string(*steps) + " must be >= 1");
  if (callback_every < 1) throw py::value_error("run: callback_every = " + std::to_string(callback_every) + " must be >= 1");
  if (!callback.is_none() && !PyCallable_Check(callback.ptr())) throw py::value_error("run: callback must be callable");
  if (t_end) s.run->extend_to(*t_end);
  std::optional<py::error_already_set> pending;
  bool interrupted = false;
  auto signals = every(1024, [&](const mixture::sim_t&) {
    py::gil_scoped_acquire gil;
    if (PyErr_CheckSignals() == 0) return true;
    interrupted = PyErr_ExceptionMatches(PyExc_KeyboardInterrupt);
    pending.emplace();  // takes the exception the handler raised
    return false;
  });
  auto user = every(callback.is_none() ? never : callback_every, [&](const mixture::sim_t&) {
    py::gil_scoped_acquire gil;
    try {
      const py::object r = callback(self);
      return !(py::isinstance<py::bool_>(r) && !r.cast<bool>());
    } catch (py::error_already_set& e) {  // Ctrl-C inside the callback stops the run as between steps
      interrupted = e.matches(PyExc_KeyboardInterrupt);
      pending.emplace(std::move(e));
      return false;
    }
  });
  std::optional<simulation_error> fault;
  s.run->begin(steps.value_or(0));
  {
    py::gil_scoped_release release;
    fault = s.run->advance(observers(signals, user));
    s.run->end(fault.has_value(), interrupted ? SIGINT : 0);
  }
  if (pending) throw std::move(*pending);
  if (fault) {
    PyErr_SetString(simulation_error_type, fault->what());
    throw py::error_already_set();
  }
  return self;
}

void bind_state(py::class_<mixture_scene>& c) {
  c.def_property_readonly("time", [](const mixture_scene& s) { return s.sim().time(); }, "simulated time [s]")
      .def_property_readonly("step", [](const mixture_scene& s) { return s.sim().step_count(); })
      .def_property_readonly("t_end", [](const mixture_scene& s) { return s.run->config().t_end; })
      .def_property_readonly("positions", [](const mixture_scene& s) { return array_n3(s.by_id(s.sim().particles().position)); },
                             "(N, 3) positions [m], rows in id order (the dump's)")
      .def_property_readonly("velocities", [](const mixture_scene& s) { return array_n3(s.by_id(s.sim().particles().velocity)); },
                             "(N, 3) velocities [m/s]")
      .def_property_readonly("radii", [](const mixture_scene& s) { return array_1d(s.by_id(s.sim().particles().radius)); }, "(N,) radii [m]")
      .def_property_readonly("species", [](const mixture_scene& s) {
        const auto sp = s.by_id(s.sim().particles().species);
        return array_1d(std::vector<int>(sp.begin(), sp.end()));
      }, "(N,) 0 large, 1 small (the dump's type - 1)")
      .def_property_readonly("box", [](const mixture_scene& s) { return std::pair(s.run->config().L, s.run->config().L); },
                             "(Lx, Ly) of the periodic box [m]")
      .def_property_readonly("out", [](const mixture_scene& s) { return s.run->directory().path(); }, "the run folder")
      .def_property_readonly("options", [](const mixture_scene& s) {
        return py::module_::import("json").attr("loads")(mixture::json(nlohmann::json(s.run->config())).dump());
      }, "the run's options as config.json records them");
}

}  // namespace

void bind_scene(py::module_& m) {
  static py::exception<simulation_error> error(m, "SimulationError", PyExc_RuntimeError);
  simulation_error_type = error.ptr();
  py::class_<mixture_scene> c(m, "VibratedMixture",
                              "The paper's vibrated binary mixture, as the program vibrated_mixture runs it (options: its names with '_')");
  c.def(py::init([](const py::kwargs& options) {
          const auto args = command_line(options);
          return std::make_unique<mixture_scene>(args);
        }))
      .def_static("resume", [](const fs::path& dir, const py::kwargs& options) {
        auto args = command_line(options);
        args.insert(args.begin(), {"--resume", dir.string()});
        return std::make_unique<mixture_scene>(args);
      }, py::arg("dir"), "Continues the run in dir from its checkpoint (options: t_end, threads, fresh_outputs, free_flight)")
      .def("run", &run_scene, py::kw_only(), py::arg("t_end") = py::none(), py::arg("steps") = py::none(),
           py::arg("callback") = py::none(), py::arg("callback_every") = 1000)
      .def("checkpoint", &mixture_scene::checkpoint, py::arg("dir") = py::none());
  bind_state(c);
}

}  // namespace granular::python
