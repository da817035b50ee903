"""long rdf, snapshots: what only the dumps of the runs still on disk give (g(R) over a span, the
last frame, the S(k) map), per state point with its seeds pooled. A run's state point and seed
come from its config.json."""
import collections
import csv
import os
import re
import sys
import textwrap

import numpy as np
import pandas as pd

from . import reproduction as rp
from .runs import run_options, run_point, run_state
from .stats import seed_stats

# a run of the series on disk whose dump covers the span asked for, and its analysis over it
Covering = collections.namedtuple("Covering", "phi_l phi_s seed series point folder state out")


def curves_on_one_grid(curves, state):
    """(R grid, array of g, one row per run) of the (name, R, g) curves of one state point; runs
    whose g(R) lie on different R grids stop the command."""
    r = curves[0][1]
    if any(len(c[1]) != len(r) or not np.allclose(c[1], r) for c in curves):
        raise SystemExit(f"granular.study: the runs of ({state[0]:g}, {state[1]:g}) have g(R) on different R grids")
    return r, np.array([c[2] for c in curves])


def curve_stats(g):
    """Per bin of the curves g (one row per seed): mean, standard error and count over seeds."""
    frame = pd.DataFrame({"bin": np.repeat(np.arange(g.shape[1])[None, :], g.shape[0], axis=0).ravel(), "g": g.ravel()})
    s = seed_stats(frame, ["bin"], ["g"])
    return s["g"].to_numpy(), s["g_err"].to_numpy(), s["g_n"].to_numpy()


def covering_run(args, series, point, t_from, t_to, states):
    """The Covering of one run folder, or None (no run, not a wanted state point, no dump, or a
    dump that does not cover the span: named)."""
    folder = os.path.join(args.runs, series, point)
    where = run_point(folder)
    if where is None or (states is not None and where[:2] not in states):
        return None
    state = run_state(folder)
    if state is None or not os.path.exists(os.path.join(folder, "dump.lammpstrj")):
        return None
    if state.begins > t_from + 1e-9 or state.reach < t_to - 1e-9:
        print(f"{series}/{point}: its dump covers {state.dump_from:g}-{state.time:g} s, not {t_from:g}-{t_to:g} s; left out")
        return None
    return Covering(*where, series, point, folder, state, None)


def runs_covering(args, t_from, t_to, states=None):
    """The runs of the series still on disk whose dump covers [t_from, t_to], one per point name,
    as Covering (with the window analysis folder); names those left out. Only the state points in
    `states` ({(phi_l, phi_s)}), where given: the others' windows are not analysed. A point in two
    series (adopt) is one run where both give it the same options, and two runs under one name
    (other options) stop the command."""
    found, counted = [], {}
    for series in dict.fromkeys(args.series):  # a series named twice counts once
        runs = os.path.join(args.runs, series)
        for point in sorted(os.listdir(runs)) if os.path.isdir(runs) else []:
            run = covering_run(args, series, point, t_from, t_to, states)
            if run is None:
                continue
            if point in counted:  # the same run continued in another series (adopt) covers the span once
                first = counted[point]
                if run_options(run.folder) != run_options(os.path.join(args.runs, first, point)):
                    raise SystemExit(f"granular.study: {first}/{point} and {series}/{point} are two runs under one name "
                                     f"(their options differ): not pooled")
                print(f"{series}/{point}: the same run as {first}/{point}, which covers {t_from:g}-{t_to:g} s; counted once")
                continue
            counted[point] = series
            out = rp.window_analysis(run.folder, args.analyse, run.state.dt, t_from, t_to, last=run.state.ends_at(t_to))
            found.append(run._replace(out=out))
    return found


def rdf_curves(args, t_from, t_to, states=None):
    """{(phi_l, phi_s): [(run label, R / d_l, g)]} of runs_covering."""
    found = []
    for run in runs_covering(args, t_from, t_to, states):
        d = rp.read_csv(os.path.join(run.out, "rdf.csv"))
        found.append({"phi_l": run.phi_l, "phi_s": run.phi_s, "curve": (f"{run.series}/{run.point}", d["r_over_d"], d["g"])})
    found = pd.DataFrame(found, columns=["phi_l", "phi_s", "curve"])
    return {state: list(of_state["curve"]) for state, of_state in found.groupby(["phi_l", "phi_s"], sort=False)}


