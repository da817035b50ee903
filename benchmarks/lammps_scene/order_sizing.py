#!/usr/bin/python3
"""Psi6 of the large spheres (type 1) in 5 s windows of runs, against the patch null's 95th
percentile, from their dumps, with the Python module granular: the short study that sizes the
box and point of a LAMMPS run on the formation of order (docs/lammps-crosscheck.md, "Order
between the codes"). Each window's values are frame means (Hexatic().compute per frame).

Usage: PYTHONPATH=build/python /usr/bin/python3 benchmarks/lammps_scene/order_sizing.py RUN... > out.csv
"""
import sys

import interpreter_check  # noqa: F401 (first: numpy or the interpreter to use)
import numpy as np

import granular

WINDOW = 5.0  # s


def frames(run):
    """(time, Psi6, patch null p95) of each dump frame of a run folder."""
    out = []
    for f in granular.read_lammps_dump(run + "/dump.lammpstrj"):
        xy = f.positions[f.types == 1, :2] - f.box_lo[:2]
        h = granular.Hexatic().compute(box=(f.box_hi - f.box_lo)[:2], points=xy)
        out.append((f.time, h.order, h.null.p95))
    return np.array(out)


def main(runs):
    if not runs:
        sys.exit(f"usage: {sys.argv[0]} RUN_FOLDER...")
    print("run,t0,t1,frames,psi6,psi6_patch_null_p95")
    for run in runs:
        a, name = frames(run), run.rstrip("/").split("/")[-1]
        for t0 in np.arange(0.0, a[:, 0].max(), WINDOW):
            w = a[(a[:, 0] >= t0) & (a[:, 0] < t0 + WINDOW)]
            if len(w) > 1:
                print(f"{name},{t0:g},{t0 + WINDOW:g},{len(w)},{w[:, 1].mean():.3f},{w[:, 2].mean():.3f}")


if __name__ == "__main__":
    main(sys.argv[1:])
