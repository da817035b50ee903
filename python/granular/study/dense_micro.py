"""dense-micro RUNS_DIR --out DIR: how the spheres of a dense state sit and touch in LAMMPS and in
granular, beyond the order: heights above the lower wall, wall contacts, overlaps, small-small
contacts and the flatness of vz, per species, over the runs whose dumps are on disk.

    PYTHONPATH=build/python /usr/bin/python3 -m granular.study dense-micro runs/dense --out OUT

RUNS_DIR is the layout of `granular.study dense` (<state>/r<k>/<code>/, benchmarks/lammps_scene/
banked_state.py --out); only finished runs are read. Every code runs there with LAMMPS's wiggle,
so the lower wall sits at z_lo(t) = A (1 - cos Omega t) and the upper one at z_lo(t) + H (A,
Omega, H from the run's config.json: granular_<code>/ or, for LAMMPS, the bank's).

Per frame (t = step dt):
  height_<sp>      mean of z - z_lo(t) over species sp (large, small) [m]
  wall_lo_<sp>     fraction of sp touching the lower wall, z - z_lo <= R
  wall_hi_<sp>     fraction of sp touching the upper wall, z_lo + H - z <= R
  flatness_vz_<sp> <(vz - <vz>)^4> / <(vz - <vz>)^2>^2 over sp (3 for a Gaussian)
  ss_contacts      small-small contacts per small sphere, 2 n_ss / N_s
  overlap_<kind>   mean overlap R_i + R_j - |r_ij| of the pair contacts of kind ll, ls, ss [m]
                   (contacts as in `dense`: observables.contacts)

Per run: the mean over the frames with t >= --settle (default 1 s). Per state and observable:
each code's mean over its runs with the standard error of their scatter (K - 1 degrees of
freedom), "granular" pooling the step and skip engines' runs as `dense` does; the gap LAMMPS -
granular with the errors in quadrature, Welch-Satterthwaite degrees of freedom and Student's
two-sided p; and the gaps of the states pooled with inverse-variance weights (dense.pooled_gap_rows).
These are run means of frames 0.1 s apart: the frames strobe the drive at the same phases in
every code, so the heights and wall contacts are those phases' and compare like with like.

Outputs in --out: micro_runs.csv (per run and observable), micro_summary.csv (kind "code", "gap",
"pooled"), micro_summary.md (one table of LAMMPS - granular: each state and pooled).
"""
import math
import os
import sys

import numpy as np
import pandas as pd

from . import dense
from .observables import contacts
from .stats import exact_mean, standard_error

SPECIES = dense.SPECIES
KINDS = (("ll", 2), ("ls", 3), ("ss", 4))  # pair kind: sum of the two types
OBSERVABLES = ([f"{q}_{sp}" for q in ("height", "wall_lo", "wall_hi", "flatness_vz") for sp, _ in SPECIES]
               + ["ss_contacts"] + [f"overlap_{k}" for k, _ in KINDS])
# the markdown table's unit and scale of each kind of observable (the CSVs are in SI)
UNITS = {"height": ("um", 1e6), "wall_lo": ("1e-3", 1e3), "wall_hi": ("1e-3", 1e3), "flatness_vz": ("", 1.0),
         "ss_contacts": ("", 1.0), "overlap": ("nm", 1e9)}


def unit(key):
    """(label, scale) of an observable in the markdown table."""
    kind = "ss_contacts" if key == "ss_contacts" else key.rsplit("_", 1)[0]
    label, scale = UNITS[kind]
    return (f"{key} [{label}]" if label else key), scale


def wall_config(run):
    """(A, Omega, H) of a run: its own config.json (granular) or the bank's (LAMMPS)."""
    c = dense.run_config_json(run["folder"], run["code"], "the wall")
    return float(c["amplitude"]), float(c["omega"]), float(c["H"])


def frame_micro(columns, box, t, amplitude, omega, height):
    """The observables of one frame (module docstring)."""
    types = columns["type"].astype(int)
    r, z, vz = columns["radius"], columns["z"], columns["vz"]
    z_lo = amplitude * (1.0 - math.cos(omega * t))
    out = {}
    for name, ty in SPECIES:
        s = types == ty
        if not s.any():
            for q in ("height", "wall_lo", "wall_hi", "flatness_vz"):
                out[f"{q}_{name}"] = math.nan
            continue
        out[f"height_{name}"] = float(np.mean(z[s] - z_lo))
        out[f"wall_lo_{name}"] = float(np.mean(z[s] - z_lo <= r[s]))
        out[f"wall_hi_{name}"] = float(np.mean(z_lo + height - z[s] <= r[s]))
        dv = vz[s] - vz[s].mean()
        m2 = np.mean(dv * dv)
        out[f"flatness_vz_{name}"] = float(np.mean(dv ** 4) / m2 ** 2) if m2 > 0 else math.nan
    (xlo, _), (ylo, _) = box[0], box[1]
    sides = dense.box_sides(box)
    pairs, distance = contacts(columns["x"] - xlo, columns["y"] - ylo, z, r, sides)
    i, j = pairs[:, 0], pairs[:, 1]
    overlap = r[i] + r[j] - distance
    kind = types[i] + types[j]
    n_small = int(np.count_nonzero(types == 2))
    out["ss_contacts"] = 2.0 * np.count_nonzero(kind == 4) / n_small if n_small else math.nan
    for name, k in KINDS:
        sel = kind == k
        out[f"overlap_{name}"] = float(overlap[sel].mean()) if sel.any() else math.nan
    return out


