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

The shared start (a frame at t = 0, which LAMMPS dumps and granular does not) is left out. Per run
and window [k W, (k + 1) W) of --window W seconds: the means of its frames, for the full windows
only (W / the frame interval frames, the first one fewer; a run stopped inside a window loses
that window)
(formation_windows.csv). Per code and window: the mean over the realisations, its standard error
and the number of runs (formation_codes.csv; "granular" pools the two engines where a state has
both, as granular.study dense does; the figure draws a code's windows that all its runs hold).

Over the span [--from, --to), whole windows (default: the second half of the full windows that
every run holds), per run: the means of its windows, the fraction of them whose Psi6 exceeds
their null, the first window from t = 0 on that does and the start of the last stretch of
windows above it that reaches --to (none: the run is not above its null then; such runs are
counted, and left out of that mean), and the S(k) peak of the large spheres over
the span's frames (the largest S off k = 0, k in units of 1 / d_l up to --k-max, as
structure_analysis reports it). A run that does not hold every window of the span is left out of
it, and said so. Per code: the mean over realisations, its standard error and count; per pair
(LAMMPS against each engine and against granular, step against skip): the gap, its error
sqrt(err_a^2 + err_b^2), Welch's degrees of freedom and the two-sided p of Student's t
(formation_span.csv, summary.md). The pairs share runs (granular is skip and step), so their p
are not independent; "above the null" is a window's mean Psi6 against the mean of its frames'
95th percentiles, a reading aid rather than a test at 5 %.

