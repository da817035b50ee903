#!/usr/bin/env python3
"""What the Python module costs over the C++ program: one 10^4-sphere frame analysed both ways.

The C++ side is structure_analysis --type 1 on a dump of one frame (g(R), S(k), Psi6 with its
nulls, the program's defaults); its --timing line gives the seconds it spends reading the dump
and analysing it. The Python side does the same work in a fresh interpreter: read_lammps_dump,
the same selection and projection, Hexatic, RDF and StructureFactor with the program's options,
timed from the read to the last result. The imports (numpy, granular and its compiled part) come
before the clock starts, as the program's start-up does: a Python session that analyses frames
has numpy already, and numpy's import (about 0.1 s) would otherwise be counted. Each side
runs --repeats times in its own process; the minimum of each is compared. The frame is a jittered
triangular lattice of 100 x 100 spheres of 1 mm (generic points: the Voronoi work is that of a
dense fluid). The two sides' Psi6 are checked to be equal.

Usage: /usr/bin/python3 benchmarks/python_overhead.py [--build build] [--repeats 5]
Prints both times, the ratio Python / C++ and whether it meets the target of 1.1.
"""
import argparse
import json
import math
import os
import pathlib
import re
import subprocess
import sys
import tempfile

import numpy as np

ROOT = pathlib.Path(__file__).resolve().parents[1]

PYTHON_SIDE = r"""
import sys, time, json
t_import = time.perf_counter()
import numpy  # a user's session has it: the module's arrays are numpy's (its import is ~0.1 s)
import granular
granular.Hexatic  # loads the compiled part
path = sys.argv[1]
t0 = time.perf_counter()
f = granular.read_lammps_dump(path)[0]
sel = f.types == 1
xy = f.positions[sel, :2] - f.box_lo[:2]
box = (f.box_hi[0] - f.box_lo[0], f.box_hi[1] - f.box_lo[1])
dsum = 0.0
for r in f.radii[sel]:
    dsum += 2.0 * r
d = dsum / int(sel.sum())
h = granular.Hexatic().compute(box=box, points=xy)
g = granular.RDF(bin_width=0.02, diameter=d).compute(box=box, points=xy)
s = granular.StructureFactor(k_max=20.0, diameter=d).compute(box=box, points=xy)
t1 = time.perf_counter()
print(json.dumps({"seconds": t1 - t0, "imports": t0 - t_import, "psi6": h.mean_order, "bins": len(g.rdf),
                  "map": list(s.S.shape)}))
"""


def write_frame(path, n_side=100, d=1e-3, jitter=0.1, seed=1):
    """A jittered triangular lattice of n_side^2 spheres of diameter d (spacing 1.05 d)."""
    rng = np.random.default_rng(seed)
    a = 1.05 * d
    h = a * math.sqrt(3.0) / 2.0
    i, j = np.meshgrid(np.arange(n_side), np.arange(n_side), indexing="xy")
    x = ((i + 0.5 * (j % 2)) * a).ravel() + rng.normal(0.0, jitter * a, i.size)
    y = (j * h).ravel() + rng.normal(0.0, jitter * a, i.size)
    lx, ly = n_side * a, n_side * h
    x, y = np.mod(x, lx), np.mod(y, ly)
    with open(path, "w") as out:
        out.write(f"ITEM: TIME\n0\nITEM: TIMESTEP\n0\nITEM: NUMBER OF ATOMS\n{x.size}\nITEM: BOX BOUNDS pp pp ff\n")
        out.write(f"0 {lx!r}\n0 {ly!r}\n0 {d!r}\nITEM: ATOMS id type radius x y z\n")
        for k in range(x.size):
            out.write(f"{k + 1} 1 {d / 2!r} {x[k]!r} {y[k]!r} {d / 2!r}\n")


def cpp_side(program, dump, out):
    r = subprocess.run([str(program), "--type", "1", "--quiet", "--timing", "--out", str(out), str(dump)],
                       capture_output=True, text=True, check=True)
    seconds = float(re.search(r"read and analysed 1 frames in (\S+) s", r.stderr).group(1))
    return seconds, json.loads((out / "summary.json").read_text())["psi6"]["mean"]


def python_side(build, dump):
    env = dict(os.environ, PYTHONPATH=str(build / "python"))
    r = subprocess.run([sys.executable, "-c", PYTHON_SIDE, str(dump)], capture_output=True, text=True, env=env, check=True)
    return json.loads(r.stdout)


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--build", type=pathlib.Path, default=ROOT / "build", help="the build folder (default: build)")
    ap.add_argument("--repeats", type=int, default=5, help="processes per side (default 5; the minimum counts)")
    args = ap.parse_args()
    if args.repeats < 1:
        ap.error(f"--repeats {args.repeats} must be >= 1")
    program = args.build / "examples" / "structure_analysis" / "structure_analysis"
    if not program.is_file():
        ap.error(f"{program} not found: build it with cmake --build {args.build} --target structure_analysis granular_python")
    with tempfile.TemporaryDirectory() as tmp:
        dump = pathlib.Path(tmp) / "frame.lammpstrj"
        write_frame(dump)
        cpp, py, imports = [], [], []
        for k in range(args.repeats):  # interleaved, so that a load change hits both sides
            seconds, psi6_cpp = cpp_side(program, dump, pathlib.Path(tmp) / f"cpp{k}")
            cpp.append(seconds)
            p = python_side(args.build, dump)
            py.append(p["seconds"])
            imports.append(p["imports"])
            if abs(p["psi6"] - psi6_cpp) > 1e-12:
                sys.exit(f"Psi6 differs: Python {p['psi6']!r}, C++ {psi6_cpp!r}")
    ratio = min(py) / min(cpp)
    print(f"one frame of 10000 spheres, g(R) {p['bins']} bins, S(k) map {p['map'][0]} x {p['map'][1]}, Psi6 {psi6_cpp:.6f}")
    print(f"C++ structure_analysis: read + analysis {min(cpp):.4f} s (min of {args.repeats}; all: "
          + ", ".join(f"{t:.4f}" for t in cpp) + ")")
    print(f"Python granular:        read + analysis {min(py):.4f} s (min of {args.repeats}; all: "
          + ", ".join(f"{t:.4f}" for t in py) + ")")
    print(f"(not counted: the Python side's imports, {min(imports):.4f} s at best)")
    print(f"ratio Python / C++ = {ratio:.3f} (target <= 1.1: {'met' if ratio <= 1.1 else 'NOT met'})")


if __name__ == "__main__":
    main()