def rdf_figure(pooled, t_from, t_to, path):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    rows = sorted({k[0] for k in pooled})
    fig, axes = plt.subplots(1, len(rows), figsize=(5.5 * len(rows), 3.8), squeeze=False)
    for ax, phi_l in zip(axes[0], rows):
        for (pl, ps), (r, mean, err, n) in sorted(pooled.items()):
            if pl != phi_l:
                continue
            line, = ax.plot(r, mean, lw=1.2, label=f"phi_s = {ps:g} ({n} seed{'s' if n > 1 else ''})")
            if n > 1:
                ax.fill_between(r, mean - err, mean + err, color=line.get_color(), alpha=0.3, lw=0)
        ax.axhline(1.0, color="0.5", lw=0.6)
        ax.set_xlim(0, 6)
        ax.set_xlabel("R / d_l")
        ax.set_ylabel("g(R) of the large spheres (xy)")
        ax.set_title(f"phi_l = {phi_l:g}, {t_from:g}-{t_to:g} s (band: seed error)", fontsize=10)
        ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(path, dpi=110)


def rdf(args):
    """g(R) of the large spheres over [--from, --to] for every run of the series still here (its
    dump must cover the span: runs of this sitting), pooled per state point: the mean over seeds
    and its standard error in every bin. Writes <store>/rdf_<series...>_<from>-<to>.csv and .png
    (a panel per phi_l, a curve per phi_s with its seed band)."""
    t_from, t_to = args.t_from, args.t_to
    curves = rdf_curves(args, t_from, t_to)
    if not curves:
        print(f"granular.study: no run of {', '.join(args.series)} under {args.runs} covers {t_from:g}-{t_to:g} s", file=sys.stderr)
        return 1
    os.makedirs(args.store, exist_ok=True)
    base = os.path.join(args.store, f"rdf_{'_'.join(args.series)}_{t_from:g}-{t_to:g}")
    pooled = {}
    with open(base + ".csv", "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(["phi_l", "phi_s", "seeds", "r_over_d", "g", "g_err"])
        for (phi_l, phi_s), cs in sorted(curves.items()):
            r, g = curves_on_one_grid(cs, (phi_l, phi_s))
            mean, err, _ = curve_stats(g)
            pooled[(phi_l, phi_s)] = (r, mean, err, len(cs))
            for ri, gi, ei in zip(r, mean, err):
                w.writerow([f"{phi_l:g}", f"{phi_s:g}", len(cs), f"{ri:g}", f"{gi:.6g}", f"{ei:.6g}"])
    rdf_figure(pooled, t_from, t_to, base + ".png")
    print(f"wrote {base}.csv, {base}.png ({sum(len(c) for c in curves.values())} runs, {len(pooled)} state points)")
    return 0


def rdf_tail(args):
    """How far g(R) stays from 1 at long range: the mean of abs(g - 1) over the bins with
    --r-from <= R/d_l <= --r-to of each state point's pooled g(R) in the stored
    <store>/rdf_<series...>_<from>-<to>.csv (written by `rdf`; no run needs to be on disk). A
    liquid's g(R) returns to 1 within a few diameters; a crystal's lattice peaks keep it away.
    Writes <store>/rdf_<series...>_<from>-<to>_tail.csv."""
    base = os.path.join(args.store, f"rdf_{'_'.join(args.series)}_{args.t_from:g}-{args.t_to:g}")
    if not os.path.exists(base + ".csv"):
        print(f"granular.study: no {base}.csv (make it with `long rdf` over the same span)", file=sys.stderr)
        return 1
    if not args.r_from < args.r_to:
        print(f"granular.study: --r-from {args.r_from:g} must be below --r-to {args.r_to:g}", file=sys.stderr)
        return 2
    g = pd.read_csv(base + ".csv")
    far = g[(g["r_over_d"] >= args.r_from) & (g["r_over_d"] <= args.r_to)]
    if far.empty:
        print(f"granular.study: {base}.csv has no bin in R/d_l {args.r_from:g}-{args.r_to:g}", file=sys.stderr)
        return 2
    rows = [{"phi_l": pl, "phi_s": ps, "seeds": int(d["seeds"].iloc[0]), "r_from": args.r_from, "r_to": args.r_to,
             "bins": len(d), "mean_abs_g_minus_1": float((d["g"] - 1).abs().mean())}
            for (pl, ps), d in far.groupby(["phi_l", "phi_s"], sort=True)]
    pd.DataFrame(rows).to_csv(base + "_tail.csv", index=False, float_format="%.6g")
    print(f"wrote {base}_tail.csv: " + ", ".join(f"({r['phi_l']:g}, {r['phi_s']:g}) {r['mean_abs_g_minus_1']:.3f}"
                                                for r in rows))
    return 0


def ending_runs(args):
    """runs_covering of the span whose dump ends at --to; names the others."""
    runs = []
    for r in runs_covering(args, args.t_from, args.t_to):
        if not r.state.ends_at(args.t_to):
            print(f"{r.series}/{r.point}: its dump ends at {r.state.time:g} s, not at {args.t_to:g} s; left out")
        else:
            runs.append(r)
    return runs


def snapshots(args):
    """The runs still on disk whose dump covers [--from, --to] and ends at --to: each one's last
    frame (discs to scale, large yellow, small purple) and its S(k) map over the span, a column
    per state point and a row per seed (the n-th seed of each point, by seed number). Writes
    <store>/snapshots_<series...>[_<suffix>]_<to>s.png and sk_maps_<series...>[_<suffix>]_<from>-<to>s.png
    (--suffix: runs drawn later, whose figure must not overwrite the committed one of the runs no
    longer on disk)."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from .plot import draw_sk, draw_snapshot
    t_from, t_to = args.t_from, args.t_to
    if args.suffix is not None and not re.fullmatch(r"[A-Za-z0-9][A-Za-z0-9._-]*", args.suffix):
        print(f"granular.study: --suffix {args.suffix!r}: letters, digits, '.', '_' and '-' only, "
              f"starting with a letter or digit (it becomes part of a file name)", file=sys.stderr)
        return 2
    runs = ending_runs(args)
    if not runs:
        print(f"granular.study: no run of {', '.join(args.series)} under {args.runs} ends at {t_to:g} s "
              f"with a dump from {t_from:g} s", file=sys.stderr)
        return 1
    states_ = sorted({(r.phi_l, r.phi_s) for r in runs})
    rank = {(r.phi_l, r.phi_s, r.seed): i for s in states_
            for i, r in enumerate(sorted((r for r in runs if (r.phi_l, r.phi_s) == s), key=lambda r: r.seed))}
    n_rows = max(rank.values()) + 1
    tag = '_'.join(args.series) + (f"_{args.suffix}" if args.suffix else "")
    figs = {kind: plt.subplots(n_rows, len(states_), figsize=(2.6 * len(states_), 2.7 * n_rows), squeeze=False)
            for kind in ("snapshots", "sk_maps")}
    for _, axes in figs.values():
        for ax in axes.flat:
            ax.axis("off")
    for r in runs:
        i, j = rank[(r.phi_l, r.phi_s, r.seed)], states_.index((r.phi_l, r.phi_s))
        title = f"({r.phi_l:g}, {r.phi_s:g}) seed {r.seed}"
        ax = figs["snapshots"][1][i][j]
        ax.axis("on")
        draw_snapshot(ax, os.path.join(r.folder, "dump.lammpstrj"), title=f"{title}, {t_to:g} s")
        ax = figs["sk_maps"][1][i][j]
        ax.axis("on")
        draw_sk(ax, r.out, title=title, k_lim=12)
        ax.set_xlabel("")
        ax.set_ylabel("")
    paths = {"snapshots": os.path.join(args.store, f"snapshots_{tag}_{t_to:g}s.png"),
             "sk_maps": os.path.join(args.store, f"sk_maps_{tag}_{t_from:g}-{t_to:g}s.png")}
    os.makedirs(args.store, exist_ok=True)
    for kind, path in paths.items():
        fig = figs[kind][0]
        title = f"{', '.join(args.series)}: " + (f"last frame, t = {t_to:g} s" if kind == "snapshots" else
                 f"S(k) of the large spheres over {t_from:g}-{t_to:g} s (log colour, k d_l in [-12, 12])")
        fig.suptitle(textwrap.fill(title, 34 * len(states_)), fontsize=10)  # one column holds about 34 characters
        fig.tight_layout()
        fig.savefig(path, dpi=90)
        plt.close(fig)
    print(f"wrote {paths['snapshots']}, {paths['sk_maps']} ({len(runs)} runs, {len(states_)} state points)")
    return 0
