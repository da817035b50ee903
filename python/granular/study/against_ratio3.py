#!/usr/bin/env python3
"""Series against the binary ratio-3 points: the same (phi_l, phi_s), the same 5 s protocol
(analysis over the last 2 s), read from the ratio3 rows of docs/reproduction/results.csv.

The paper's checks of items 4 of issue 12: bidisperse spheres (+-10%, series bidisperse) and the
separated start (series bidisperse_separated) should reach the states of the binary mixture. For
each point finished in any of --series, writes one row per point with each series' observables
to <out>/<name>.csv, plots the contact peak of g(R), the large-large contacts and Psi6 (with its
patch null) against phi_s to <out>/<name>.png, and prints a markdown table. The large-large
contacts are also given over 1-2 s (`ll_contacts_early_<series>`), against the analysis window,
to show whether a start (the separated one) is still relaxing.

    python3 -m granular.study ratio3 [--runs runs/sweep] [--analyse BIN] [--out docs/reproduction]
                                      [--reference docs/reproduction/results.csv] [--series bidisperse bidisperse_separated] [--name bidisperse]
"""
import math
import os

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import pandas as pd  # noqa: E402

from . import convention as cc  # noqa: E402
from . import reproduction as rp  # noqa: E402

KEYS = ["g_contact", "g_outer", "R_outer", "ll_contacts", "psi6", "psi6_err", "psi6_null_p95", "psi6_local", "S_max",
        "T_h_large", "T_z_large"]


def key_of(phi_l, phi_s):
    return (round(float(phi_l), 6), round(float(phi_s), 6))


def add_arguments(ap):
    rp.add_run_arguments(ap)
    ap.add_argument("--out", default="docs/reproduction")
    ap.add_argument("--reference", default="docs/reproduction/results.csv", help="the ratio3 rows to compare with")
    ap.add_argument("--series", nargs="+", default=["bidisperse", "bidisperse_separated"])
    ap.add_argument("--name", default="bidisperse", help="base name of the csv and png written to --out")


def point_records(args):
    """One row per analysed point folder of each series: its state point (key_of), its series and
    its quantities (KEYS, core_hours, N, dt, and ll_contacts_early: the first second of sampling
    against the analysis window, is the state still changing?). Object columns: a count stays an int."""
    records = []
    for series in args.series:
        for folder in rp.points_of(args.runs, series):  # the analysed points only
            rec = rp.point_record(series, folder, args.analyse)
            phi_l, phi_s = key_of(rec["phi_l"], rec["phi_s"])
            early = rp.large_contacts(os.path.join(folder, "dump.lammpstrj"), round(1.0 / rec["dt"]), round(2.0 / rec["dt"]))[0]
            records.append({"phi_l": phi_l, "phi_s": phi_s, "series": series, **{k: rec[k] for k in KEYS},
                            "core_hours": rec["wall_seconds"] / 3600, "N": rec["N_l"] + rec["N_s"], "dt": rec["dt"],
                            "ll_contacts_early": early})
    return pd.DataFrame(records, dtype=object)


def point_table(records, ref):
    """One row per state point (sorted): <quantity>_<series> for every series (NaN where a series
    lacks the point; a point twice in a series: its last folder) and <key>_ratio3 of the reference."""
    last = records.drop_duplicates(["phi_l", "phi_s", "series"], keep="last")
    wide = last.pivot(index=["phi_l", "phi_s"], columns="series").sort_index()
    wide.columns = [f"{q}_{series}" for q, series in wide.columns]
    for key in KEYS:
        wide[f"{key}_ratio3"] = [float(ref[k][key]) if k in ref and key in ref[k] and ref[k][key] != "" else math.nan
                                 for k in wide.index]
    cols = sorted(wide.columns)
    return [{"phi_l": k[0], "phi_s": k[1], **{c: v[c] for c in cols}} for k, v in zip(wide.index, wide.to_dict("records"))]


def figure(args, rows, names):
    fig, axes = plt.subplots(1, 3, figsize=(13, 3.8))
    for ax, key, label in zip(axes, ["g_contact", "ll_contacts", "psi6"],
                              ["contact peak of g(R)", "large-large contacts per large sphere", "global Psi6"]):
        for phi_l, marker in ((0.2, "o"), (0.55, "s")):
            sel = [r for r in rows if abs(r["phi_l"] - phi_l) < 1e-9]
            for name, style in zip(names, ("-", "--", ":", "-.")):
                pts = [(r["phi_s"], r.get(f"{key}_{name}", math.nan)) for r in sel]
                pts = [p for p in pts if not math.isnan(p[1])]
                if pts:
                    ax.plot(*zip(*pts), style, marker=marker, label=f"phi_l = {phi_l}, {name}")
            if key == "psi6":
                pts = [(r["phi_s"], r.get(f"psi6_null_p95_{args.series[0]}", math.nan)) for r in sel]
                pts = [p for p in pts if not math.isnan(p[1])]
                if pts:
                    ax.plot(*zip(*pts), color="grey", lw=0.8, marker=marker, ms=3, label=f"phi_l = {phi_l}, patch null p95")
        ax.set_xlabel("phi_s")
        ax.set_title(label)
    axes[0].legend(fontsize=6)
    rp.save(fig, os.path.join(args.out, f"{args.name}.png"))


def markdown(args, rows, names):
    def cell(r, key, fmt="{:.3g}"):
        return " / ".join("-" if math.isnan(r.get(f"{key}_{n}", math.nan)) else fmt.format(r[f"{key}_{n}"]) for n in names)

    print(f"values: {' / '.join(names)}")
    print("| point | contact peak | outer peak (R/d_l) | l-l contacts | l-l contacts at 1-2 s | Psi6 | Psi6 null p95 | S_max | core-h |")
    print("|---|---|---|---|---|---|---|---|---|")
    for r in rows:
        ch = " / ".join(f"{r[f'core_hours_{n}']:.2f}" for n in args.series if not math.isnan(r[f"core_hours_{n}"]))
        nulls = " / ".join("-" if math.isnan(r.get(f"psi6_null_p95_{n}", math.nan)) else f"{r[f'psi6_null_p95_{n}']:.3f}"
                           for n in args.series)
        early = " / ".join("-" if math.isnan(r.get(f"ll_contacts_early_{n}", math.nan)) else f"{r[f'll_contacts_early_{n}']:.3g}"
                           for n in args.series)
        print(f"| ({r['phi_l']}, {r['phi_s']}) | {cell(r, 'g_contact')} | {cell(r, 'g_outer')} ({cell(r, 'R_outer', '{:.2f}')}) | "
              f"{cell(r, 'll_contacts')} | {early} | {cell(r, 'psi6', '{:.3f}')} | {nulls} | {cell(r, 'S_max')} | {ch} |")


def run(args):
    ref = {key_of(r["phi_l"], r["phi_s"]): r for r in cc.reference_rows(args.reference, args.error).values()}
    rows = point_table(point_records(args), ref)
    rp.write_csv(os.path.join(args.out, f"{args.name}.csv"), rows)
    names = ["ratio3"] + args.series
    figure(args, rows, names)
    markdown(args, rows, names)
