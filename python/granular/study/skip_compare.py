#!/usr/bin/env python3
"""Skipping free flight against stepping: the same points, seeds, starts and options, once with
--free-flight step and once with --free-flight skip, as the runs of a series whose point names
are <point>_<step|skip>_s<seed> (workflow/series/skip_check.yaml, `snakemake -c2
all_skip_check`; runs/sweep/skip_check/). The trajectories part (chaos), so the comparison is
statistical: each observable is measured in the 1 s windows of the analysis interval (3-5 s)
of each run and averaged into the run's value; over the seeds of each path the mean and its
standard error follow, and the difference skip - step is reported in units of the combined
error. Only the runs of the series are pooled (seeds 1-5 of an earlier session are quoted in
docs/free-flight.md, not read here).

    python3 -m granular.study skip-compare [--runs runs/sweep] [--series skip_check] [--analyse build/.../structure_analysis]
"""
import functools
import json
import math
import os
import statistics
import sys

import pandas as pd

from . import reproduction as rp  # noqa: E402
from .runs import run_point  # noqa: E402
from .stats import mean_err  # noqa: E402

KEYS = [("g_contact", "contact peak of g(R)"), ("psi6", "global Psi6"), ("psi6_local", "local Psi6"),
        ("S_max", "S(k) peak"), ("ll_contacts", "large-large contacts per large sphere"),
        ("T_h_large", "T_h large [m^2/s^2]"), ("T_z_large", "T_z large"), ("T_h_small", "T_h small"),
        ("contacts_per_particle", "contacts per particle")]


@functools.lru_cache(maxsize=None)
def windows(folder, analyse, t0=3.0, t1=5.0):
    """Observables of each 1 s window of [t0, t1]."""
    s = rp.load_json(os.path.join(folder, "summary.json"))
    dt = float(s["parameters"]["dt"])
    out = []
    for w0 in range(int(t0), int(t1)):
        last = w0 + 1 >= t1
        wdir = rp.window_analysis(folder, analyse, dt, float(w0), float(w0 + 1), last=last)
        a = rp.load_json(os.path.join(wdir, "summary.json"))
        rec = {"psi6": a["psi6"]["mean"], "psi6_local": a.get("psi6_local", {}).get("mean", float("nan")),
               "S_max": a["sk"]["peak"]["S"]}
        rec.update(rp.rdf_peaks(wdir))
        rec["ll_contacts"], _ = rp.large_contacts(os.path.join(folder, "dump.lammpstrj"), round(w0 / dt),
                                                  round((w0 + 1) / dt) - (0 if last else 1))
        m = rp.series_window(os.path.join(folder, "series.csv"), float(w0), float(w0 + 1))
        for k in ("T_h_large", "T_z_large", "T_h_small", "contacts_per_particle"):
            rec[k] = m.get(k, float("nan"))
        out.append(rec)
    return out


def run_value(folder, analyse, key):
    """A run's value: the mean over its 1 s windows of 3-5 s."""
    return statistics.fmean(w[key] for w in windows(folder, analyse))


def paired_series(runs, series):
    """{point: {"step": [folders], "skip": [folders]}} of the finished runs of a series, by the
    state point and free-flight path of each run's config.json (a point labelled pl<phi_l>_ps<phi_s>),
    in the order of first appearance."""
    found = []
    base = os.path.join(runs, series)
    for n in sorted(os.listdir(base)) if os.path.isdir(base) else []:
        folder = os.path.join(base, n)
        where = run_point(folder)
        if where is None or not os.path.exists(os.path.join(folder, "summary.json")):
            continue
        mode = rp.load_json(os.path.join(folder, "config.json"))["free_flight"]
        if mode in ("step", "skip"):
            found.append({"point": f"pl{where[0]:g}_ps{where[1]:g}", "mode": mode, "folder": folder})
    found = pd.DataFrame(found, columns=["point", "mode", "folder"])
    return {point: {m: list(of_point.loc[of_point["mode"] == m, "folder"]) for m in ("step", "skip")}
            for point, of_point in found.groupby("point", sort=False)}


def add_arguments(ap):
    rp.add_run_arguments(ap)
    ap.add_argument("--series", default="skip_check", help="a series of step and skip runs (their config.json says which)")
    ap.add_argument("--json", help="write the comparison here")


def run(args):
    result = []
    groups = paired_series(args.runs, args.series)
    if not any(g["step"] and g["skip"] for g in groups.values()):
        print(f"skip_compare: no finished step and skip runs of one state point in "
              f"{os.path.join(args.runs, args.series)}", file=sys.stderr)
        return 2
    for point, g in groups.items():
        step, skip = g["step"], g["skip"]
        if not step or not skip:
            continue
        cost = {m: [rp.load_json(os.path.join(f, "summary.json")) for f in fs] for m, fs in (("step", step), ("skip", skip))}
        print(f"\n{point}: {len(step)} step runs ({statistics.fmean(c['ns_per_particle_step'] for c in cost['step']):.2f} "
              f"ns/particle-step), {len(skip)} skip runs ({statistics.fmean(c['ns_per_particle_step'] for c in cost['skip']):.2f}; "
              f"awake fraction {statistics.fmean(c['free_flight']['awake_fraction'] for c in cost['skip']):.4f}); "
              "not a benchmark: the runs shared the machine with other work")
        print("| observable (3-5 s; mean over seeds +- seed error) | step | skip | (skip - step) / combined error |")
        print("|---|---|---|---|")
        rows = {}
        for key, label in KEYS:
            step_values = [run_value(f, args.analyse, key) for f in step]
            skip_values = [run_value(f, args.analyse, key) for f in skip]
            (a, ea, _), (b, eb, _) = mean_err(step_values), mean_err(skip_values)
            z = (b - a) / math.hypot(ea, eb) if (ea > 0 or eb > 0) else float("nan")
            rows[key] = dict(step=a, step_err=ea, skip=b, skip_err=eb, z=z, step_values=step_values,
                             skip_values=skip_values)
            print(f"| {label} | {a:.4g} +- {ea:.2g} | {b:.4g} +- {eb:.2g} | {z:+.2f} |")
        result.append(dict(point=point, step_runs=len(step), skip_runs=len(skip), observables=rows))
    if args.json:
        json.dump(result, open(args.json, "w"), indent=1)
    return 0

