"""granular from Python: the C++ library's LAMMPS readers, structure analysis and the paper's scene.

The compiled names (read_lammps_dump, read_lammps_data, Hexatic, RDF, StructureFactor,
VibratedMixture) come from the extension ``granular._core``, built with the project
(``cmake --build build``; see docs/python.md) and loaded on first use, so that the pure-Python
parts of the package import without it: ``granular.study`` holds the study tools
(``PYTHONPATH=python /usr/bin/python3 -m granular.study --help``).
"""

_COMPILED = ("Frame", "read_lammps_dump", "read_lammps_data", "Hexatic", "Psi6Null", "RDF", "StructureFactor",
             "VibratedMixture", "SimulationError")

__all__ = list(_COMPILED)


def _load_core():
    try:
        import granular._core as core
    except ImportError as e:
        raise ImportError(
            "granular's compiled part (granular._core) is not built or not on the path: build it with "
            "`cmake -S . -B build && cmake --build build --target granular_python` (needs Debian's "
            "pybind11-dev, python3-pybind11, python3-dev) and run with PYTHONPATH=build/python and the "
            "interpreter cmake reported (`granular: Python module for ...`); " + str(e)) from e
    return core


def __getattr__(name):
    if name in _COMPILED:
        value = getattr(_load_core(), name)
        globals()[name] = value  # later look-ups skip this function
        return value
    raise AttributeError(f"module 'granular' has no attribute {name!r}")


def __dir__():
    return sorted(list(globals()) + list(_COMPILED))
