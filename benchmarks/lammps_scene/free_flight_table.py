#!/usr/bin/python3
"""Skipping free flight against stepping and LAMMPS at the ten ratio-3 state points.

For each point (L = 50 mm, dt = 3e-7 s, lammps-2021, the scene of benchmarks/lammps_scene):
  1. vibrated_mixture makes a random state and shakes it for whole drive periods (>= --t-shake),
     written as a LAMMPS data file (speed.make_state);
  2. the SAME number of steps from that file is timed, interleaved, --repeats times each:
     LAMMPS (serial, neighbour style bin), vibrated_mixture --free-flight step, and
     vibrated_mixture --free-flight skip (one thread each; summary.json ns_per_particle_step);
  3. the table holds medians of ns per particle-step, the median of the per-repeat ratios
     step/skip and LAMMPS/skip, and skip's awake fraction and events per sphere-step.
Run it on an otherwise idle machine.

Usage: /usr/bin/python3 benchmarks/lammps_scene/free_flight_table.py [--steps 50000] [--repeats 3] [--doc docs/free-flight-benchmark.md]
"""
from __future__ import annotations

import argparse
import datetime
import os
import statistics
import sys
import time

import interpreter_check  # noqa: F401,E402 (first: numpy or the interpreter to use)
import common  # noqa: E402
import speed  # noqa: E402

POINTS = [(0.55, 0.45), (0.55, 0.5), (0.55, 0.6), (0.55, 0.7), (0.55, 0.8),
          (0.2, 0.8), (0.2, 0.9), (0.2, 1.0), (0.2, 1.2), (0.2, 1.4)]


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--vm", default=common.DEFAULT_VM)
    ap.add_argument("--work", default="/tmp/free_flight_table")
    ap.add_argument("--steps", type=int, default=50000)
    ap.add_argument("--repeats", type=int, default=3)
    ap.add_argument("--t-shake", type=float, default=0.015)
    ap.add_argument("--points", type=int, nargs="+", default=list(range(len(POINTS))), help="indices into POINTS")
    ap.add_argument("--no-lammps", dest="lammps", action="store_false")
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--doc", help="write the table as markdown to this file")
    args = ap.parse_args()
    if args.lammps:
        speed.ensure_tools()
    t0 = time.time()
    os.makedirs(args.work, exist_ok=True)
    args.vm, vm_desc = common.snapshot_vm(args.vm, args.work)
    mach, load0 = common.machine(), common.loadavg()
    print(f"machine: {mach}\ngranular: {vm_desc}\nload average at start: {load0}", flush=True)
    rows = []
    for pi in args.points:
        phl, phs = POINTS[pi]
        sc = common.Scene(L=0.05, phi_large=phl, phi_small=phs)
        work = os.path.join(args.work, f"p{pi}")
        os.makedirs(work, exist_ok=True)
        data, info = speed.make_state(args.vm, sc, work, args.t_shake, args.seed)
        lr, st, sk = [], [], []
        for rep in range(args.repeats):  # interleaved: all three see the same machine load
            if args.lammps:
                lr.append(speed.time_lammps(sc, data, args.steps, work, f"r{rep}", "bin"))
            st.append(speed.time_granular(args.vm, sc, data, args.steps, work, f"step{rep}", 1, ["--free-flight", "step"]))
            sk.append(speed.time_granular(args.vm, sc, data, args.steps, work, f"skip{rep}", 1, ["--free-flight", "skip"]))
            print(f"({phl}, {phs}) repeat {rep}: " + (f"LAMMPS {lr[-1]['ns']:.1f}, " if lr else "") +
                  f"step {st[-1]['ns']:.2f}, skip {sk[-1]['ns']:.2f} ns/particle-step; load {common.loadavg()}", flush=True)
        med = lambda rs: statistics.median(r["ns"] for r in rs)  # noqa: E731
        ff = sorted(sk, key=lambda r: r["ns"])[len(sk) // 2]["free_flight"]
        rows.append(dict(point=(phl, phs), n=info["atoms"], lammps=med(lr) if lr else float("nan"), step=med(st),
                         skip=med(sk), step_over_skip=statistics.median(a["ns"] / b["ns"] for a, b in zip(st, sk)),
                         lammps_over_skip=statistics.median(a["ns"] / b["ns"] for a, b in zip(lr, sk)) if lr else float("nan"),
                         awake=ff.get("awake_fraction", float("nan")), events=ff.get("events_per_sphere_step", float("nan")),
                         all=[(a["ns"] if lr else None, b["ns"], c["ns"]) for a, b, c in zip(lr or [None] * len(st), st, sk)]))
    L = []
    p = L.append
    p(f"Machine: {mach}. granular: {vm_desc}, one thread. LAMMPS {common.lammps_version()} serial, neighbor bin. "
      f"L = 50 mm, dt = 3e-7 s, lammps-2021, {args.steps} timed steps from the same shaken state "
      f"(>= {args.t_shake} s of shaking), median of {args.repeats} interleaved repeats. "
      f"Load average {load0} at start, {common.loadavg()} at the end.")
    p("")
    p("| (phi_l, phi_s) | spheres | LAMMPS ns | step ns | skip ns | step/skip | LAMMPS/skip | awake fraction | events per sphere-step |")
    p("|---|---|---|---|---|---|---|---|---|")
    for r in rows:
        p(f"| ({r['point'][0]}, {r['point'][1]}) | {r['n']} | {r['lammps']:.1f} | {r['step']:.2f} | {r['skip']:.2f} | "
          f"{r['step_over_skip']:.2f} | {r['lammps_over_skip']:.2f} | {r['awake']:.4f} | {r['events']:.5f} |")
    p("")
    p("ns: ns per particle-step of the step loop (LAMMPS 'Loop time', granular summary.json ns_per_particle_step). "
      "Ratios: median over repeats of the ratio within each repeat. Awake fraction and events: summary.json "
      "free_flight of the median skip run.")
    p("")
    p(f"Total benchmark time {time.time() - t0:.0f} s.")
    report = "\n".join(L)
    print("\n" + report)
    if args.doc:
        with open(args.doc, "w") as f:
            f.write("# Skipping free flight: speed at the ten ratio-3 points\n\n")
            f.write(f"Generated by `benchmarks/lammps_scene/free_flight_table.py` on {datetime.date.today()}:\n\n```\n"
                    f"/usr/bin/python3 benchmarks/lammps_scene/free_flight_table.py {' '.join(sys.argv[1:])}\n```\n\n")
            f.write(report + "\n")
        print(f"wrote {args.doc}")


if __name__ == "__main__":
    main()
