#!/usr/bin/python3
"""LAMMPS reference for a dense state that starts with contacts (pairs and walls) at t = 0:
writes tests/data/lammps_dense_start.json, which tests/lammps/dense_start.test.cpp compares
granular with (both engines).

Usage:
  /usr/bin/python3 tests/lammps/dense_start.py [--from-dump DUMP --step N]

Without --from-dump it runs LAMMPS on the committed data file tests/data/lammps_dense_start.data.
With it, that data file is first written from frame N of a vibrated_mixture dump (the committed
file came from `vibrated_mixture --L 0.02 --phi-large 0.55 --phi-small 0.7 --t-end 5
--t-sample 4.9 --sample-every 2000 --dump-every 2000`, the frame with the most contacts):
z shifted by -A sin(Omega t), so that the paper's wall V(t) = A sin(Omega t) sits at 0 as LAMMPS's
wiggle A (1 - cos Omega t) starts; wall overlaps kept; spins and histories zero.

LAMMPS (benchmarks/lammps_scene/scene.in: pair granular hertz/material + mindlin + tsuji,
fix wall/gran with wiggle, fix nve/sphere, gravity; ONE run command) runs 200 steps of dt = 4e-7 s
and dumps every step at %.17g, and the set-up call (step 0) on its own; the JSON keeps the set-up
call and steps 1, 10 and 200:
velocities, spins and forces per sphere in id order, and what the start holds (contacts, and the
contacts whose dashpot force is above the Coulomb limit at set-up, where LAMMPS gives F_t = 0).
About 2 s on one core. Needs numpy, scipy and a serial `lmp` with the GRANULAR package.
"""
from __future__ import annotations

import argparse
import json
import math
import os
import sys
import tempfile

import importlib.util

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(os.path.dirname(HERE))


def _load_scene_module(name):
    """benchmarks/lammps_scene/<name>.py, loaded from its file (no sys.path edit)."""
    path = os.path.join(ROOT, "benchmarks", "lammps_scene", name + ".py")
    spec = importlib.util.spec_from_file_location("lammps_scene_" + name, path)
    module = importlib.util.module_from_spec(spec)
    sys.modules[spec.name] = module  # its dataclasses look their module up there
    spec.loader.exec_module(module)
    return module


_load_scene_module("interpreter_check")  # first: numpy, or the interpreter to use
common = _load_scene_module("common")
import numpy as np  # noqa: E402 (after the interpreter check)

DATA = os.path.join(ROOT, "tests", "data", "lammps_dense_start.data")
OUT = os.path.join(ROOT, "tests", "data", "lammps_dense_start.json")
KEPT = (0, 1, 10, 200)  # 0: the set-up call
COLUMNS = "id type radius x y z vx vy vz fx fy fz omegax omegay omegaz"


def scene() -> common.Scene:
    return common.Scene(L=0.02, phi_large=0.55, phi_small=0.7, dt=4e-7)


def frame_at(dump: str, step: int):
    for fr in common.read_dump(dump):
        if fr[0] == step:
            return fr
    raise ValueError(f"{dump}: no frame at step {step}")


def write_data(dump: str, step: int, sc: common.Scene, dt_run: float) -> dict:
    """The data file from frame `step` of a vibrated_mixture dump written with time step dt_run."""
    t = step * dt_run
    return common.dump_to_data(frame_at(dump, step), sc, DATA, z_shift=-sc.A * math.sin(sc.omega * t),
                               keep_wall_overlaps=True)


def start_contacts(c: dict, sc: common.Scene) -> dict:
    """Contacts of the data file's state (walls at 0 and H), and those whose set-up dashpot
    force eta v_t exceeds mu |F_n| (the lammps-2021 formulas of docs/lammps-reference.md)."""
    from scipy.spatial import cKDTree

    pos = np.column_stack([c["x"], c["y"], c["z"]])
    v = np.column_stack([c["vx"], c["vy"], c["vz"]])
    r = c["radius"]
    m = sc.rho * 4.0 / 3.0 * math.pi * r ** 3
    poly = tsuji_polynomial(sc.e)
    nu, E = sc.nu, sc.E
    kn_pair, kn_wall = 2 * E / (3 * (1 - nu * nu)), (4.0 / 3.0) * E / (2 * (1 - nu))
    tree = cKDTree(pos, boxsize=[sc.L, sc.L, 1.0])
    pairs = tree.query_pairs(2 * r.max(), output_type="ndarray")
    d = pos[pairs[:, 0]] - pos[pairs[:, 1]]
    d[:, :2] -= sc.L * np.round(d[:, :2] / sc.L)
    dist = np.linalg.norm(d, axis=1)
    touch = dist < r[pairs[:, 0]] + r[pairs[:, 1]]
    i, j, d, dist = pairs[touch, 0], pairs[touch, 1], d[touch], dist[touch]
    n = d / dist[:, None]
    delta = r[i] + r[j] - dist
    reff, meff = r[i] * r[j] / (r[i] + r[j]), m[i] * m[j] / (m[i] + m[j])
    vr = v[i] - v[j]
    vn = np.einsum("ij,ij->i", vr, n)
    vt = np.linalg.norm(vr - vn[:, None] * n, axis=1)
    pair_above = above_cap(kn_pair, delta, reff, meff, vn, vt, poly, sc.mu)
    walls_above, wall_count = 0, 0
    for side, zw in ((+1, 0.0), (-1, sc.H)):
        dw = r - side * (pos[:, 2] - zw)
        k = dw > 0
        wall_count += int(k.sum())
        vn_w = side * v[k, 2]
        vt_w = np.hypot(v[k, 0], v[k, 1])
        walls_above += int(above_cap(kn_wall, dw[k], r[k], m[k], vn_w, vt_w, poly, sc.mu).sum())
    in_contact = np.zeros(len(r), bool)
    in_contact[i] = in_contact[j] = True
    in_contact |= (pos[:, 2] < r) | (pos[:, 2] > sc.H - r)
    return {"pair_contacts": int(len(i)), "wall_contacts": wall_count, "spheres_in_contact": int(in_contact.sum()),
            "pairs_above_coulomb_at_setup": int(pair_above.sum()), "walls_above_coulomb_at_setup": walls_above}


