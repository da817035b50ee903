#!/usr/bin/python3
"""Speed and memory of granular against LAMMPS on the paper's scenes.

For each scene (L = 50 mm, dt = 3e-7 s, lammps-2021):
  1. vibrated_mixture makes a random state and shakes it (--wall-motion lammps-wiggle) for the
     smallest whole number of drive periods >= --t-shake (0.015 s: 3 periods = 0.0212 s), so that
     the walls end where a new wiggle starts (z = 0 and H, at rest); its last dump frame becomes
     a LAMMPS data file (common.dump_to_data; spheres resting a micron inside a wall are moved
     back by their overlap, angular velocities and tangential histories start at zero);
  2. LAMMPS picks its faster neighbour style (bin or multi): best of two short trial runs each;
  3. the SAME number of steps is timed in LAMMPS (serial, `lmp -in scene.in`, "Loop time") and in
     granular (--init-from the same file, no dumps in the window; summary.json wall_seconds and
     ns_per_particle_step, which time the step loop only), interleaved, --repeats times each,
     every run under /usr/bin/time -v (peak RSS, CPU time);
  4. memory: peak RSS, and bytes per particle net of each program's fixed cost, measured on a
     tiny scene (L = 10 mm, 130 spheres) run the same way.
Prints medians of ns per particle-step and the ratio; with --doc writes a markdown report.

Usage: /usr/bin/python3 benchmarks/lammps_scene/speed.py [--steps 30000] [--repeats 3] [--doc docs/performance-lammps.md]
"""
from __future__ import annotations

import argparse
import datetime
import json
import math
import os
import shutil
import statistics
import subprocess
import sys
import time

import interpreter_check  # noqa: F401,E402 (first: numpy or the interpreter to use)
import common  # noqa: E402

SCENES = [  # name, phi_l, phi_s, d_s
    ("ratio 3, (0.2, 1.0)", 0.2, 1.0, 1e-3),
    ("ratio 3, (0.55, 0.6)", 0.55, 0.6, 1e-3),
    ("ratio 4, (0.2, 2.0)", 0.2, 2.0, 0.75e-3),
]


def apt_install(pkg):
    if subprocess.run(["apt-get", "install", "-y", pkg]).returncode != 0:
        subprocess.run(["apt-get", "update"], check=True)
        subprocess.run(["apt-get", "install", "-y", pkg], check=True)


def ensure_tools():
    if not os.path.exists(common.LMP):
        print("LAMMPS missing: installing Debian's package 'lammps'", flush=True)
        apt_install("lammps")
        common.LMP = shutil.which("lmp") or "/usr/bin/lmp"
    if not os.path.exists(common.TIME):
        print("/usr/bin/time missing: installing Debian's package 'time'", flush=True)
        apt_install("time")


def make_state(vm, sc: common.Scene, work: str, t_shake: float, seed: int) -> tuple[str, dict]:
    """Random state shaken by granular for whole drive periods, as a data file for both codes."""
    periods = math.ceil(t_shake / sc.period - 1e-9)
    nsteps = int(round(periods * sc.period / sc.dt))
    out = os.path.join(work, "shake")
    common.run_vm(vm, ["--L", repr(sc.L), "--phi-large", repr(sc.phi_large), "--phi-small", repr(sc.phi_small),
                       "--d-large", repr(sc.d_large), "--d-small", repr(sc.d_small), "--seed", str(seed),
                       "--init", "random", "--t-end", repr(nsteps * sc.dt), "--t-sample", repr((nsteps - 1) * sc.dt),
                       "--sample-every", str(nsteps), "--dump-every", str(nsteps), "--out", out, "--overwrite"]
                  + sc.vm_args(), os.path.join(work, "shake.log"))
    frame = common.last_dump_frame(os.path.join(out, "dump.lammpstrj"))
    if frame[0] != nsteps:
        raise RuntimeError(f"last dump frame is at step {frame[0]}, expected {nsteps}")
    data = os.path.join(work, "shaken.data")
    info = common.dump_to_data(frame, sc, data)
    info.update(shake_steps=nsteps, shake_time=nsteps * sc.dt, periods=periods,
                wall_at_end=sc.wall_lo(nsteps))
    return data, info


