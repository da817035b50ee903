"""formation RUNS_DIR --out DIR: how hexagonal order forms from one disordered start in LAMMPS and
in granular's two engines (docs/lammps-crosscheck.md, "The formation of order").

    PYTHONPATH=build/python /usr/bin/python3 -m granular.study formation runs/formation --out OUT \
        [--window 5] [--from 30 --to 60]

RUNS_DIR holds <state>/r<k>/<code>/ as benchmarks/lammps_scene/dense_lane.sh leaves them with
FROM_RUN set: every code's realisation k starts from the same data file (realisation k > 0 with
sphere id k moved by 1e-9 m), so that the realisations of a code are independent draws of its
dynamics after a few milliseconds (benchmarks/lammps_scene/divergence.py) from one start.

Per frame (every frame of the dump): Psi6 of the large spheres (type 1) on xy with Voronoi
neighbours, the 95th percentile of its patch null (granular.Hexatic: the frame's own psi6_j with
one random phase per patch of a 4 x 4 grid, 64 draws; docs/analysis.md), local Psi6 and the
large-large contacts per large sphere (as granular.study dense).

Per run and window [k W, (k + 1) W) of --window W seconds: the means of its frames
(formation_windows.csv). Per code and window: the mean over the realisations and its standard
error (formation_codes.csv; "granular" pools the two engines, as granular.study dense does).

Over the span [--from, --to] (default: the second half of the shortest run), per run: the means of
its frames, the fraction of its windows whose Psi6 exceeds their null, the first window that does,
and the S(k) peak of the large spheres over the span's frames (the largest S off k = 0, k in units
of 1 / d_l up to --k-max, as structure_analysis reports it). Per code: the mean over realisations
and its standard error; per pair (LAMMPS against each engine and against granular): the gap, its
error sqrt(err_a^2 + err_b^2), Welch's degrees of freedom and the two-sided p of Student's t
(formation_span.csv, summary.md).

Figures: formation_psi6.png (Psi6 against time per code, band one standard error, dashed the
mean null) and formation_sk.png (the S(k) map over the span of each code's first realisation).
"""
import math
import os
import sys

import numpy as np
import pandas as pd

from . import dense
from .stats import standard_error

OBSERVABLES = ("psi6", "psi6_null_p95", "psi6_local", "ll_contacts")
SPAN_KEYS = ("psi6", "psi6_local", "ll_contacts", "above_null", "first_above_null", "S_max")
PAIRS = (("lammps", "skip"), ("lammps", "step"), ("lammps", "granular"), ("step", "skip"))


def large_xy(columns, box):
    """The large spheres' xy in [0, Lx) x [0, Ly), and the box's sides."""
    large = columns["type"].astype(int) == 1
    (xlo, _), (ylo, _) = box[0], box[1]
    lx, ly = dense.box_sides(box)
    return np.column_stack([np.mod(columns["x"][large] - xlo, lx), np.mod(columns["y"][large] - ylo, ly)]), (lx, ly)


def run_frames(run, frames):
    """Per frame of one run: t and the OBSERVABLES."""
    import granular

    hexatic = granular.Hexatic()
    rows = []
    for step, columns, box in frames:
        xy, sides = large_xy(columns, box)
        hexatic.compute(box=sides, points=xy)
        rows.append({"state": run["state"], "code": run["code"], "realisation": run["realisation"], "t": step * run["dt"],
                     "psi6": float(hexatic.order), "psi6_null_p95": float(hexatic.null.p95),
                     "psi6_local": float(hexatic.local_order), **dense.contact_numbers(columns, box)})
    return pd.DataFrame(rows)