def tsuji_polynomial(e: float) -> float:
    """Tsuji's polynomial (Marshall 2009; paper eq. 10), alpha of lammps-2021 (no sqrt 2)."""
    return (1.2728 - 4.2783 * e + 11.087 * e ** 2 - 22.348 * e ** 3 + 27.467 * e ** 4 - 18.022 * e ** 5
            + 4.8218 * e ** 6)


def above_cap(kn, delta, reff, meff, vn, vt, alpha, mu):
    a = np.sqrt(reff * delta)
    eta = alpha * np.sqrt(meff * kn * a)
    fn = kn * a * delta - eta * vn
    return eta * vt > mu * np.abs(fn)


def run_lammps(sc: common.Scene, work: str) -> dict:
    dump, log = os.path.join(work, "dense.dump"), os.path.join(work, "log.lammps")
    setup = os.path.join(work, "setup.dump")
    cmd = common.lmp_cmd(sc, DATA, KEPT[-1], log, dump=dump, dfirst=1, devery=1, thermo=KEPT[-1])
    cmd += ["-var", "dumpcols", COLUMNS, "-var", "dumpfloat", "%.17g", "-var", "setupdump", "1", "-var", "setupfile", setup]
    common.run_lmp(cmd, log)
    frames = {}
    for step, c, _ in list(common.read_dump(setup)) + list(common.read_dump(dump)):
        if step in KEPT:
            frames[str(step)] = {name: np.column_stack([c[prefix + a] for a in "xyz"]).tolist()
                                 for name, prefix in (("v", "v"), ("omega", "omega"), ("f", "f"))}
    return frames


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--from-dump", help="vibrated_mixture dump to take the state from (rewrites the data file)")
    ap.add_argument("--step", type=int, help="with --from-dump: the frame's step")
    ap.add_argument("--dump-dt", type=float, default=3e-7, help="with --from-dump: the run's time step [s]")
    a = ap.parse_args()
    sc = scene()
    if a.from_dump:
        if a.step is None:
            raise ValueError("--from-dump needs --step")
        print(write_data(a.from_dump, a.step, sc, a.dump_dt))
    with tempfile.TemporaryDirectory() as work:
        frames = run_lammps(sc, work)
    ids, cols = read_data_atoms(DATA)
    if list(ids) != sorted(ids) or ids[0] != 1 or ids[-1] != len(ids):
        raise ValueError(f"{DATA}: atom ids must be 1..N in order")
    out = {
        "description": "dense state with contacts at t = 0; LAMMPS set-up call (0) and steps 1, 10, 200",
        "lammps": common.lammps_version(), "data": os.path.basename(DATA),
        "scene": {"L": sc.L, "H": sc.H, "E": sc.E, "e": sc.e, "nu": sc.nu, "mu": sc.mu, "rho": sc.rho, "A": sc.A,
                  "omega": sc.omega, "g": sc.g, "dt": sc.dt, "skin": sc.skin},
        "start": start_contacts(cols, sc),
        "steps": list(KEPT), "frames": frames,
    }
    with open(OUT, "w") as f:
        json.dump(out, f, separators=(",", ":"))
        f.write("\n")
    print(f"wrote {OUT}: {len(ids)} spheres, start {out['start']}")


def read_data_atoms(path: str):
    """ids and columns (x y z vx vy vz radius) of an atom_style sphere data file."""
    atoms, vel, section = {}, {}, None
    for line in open(path):
        s = line.split("#")[0].strip()
        if s in ("Atoms", "Velocities"):
            section = s
            continue
        if not s or section is None:
            continue
        w = s.split()
        if section == "Atoms" and len(w) >= 7:
            atoms[int(w[0])] = (0.5 * float(w[2]), float(w[4]), float(w[5]), float(w[6]))
        elif section == "Velocities" and len(w) >= 4:
            vel[int(w[0])] = tuple(map(float, w[1:4]))
    ids = sorted(atoms)
    a = np.array([atoms[i] for i in ids])
    v = np.array([vel[i] for i in ids])
    return ids, {"radius": a[:, 0], "x": a[:, 1], "y": a[:, 2], "z": a[:, 3], "vx": v[:, 0], "vy": v[:, 1], "vz": v[:, 2]}


if __name__ == "__main__":
    main()