def time_lammps(sc, data, steps, work, tag, nstyle):
    log = os.path.join(work, f"lammps_{tag}.log")
    r = common.run_lmp(common.lmp_cmd(sc, data, steps, log, nstyle=nstyle, thermo=max(steps // 4, 1)), log, timed=True)
    r["ns"] = r["loop_time"] * 1e9 / (r["atoms"] * r["steps"])
    r["cpu_ns"] = (r["user_s"] + r["sys_s"]) * 1e9 / (r["atoms"] * r["steps"])
    text = open(log).read()
    r["breakdown"] = {}
    for sec in ("Pair", "Neigh", "Comm", "Output", "Modify", "Other"):
        for line in text.splitlines():
            if line.startswith(sec + " ") and "|" in line:
                r["breakdown"][sec] = float(line.split("|")[-1])
    return r


def time_granular(vm, sc, data, steps, work, tag, threads=1, extra=()):
    out = os.path.join(work, f"granular_{tag}")
    r = common.run_vm(vm, ["--threads", str(threads), "--thread-probe-steps", "0", "--init-from", data, "--out", out, "--overwrite", "--t-end", repr(steps * sc.dt),
                           "--t-sample", repr((steps - 1) * sc.dt), "--sample-every", str(steps),
                           "--dump-every", str(steps), "--checkpoint-every", str(10 * steps)] + sc.vm_args() + list(extra),
                      os.path.join(work, f"granular_{tag}.log"), timed=True)
    s = json.load(open(os.path.join(out, "summary.json")))
    n = s["particles"]["large"] + s["particles"]["small"]
    r.update(atoms=n, steps=s["steps"], loop_time=s["wall_seconds"], ns=s["ns_per_particle_step"],
             ns_from_wall=s["wall_seconds"] * 1e9 / (n * s["steps"]), threads=s["threads"])
    r["cpu_ns"] = (r["user_s"] + r["sys_s"]) * 1e9 / (n * s["steps"])
    perf = s.get("performance", {})  # newer builds: own memory estimate and a per-phase profile
    r["own_bpp"] = perf.get("memory_bytes_per_particle", float("nan"))
    r["profile"] = perf.get("profile_ns_per_particle_step", {})
    r["free_flight"] = s.get("free_flight", {})
    return r


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--vm", default=common.DEFAULT_VM)
    ap.add_argument("--work", default="/tmp/lammps_speed", help="work directory (overwritten)")
    ap.add_argument("--steps", type=int, default=30000, help="timed steps per run")
    ap.add_argument("--repeats", type=int, default=3)
    ap.add_argument("--t-shake", type=float, default=0.015)
    ap.add_argument("--trial-steps", type=int, default=5000, help="steps of each neighbour-style trial run (2 per style)")
    ap.add_argument("--nstyle", choices=["auto", "bin", "multi"], default="auto")
    ap.add_argument("--scenes", type=int, nargs="+", default=[0, 1, 2], help="indices into SCENES")
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--threads", type=int, nargs="+", default=[1],
                    help="granular thread counts to time; the first is compared with serial LAMMPS")
    ap.add_argument("--doc", help="write the report as markdown to this file")
    ap.add_argument("--no-memory-scene", dest="memory_scene", action="store_false",
                    help="skip the 45,554-sphere memory measurement")
    ap.add_argument("--memory-steps", type=int, default=300)
    args = ap.parse_args()
    ensure_tools()
    t0 = time.time()
    os.makedirs(args.work, exist_ok=True)
    args.vm, vm_desc = common.snapshot_vm(args.vm, args.work)
    mach = common.machine()
    lver = common.lammps_version()
    load0 = common.loadavg()
    cpu0 = common.cpu_times()
    print(f"machine: {mach}\nLAMMPS: {lver} ({common.LMP}), serial; granular: {vm_desc}\nload average at start: {load0}",
          flush=True)

    # Fixed memory cost of each program: a tiny scene run the same way.
    tiny = common.Scene(L=0.01)
    tw = os.path.join(args.work, "tiny")
    os.makedirs(tw, exist_ok=True)
    common.run_vm(args.vm, ["--L", repr(tiny.L), "--t-end", repr(10 * tiny.dt), "--t-sample", "0", "--sample-every", "10",
                            "--out", os.path.join(tw, "init"), "--overwrite"] + tiny.vm_args(), os.path.join(tw, "init.log"))
    tdata = os.path.join(tw, "init", "initial.data")
    base_l = time_lammps(tiny, tdata, 2000, tw, "base", "bin")
    base_g = time_granular(args.vm, tiny, tdata, 2000, tw, "base")
    print(f"fixed cost (tiny scene, {base_l['atoms']} spheres): LAMMPS {base_l['max_rss_kb'] / 1024:.1f} MB, "
          f"granular {base_g['max_rss_kb'] / 1024:.1f} MB peak RSS", flush=True)

    rows = []
    for si in args.scenes:
        name, phl, phs, ds = SCENES[si]
        sc = common.Scene(L=0.05, phi_large=phl, phi_small=phs, d_small=ds)
        work = os.path.join(args.work, f"scene{si}")
        os.makedirs(work, exist_ok=True)
        t1 = time.time()
        data, info = make_state(args.vm, sc, work, args.t_shake, args.seed)
        print(f"\n{name}: {info['atoms']} spheres, shaken {info['shake_time']:.4f} s ({info['periods']} periods, "
              f"{info['shake_steps']} steps) by granular in {time.time() - t1:.0f} s; {info['moved']} spheres moved "
              f"back inside the slab by at most {info['max_move']:.2e} m", flush=True)
        if args.nstyle == "auto":
            trial = {"bin": float("inf"), "multi": float("inf")}
            for k in range(2):  # alternate, keep the best of two: one run is at the mercy of other load
                for ns in trial:
                    trial[ns] = min(trial[ns], time_lammps(sc, data, args.trial_steps, work, f"trial_{ns}{k}", ns)["ns"])
            nstyle = min(trial, key=trial.get)
            print("  LAMMPS neighbour trial (ns/particle-step): " +
                  ", ".join(f"{k} {v:.1f}" for k, v in trial.items()) + f" -> {nstyle}", flush=True)
        else:
            nstyle, trial = args.nstyle, {}
        lr, gr, gt = [], [], {t: [] for t in args.threads[1:]}
        for rep in range(args.repeats):  # interleaved, so that both see the same machine load
            lr.append(time_lammps(sc, data, args.steps, work, f"r{rep}", nstyle))
            gr.append(time_granular(args.vm, sc, data, args.steps, work, f"r{rep}", args.threads[0]))
            for t in gt:
                gt[t].append(time_granular(args.vm, sc, data, args.steps, work, f"r{rep}_t{t}", t))
            print(f"  repeat {rep}: LAMMPS {lr[-1]['ns']:.1f} ns ({lr[-1].get('cpu_percent', 0):.0f}% CPU), "
                  f"granular {gr[-1]['ns']:.1f} ns ({args.threads[0]} thread)" +
                  "".join(f", {gt[t][-1]['ns']:.1f} ns ({t} threads)" for t in gt) +
                  f" per particle-step; load {common.loadavg()}", flush=True)
        n = info["atoms"]
        med = lambda rs, k: statistics.median(r[k] for r in rs)  # noqa: E731
        row = dict(name=name, n=n, steps=args.steps, nstyle=nstyle, trial=trial,
                   l_ns=med(lr, "ns"), g_ns=med(gr, "ns"), l_all=[r["ns"] for r in lr], g_all=[r["ns"] for r in gr],
                   l_cpu=med(lr, "cpu_ns"), g_cpu=med(gr, "cpu_ns"),
                   l_cpupct=med(lr, "cpu_percent") if all("cpu_percent" in r for r in lr) else float("nan"),
                   g_cpupct=med(gr, "cpu_percent_time"),
                   l_rss=max(r["max_rss_kb"] for r in lr) * 1024, g_rss=max(r["max_rss_kb"] for r in gr) * 1024,
                   l_lmpmb=lr[0].get("lammps_mbytes", float("nan")), breakdown=lr[0]["breakdown"],
                   g_threads=gr[0]["threads"], info=info, g_own_bpp=gr[0]["own_bpp"],
                   g_profile=sorted(gr, key=lambda r: r["ns"])[len(gr) // 2]["profile"],
                   g_more={t: (statistics.median(r["ns"] for r in v), v[0]["threads"], v[0]["max_rss_kb"] * 1024)
                           for t, v in gt.items()})
        row["l_bpp"] = (row["l_rss"] - base_l["max_rss_kb"] * 1024) / (n - base_l["atoms"])
        row["g_bpp"] = (row["g_rss"] - base_g["max_rss_kb"] * 1024) / (n - base_g["atoms"])
        rows.append(row)

    # Memory at the paper's largest scene (L = 100 mm, ratio 4, (0.2, 2.0): 45,554 spheres), where
    # LAMMPS's per-atom arrays (grown in chunks of 16384 atoms, AtomVec DELTA) no longer hide in its
    # fixed cost. Random state at rest, a few hundred steps: memory only, no timing.
    big = None
    if args.memory_scene:
        bs = common.Scene(L=0.1, phi_large=0.2, phi_small=2.0, d_small=0.75e-3)
        bw = os.path.join(args.work, "memory")
        os.makedirs(bw, exist_ok=True)
        common.run_vm(args.vm, ["--L", repr(bs.L), "--phi-large", repr(bs.phi_large), "--phi-small", repr(bs.phi_small),
                                "--d-small", repr(bs.d_small), "--t-end", repr(10 * bs.dt), "--t-sample", "0",
                                "--sample-every", "10", "--out", os.path.join(bw, "init"), "--overwrite"] + bs.vm_args(),
                      os.path.join(bw, "init.log"))
        bdata = os.path.join(bw, "init", "initial.data")
        ml = time_lammps(bs, bdata, args.memory_steps, bw, "mem", "bin")
        mg = time_granular(args.vm, bs, bdata, args.memory_steps, bw, "mem", args.threads[0])
        big = dict(n=ml["atoms"], l_rss=ml["max_rss_kb"] * 1024, g_rss=mg["max_rss_kb"] * 1024,
                   l_lmpmb=ml.get("lammps_mbytes", float("nan")), g_own=mg["own_bpp"])
        big["l_bpp"] = (big["l_rss"] - base_l["max_rss_kb"] * 1024) / (big["n"] - base_l["atoms"])
        big["g_bpp"] = (big["g_rss"] - base_g["max_rss_kb"] * 1024) / (big["n"] - base_g["atoms"])
        print(f"\nmemory scene L = 100 mm, ratio 4, (0.2, 2.0): {big['n']} spheres: peak RSS LAMMPS "
              f"{big['l_rss'] / 2**20:.1f} MB, granular {big['g_rss'] / 2**20:.1f} MB", flush=True)

    load1 = common.loadavg()
    cpu1 = common.cpu_times()
    busy = common.busy_fraction(cpu0, cpu1)
    L = []
    p = L.append
    p(f"Machine: {mach}. LAMMPS {lver} ({common.LMP}), serial (1 MPI rank, no OpenMP package in this build). "
      f"granular: {vm_desc}, --threads {args.threads[0]} (summary.json reports {rows[0]['g_threads'] if rows else '?'}). "
      f"dt = 3e-7 s, lammps-2021, L = 50 mm, {args.steps} timed steps per run from the same shaken state, "
      f"median of {args.repeats} interleaved repeats. Load average {load0} at start, {load1} at the end; "
      f"over the benchmark the machine's CPUs were {busy['busy']:.0%} busy (one benchmark process keeps "
      f"{1 / (os.cpu_count() or 1):.0%} busy; more means other work ran beside it), steal {busy['steal']:.1%}.")
    p("")
    p("| scene | spheres | LAMMPS neighbor | LAMMPS ns/particle-step | granular ns/particle-step | ratio LAMMPS/granular "
      "(medians) | median of paired ratios | ratio of minima | LAMMPS CPU-time ns | granular CPU-time ns | CPU-time ratio |")
    p("|---|---|---|---|---|---|---|---|---|---|---|")
    for r in rows:
        paired = statistics.median(a / b for a, b in zip(r["l_all"], r["g_all"]))
        p(f"| {r['name']} | {r['n']} | {r['nstyle']} | {r['l_ns']:.1f} ({', '.join(f'{x:.1f}' for x in r['l_all'])}) | "
          f"{r['g_ns']:.1f} ({', '.join(f'{x:.1f}' for x in r['g_all'])}) | {r['l_ns'] / r['g_ns']:.2f} | {paired:.2f} | "
          f"{min(r['l_all']) / min(r['g_all']):.2f} | "
          f"{r['l_cpu']:.1f} | {r['g_cpu']:.1f} | {r['l_cpu'] / r['g_cpu']:.2f} |")
    p("")
    if args.threads[1:]:
        p(f"granular with more OpenMP threads (same runs, interleaved; speed-up over {args.threads[0]} thread; "
          "threads as reported in summary.json):")
        p("")
        p("| scene | " + " | ".join(f"granular --threads {t}: ns/particle-step (speed-up, ratio LAMMPS/granular)"
                                    for t in args.threads[1:]) + " |")
        p("|---|" + "---|" * len(args.threads[1:]))
        for r in rows:
            p(f"| {r['name']} | " + " | ".join(
                f"{ns:.1f} ({r['g_ns'] / ns:.2f}x, {r['l_ns'] / ns:.2f}; reported threads {th})"
                for t, (ns, th, _) in r["g_more"].items()) + " |")
        p("")
    p("ns/particle-step: step-loop wall time / (spheres x steps): LAMMPS 'Loop time', granular summary.json "
      "ns_per_particle_step. CPU-time ns: user + sys time of the whole process (setup included) from "
      "/usr/bin/time -v (median), less sensitive to other load on the machine. In parentheses: every repeat, in "
      "order. Paired ratio: LAMMPS run / the granular run right after it, which cancels slow changes of the "
      "machine's load; the ratio of the fastest repeats is also little affected by other load.")
    p("")
    p("| scene | spheres | LAMMPS peak RSS | granular peak RSS | LAMMPS bytes/particle | granular bytes/particle | "
      "LAMMPS own estimate (MB/rank) | granular own estimate (bytes/particle) |")
    p("|---|---|---|---|---|---|---|---|")
    for r in rows:
        p(f"| {r['name']} | {r['n']} | {r['l_rss'] / 2**20:.1f} MB | {r['g_rss'] / 2**20:.1f} MB | {r['l_bpp']:.0f} | "
          f"{r['g_bpp']:.0f} | {r['l_lmpmb']:.2f} | {r['g_own_bpp']:.0f} |")
    if big:
        p(f"| memory only: L = 100 mm, ratio 4, (0.2, 2.0), random state at rest, {args.memory_steps} steps | {big['n']} | "
          f"{big['l_rss'] / 2**20:.1f} MB | {big['g_rss'] / 2**20:.1f} MB | {big['l_bpp']:.0f} | {big['g_bpp']:.0f} | "
          f"{big['l_lmpmb']:.2f} | {big['g_own']:.0f} |")
        p("")
        p(f"Total peak RSS per sphere at {big['n']} spheres: LAMMPS {big['l_rss'] / big['n']:.0f} bytes, granular "
          f"{big['g_rss'] / big['n']:.0f} bytes (ratio {big['l_rss'] / big['g_rss']:.2f}).")
    p("")
    p(f"bytes/particle = (peak RSS - peak RSS of the same program on a {base_l['atoms']}-sphere scene) / "
      f"(spheres - {base_l['atoms']}): the part that grows with N (arrays, neighbour lists, contact histories), "
      f"without the fixed cost of libraries (LAMMPS + MPI {base_l['max_rss_kb'] / 1024:.1f} MB, "
      f"granular {base_g['max_rss_kb'] / 1024:.1f} MB on the tiny scene). Own estimates: LAMMPS's 'Per MPI rank "
      "memory allocation' line (its arrays and neighbour pages, total), granular's summary.json "
      "performance.memory_bytes_per_particle (its simulation state, lists and histories). LAMMPS grows its "
      "per-atom arrays in chunks of 16384 atoms (local + ghost; AtomVec DELTA), so below about 12,000 spheres in "
      "this box its per-atom arrays are the same size as on the tiny scene and drop out of the difference: its "
      "bytes/particle at the L = 50 mm scenes count mostly neighbour pages and are noisy; the 45,554-sphere row is "
      "the one to compare.")
    p("")
    p("| scene | LAMMPS neighbour trial (ns/particle-step) | LAMMPS time breakdown (% of loop) | "
      "granular profile (ns/particle-step, median run) | shaken state |")
    p("|---|---|---|---|---|")
    for r in rows:
        tr = ", ".join(f"{k} {v:.1f}" for k, v in r["trial"].items()) or "not run"
        bd = ", ".join(f"{k} {v:.0f}" for k, v in r["breakdown"].items())
        gp = ", ".join(f"{k} {v:.1f}" for k, v in r["g_profile"].items()) or "not reported"
        inf = r["info"]
        p(f"| {r['name']} | {tr} | {bd} | {gp} | {inf['shake_time']:.4f} s ({inf['periods']} periods) of granular; "
          f"{inf['moved']} spheres moved inside by <= {inf['max_move']:.1e} m |")
    p("")
    p(f"Total benchmark time {time.time() - t0:.0f} s.")
    report = "\n".join(L)
    print("\n" + report)
    with open(os.path.join(args.work, "speed_report.md"), "w") as f:
        f.write(report + "\n")
    json.dump(rows, open(os.path.join(args.work, "speed.json"), "w"), indent=1, default=str)
    if args.doc:
        cmd = "/usr/bin/python3 benchmarks/lammps_scene/speed.py " + " ".join(
            a for a in sys.argv[1:])
        with open(args.doc, "w") as f:
            f.write("# Speed and memory against LAMMPS on the paper's scenes\n\n")
            f.write(f"Generated by `benchmarks/lammps_scene/speed.py` on {datetime.date.today()}. "
                    "Regenerate (about 5-10 minutes; run it on an otherwise idle machine: other load slows both "
                    "codes and the wall-clock numbers):\n\n")
            f.write(f"```\ncd /work/main && {cmd}\n```\n\n")
            f.write("Method: see the docstring of speed.py. Each scene is created by vibrated_mixture, shaken by "
                    "granular for >= 0.015 s, converted to a LAMMPS data file, and then both codes time the same "
                    "number of steps from that file with identical settings (LAMMPS: `scene.in`, pair granular "
                    "hertz/material + mindlin + tsuji, fix wall/gran with wiggle, fix nve/sphere, fix gravity, "
                    "skin 0.2 mm, neigh_modify delay 0 every 1 check yes).\n\n")
            f.write(report + "\n")
        print(f"wrote {args.doc}")


if __name__ == "__main__":
    main()