def sk_over(frames, t_from, t_to, dt, d_large, k_max):
    """The S(k) map (kx, ky, S) of the large spheres over the frames in [t_from, t_to], and its peak."""
    import granular

    sk = granular.StructureFactor(k_max=k_max, diameter=d_large)
    n = 0
    for step, columns, box in frames:
        if t_from <= step * dt <= t_to:
            xy, sides = large_xy(columns, box)
            sk.compute(box=sides, points=xy, reset=n == 0)
            n += 1
    if n == 0:
        return None, math.nan
    kx, ky, s = np.asarray(sk.kx), np.asarray(sk.ky), np.array(sk.S, dtype=float)
    s[np.searchsorted(kx, 0.0), np.searchsorted(ky, 0.0)] = np.nan  # S(0) = N
    return (kx, ky, s), float(np.nanmax(s))


def window_table(table, width):
    """Per run and window [k W, (k + 1) W): the frame means (windows holding a frame only)."""
    t = table.assign(t0=np.floor(table["t"] / width + 1e-9) * width)
    keys = ["state", "code", "realisation", "t0"]
    out = t.groupby(keys, sort=True)[list(OBSERVABLES)].mean().reset_index()
    out["frames"] = t.groupby(keys, sort=True).size().to_numpy()
    out["t1"] = out["t0"] + width
    out["above_null"] = (out["psi6"] > out["psi6_null_p95"]).astype(float)
    return out


def with_granular(table):
    """The table with the engines' rows again as code "granular" (where both engines ran)."""
    name, engines = dense.GRANULAR
    eng = table[table["code"].isin(engines)]
    if set(eng["code"]) != set(engines):
        return table
    return pd.concat([table, eng.assign(code=name)], ignore_index=True)


def code_windows(windows):
    """Per state, code and window: the mean over realisations, its standard error and their count."""
    rows = []
    for (state, code, t0), g in with_granular(windows).groupby(["state", "code", "t0"], sort=True):
        row = {"state": state, "code": code, "t0": t0, "t1": t0 + (g["t1"] - g["t0"]).iloc[0], "runs": len(g)}
        for key in OBSERVABLES + ("above_null",):
            row[key], row[key + "_err"] = float(g[key].mean()), standard_error(g[key])
        rows.append(row)
    return pd.DataFrame(rows)


def span_row(run, table, windows, t_from, t_to, sk_peak):
    """One run over [t_from, t_to]: its frame means, windows above their null, the first such window."""
    f = table[(table["t"] >= t_from) & (table["t"] <= t_to)]
    w = windows[(windows["t0"] >= t_from - 1e-9) & (windows["t1"] <= t_to + 1e-9)]
    first = windows.loc[windows["above_null"] > 0, "t0"]
    return {"state": run["state"], "code": run["code"], "realisation": run["realisation"], "frames": len(f),
            "psi6": f["psi6"].mean(), "psi6_null_p95": f["psi6_null_p95"].mean(), "psi6_local": f["psi6_local"].mean(),
            "ll_contacts": f["ll_contacts"].mean(), "above_null": w["above_null"].mean() if len(w) else math.nan,
            "first_above_null": float(first.min()) if len(first) else math.nan, "S_max": sk_peak}


def span_summary(span):
    """Per state and code, the mean of the runs' span values +- standard error; per pair the gap."""
    rows = []
    for (state, code), g in with_granular(span).groupby(["state", "code"], sort=True):
        row = {"kind": "code", "state": state, "code": code, "runs": len(g)}
        for key in SPAN_KEYS:
            v = g[key].dropna()
            row[key], row[key + "_err"], row[key + "_n"] = (float(v.mean()) if len(v) else math.nan), standard_error(v), len(v)
        rows.append(row)
    codes = {(r["state"], r["code"]): r for r in rows}
    for state in sorted({r["state"] for r in rows}):
        for a, b in PAIRS:
            if (state, a) not in codes or (state, b) not in codes:
                continue
            ra, rb = codes[(state, a)], codes[(state, b)]
            row = {"kind": "gap", "state": state, "code": f"{a} - {b}", "runs": f"{ra['runs']} / {rb['runs']}"}
            for key in SPAN_KEYS:
                ea, eb = ra[key + "_err"], rb[key + "_err"]
                err = math.hypot(ea, eb)
                gap = ra[key] - rb[key]
                dof = dense.welch_dof(ea, ra[key + "_n"] - 1, eb, rb[key + "_n"] - 1)
                row[key], row[key + "_err"] = gap, err
                row[key + "_p"] = dense.two_sided_p(gap / err if err > 0 else math.nan, dof)
            rows.append(row)
    return pd.DataFrame(rows)


