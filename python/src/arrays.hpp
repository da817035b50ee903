// Read-only numpy arrays from the library's vectors, and the point sets and boxes the analysis
// takes from Python (shared by the binding's translation units).
#pragma once

#include <granular/analysis/periodic_box.hpp>
#include <granular/core/types.hpp>

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include <Eigen/Core>

#include <complex>
#include <cstddef>
#include <span>
#include <string>
#include <vector>

namespace granular::python {

namespace py = pybind11;

/// Marks a freshly made array read-only (results are attributes, not buffers to write into).
template <class A>
A read_only(A a) {
  a.attr("setflags")(py::arg("write") = false);
  return a;
}

/// A 1D read-only copy of v.
template <class T>
py::array_t<T> array_1d(std::span<const T> v) {
  py::array_t<T> a(static_cast<py::ssize_t>(v.size()));
  std::copy(v.begin(), v.end(), a.mutable_data());
  return read_only(std::move(a));
}
template <class T>
py::array_t<T> array_1d(const std::vector<T>& v) {
  return array_1d(std::span<const T>(v));
}

/// An (N, 3) read-only copy of 3-vectors.
inline py::array_t<real> array_n3(std::span<const vec3> v) {
  py::array_t<real> a({static_cast<py::ssize_t>(v.size()), py::ssize_t{3}});
  auto m = a.mutable_unchecked<2>();
  for (std::size_t i = 0; i < v.size(); ++i)
    for (py::ssize_t c = 0; c < 3; ++c) m(static_cast<py::ssize_t>(i), c) = v[i][c];
  return read_only(std::move(a));
}

/// The xy of an (N, 2) or (N, 3) array of finite coordinates (z ignored); `what` names it in errors.
inline std::vector<Eigen::Vector2d> points_2d(const py::array_t<real, py::array::c_style | py::array::forcecast>& a,
                                              const char* what) {
  if (a.ndim() != 2 || (a.shape(1) != 2 && a.shape(1) != 3))
    throw py::value_error(std::string(what) + " must be an (N, 2) or (N, 3) array of coordinates (got " +
                          std::to_string(a.ndim()) + " dimensions" +
                          (a.ndim() == 2 ? ", shape (" + std::to_string(a.shape(0)) + ", " + std::to_string(a.shape(1)) + ")" : "") + ")");
  if (a.shape(0) == 0) throw py::value_error(std::string(what) + " is empty (N = 0 points)");
  const auto r = a.unchecked<2>();
  std::vector<Eigen::Vector2d> out(static_cast<std::size_t>(a.shape(0)));
  for (py::ssize_t i = 0; i < a.shape(0); ++i) out[static_cast<std::size_t>(i)] = {r(i, 0), r(i, 1)};
  return out;
}

/// The periodic box from a sequence (Lx, Ly) of finite positive side lengths.
inline periodic_box box_2d(const py::sequence& box) {
  if (py::len(box) != 2) throw py::value_error("box must be (Lx, Ly), two side lengths (got " + std::to_string(py::len(box)) + " values)");
  const periodic_box b{box[0].cast<real>(), box[1].cast<real>()};
  b.validate();  // std::invalid_argument -> ValueError
  return b;
}

void bind_io(py::module_& m);
void bind_analysis(py::module_& m);
void bind_scene(py::module_& m);

}  // namespace granular::python
