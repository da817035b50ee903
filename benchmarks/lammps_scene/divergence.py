#!/usr/bin/python3
"""How fast LAMMPS and granular's two engines part from the same dense state, against how fast
one code parts from itself when a sphere is moved by a tiny delta.

The many-body test (tests/lammps/dense_start.test.cpp) shows the codes equal to round-off for
200 steps. A dense granular bed is chaotic, so differences of round-off size grow, and after a
while the codes' trajectories are unrelated; what is left to compare is then statistics (the
dense-state study, `granular.study dense`). This script asks whether anything beyond round-off
separates the codes in between: if the codes differ only by round-off, the distance between
LAMMPS and granular grows as the distance between one code and itself, started a round-off
apart, does (the same Lyapunov growth from the same floor). A difference in the model (a rule
for opening or re-closing contacts, a wall history, a history rotation) would instead put the
codes apart sooner, at the first such event.

Runs, each from the same data file of a banked_state.py run folder (RUN/state_r<k>.data, the
scene from RUN/bank/config.json), for --t-run simulated seconds with a frame every --dump-every
steps:
  lammps, step, skip                   the data file as it is
  lammps+d, step+d, skip+d             every sphere's x moved by one unit in the last place
                                       (about 3e-18 m; --sphere K --delta D: sphere id K
                                       alone, by D metres)
Per frame and pair of runs (a, b): rms and max over the spheres of |x_a - x_b| (minimum image in
x and y) and of |v_a - v_b|. granular's dumps hold 9 significant digits (about 1e-11 m in
position and 5e-10 m/s in velocity is their floor); LAMMPS's are written at %.17g.

  /usr/bin/python3 benchmarks/lammps_scene/divergence.py RUN --out DIR [--t-run 0.1]
      [--dump-every 1250] [--sphere K --delta D] [--vm PATH]

Writes DIR/divergence.csv (t, pair, rms_dx, max_dx, rms_dv, max_dv), DIR/crossings.csv (per pair,
the first time rms |v_a - v_b| reaches 1e-8, 1e-6 and 1e-4 m/s) and DIR/divergence.png.
About 2 CPU minutes for 0.1 s of a 2423-sphere state (LAMMPS ~40 ns per particle-step).
"""
from __future__ import annotations

import argparse
import json
import os
import sys

import interpreter_check  # noqa: F401 (first: numpy, or the interpreter to use)
import common  # noqa: E402
import numpy as np  # noqa: E402
import pandas as pd  # noqa: E402

from banked_state import scene_of  # noqa: E402

PAIRS = (("lammps", "lammps+d"), ("step", "step+d"), ("skip", "skip+d"),
         ("lammps", "step"), ("lammps", "skip"), ("step", "skip"))


def run(name: str, data: str, sc: common.Scene, nsteps: int, every: int, vm: str, work: str) -> str:
    """One code from a data file; returns its dump."""
    code = name.split("+")[0]
    folder = os.path.join(work, name)
    os.makedirs(folder, exist_ok=True)
    log = os.path.join(folder, "run.log")
    if code == "lammps":
        dump = os.path.join(folder, "lammps.dump")
        common.run_lmp(common.lmp_cmd(sc, data, nsteps, log, dump=dump, dfirst=every, devery=every, thermo=nsteps)
                       + ["-var", "dumpfloat", "%.17g"], log)
        return dump
    common.run_vm(vm, ["--init-from", data, "--out", folder, "--overwrite", "--t-end", repr(nsteps * sc.dt),
                       "--t-sample", "0", "--sample-every", str(every), "--dump-every", str(every),
                       "--checkpoint-every", str(10 * nsteps), "--free-flight", code, "--threads", "1"]
                  + sc.vm_args(), log)
    return os.path.join(folder, "dump.lammpstrj")


def distances(a: dict, b: dict, L: float) -> dict:
    """rms and max over spheres of |x_a - x_b| (minimum image in x, y) and |v_a - v_b|."""
    d = np.column_stack([a[k] - b[k] for k in ("x", "y", "z")])
    d[:, :2] -= L * np.round(d[:, :2] / L)
    dv = np.column_stack([a[k] - b[k] for k in ("vx", "vy", "vz")])
    nx, nv = np.linalg.norm(d, axis=1), np.linalg.norm(dv, axis=1)
    return {"rms_dx": float(np.sqrt(np.mean(nx ** 2))), "max_dx": float(nx.max()),
            "rms_dv": float(np.sqrt(np.mean(nv ** 2))), "max_dv": float(nv.max())}