def run_means(run, settle):
    """{observable: mean over the run's frames with t >= settle} (NaN frames left out)."""
    amplitude, omega, height = wall_config(run)
    rows = []
    for step, columns, box in dense.read_frames(run["dump"]):
        t = step * run["dt"]
        if t >= settle - 1e-9:
            rows.append(frame_micro(columns, box, t, amplitude, omega, height))
    if not rows:
        raise ValueError(f"{run['dump']}: no frame at t >= {settle:g} s")
    table = pd.DataFrame(rows)
    return {key: float(table[key].mean()) for key in OBSERVABLES}, len(table)


def code_value(values):
    """(mean, err, dof) of K run means: the scatter's standard error, K - 1 degrees of freedom."""
    values = [v for v in values if math.isfinite(v)]
    k = len(values)
    return (exact_mean(values) if k else math.nan, standard_error(values) if k >= 2 else math.nan, k - 1)


def summarise(runs_table):
    """kind 'code' rows (lammps, granular), 'gap' rows (lammps-granular) per state and
    observable, and the 'pooled' gaps over states."""
    rows, gaps = [], []
    for (state, key), g in runs_table.groupby(["state", "observable"], sort=True):
        by = {"lammps": g[g["code"] == "lammps"]["value"],
              "granular": g[g["code"].isin(dense.GRANULAR[1])]["value"]}
        values = {}
        for name, v in by.items():
            mean, err, dof = code_value(v)
            values[name] = (mean, err, dof)
            rows.append({"state": state, "kind": "code", "name": name, "observable": key, "value": mean,
                         "err": err, "dof": dof, "realisations": int(v.notna().sum())})
        (ma, ea, da), (mb, eb, db) = values["lammps"], values["granular"]
        err = math.hypot(ea, eb)
        if not (math.isfinite(err) and err > 0):
            continue
        dof = dense.welch_dof(ea, da, eb, db)
        z = (ma - mb) / err
        p = dense.two_sided_p(z, dof)
        gaps.append({"state": state, "kind": "gap", "name": "lammps-granular", "observable": key, "value": ma - mb,
                     "err": err, "z": z, "dof": dof, "p": p,
                     "agree_95": bool(p >= 0.05) if math.isfinite(p) else None})
    return pd.DataFrame(rows + gaps + dense.pooled_gap_rows(gaps))


def markdown(summary):
    """One table: granular's level, and LAMMPS - granular for each state and pooled, as value +- err
    (z, p), in the units of UNITS."""
    gaps = summary[summary["kind"].isin(["gap", "pooled"])]
    states = [s for s in dict.fromkeys(gaps["state"]) if s != "pooled"] + (["pooled"] if (gaps["state"] == "pooled").any() else [])
    lines = ["| observable | granular's level (mean of the states) | " + " | ".join(states) + " |",
             "|---|---|" + "---|" * len(states)]
    levels = summary[(summary["kind"] == "code") & (summary["name"] == "granular")].groupby("observable")["value"].mean()
    for key in OBSERVABLES:
        label, scale = unit(key)
        cells = [f"{levels.get(key, math.nan) * scale:.4g}"]
        for state in states:
            r = gaps[(gaps["state"] == state) & (gaps["observable"] == key)]
            if r.empty:
                cells.append("")
                continue
            r = r.iloc[0]
            cells.append(f"{dense.format_pm(r['value'], r['err'], scale=scale, signed=True)} (z {r['z']:+.1f}, p {r['p']:.2g})")
        lines.append(f"| {label} | " + " | ".join(cells) + " |")
    return "\n".join(lines) + "\n"


def analyse(root, settle=1.0, log=None):
    """(runs table, summary) of the finished runs under root."""
    runs = dense.find_runs(root)
    rows = []
    for run in runs:
        means, frames = run_means(run, settle)
        if log:
            print(f"{run['folder']}: {frames} frames from t = {settle:g} s", file=log)
        rows += [{"state": run["state"], "code": run["code"], "realisation": run["realisation"], "observable": key,
                  "value": value, "frames": frames, "settle": settle} for key, value in means.items()]
    runs_table = pd.DataFrame(rows)
    missing = sorted(set(runs_table["state"]) - set(runs_table[runs_table["code"] == "lammps"]["state"]))
    if log and missing:
        print(f"no LAMMPS run on disk for {', '.join(missing)}: no gap there", file=log)
    return runs_table, summarise(runs_table)


def add_arguments(p):
    from .options import nonnegative_float

    p.add_argument("runs", help="folder of <state>/r<k>/<code>/ runs (banked_state.py --out), as for `dense`")
    p.add_argument("--out", required=True, help="folder for micro_runs.csv, micro_summary.csv and micro_summary.md")
    p.add_argument("--settle", type=nonnegative_float, default=1.0, help="frames before this time are dropped [s] (default 1)")


def run(args):
    try:
        runs_table, summary = analyse(args.runs, args.settle, log=sys.stderr)
    except ValueError as err:
        print(f"granular.study dense-micro: {err}", file=sys.stderr)
        return 2
    os.makedirs(args.out, exist_ok=True)
    runs_table.to_csv(os.path.join(args.out, "micro_runs.csv"), index=False, float_format="%.9g")
    summary.to_csv(os.path.join(args.out, "micro_summary.csv"), index=False, float_format="%.6g")
    text = markdown(summary)
    with open(os.path.join(args.out, "micro_summary.md"), "w") as f:
        f.write(text)
    print(text)
    return 0
