#!/usr/bin/env python3
"""Summary of free_flight_paired's per-pair lines (one or more logs, pooled): for T_h small,
T_h large and pair contacts, the mean of skip/step - 1 over the pairs, its standard error, and
the lag-1 autocorrelation of successive pairs of each chain (pairs start 0.02 s apart on one
chain, so their slow state overlaps; a correlation near 0 means the standard error stands),
and the standard error from batch means of 8 successive pairs as a check.

    granular.study paired-summary docs/free-flight/paired_seed2.txt docs/free-flight/paired_seed3.txt
"""
import re
import statistics

from .stats import mean_err

PATTERNS = {"T_h small": r"T_h small step \S+ skip \S+ \(([-+\d.]+)%\)", "T_h large": r"T_h large ([-+\d.]+)%",
            "pair contacts": r"pair contacts ([-+\d.]+)%", "T_z large": r"T_z large ([-+\d.]+)%", "T_z small": r"T_z small ([-+\d.]+)%"}


def lag1(v):
    m = statistics.fmean(v)
    den = sum((x - m) ** 2 for x in v)
    return sum((a - m) * (b - m) for a, b in zip(v, v[1:])) / den if den > 0 else float("nan")


def add_arguments(ap):
    ap.add_argument("logs", nargs="+", help="free_flight_paired logs (one chain each), pooled")


def run(args):
    chains = [open(p).read() for p in args.logs]
    for key, rx in PATTERNS.items():
        per = [[float(m.group(1)) for m in re.finditer(rx, c)] for c in chains]
        allv = [x for c in per for x in c]
        if len(allv) < 2:
            print(f"{key}: fewer than 2 pairs")
            continue
        m, e, n = mean_err(allv)
        rho = statistics.fmean(lag1(c) for c in per if len(c) > 2)
        batches = [statistics.fmean(c[i:i + 8]) for c in per for i in range(0, len(c) - 7, 8)]
        _, eb, n_b = mean_err(batches)
        print(f"{key:14s} skip/step - 1 = {m:+.3f}% +- {e:.3f}% over {n} pairs (z {m / e:+.2f}); "
              f"lag-1 correlation {rho:+.2f}; batch-means error {eb:.3f}% ({n_b} batches of 8)")
    return 0
