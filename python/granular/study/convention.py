#!/usr/bin/env python3
"""The coefficient convention at every ratio-3 point: the physical convention (rebounds at
e = 0.70, series convention_ratio3) against lammps-2021 (rebounds at ~0.78, the ratio3 rows of
docs/reproduction/results.csv), same points, seed, start, 5 s, analysis over 3-5 s.

Writes docs/reproduction/convention_all.csv (paired observables per point, the points that have
finished) and convention_all.png (contact peak, large-large contacts and Psi6 against phi_s for
both conventions), and prints a markdown table for docs/reproduction.md.

    python3 -m granular.study convention [--runs runs/sweep] [--out docs/reproduction]
"""
import csv
import os

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

from . import reproduction as rp  # noqa: E402

KEYS = ["g_contact", "g_outer", "ll_contacts", "psi6", "psi6_err", "psi6_local", "S_max", "T_h_large", "T_z_large"]


def reference_rows(path, error):
    """The ratio3 rows of a results.csv (granular.study reproduction), by point; a missing file is
    refused through error (exit 2)."""
    if not os.path.exists(path):
        error(f"{path}: no results.csv (written by granular.study reproduction) to compare with")
    with open(path) as f:
        return {r["point"]: r for r in csv.DictReader(f) if r["series"] == "ratio3"}


def add_arguments(ap):
    rp.add_run_arguments(ap)
    ap.add_argument("--out", default="docs/reproduction")
    ap.add_argument("--series", default="convention_ratio3")


def run(args):
    ref = reference_rows(os.path.join(args.out, "results.csv"), args.error)
    rows = []
    for folder in rp.points_of(args.runs, args.series):
        rec = rp.point_record(args.series, folder, args.analyse)
        base = ref.get(rec["point"])
        if base is None:
            continue
        row = {"point": rec["point"], "phi_l": rec["phi_l"], "phi_s": rec["phi_s"], "core_hours": rec["wall_seconds"] / 3600}
        for k in KEYS:
            row[f"{k}_lammps2021"] = float(base[k])
            row[f"{k}_physical"] = rec[k]
        rows.append(row)
    rows.sort(key=lambda r: (r["phi_l"], r["phi_s"]))
    rp.write_csv(os.path.join(args.out, "convention_all.csv"), rows)
    fig, axes = plt.subplots(1, 3, figsize=(13, 3.8))
    for ax, key, label in zip(axes, ["g_contact", "ll_contacts", "psi6"],
                              ["contact peak of g(R)", "large-large contacts per large sphere", "global Psi6"]):
        for phi_l, marker in ((0.2, "o"), (0.55, "s")):
            sel = [r for r in rows if abs(r["phi_l"] - phi_l) < 1e-9]
            if not sel:
                continue
            x = [r["phi_s"] for r in sel]
            for conv, style in (("lammps2021", "-"), ("physical", "--")):
                ax.plot(x, [r[f"{key}_{conv}"] for r in sel], style, marker=marker,
                        label=f"phi_l = {phi_l}, {conv.replace('lammps2021', 'lammps-2021')}")
        ax.set_xlabel("phi_s")
        ax.set_title(label)
    axes[0].legend(fontsize=7)
    rp.save(fig, os.path.join(args.out, "convention_all.png"))
    print("| point | contact peak (lammps-2021 / physical) | l-l contacts | Psi6 | local Psi6 | S_max | T_h large [m^2/s^2] | core-h |")
    print("|---|---|---|---|---|---|---|---|")
    for r in rows:
        def pair(k, fmt="{:.3g}"):
            return f"{fmt.format(r[k + '_lammps2021'])} / {fmt.format(r[k + '_physical'])}"
        print(f"| ({r['phi_l']}, {r['phi_s']}) | {pair('g_contact')} | {pair('ll_contacts')} | "
              f"{r['psi6_lammps2021']:.3f} / {r['psi6_physical']:.3f} +- {r['psi6_err_physical']:.3f} | {pair('psi6_local')} | "
              f"{pair('S_max')} | {pair('T_h_large')} | {r['core_hours']:.2f} |")
