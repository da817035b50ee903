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
      [--dump-every 1250] [--sphere K --delta D] [--vm PATH] [--starts N]

With --starts N the same comparison starts from N states instead of RUN's data file: frames of
RUN/lammps.dump (a LAMMPS run of the dense-state study, frames every 0.1 s), evenly spaced after
its first, each written as a data file (its wall displacement taken out). Per start, the first
times of each level go to DIR/starts.csv; DIR/starts_summary.csv has, per pair and level, their
mean over the starts and its standard error, and the mean difference from LAMMPS vs LAMMPS+d of
the same start with its standard error (zero when a pair parts as fast as a code from itself).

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
    common.run_vm(vm, common.vm_from_data_args(sc, data, folder, nsteps, every, code), log)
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


def compare(data: str, moved: str, sc: common.Scene, nsteps: int, every: int, vm: str, work: str) -> pd.DataFrame:
    """Every code from data and from moved; the distances of PAIRS per frame."""
    dumps = {name: run(name, moved if name.endswith("+d") else data, sc, nsteps, every, vm, work)
             for name in ("lammps", "lammps+d", "step", "step+d", "skip", "skip+d")}
    return table(dumps, sc)


def start_states(dump: str, sc: common.Scene, n: int, work: str) -> list[str]:
    """n data files from frames of a LAMMPS run's dump, evenly spaced after its first frame: z
    moved by -A (1 - cos Omega t), so that the wall that LAMMPS's wiggle had displaced sits at 0
    again as a new run's wiggle starts; spins and histories zero, as in any data file."""
    frames = list(common.read_dump(dump))[1:]
    if len(frames) < n:
        raise ValueError(f"{dump}: {len(frames)} frames after the first; --starts {n} needs as many")
    picks = [frames[round(k * (len(frames) - 1) / max(n - 1, 1))] for k in range(n)]
    out = []
    for k, (step, c, box) in enumerate(picks):
        t = step * sc.dt
        path = os.path.join(work, f"start_{k:02d}.data")
        common.dump_to_data((step, c, box), sc, path, z_shift=-sc.A * (1 - np.cos(sc.omega * t)), keep_wall_overlaps=True)
        out.append(path)
    return out


def starts_summary(c: pd.DataFrame) -> pd.DataFrame:
    """Per pair and level over the starts: the mean first time, its standard error, and the mean
    and standard error of its difference from LAMMPS vs LAMMPS+d in the same start (the
    reference: how fast a code parts from itself)."""
    rows = []
    ref = c[c["pair"] == "lammps vs lammps+d"].set_index("start")
    for pair, g in c.groupby("pair", sort=False):
        g = g.set_index("start")
        for level in LEVELS:
            col = f"t_rms_dv_{level:g}"
            x, d = g[col].dropna(), (g[col] - ref[col]).dropna()
            rows.append({"pair": pair, "level_m_per_s": level, "starts": len(x), "mean_s": x.mean(),
                         "err_s": x.std(ddof=1) / np.sqrt(len(x)) if len(x) > 1 else np.nan,
                         "minus_lammps_self_s": d.mean(),
                         "minus_lammps_self_err_s": d.std(ddof=1) / np.sqrt(len(d)) if len(d) > 1 else np.nan})
    return pd.DataFrame(rows)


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
    ap.add_argument("--starts", type=int, default=0,
                    help="N > 0: instead of RUN's data file, N start states from the frames of RUN/lammps.dump "
                         "(a LAMMPS run of the dense-state study), each compared over --t-run")
    a = ap.parse_args()
    datas = sorted(f for f in os.listdir(a.run) if f.startswith("state_r") and f.endswith(".data")) \
        if os.path.isdir(a.run) else []
    if len(datas) != 1:
        print(f"divergence: {a.run} must hold one state_r<k>.data (found {len(datas)})", file=sys.stderr)
        return 2
    if not (a.t_run > 0 and a.dump_every > 0 and a.delta != 0 and a.starts >= 0):
        print(f"divergence: --t-run {a.t_run} and --dump-every {a.dump_every} must be > 0, --delta {a.delta} "
              f"not 0, --starts {a.starts} >= 0", file=sys.stderr)
        return 2
    if a.starts:
        return many_starts(a)
    sc = scene_of(json.load(open(os.path.join(a.run, "bank", "config.json"))))
    os.makedirs(a.out, exist_ok=True)
    data = os.path.join(a.run, datas[0])
    moved = common.moved_data(data, os.path.join(a.out, "moved.data"), a.sphere, a.delta)
    t = compare(data, moved, sc, round(a.t_run / sc.dt), a.dump_every, a.vm, a.out)
    t.to_csv(os.path.join(a.out, "divergence.csv"), index=False, float_format="%.6g")
    figure(t, os.path.join(a.out, "divergence.png"),
           "every sphere moved by one ulp in x" if a.sphere is None else f"sphere {a.sphere} moved by {a.delta:g} m")
    c = crossings(t)
    c.to_csv(os.path.join(a.out, "crossings.csv"), index=False, float_format="%.6g")
    print(c.to_string(index=False))
    return 0


def many_starts(a) -> int:
    """--starts N: the comparison from N states of a LAMMPS run; starts.csv and starts_summary.csv."""
    dump = os.path.join(a.run, "lammps.dump")
    if not os.path.exists(dump):
        print(f"divergence: --starts needs {dump} (a LAMMPS run of banked_state.py)", file=sys.stderr)
        return 2
    sc = scene_of(json.load(open(os.path.join(a.run, "bank", "config.json"))))
    os.makedirs(a.out, exist_ok=True)
    rows = []
    for k, data in enumerate(start_states(dump, sc, a.starts, a.out)):
        work = os.path.join(a.out, f"start_{k:02d}")
        moved = common.moved_data(data, os.path.join(a.out, f"start_{k:02d}_moved.data"), a.sphere, a.delta)
        c = crossings(compare(data, moved, sc, round(a.t_run / sc.dt), a.dump_every, a.vm, work))
        c.insert(0, "start", k)
        rows.append(c)
        at = c.set_index("pair")["t_rms_dv_1e-06"]
        print(f"start {k}: LAMMPS vs step {at['lammps vs step']:.4g} s, LAMMPS vs LAMMPS+d {at['lammps vs lammps+d']:.4g} s "
              f"(rms dv 1e-6 m/s)", flush=True)
    c = pd.concat(rows, ignore_index=True)
    c.to_csv(os.path.join(a.out, "starts.csv"), index=False, float_format="%.6g")
    summary = starts_summary(c)
    summary.to_csv(os.path.join(a.out, "starts_summary.csv"), index=False, float_format="%.6g")
    print(summary.to_string(index=False))
    return 0


if __name__ == "__main__":
    sys.exit(main())
