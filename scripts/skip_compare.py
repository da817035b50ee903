#!/usr/bin/env python3
"""Skipping free flight against stepping over 5 s: the same points, seed, start and options
(the series convention_ratio3, physical convention), once with --free-flight step (that
series) and once with --free-flight skip (runs/sweep/skip_check/<point>, made with the options
of the step run plus --free-flight skip). The trajectories part (chaos), so the comparison is
statistical: each observable is measured in the 1 s windows of the analysis interval (3-5 s)
of each run, its error is the standard error over those windows, and the difference
skip - step is reported in units of the combined error.

    python3 scripts/skip_compare.py [--runs runs/sweep] [--analyse build/.../structure_analysis]
"""
import argparse
import json
import math
import os
import statistics
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import reproduction as rp  # noqa: E402

KEYS = [("g_contact", "contact peak of g(R)"), ("psi6", "global Psi6"), ("psi6_local", "local Psi6"),
        ("S_max", "S(k) peak"), ("ll_contacts", "large-large contacts per large sphere"),
        ("T_h_large", "T_h large [m^2/s^2]"), ("T_z_large", "T_z large"), ("T_h_small", "T_h small"),
        ("contacts_per_particle", "contacts per particle")]


def series_window(path, t0, t1):
    """Means of the series.csv columns over t0 <= time < t1."""
    d = rp.read_csv(path)
    sel = (d["time"] >= t0 - 1e-12) & (d["time"] < t1 - 1e-12)
    return {k: float(v[sel].mean()) for k, v in d.items() if k != "time" and sel.any()}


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
        m = series_window(os.path.join(folder, "series.csv"), float(w0), float(w0 + 1))
        for k in ("T_h_large", "T_z_large", "T_h_small", "contacts_per_particle"):
            rec[k] = m.get(k, float("nan"))
        out.append(rec)
    return out


def mean_err(ws, key):
    v = [w[key] for w in ws]
    return statistics.fmean(v), (statistics.stdev(v) / math.sqrt(len(v)) if len(v) > 1 else float("nan"))


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--runs", default="runs/sweep")
    ap.add_argument("--step-series", default="convention_ratio3")
    ap.add_argument("--skip-series", default="skip_check")
    ap.add_argument("--analyse", default="build/examples/structure_analysis/structure_analysis")
    ap.add_argument("--json", help="write the comparison here")
    args = ap.parse_args(argv)
    result = []
    for name in sorted(os.listdir(os.path.join(args.runs, args.skip_series))):
        skip = os.path.join(args.runs, args.skip_series, name)
        step = os.path.join(args.runs, args.step_series, name)
        if not (os.path.exists(os.path.join(skip, "summary.json")) and os.path.exists(os.path.join(step, "summary.json"))):
            continue
        ws, wk = windows(step, args.analyse), windows(skip, args.analyse)
        ss, sk = rp.load_json(os.path.join(step, "summary.json")), rp.load_json(os.path.join(skip, "summary.json"))
        print(f"\n{name}: step {ss['wall_seconds']:.0f} s ({ss['ns_per_particle_step']:.2f} ns/particle-step), "
              f"skip {sk['wall_seconds']:.0f} s ({sk['ns_per_particle_step']:.2f}); awake fraction "
              f"{sk['free_flight']['awake_fraction']:.4f}")
        print("| observable (3-5 s, 1 s windows) | step | skip | (skip - step) / combined error |")
        print("|---|---|---|---|")
        rows = {}
        for key, label in KEYS:
            (a, ea), (b, eb) = mean_err(ws, key), mean_err(wk, key)
            z = (b - a) / math.hypot(ea, eb) if ea > 0 or eb > 0 else float("nan")
            rows[key] = dict(step=a, step_err=ea, skip=b, skip_err=eb, z=z)
            print(f"| {label} | {a:.4g} +- {ea:.2g} | {b:.4g} +- {eb:.2g} | {z:+.2f} |")
        result.append(dict(point=name, step_ns=ss["ns_per_particle_step"], skip_ns=sk["ns_per_particle_step"],
                           awake=sk["free_flight"]["awake_fraction"], observables=rows))
    if args.json:
        json.dump(result, open(args.json, "w"), indent=1)


if __name__ == "__main__":
    main()