Figures: formation_psi6.png (Psi6 against time per code, band one standard error, dashed the
mean null) and formation_sk.png (the S(k) map over the span of each code's first realisation).
"""
import math
import os
import sys

import numpy as np
import pandas as pd

from . import dense
from .stats import seed_stats
from .windows import whole_windows

OBSERVABLES = ("psi6", "psi6_null_p95", "psi6_local", "ll_contacts")
SPAN_KEYS = ("psi6", "psi6_local", "ll_contacts", "above_null", "first_above_null", "stays_above_null", "S_max")
EPS = 1e-6  # of a window: a frame at t = k W (to rounding) opens window k


def run_frames(run, frames):
    """Per frame of one run after t = 0: t, its window's index is set later, and the OBSERVABLES."""
    import granular

    hexatic = granular.Hexatic()  # with its patch null (4 x 4 patches, 64 draws)
    rows = []
    for step, columns, box in frames:
        if step == 0:
            continue
        row = {"state": run["state"], "code": run["code"], "realisation": run["realisation"], "t": step * run["dt"]}
        row.update(dense.hexatic_order(columns, box, hexatic))
        row.update(psi6_null_p95=float(hexatic.null.p95), **dense.contact_numbers(columns, box))
        rows.append(row)
    return pd.DataFrame(rows)


def full_windows(table, width):
    """Per window [k W, (k + 1) W) that holds W / interval frames of the run (one fewer in the first,
    without its t = 0 frame): the frame means."""
    per = round(width / dense.frame_interval(table["t"]))
    if per < 1:
        raise ValueError(f"--window {width:g} s is shorter than the frames' interval")
    t = table.assign(k=np.floor(table["t"] / width + EPS).astype(int))
    g = t.groupby("k", sort=True)
    out = g[list(OBSERVABLES)].mean()
    out["frames"] = g.size()
    out = out[out["frames"] == per - (out.index == 0)].reset_index()  # [0, W) lacks the t = 0 frame
    for c in ("state", "code", "realisation"):
        out.insert(0, c, table[c].iloc[0])
    out["t0"], out["t1"] = out["k"] * width, (out["k"] + 1) * width
    out["above_null"] = (out["psi6"] > out["psi6_null_p95"]).astype(float)
    return out


def with_granular(table):
    """The table with the engines' rows again as code "granular", in each state that has both."""
    name, engines = dense.GRANULAR
    parts = [table]
    for _, g in table[table["code"].isin(engines)].groupby("state"):
        if set(g["code"]) == set(engines):
            parts.append(g.assign(code=name))
    return pd.concat(parts, ignore_index=True)


def code_windows(windows):
    """Per state, code and window: mean over realisations, standard error, count."""
    out = seed_stats(with_granular(windows), ["state", "code", "k", "t0", "t1"], OBSERVABLES + ("above_null",))
    return out.rename(columns={"psi6_n": "runs"})


def sk_over(frames, dt, k_range, width, d_large, k_max):
    """The S(k) map (kx, ky, S) of the large spheres over the frames of windows k_range, and its peak."""
    import granular

    sk = granular.StructureFactor(k_max=k_max, diameter=d_large)
    n = 0
    for step, columns, box in frames:
        if step > 0 and math.floor(step * dt / width + EPS) in k_range:
            xy, sides = dense.large_xy(columns, box)
            sk.compute(box=sides, points=xy, reset=n == 0)
            n += 1
    kx, ky, s = np.asarray(sk.kx), np.asarray(sk.ky), np.array(sk.S, dtype=float)
    s[np.searchsorted(kx, 0.0), np.searchsorted(ky, 0.0)] = np.nan  # S(0) = N
    return (kx, ky, s), float(np.nanmax(s))


def span_row(windows, k_range, t_to):
    """One run over the span's windows: their means, the share above their null; its first window
    above the null from t = 0 up to t_to."""
    w = windows[windows["k"].isin(k_range)]
    upto = windows[windows["t1"] <= t_to + 1e-9].sort_values("k")
    first = upto.loc[upto["above_null"] > 0, "t0"]
    below = upto.loc[upto["above_null"] == 0, "t1"]
    # the start of the last stretch of windows above the null, when it reaches t_to
    stays = (float(below.max()) if len(below) else float(upto["t0"].min())) if upto["above_null"].iloc[-1] > 0 else math.nan
    return {**{k: w[k].mean() for k in OBSERVABLES}, "above_null": w["above_null"].mean(), "windows": len(w),
            "first_above_null": float(first.min()) if len(first) else math.nan, "stays_above_null": stays}


def span_summary(span):
    """Per state and code, the runs' span values pooled; per pair of codes, the gap."""
    codes = seed_stats(with_granular(span), ["state", "code"], SPAN_KEYS)
    codes["runs"] = codes["psi6_n"]
    rows = [{"kind": "code", **r} for r in codes.to_dict("records")]
    by = {(r["state"], r["code"]): r for r in rows}
    for state in sorted(set(codes["state"])):
        for a, b in dense.PAIRS:
            if (state, a) not in by or (state, b) not in by:
                continue
            ra, rb = by[(state, a)], by[(state, b)]
            row = {"kind": "gap", "state": state, "code": f"{a} - {b}", "runs": f"{ra['runs']} / {rb['runs']}"}
            for key in SPAN_KEYS:
                ea, eb = ra[key + "_err"], rb[key + "_err"]
                err = math.hypot(ea, eb)
                gap = ra[key] - rb[key]
                dof = dense.welch_dof(ea, ra[key + "_n"] - 1, eb, rb[key + "_n"] - 1)
                row.update({key: gap, key + "_err": err, key + "_n": min(ra[key + "_n"], rb[key + "_n"]),
                            key + "_p": dense.two_sided_p(gap / err if err > 0 else math.nan, dof)})
            rows.append(row)
    return pd.DataFrame(rows)


def markdown(summary, t_from, t_to):
    lines = [f"{t_from:g}-{t_to:g} s: mean over realisations ± standard error; gaps with the two-sided p (Welch); "
             "first above null, above null from: means over the runs that got there (n of the runs)", "",
             "| state | code | runs | Psi6 | local Psi6 | l-l contacts | windows above null | first above null [s] | above null from [s] | S(k) peak |",
             "|---|---|---|---|---|---|---|---|---|---|"]
    for _, r in summary.iterrows():
        cells = []
        for key in SPAN_KEYS:
            c = "n/a" if not math.isfinite(r[key]) else dense.format_pm(r[key], r[key + "_err"], signed=r["kind"] == "gap")
            if key in ("first_above_null", "stays_above_null") and r["kind"] == "code":
                c += f" (n {int(r[key + '_n'])})"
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
            g = g[g["runs"] == g["runs"].max()]  # the windows every run of the code holds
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


def span_of(windows, width, t_from, t_to, log):
    """The span [t_from, t_to) in whole windows; by default the second half of the full windows
    that every run holds."""
    for name, t in (("--from", t_from), ("--to", t_to)):
        if t is not None and abs(t / width - round(t / width)) > EPS:
            raise ValueError(f"{name} {t:g} is not a whole number of windows of {width:g} s")
    if t_to is None:
        t_to = float(windows.groupby(["state", "code", "realisation"])["t1"].max().min())
        if log:
            print(f"the span ends at {t_to:g} s, the end of the last full window of the shortest run", file=log)
    if t_from is None:
        t_from = math.floor(t_to / 2 / width + EPS) * width
    if not t_from < t_to:
        raise ValueError(f"the span {t_from:g}-{t_to:g} s is empty (--from must lie below --to)")
    return t_from, t_to


def analyse(root, width, t_from=None, t_to=None, k_max=12.0, unfinished=False, log=None):
    """(per-frame table, windows, code windows, span rows, span summary, S(k) maps, span)."""
    runs, tables, windows = dense.find_runs(root, unfinished=unfinished), [], []
    for run in runs:
        frames = dense.read_frames(run["dump"], run["finished"])
        table = run_frames(run, frames)
        w = full_windows(table, width) if len(table) >= 2 else pd.DataFrame()
        if w.empty:
            if log:
                print(f"left out: {run['folder']} holds no full window of {width:g} s", file=log)
            continue
        run["frames"] = frames
        tables.append(table)
        windows.append(w)
    if not windows:
        raise ValueError(f"no run under {root!r} holds a full window of {width:g} s yet")
    table, windows = pd.concat(tables, ignore_index=True), pd.concat(windows, ignore_index=True)
    t_from, t_to = span_of(windows, width, t_from, t_to, log)
    k_range = whole_windows(t_from, t_to, width)
    span, sk_maps = [], {}
    for run in (r for r in runs if "frames" in r):
        key = (run["state"], run["code"], run["realisation"])
        mine = windows[(windows["state"] == key[0]) & (windows["code"] == key[1]) & (windows["realisation"] == key[2])]
        if not set(k_range) <= set(mine["k"]):
            if log:
                print(f"left out of the span: {run['folder']} does not hold every window of {t_from:g}-{t_to:g} s", file=log)
            continue
        columns = run["frames"][0][1]
        d_large = float(2 * np.max(columns["radius"][columns["type"].astype(int) == 1]))
        sk_map, peak = sk_over(run["frames"], run["dt"], k_range, width, d_large, k_max)
        if not any(k[:2] == key[:2] for k in sk_maps):
            sk_maps[key] = sk_map
        span.append({"state": key[0], "code": key[1], "realisation": key[2], **span_row(mine, k_range, t_to), "S_max": peak})
    if not span:
        raise ValueError(f"no run holds every window of {t_from:g}-{t_to:g} s")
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
        t.to_csv(os.path.join(args.out, name + ".csv"), index=False, float_format="%.9g")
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