def markdown(summary, t_from, t_to):
    pm = lambda v, e, d: "n/a" if not math.isfinite(v) else f"{v:.{d}f}" + ("" if not math.isfinite(e) else f" +- {e:.{d}f}")
    lines = [f"{t_from:g}-{t_to:g} s: mean over realisations +- standard error; gaps with the two-sided p (Welch)", "",
             "| state | code | runs | Psi6 | local Psi6 | l-l contacts | windows above null | first above null [s] | S(k) peak |",
             "|---|---|---|---|---|---|---|---|---|"]
    for _, r in summary.iterrows():
        cells = []
        for key, d in (("psi6", 3), ("psi6_local", 3), ("ll_contacts", 3), ("above_null", 2), ("first_above_null", 1),
                       ("S_max", 1)):
            c = pm(r[key], r[key + "_err"], d)
            if r["kind"] == "gap" and math.isfinite(r[key + "_p"]):
                c += f" (p {r[key + '_p']:.2g})"
            cells.append(c)
        lines.append(f"| {r['state']} | {r['code']} | {r['runs']} | " + " | ".join(cells) + " |")
    return "\n".join(lines)


def figures(out, codes, sk_maps, t_from, t_to):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from matplotlib.colors import LogNorm

    states = sorted(set(codes["state"]))
    fig, axes = plt.subplots(1, len(states), figsize=(6.5 * len(states), 4), squeeze=False)
    for ax, state in zip(axes[0], states):
        for code, g in codes[codes["state"] == state].groupby("code", sort=True):
            mid = (g["t0"] + g["t1"]) / 2
            err = np.nan_to_num(g["psi6_err"].to_numpy())
            line, = ax.plot(mid, g["psi6"], marker="o", ms=3, label=f"{code} ({g['runs'].max()} runs)")
            ax.fill_between(mid, g["psi6"] - err, g["psi6"] + err, color=line.get_color(), alpha=0.2)
            ax.plot(mid, g["psi6_null_p95"], "--", lw=0.8, color=line.get_color())
        ax.axvspan(t_from, t_to, color="0.9", zorder=0)
        ax.set_xlabel("t [s]")
        ax.set_ylabel("global Psi6 of the large spheres")
        ax.set_title(f"{state}: window means; dashed: patch null p95; grey: the span compared", fontsize=9)
        ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(os.path.join(out, "formation_psi6.png"), dpi=90)
    plt.close(fig)
    if not sk_maps:
        return
    keys = sorted(sk_maps)
    fig, axes = plt.subplots(1, len(keys), figsize=(3.2 * len(keys), 3.4), squeeze=False)
    for ax, key in zip(axes[0], keys):
        kx, ky, s = sk_maps[key]
        vmax = np.nanmax(s)
        norm = LogNorm(vmin=max(1e-2, min(0.1, vmax / 10)), vmax=max(vmax, 1.0))
        ax.pcolormesh(kx, ky, np.clip(s.T, norm.vmin, None), norm=norm, cmap="inferno", shading="nearest")
        ax.set_aspect("equal")
        ax.set_title(f"{key[0]}, {key[1]} r{key[2]}", fontsize=9)
        ax.set_xlabel(r"$k_x d_l$")
    fig.suptitle(f"S(k) of the large spheres over {t_from:g}-{t_to:g} s (log colour)", fontsize=10)
    fig.tight_layout()
    fig.savefig(os.path.join(out, "formation_sk.png"), dpi=90)
    plt.close(fig)


