#!/usr/bin/env python3
"""Frozen, fluid or drifting? The paper's regime limits (Nakai & Yoshii, Sec. 2) and the
one-size control, judged from a run's dump and series:

- horizontal temperature T_h per species in windows of the run (series.csv), and over the whole
  dumped interval balanced over the phase of the drive (phase_balanced: series.csv is a
  stroboscope of the vibration, below);
- xy displacements from the first dump frame, unwrapped frame to frame (minimum image), split
  into the collective drift D(t) (the mean displacement of all spheres) and the rms displacement
  relative to it, per species: a horizontal absorbing state has T_h -> 0 and relative
  displacements that stop growing; an arrested state keeps T_h > 0 but its relative
  displacements stop growing (the spheres rattle in place); a jammed, collectively drifting state
  is arrested with a drift |D| larger than half a large diameter and than twice the relative
  displacements (the configuration "remains almost unchanged" while it moves as a whole);
  a fluid has relative displacements that keep growing (by more than 5% of d_l over the second
  half of the dumps).

    python3 -m granular.study regime RUN_DIR [RUN_DIR ...] [--json out.json] [--markdown out.md]
                                    [--plot out.png] [--snapshots out.png] [--pooled-json out.json]
                                    [--csv out.csv] [--pooled-csv out.csv]

--plot draws, per run, T_h of both species in 1 s means and the rms relative xy displacement of
the large spheres against time (log-log: a fluid's grows as t^(1/2), a frozen or arrested one's
flattens); --snapshots puts each run's snapshot_start.png and snapshot_end.png side by side.

Runs of one state point with different seeds are named <point>_s<seed> (a run named <point>
alone is its seed 1): a second table pools each point's seeds into a mean and its seed error (the
standard error of the mean over seeds) of T_h per species over the run, of the large spheres'
rms relative displacement and the collective drift at the end, of their diffusion constant D (a least-squares fit of the
mean square relative displacement, <r^2> = 4 D t + c in two dimensions, over the last three
quarters of the dumps, the first quarter left out as the transient from the start) and of the contact peak of
g(R) (the largest g at R/d_l 0.9-1.2 in analysis/rdf.csv, where the run has been analysed);
--pooled-json writes it with each seed's values; --csv and --pooled-csv write both tables' numbers
as CSV (one row per run and quarter; one per state point and quantity). --add-results pools in the runs of an earlier
--json output whose folders are gone (kept only as their results): they join both tables and the
JSON as they were; a run named as one already given is left out with a note. Two runs of one
state point with the same seed, or ending at different times, are refused (exit status 2).
"""
import csv
import json
import os
import sys

import numpy as np
import pandas as pd

from .dump import read_dump
from .stats import mean_err


def dump_frames(path):
    """Yields (timestep, box lengths (lx, ly), type array, xy array) per frame of a text dump
    (dump.read_dump); a truncated last frame ends the frames."""
    frames = read_dump(path)
    while True:
        try:
            step, cols, box = next(frames)
        except StopIteration:
            return
        except ValueError:  # a truncated last frame
            return
        yield step, (box[0][1] - box[0][0], box[1][1] - box[1][0]), cols["type"].astype(int), \
            np.column_stack([cols["x"], cols["y"]])


def nearest_image(d, lx, ly):
    """xy displacements d (rows) taken to their nearest periodic image, in place."""
    d[:, 0] -= lx * np.round(d[:, 0] / lx)
    d[:, 1] -= ly * np.round(d[:, 1] / ly)
    return d


