"""The LAMMPS text dump reader of the study tools and of the LAMMPS comparisons
(benchmarks/lammps_scene/common.py loads this file): both codes' dumps
(ITEM: ATOMS id type radius x y z vx vy vz), frame by frame. Needs numpy only."""
import numpy as np


def read_dump(path):
    """Yield (step, columns, box) for each frame of a LAMMPS text dump, columns a dict of arrays
    sorted by id, box three (lo, hi). A truncated last frame raises ValueError."""
    with open(path) as f:
        while True:
            line = f.readline()
            if not line:
                return
            if not line.startswith("ITEM: TIMESTEP"):
                continue
            step = int(f.readline())
            f.readline()  # ITEM: NUMBER OF ATOMS
            n = int(f.readline())
            f.readline()  # BOX BOUNDS
            box = [tuple(map(float, f.readline().split()[:2])) for _ in range(3)]
            names = f.readline().split()[2:]
            rows = [f.readline() for _ in range(n)]
            a = np.array(" ".join(rows).split(), dtype=float).reshape(n, len(names))
            cols = {k: a[:, i] for i, k in enumerate(names)}
            order = np.argsort(cols["id"], kind="stable")
            yield step, {k: v[order] for k, v in cols.items()}, box