def analyse(root, width, t_from=None, t_to=None, k_max=12.0, unfinished=False, log=None):
    """(per-frame table, windows, code windows, span rows, span summary, S(k) maps, span)."""
    runs = dense.find_runs(root, unfinished=unfinished)
    tables, dumps = [], {}
    for run in runs:
        frames = dense.read_frames(run["dump"], run["finished"])
        if len(frames) < 2:
            if log:
                print(f"left out: {run['folder']} holds {len(frames)} frames", file=log)
            continue
        tables.append(run_frames(run, frames))
        dumps[(run["state"], run["code"], run["realisation"])] = (run, frames)
    if not tables:
        raise ValueError(f"no run under {root!r} holds two frames yet")
    table = pd.concat(tables, ignore_index=True)
    shortest = min(t["t"].max() for t in tables)
    t_to = shortest if t_to is None else t_to
    t_from = t_to / 2 if t_from is None else t_from
    if not t_from < t_to:
        raise ValueError(f"the span {t_from:g}-{t_to:g} s is empty (--from must lie below --to)")
    windows = window_table(table, width)
    span, sk_maps = [], {}
    for key, (run, frames) in sorted(dumps.items()):
        mine = table[(table["state"] == key[0]) & (table["code"] == key[1]) & (table["realisation"] == key[2])]
        if mine["t"].max() < t_to - 1e-9:
            if log:
                print(f"left out of the span: {run['folder']} reaches {mine['t'].max():g} s, not {t_to:g} s", file=log)
            continue
        d_large = float(2 * np.max(frames[0][1]["radius"][frames[0][1]["type"].astype(int) == 1]))
        sk_map, peak = sk_over(frames, t_from, t_to, run["dt"], d_large, k_max)
        if (key[0], key[1]) not in {(k[0], k[1]) for k in sk_maps} and sk_map is not None:
            sk_maps[key] = sk_map
        mw = windows[(windows["state"] == key[0]) & (windows["code"] == key[1]) & (windows["realisation"] == key[2])]
        span.append(span_row(run, mine, mw, t_from, t_to, peak))
    span = pd.DataFrame(span)
    return table, windows, code_windows(windows), span, span_summary(span), sk_maps, (t_from, t_to)


def run(args):
    try:
        table, windows, codes, span, summary, sk_maps, (t_from, t_to) = analyse(
            args.runs, args.window, args.t_from, args.t_to, args.k_max, args.unfinished, log=sys.stderr)
    except ValueError as err:
        print(f"granular.study formation: {err}", file=sys.stderr)
        return 2
    except ImportError as err:  # Psi6 and S(k) need the compiled module
        print(f"granular.study formation: {err}", file=sys.stderr)
        return 1
    os.makedirs(args.out, exist_ok=True)
    for name, t in (("formation_frames", table), ("formation_windows", windows), ("formation_codes", codes),
                    ("formation_runs", span), ("formation_span", summary)):
        t.to_csv(os.path.join(args.out, name + ".csv"), index=False, float_format="%.6g")
    text = markdown(summary, t_from, t_to)
    with open(os.path.join(args.out, "summary.md"), "w") as f:
        f.write(text + "\n")
    figures(args.out, codes, sk_maps, t_from, t_to)
    print(text)
    return 0


def add_arguments(p):
    from .options import nonnegative_float, positive_float

    p.add_argument("runs", help="folder of <state>/r<k>/<code>/ runs (dense_lane.sh with FROM_RUN)")
    p.add_argument("--out", required=True, help="folder for the tables (formation_*.csv, summary.md) and figures")
    p.add_argument("--window", type=positive_float, default=5.0, help="window width [s] (default 5)")
    p.add_argument("--from", dest="t_from", type=nonnegative_float, help="start of the span compared [s] (default: half of --to)")
    p.add_argument("--to", dest="t_to", type=positive_float, help="end of the span [s] (default: the end of the shortest run)")
    p.add_argument("--k-max", type=positive_float, default=12.0, help="S(k) up to |k_x|, |k_y| <= k_max / d_l (default 12)")
    p.add_argument("--unfinished", action="store_true", help="read runs still going too (their complete frames)")