def displacements(dump, dt):
    """Times, collective drift |D| and rms relative xy displacement per type, from the first
    frame; and the first frame itself (box lengths, xy), None for a dump without frames."""
    out = []
    first = prev = unwrapped = None
    for step, (lx, ly), types, xy in dump_frames(dump):
        if first is None:
            first, prev, unwrapped = xy.copy(), xy.copy(), xy.copy()
            first_frame = ((lx, ly), xy.copy())
        else:
            unwrapped += nearest_image(xy - prev, lx, ly)
            prev = xy.copy()
        u = unwrapped - first
        drift = u.mean(axis=0)
        rel = u - drift
        rec = {"t": step * dt, "drift": float(np.hypot(*drift)), "drift_xy": drift.copy()}
        for t in sorted(set(types.tolist())):
            sel = types == t
            rec[f"rms_rel_{t}"] = float(np.sqrt((rel[sel] ** 2).sum(axis=1).mean()))
        out.append(rec)
    return out, (first_frame if first is not None else None)


def start_displacement(folder, first_frame):
    """rms xy displacement (minimum image) of the large spheres (type 1) from the start
    (initial.data) to the first dump frame ((lx, ly), xy by id): what moved before the dumps
    began; NaN for a run without its initial.data (one restored from a banked state)."""
    if first_frame is None or not os.path.exists(os.path.join(folder, "initial.data")):
        return float("nan")
    lines = open(os.path.join(folder, "initial.data")).read().split("\n")
    i = lines.index("Atoms # sphere") + 2
    start = {}
    while i < len(lines) and lines[i].strip():
        w = lines[i].split()
        start[int(w[0])] = (int(w[1]), float(w[4]), float(w[5]))
        i += 1
    (lx, ly), xy = first_frame
    ids = sorted(start)
    a = np.array([[start[k][1], start[k][2]] for k in ids])
    d = nearest_image(xy - a, lx, ly)
    sel = np.array([start[k][0] == 1 for k in ids])
    return float(np.sqrt((d[sel] ** 2).sum(axis=1).mean())) if sel.any() else float("nan")


def read_series(path):
    """The rows of a run's series.csv (dicts of strings), read once for every use of a run."""
    return list(csv.DictReader(open(path)))


def series_windows(rows, edges):
    """Means of T_h_large, T_h_small, contacts_per_particle over [edges[k], edges[k+1]) of the
    rows of read_series."""
    out = []
    for a, b in zip(edges[:-1], edges[1:]):
        sel = [r for r in rows if a - 1e-12 <= float(r["time"]) < b - 1e-12] or \
              [r for r in rows if a - 1e-12 <= float(r["time"]) <= b + 1e-12]
        mean = lambda k: sum(float(r[k]) for r in sel) / len(sel) if sel else float("nan")  # noqa: E731
        out.append({"window": f"{a:g}-{b:g}", "T_h_large": mean("T_h_large"), "T_h_small": mean("T_h_small"),
                    "contacts_per_particle": mean("contacts_per_particle")})
    return out


def phase_balanced(rows, t0, omega, bins=10):
    """T_h_large and T_h_small over t >= t0 (rows of read_series), averaged per phase of the drive
    (omega t mod 2 pi, in `bins` equal bins) and then over the bins that hold samples; and how many
    bins do. Why: series.csv holds instantaneous values every sample_every steps, and the workflow's
    10^5 steps of 4e-7 s are 5.666 periods of Omega = 890 rad/s: a stroboscope at three phases of
    the drive, drifting through the cycle by one period in about 53 s. In a dense slab T_h of the
    large spheres depends on the phase by a factor of about 6 (two peaks a cycle, the impacts on the
    two walls; at (0.55, 1.2) 5e-4 to 3.3e-3 m^2/s^2), so a plain mean over a few seconds is the mean
    of the phases that happened to be sampled, the same in every seed. With every bin sampled the
    balanced mean is the time average up to the variation within a bin; with bins missing it is
    not, hence the count."""
    rows = [r for r in rows if float(r["time"]) >= t0 - 1e-12]
    if not rows:
        return {"large": float("nan"), "small": float("nan"), "bins_covered": 0, "bins": bins}
    t = np.array([float(r["time"]) for r in rows])
    k = np.minimum((np.mod(omega * t / (2 * np.pi), 1.0) * bins).astype(int), bins - 1)
    count = np.bincount(k, minlength=bins)
    out = {"bins_covered": int((count > 0).sum()), "bins": bins}
    for name in ("large", "small"):
        v = np.array([float(r[f"T_h_{name}"]) for r in rows])
        out[name] = float((np.bincount(k, v, bins)[count > 0] / count[count > 0]).mean())
    return out


