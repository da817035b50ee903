// granular.read_lammps_dump and granular.read_lammps_data: frames of LAMMPS text files as
// read-only numpy arrays, read by the library's readers (io/lammps_dump_reader.hpp,
// io/lammps_data.hpp). Malformed files raise ValueError with the reader's "file:line: what".
#include "arrays.hpp"

#include <granular/io/lammps_data.hpp>
#include <granular/io/lammps_dump_reader.hpp>

#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>

#include <filesystem>
#include <optional>

namespace granular::python {

namespace {

/// One frame as Python sees it; an array is None when its columns are absent.
struct frame {
  std::int64_t step = 0;
  std::optional<real> time;
  py::array_t<real> box_lo, box_hi;
  py::object ids = py::none(), types = py::none(), radii = py::none(), positions = py::none(), velocities = py::none();
  py::object densities = py::none(), angular_velocities = py::none();  // data files only
  std::vector<std::string> columns;
  std::size_t atoms = 0;
};

py::array_t<real> triple(const std::array<real, 3>& a) { return array_1d(std::span<const real>(a)); }

frame from_dump(const dump_frame& f) {
  frame p;
  p.step = f.timestep;
  p.time = f.time;
  p.box_lo = triple(f.lo);
  p.box_hi = triple(f.hi);
  p.atoms = f.atoms;
  p.columns = f.columns;
  if (f.has_id()) p.ids = array_1d(f.id);
  if (f.has_type()) p.types = array_1d(f.type);
  if (f.has_radius()) p.radii = array_1d(f.radius);
  if (!f.position.empty()) p.positions = array_n3(f.position);
  if (!f.velocity.empty()) p.velocities = array_n3(f.velocity);
  return p;
}

void require_file(const std::filesystem::path& path) {
  if (!std::filesystem::exists(path)) {
    PyErr_SetFromErrnoWithFilename(PyExc_FileNotFoundError, path.string().c_str());
    throw py::error_already_set();
  }
}

std::vector<frame> read_dump(const std::filesystem::path& path) {
  require_file(path);
  std::vector<dump_frame> frames;
  {
    py::gil_scoped_release release;
    frames = read_lammps_dump(path);
  }
  std::vector<frame> out;
  out.reserve(frames.size());
  for (const auto& f : frames) out.push_back(from_dump(f));
  return out;
}

frame read_data(const std::filesystem::path& path) {
  require_file(path);
  lammps_data d;
  {
    py::gil_scoped_release release;
    d = read_lammps_data(path.string());
  }
  frame p;
  const std::size_t n = d.atoms.size();
  std::vector<std::int64_t> id(n);
  std::vector<int> type(n);
  std::vector<real> radius(n), density(n);
  std::vector<vec3> x(n), v(n), w(n);
  for (std::size_t i = 0; i < n; ++i) {
    const auto& a = d.atoms[i];
    std::tie(id[i], type[i], radius[i], density[i]) = std::tuple(a.id, a.type, 0.5 * a.diameter, a.density);
    std::tie(x[i], v[i], w[i]) = std::tuple(a.x, a.v, a.omega);
  }
  p.box_lo = triple({d.lo.x(), d.lo.y(), d.lo.z()});
  p.box_hi = triple({d.hi.x(), d.hi.y(), d.hi.z()});
  p.atoms = n;
  p.ids = array_1d(id);
  p.types = array_1d(type);
  p.radii = array_1d(radius);
  p.densities = array_1d(density);
  p.positions = array_n3(x);
  p.velocities = array_n3(v);
  p.angular_velocities = array_n3(w);
  return p;
}

}  // namespace

void bind_io(py::module_& m) {
  py::register_exception_translator([](std::exception_ptr e) {
    try {
      if (e) std::rethrow_exception(e);
    } catch (const dump_error& x) {
      PyErr_SetString(PyExc_ValueError, x.what());
    } catch (const data_file_error& x) {
      PyErr_SetString(PyExc_ValueError, x.what());
    }
  });
  py::class_<frame>(m, "Frame", "One frame of a LAMMPS dump or data file (arrays are read-only; None when absent)")
      .def_readonly("step", &frame::step, "ITEM: TIMESTEP (0 for a data file)")
      .def_readonly("time", &frame::time, "ITEM: TIME in seconds when the file has it, else None")
      .def_readonly("box_lo", &frame::box_lo, "(3,) lower box bounds")
      .def_readonly("box_hi", &frame::box_hi, "(3,) upper box bounds")
      .def_readonly("ids", &frame::ids, "(N,) atom ids; rows are sorted by id")
      .def_readonly("types", &frame::types, "(N,) atom types")
      .def_readonly("radii", &frame::radii, "(N,) radii (from radius, or diameter / 2)")
      .def_readonly("positions", &frame::positions, "(N, 3) positions (x y z, else xu yu zu, else scaled)")
      .def_readonly("velocities", &frame::velocities, "(N, 3) velocities")
      .def_readonly("densities", &frame::densities, "(N,) densities (data files)")
      .def_readonly("angular_velocities", &frame::angular_velocities, "(N, 3) spins (data files)")
      .def_readonly("columns", &frame::columns, "names after ITEM: ATOMS (empty for a data file)")
      .def("__len__", [](const frame& f) { return f.atoms; })
      .def("__repr__", [](const frame& f) {
        return "<granular.Frame step " + std::to_string(f.step) + ", " + std::to_string(f.atoms) + " atoms>";
      });
  m.def("read_lammps_dump", &read_dump, py::arg("path"),
        "All frames of a LAMMPS text dump file (dump atom / custom), as a list of Frame");
  m.def("read_lammps_data", &read_data, py::arg("path"),
        "The atoms of a LAMMPS data file (atom_style sphere) as one Frame");
}

}  // namespace granular::python