def table(dumps: dict, sc: common.Scene) -> pd.DataFrame:
    frames = {name: {step: c for step, c, _ in common.read_dump(path)} for name, path in dumps.items()}
    rows = []
    for a, b in PAIRS:
        for step in sorted(set(frames[a]) & set(frames[b])):
            fa, fb = frames[a][step], frames[b][step]
            if not np.array_equal(fa["id"], fb["id"]):
                raise ValueError(f"{a} and {b} hold other spheres at step {step}")
            rows.append({"t": step * sc.dt, "step": step, "pair": f"{a} vs {b}", **distances(fa, fb, sc.L)})
    return pd.DataFrame(rows)


LEVELS = (1e-8, 1e-6, 1e-4)  # m/s


def crossings(t: pd.DataFrame) -> pd.DataFrame:
    """Per pair, the first time [s] at which rms |v_a - v_b| reaches each of LEVELS (NaN: not
    within the run): the earlier a pair gets there, the sooner its runs parted."""
    rows = []
    for pair, g in t.groupby("pair", sort=False):
        row = {"pair": pair}
        for level in LEVELS:
            hit = g[g["rms_dv"] >= level]
            row[f"t_rms_dv_{level:g}"] = float(hit["t"].iloc[0]) if len(hit) else float("nan")
        rows.append(row)
    return pd.DataFrame(rows)


def figure(t: pd.DataFrame, path: str, what: str) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(1, 2, figsize=(11, 4.2))
    for pair, g in t.groupby("pair", sort=False):
        style = "--" if "+d" in pair else "-"
        axes[0].semilogy(g["t"] * 1e3, g["rms_dx"], style, label=pair)
        axes[1].semilogy(g["t"] * 1e3, g["rms_dv"], style, label=pair)
    axes[0].set_ylabel("rms |x_a - x_b| [m]")
    axes[1].set_ylabel("rms |v_a - v_b| [m/s]")
    for ax in axes:
        ax.set_xlabel("t [ms]")
        ax.grid(True, which="major", alpha=0.3)
    axes[0].legend(fontsize=8, title=f"+d: {what}", title_fontsize=8)
    fig.tight_layout()
    fig.savefig(path, dpi=120)


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("run", help="a banked_state.py run folder (holds state_r<k>.data and bank/config.json)")
    ap.add_argument("--out", required=True, help="work folder (created)")
    ap.add_argument("--t-run", type=float, default=0.1, help="simulated time of each run [s] (default 0.1)")
    ap.add_argument("--dump-every", type=int, default=1250, help="steps between frames (default 1250)")
    ap.add_argument("--sphere", type=int, default=None,
                    help="move this sphere alone, by --delta (default: every sphere by one ulp)")
    ap.add_argument("--delta", type=float, default=1e-15, help="with --sphere: its move along x [m] (default 1e-15)")
    ap.add_argument("--vm", default=common.DEFAULT_VM, help="vibrated_mixture binary")
    a = ap.parse_args()
    datas = sorted(f for f in os.listdir(a.run) if f.startswith("state_r") and f.endswith(".data")) \
        if os.path.isdir(a.run) else []
    if len(datas) != 1:
        print(f"divergence: {a.run} must hold one state_r<k>.data (found {len(datas)})", file=sys.stderr)
        return 2
    if not (a.t_run > 0 and a.dump_every > 0 and a.delta != 0):
        print(f"divergence: --t-run {a.t_run} and --dump-every {a.dump_every} must be > 0, --delta {a.delta} "
              f"not 0", file=sys.stderr)
        return 2
    sc = scene_of(json.load(open(os.path.join(a.run, "bank", "config.json"))))
    os.makedirs(a.out, exist_ok=True)
    data = os.path.join(a.run, datas[0])
    moved = common.moved_data(data, os.path.join(a.out, "moved.data"), a.sphere, a.delta)
    nsteps = round(a.t_run / sc.dt)
    dumps = {}
    for name in ("lammps", "lammps+d", "step", "step+d", "skip", "skip+d"):
        dumps[name] = run(name, moved if name.endswith("+d") else data, sc, nsteps, a.dump_every, a.vm, a.out)
        print(f"{name}: done", flush=True)
    t = table(dumps, sc)
    t.to_csv(os.path.join(a.out, "divergence.csv"), index=False, float_format="%.6g")
    figure(t, os.path.join(a.out, "divergence.png"),
           "every sphere moved by one ulp in x" if a.sphere is None else f"sphere {a.sphere} moved by {a.delta:g} m")
    c = crossings(t)
    c.to_csv(os.path.join(a.out, "crossings.csv"), index=False, float_format="%.6g")
    print(c.to_string(index=False))
    return 0


if __name__ == "__main__":
    sys.exit(main())