def verdict(disp, wins, d_large):
    """frozen / drifting / fluid, from the last half of the run (docs/reproduction.md)."""
    if len(disp) < 3:
        return "too few frames"
    half = disp[len(disp) // 2]
    last = disp[-1]
    grow = {k: last[k] - half[k] for k in last if k.startswith("rms_rel_")}
    moving = any(g > 0.05 * d_large for g in grow.values())
    th = wins[-1]["T_h_large"]
    if moving:
        return "fluid (relative displacements keep growing)"
    if th != th or th < 1e-12 or all(g < 1e-9 for g in grow.values()):
        return "frozen (horizontal absorbing state)"
    rel = max(v for k, v in last.items() if k.startswith("rms_rel_"))
    if last["drift"] > 2 * rel and last["drift"] > 0.5 * d_large:
        return (f"jammed, drifting collectively (drift {1e3 * last['drift']:.2g} mm against "
                f"{1e3 * rel:.2g} mm relative)")
    return "arrested (T_h > 0, relative displacements grow by less than 5% of d_l)"


def check(folder):
    s = json.load(open(os.path.join(folder, "summary.json")))
    p = s["parameters"]
    dt, t_end = float(p["dt"]), float(s["time"])
    disp, first_frame = displacements(os.path.join(folder, "dump.lammpstrj"), dt)
    n = 4
    t0 = disp[0]["t"] if disp else float(p["t_sample"])
    edges = [t0 + (t_end - t0) * k / n for k in range(n + 1)]
    series = read_series(os.path.join(folder, "series.csv"))
    wins = series_windows(series, edges)
    seconds = [t0 + j for j in range(int(t_end - t0) + 1)]  # 1 s windows, for the plot's T_h curves
    per_second = series_windows(series, seconds) if len(seconds) > 1 else []
    at = lambda t: min(disp, key=lambda r: abs(r["t"] - t)) if disp else {"drift": float("nan")}  # noqa: E731
    late = [r for r in disp if r["t"] >= edges[1] - 1e-9 and "rms_rel_1" in r]
    diffusion = float(np.polyfit([r["t"] for r in late], [r["rms_rel_1"] ** 2 for r in late], 1)[0] / 4) \
        if len(late) >= 3 else float("nan")
    return {"run": os.path.basename(os.path.normpath(folder)), "phi_l": p["phi_large"], "phi_s": p["phi_small"],
            "seed": int(p["seed"]),
            "init_speed": p.get("init_speed", 0.0), "N_l": s["particles"]["large"], "N_s": s["particles"]["small"],
            "t_end": t_end, "windows": wins, "displacement": [at(e) for e in edges],
            "start_displacement_large": start_displacement(folder, first_frame),
            "verdict": verdict(disp, wins, float(p["d_large"])),
            "T_h_phase_balanced": phase_balanced(series, t0, float(p["omega"])),
            "D_large": diffusion, "contact_peak": contact_peak(folder),
            "t0": t0,
            "curves": {"t": [r["t"] for r in disp], "rms_rel_large": [r.get("rms_rel_1", float("nan")) for r in disp],
                       "T_h_t": [e + 0.5 for e in seconds[:-1]], "T_h_large": [w["T_h_large"] for w in per_second],
                       "T_h_small": [w["T_h_small"] for w in per_second]}}


def contact_peak(folder):
    """The contact peak of the large spheres' g(R) as everywhere in the project (the largest g at
    R/d_l 0.9-1.2, reproduction.rdf_peaks) from analysis/rdf.csv of the workflow's analysis; None
    where the run has not been analysed."""
    if not os.path.exists(os.path.join(folder, "analysis", "rdf.csv")):
        return None
    from . import reproduction  # loads matplotlib, so only where there is a g(R) to read
    return reproduction.rdf_peaks(os.path.join(folder, "analysis"))["g_contact"]


def seed_mean(values):
    """Mean, standard error of the mean over seeds (None for one seed) and the count, of the
    values given (None and NaN left out; stats.mean_err)."""
    m, e, n = mean_err(float("nan") if x is None else x for x in values)
    return m, (e if n > 1 else None), n


def run_quantities(r):
    """The pooled table's quantities of one run's result (None where the run has no value)."""
    return {
        "T_h_large": float(np.mean([w["T_h_large"] for w in r["windows"]])),
        "T_h_small": float(np.mean([w["T_h_small"] for w in r["windows"]])) if r["N_s"] else None,
        "T_h_large_phase_balanced": (r.get("T_h_phase_balanced") or {}).get("large"),
        "rms_rel_large_end": r["displacement"][-1].get("rms_rel_1"),
        "drift_end": r["displacement"][-1].get("drift"),
        "D_large": r["D_large"],
        "contact_peak": r["contact_peak"]}


def check_seeds(phi_l, phi_s, rs):
    """Two runs of one seed, or runs ending at different times, are not pooled (ValueError)."""
    if len(rs) > 1 and any(r.get("seed") is None for r in rs):  # a result written before seeds were kept
        raise ValueError(f"state point ({phi_l:g}, {phi_s:g}): {len(rs)} runs ({', '.join(r['run'] for r in rs)}), "
                         f"not all with a seed: they cannot be told apart as seeds")
    seeds = [r["seed"] for r in rs]
    if len(set(seeds)) != len(seeds):
        raise ValueError(f"state point ({phi_l:g}, {phi_s:g}): two runs of the same seed "
                         f"({', '.join(r['run'] for r in rs)}): check them in separate calls")
    if len({r["t_end"] for r in rs}) > 1:
        ends = ", ".join(f"{r['run']} {r['t_end']:g} s" for r in rs)
        raise ValueError(f"state point pl{phi_l:g}_ps{phi_s:g}: its runs end at different times ({ends}): "
                         f"seeds pool only over the same span")


def pooled(results):
    """Per state point, in the order of first appearance: the seeds' runs pooled (module doc).
    A state point is its (phi_l, phi_s) values and its start's kick (init_speed), a seed its
    run's seed (config.json, the "seed" of
    a --json result). Raises ValueError where two runs of a point have the same seed (the same run
    twice, or the same point of two series) or the runs of a point end at different times."""
    if not results:
        return []
    # one row per run; object columns keep each value as the result holds it (an int stays an int in the JSON)
    runs = pd.DataFrame([{"state_l": float(r["phi_l"]), "state_s": float(r["phi_s"]),
                          "state_kick": float(r.get("init_speed") or 0.0), "result": r, **run_quantities(r)}
                         for r in results], dtype=object)
    out = []
    for (phi_l, phi_s, kick), group in runs.groupby(["state_l", "state_s", "state_kick"], sort=False):
        rs = list(group["result"])
        check_seeds(phi_l, phi_s, rs)
        row = {"point": f"pl{phi_l:g}_ps{phi_s:g}" + (f"_kick{kick:g}" if kick else ""), "init_speed": kick,
               "phi_l": rs[0]["phi_l"], "phi_s": rs[0]["phi_s"], "seeds": len(rs),
               "runs": [r["run"] for r in rs], "t_end": sorted({r["t_end"] for r in rs}),
               "verdicts": sorted({r["verdict"] for r in rs})}
        for k in runs.columns.drop(["state_l", "state_s", "state_kick", "result"]):
            v = list(group[k])
            m, e, n = seed_mean(v)
            row[k] = {"mean": m if n else None, "seed_error": e, "n": n,
                      "per_seed": [x if x is not None and x == x else None for x in v]}
        out.append(row)
    return out


def fmt(q, seeds, scale=1.0, spec=".3g"):
    """mean +- seed error, or the one value, or '-'; with the number of seeds behind it where
    that is fewer than the point's seeds (a value missing from some runs)."""
    if q["n"] == 0:
        return "-"
    few = f" (n = {q['n']})" if q["n"] < seeds else ""
    if q["seed_error"] is None:
        return f"{scale * q['mean']:{spec}}" + (few or " (1 seed)")
    return f"{scale * q['mean']:{spec}} +- {scale * q['seed_error']:.2g}{few}"


def pooled_markdown(rows):
    out = ["| state point | seeds | t_end [s] | T_h large over the run [m^2/s^2] | T_h small | "
           "T_h large, balanced over the drive's phase | rms relative xy displacement of the large spheres at the end [mm] | collective drift at the end [mm] | "
           "D of the large spheres [m^2/s] | "
           "contact peak of g(R), last analysed frames | verdicts |",
           "|---|---|---|---|---|---|---|---|---|---|---|"]
    for r in rows:
        n = r["seeds"]
        kick = f", kick {r['init_speed']:g} m/s" if r.get("init_speed") else ""
        out.append(f"| ({r['phi_l']:g}, {r['phi_s']:g}){kick} | {r['seeds']} | {', '.join(f'{t:g}' for t in r['t_end'])} | "
                   f"{fmt(r['T_h_large'], n)} | {fmt(r['T_h_small'], n)} | {fmt(r['T_h_large_phase_balanced'], n)} | "
                   f"{fmt(r['rms_rel_large_end'], n, 1e3)} | "
                   f"{fmt(r['drift_end'], n, 1e3)} | {fmt(r['D_large'], n, 1.0, '.2g')} | {fmt(r['contact_peak'], n)} | "
                   f"{'; '.join(r['verdicts'])} |")
    return "\n".join(out) + "\n"


def markdown(results):
    out = ["| run | (phi_l, phi_s) | kick [m/s] | T_h large per quarter [m^2/s^2] | T_h small per quarter | "
           "T_h large / small over the run, balanced over the drive's phase (phase bins sampled) | "
           "large spheres: rms xy displacement from the start to the first frame (nearest image, a lower bound) [mm] | "
           "rms relative xy displacement of the large spheres from the first frame, at the end of each quarter [mm] | collective drift at the end [mm] | verdict |",
           "|---|---|---|---|---|---|---|---|---|---|"]
    for r in results:
        th_l = ", ".join(f"{w['T_h_large']:.2g}" for w in r["windows"])
        th_s = ", ".join(f"{w['T_h_small']:.2g}" for w in r["windows"]) if r["N_s"] else "-"
        dl = ", ".join(f"{1e3 * d.get('rms_rel_1', float('nan')):.3g}" for d in r["displacement"][1:])
        pb = r.get("T_h_phase_balanced")  # absent from results written before it existed (--add-results)
        pb = (f"{pb['large']:.2g} / " + (f"{pb['small']:.2g}" if r["N_s"] else "-") + f" ({pb['bins_covered']} of {pb['bins']})") if pb else "-"
        out.append(f"| {r['run']} | ({r['phi_l']:g}, {r['phi_s']:g}) | {r['init_speed']:g} | {th_l} | {th_s} | {pb} | "
                   f"{1e3 * r['start_displacement_large']:.3g} | {dl} | "
                   f"{1e3 * r['displacement'][-1]['drift']:.3g} | {r['verdict']} |")
    return "\n".join(out) + "\n"


def plot(results, path):
    """T_h per species (the 1 s means check() took from series.csv) and the large spheres' rms
    relative displacement against time."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, (a, b) = plt.subplots(1, 2, figsize=(11, 4.2))
    for k, r in enumerate(results):
        c = f"C{k}"
        lab = f"{r['run']} ({r['phi_l']:g}, {r['phi_s']:g})"
        cv = r["curves"]
        if cv["T_h_t"]:
            a.semilogy(cv["T_h_t"], cv["T_h_large"], "-", color=c, label=f"{lab}, large")
            if r["N_s"]:
                a.semilogy(cv["T_h_t"], cv["T_h_small"], "--", color=c, label=f"{lab}, small")
        t = np.array(cv["t"])
        d = 1e3 * np.array(cv["rms_rel_large"])
        ok = (t > t[0]) & (d > 0) if len(t) else np.array([], bool)
        if ok.any():
            b.loglog(t[ok] - t[0], d[ok], "-", color=c, label=lab)
    a.set_xlabel("t [s]")
    a.set_ylabel("horizontal temperature T_h [m^2/s^2]")
    a.legend(fontsize=7)
    b.set_xlabel("time since the first dump frame [s]")
    b.set_ylabel("rms relative xy displacement, large [mm]")
    xs = np.array([0.1, 100.0])
    b.loglog(xs, 1.0 * np.sqrt(xs), ":", color="grey", label="slope 1/2 (diffusion)")
    b.legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(path, dpi=110)


def snapshots(folders, results, path):
    """Each run's start and end snapshots (the PNGs vibrated_mixture writes), one row per run."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.image as mpimg
    import matplotlib.pyplot as plt
    fig, ax = plt.subplots(len(folders), 2, figsize=(9, 4.4 * len(folders)), squeeze=False)
    for i, (folder, r) in enumerate(zip(folders, results)):
        for j, (name, label) in enumerate([("snapshot_start.png", "start"), ("snapshot_end.png", f"end, t = {r['t_end']:.4g} s")]):
            ax[i][j].axis("off")
            f = os.path.join(folder, name)
            if os.path.exists(f):
                ax[i][j].imshow(mpimg.imread(f))
            ax[i][j].set_title(f"{r['run']}: {label}", fontsize=9)
    fig.tight_layout()
    fig.savefig(path, dpi=90)


def run_rows(results):
    """--csv: one row per run and window of T_h (the quarters of the run): the window's T_h and
    contacts, and each species' rms relative xy displacement and the collective drift at its
    end [m]; the run's own values (start displacement [m], D [m^2/s], contact peak, T_h balanced
    over the drive's phase) repeated on each of its rows."""
    rows = []
    for r in results:
        pb = r.get("T_h_phase_balanced") or {}
        run = {"run": r["run"], "phi_l": r["phi_l"], "phi_s": r["phi_s"], "seed": r.get("seed"),
               "init_speed": r.get("init_speed"), "N_l": r.get("N_l"), "N_s": r["N_s"], "t_end": r["t_end"],
               "verdict": r["verdict"], "start_displacement_large": r.get("start_displacement_large"),
               "D_large": r.get("D_large"), "contact_peak": r.get("contact_peak"),
               "T_h_large_phase_balanced": pb.get("large"), "T_h_small_phase_balanced": pb.get("small") if r["N_s"] else None}
        if len(r["displacement"]) != len(r["windows"]) + 1:
            raise ValueError(f"{r['run']}: {len(r['windows'])} windows of T_h but {len(r['displacement'])} "
                             f"displacements (want the first frame and one at the end of each window)")
        for w, d in zip(r["windows"], r["displacement"][1:]):
            rows.append({**run, "window_s": w["window"], "T_h_large": w["T_h_large"],
                         "T_h_small": w["T_h_small"] if r["N_s"] else None,
                         "contacts_per_particle": w.get("contacts_per_particle"), "t_displacement": d.get("t"),
                         "rms_rel_large": d.get("rms_rel_1"), "rms_rel_small": d.get("rms_rel_2") if r["N_s"] else None,
                         "drift": d.get("drift")})
    return pd.DataFrame(rows)


def pooled_rows(groups):
    """--pooled-csv: one row per state point and quantity of the pooled table (mean, seed error,
    seeds with a value), in SI units."""
    rows = []
    for g in groups:
        for key, q in g.items():
            if isinstance(q, dict) and "mean" in q:
                rows.append({"point": g["point"], "phi_l": g["phi_l"], "phi_s": g["phi_s"],
                             "init_speed": g["init_speed"], "seeds": g["seeds"],
                             "t_end": " ".join(f"{t:g}" for t in g["t_end"]), "verdicts": "; ".join(g["verdicts"]),
                             "quantity": key, "mean": q["mean"], "seed_error": q["seed_error"], "n": q["n"]})
    return pd.DataFrame(rows)


def add_arguments(ap):
    ap.add_argument("runs", nargs="*", help="run directories (summary.json, series.csv, dump.lammpstrj)")
    ap.add_argument("--json", help="write the full results here")
    ap.add_argument("--markdown", help="write the table here")
    ap.add_argument("--pooled-json", help="write the seeds pooled per state point here")
    ap.add_argument("--csv", help="write one row per run and quarter of the run here (the tables' numbers, SI units)")
    ap.add_argument("--pooled-csv", help="write one row per state point and pooled quantity here")
    ap.add_argument("--add-results", metavar="JSON", action="append", default=[],
                    help="also pool the runs of an earlier --json output (runs no longer on disk; repeatable): "
                         "they join the tables, not the plot or the snapshots")
    ap.add_argument("--plot", help="draw T_h and the relative displacement against time here (PNG)")
    ap.add_argument("--snapshots", help="put each run's start and end snapshots side by side here (PNG)")


def run(args):
    if not args.runs and not args.add_results:
        args.error("needs run directories or --add-results")
    results = []
    for folder in args.runs:
        if not os.path.exists(os.path.join(folder, "summary.json")):
            print(f"granular.study regime: {folder}: no summary.json (not a finished run)", file=sys.stderr)
            return 2
        results.append(check(folder))
    need = {"run", "phi_l", "phi_s", "N_s", "t_end", "windows", "displacement", "verdict"}  # no seed before it was kept
    for path in args.add_results:
        try:
            earlier = json.load(open(path))
        except (OSError, ValueError) as e:
            print(f"granular.study regime: --add-results {path}: {e}", file=sys.stderr)
            return 2
        if not isinstance(earlier, list) or not all(isinstance(r, dict) and need <= set(r) for r in earlier):
            print(f"granular.study regime: --add-results {path}: not the output of --json (a list of runs, each with "
                  f"{', '.join(sorted(need))})", file=sys.stderr)
            return 2
        known = {r["run"] for r in results}
        for r in earlier:
            if r["run"] in known:
                print(f"granular.study regime: --add-results {path}: {r['run']} is already here (a run directory or an "
                      f"earlier file); the earlier one is kept", file=sys.stderr)
                continue
            results.append(dict(r, seed=r.get("seed"), D_large=r.get("D_large", float("nan")),
                                contact_peak=r.get("contact_peak")))
            known.add(r["run"])
    try:  # every refusal before the first output is written
        groups = pooled(results)
        run_table = run_rows(results) if args.csv else None
    except ValueError as e:
        print(f"granular.study regime: {e}", file=sys.stderr)
        return 2
    table = markdown(results)
    if any(g["seeds"] > 1 for g in groups):
        table += "\nSeeds pooled (mean +- seed error, the standard error of the mean over seeds):\n\n" + pooled_markdown(groups)
    print(table)
    if args.markdown:
        open(args.markdown, "w").write(table)
    on_disk = results[:len(args.runs)]
    if args.plot:
        plot(on_disk, args.plot)
    if args.snapshots:
        snapshots(args.runs, on_disk, args.snapshots)
    if args.json:  # the plot's inputs stay out: the JSON is the table's numbers
        slim = [{k: v for k, v in r.items() if k not in ("t0", "curves")} for r in results]
        json.dump(slim, open(args.json, "w"), indent=1, default=lambda x: x.tolist())
    if args.pooled_json:
        json.dump(groups, open(args.pooled_json, "w"), indent=1)
    if args.csv:
        run_table.to_csv(args.csv, index=False, float_format="%.9g")
    if args.pooled_csv:
        pooled_rows(groups).to_csv(args.pooled_csv, index=False, float_format="%.9g")
    return 0

