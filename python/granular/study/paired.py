#!/usr/bin/env python3
"""Does the skip path order the large spheres faster than the step path? Paired continuations:
every banked state of a long series (granular.study long) goes on for SPAN seconds once with
--free-flight step and once with --free-flight skip, from the same checkpoint. Psi6 changes
slowly (seconds), so the two continuations of one state share most of it although their
trajectories part within milliseconds; the difference skip - step of Psi6 (and of the S(k) peak
and the contact peak of g(R)) over the span, averaged over the states, measures a bias of the
path with far less noise than independent seeds do (docs/free-flight.md, "Paired continuations").

    granular.study paired --series finding2 --build BUILD [--span 1] [--work /tmp/paired]
    granular.study paired --series finding2 --build BUILD --work /tmp/paired2 --chain-from /tmp/paired

BUILD holds examples/vibrated_mixture/vibrated_mixture and examples/structure_analysis/structure_analysis.
Runs that already finished in WORK (their summary.json) are not run again (it can be interrupted
and rerun). --chain-from starts a further round from the end states of an earlier round's step
continuations, so the rounds follow one step trajectory per state.
"""
import argparse
import math
import os
import re
import shutil
import subprocess
import sys

from . import bank
from . import reproduction as rp
from .runs import load_json, run_state
from .options import positive_float
from .stats import mean_err


def call(cmd, log):
    with open(log, "w") as f:
        r = subprocess.run(cmd, stdout=f, stderr=subprocess.STDOUT)
    if r.returncode != 0:
        sys.exit(f"granular.study paired: {' '.join(cmd)} failed (exit {r.returncode}); see {log}")


def span_of(folder):
    """(t0, t1) of a continuation in folder: a continued run (summary.json) started its fresh
    outputs at t0 and its checkpoint is at t1; a state not yet continued has t1 = None."""
    rs = run_state(folder)
    if rs is None:
        sys.exit(f"granular.study paired: {folder} holds no checkpoint.bin and config.json")
    if os.path.exists(os.path.join(folder, "summary.json")):
        return rs.outputs_from, rs.time
    return rs.time, None


def analyse(folder, analyse_prog):
    """Psi6, S(k) peak and g(R) contact peak over the frames of the continuation's dump."""
    t0, t1 = span_of(folder)
    out = rp.window_analysis(folder, analyse_prog, run_state(folder).dt, t0, t1, last=True)
    a = load_json(os.path.join(out, "summary.json"))
    return {"psi6": a["psi6"]["mean"], "S_max": a["sk"]["peak"]["S"], "g_contact": rp.rdf_peaks(out)["g_contact"]}


def add_arguments(ap):
    ap.add_argument("--series", required=True)
    ap.add_argument("--build", required=True, help="build folder with the example programs")
    ap.add_argument("--banks", default="data/banks", help="where the banked states live")
    ap.add_argument("--span", type=positive_float, default=1.0, help="seconds of each continuation (> 0)")
    ap.add_argument("--work", default="/tmp/paired_continuation")
    ap.add_argument("--only", default="", help="only the states whose names match this regular expression (to split the work over cores)")
    ap.add_argument("--chain-from", help="a WORK folder of an earlier round: start from its step continuations' end states")


def common_states(args):
    """The states both paths start from, in WORK/<mode>/<series>/: the banks, or the end states of
    an earlier round's step continuations."""
    for mode in ("skip", "step"):
        base = os.path.join(args.work, mode)
        if os.path.isdir(os.path.join(base, args.series)):
            continue
        if args.chain_from:  # the step continuations of an earlier round are the new common states
            src = os.path.join(args.chain_from, "step", args.series)
            for p in sorted(os.listdir(src)):
                d = os.path.join(base, args.series, p)
                os.makedirs(d)
                for f in ("checkpoint.bin", "config.json"):
                    shutil.copy2(os.path.join(src, p, f), d)
        else:
            bank.restore(argparse.Namespace(series=args.series, banks=args.banks, runs=base))


def run(args):
    vib = os.path.join(args.build, "examples", "vibrated_mixture", "vibrated_mixture")
    ana = os.path.join(args.build, "examples", "structure_analysis", "structure_analysis")
    for prog in (vib, ana):
        if not os.access(prog, os.X_OK):
            args.error(f"--build {args.build}: {prog} is not built")
    common_states(args)
    rows = []
    for p in sorted(p for p in os.listdir(os.path.join(args.work, "skip", args.series)) if re.search(args.only, p)):
        res = {}
        for mode in ("skip", "step"):
            d = os.path.join(args.work, mode, args.series, p)
            t0, t1 = span_of(d)
            if t1 is None:
                call([vib, "--resume", d, "--fresh-outputs", "--t-end", f"{t0 + args.span:g}", "--free-flight", mode],
                     os.path.join(args.work, f"{mode}-{p}.log"))
            res[mode] = analyse(d, ana)
        rows.append((p, res))
    keys = ("psi6", "S_max", "g_contact")
    print(f"{args.series}: {len(rows)} states, each continued {args.span:g} s on both paths")
    print("| state | " + " | ".join(f"{k} step | {k} skip" for k in keys) + " |")
    print("|---|" + "---|---|" * len(keys))
    for p, r in rows:
        print(f"| {p} | " + " | ".join(f"{r['step'][k]:.3f} | {r['skip'][k]:.3f}" for k in keys) + " |")
    for k in keys:
        d = [r["skip"][k] - r["step"][k] for _, r in rows if not (math.isnan(r["skip"][k]) or math.isnan(r["step"][k]))]
        if len(d) >= 2:
            m, e, n = mean_err(d)
            print(f"{k}: skip - step = {m:+.4f} +- {e:.4f} over {n} pairs (z {m / e if e > 0 else float('nan'):+.2f})")
    return 0
