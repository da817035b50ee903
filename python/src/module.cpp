// granular._core: the compiled part of the Python module `granular` (python/granular/__init__.py
// is its public face). Readers, analysis and the paper's scene from the library's headers.
#include "arrays.hpp"

PYBIND11_MODULE(_core, m) {
  m.doc() = "granular's C++ core: LAMMPS readers, Psi6 / g(R) / S(k) analysis, the vibrated mixture";
  granular::python::bind_io(m);
  granular::python::bind_analysis(m);
  granular::python::bind_scene(m);
}
