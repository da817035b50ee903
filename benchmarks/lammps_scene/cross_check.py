#!/usr/bin/python3
"""Physics cross-check of granular against LAMMPS on the paper's vibrated scene.

For each seed:
  1. vibrated_mixture makes a random initial state (--init random) and writes it as initial.data;
  2. LAMMPS (scene.in: pair granular hertz/material + mindlin + tsuji, fix wall/gran with wiggle,
     fix nve/sphere, ONE run command) and vibrated_mixture --init-from initial.data
     (--wall-motion lammps-wiggle --convention lammps-2021) both shake the same state for t_end,
     and dump id type radius x y z vx vy vz on the same steps inside [t_sample, t_end];
  3. the same python code (common.frame_observables) computes from both dumps, per frame: T_h and
     T_z per species, pair contacts per particle (|r_ij| < R_i + R_j), wall contacts per particle
     (with the wiggle position at the frame's step) and mean heights; our summary.json is reported
     beside them.
Errors: frames are cut into blocks of whole drive periods (the sampling interval is chosen so that
an integer number of frames spans one period, so each block samples every phase equally); the error
of a mean is the standard error of the block means pooled over seeds, taking the largest over
blocks of 1, 2 and 4 periods and, with 3 or more seeds, the standard error of the seed means. The two codes' runs are independent, so the combined error is the
quadrature sum. Trajectories diverge chaotically: agreement can only be statistical.

Usage: /usr/bin/python3 benchmarks/lammps_scene/cross_check.py [--out DIR] [--seeds 1 2] ...
"""
from __future__ import annotations

import argparse
import concurrent.futures as cf
import json
import math
import os
import shlex
import time

import interpreter_check  # noqa: F401,E402 (first: numpy or the interpreter to use)
import numpy as np

import common  # noqa: E402

OBS = [("T_h_large", "T_h large [m^2/s^2]"), ("T_z_large", "T_z large [m^2/s^2]"),
       ("T_h_small", "T_h small [m^2/s^2]"), ("T_z_small", "T_z small [m^2/s^2]"),
       ("contacts_per_particle", "pair contacts per particle"),
       ("wall_contacts_per_particle", "wall contacts per particle"),
       ("z_mean_large", "mean height above wall, large [m]"), ("z_mean_small", "mean height above wall, small [m]")]
SUMMARY_KEYS = {"T_h_large": ("temperature", "large", "horizontal"), "T_z_large": ("temperature", "large", "vertical"),
                "T_h_small": ("temperature", "small", "horizontal"), "T_z_small": ("temperature", "small", "vertical"),
                "contacts_per_particle": ("contacts_per_particle",),
                "wall_contacts_per_particle": ("wall_contacts_per_particle",)}


def block_stats(series_per_seed: list[np.ndarray], frames_per_block: int) -> tuple[float, float, int]:
    """Mean and standard error from block means pooled over seeds (whole blocks only)."""
    means = []
    for s in series_per_seed:
        nb = len(s) // frames_per_block
        means += [s[b * frames_per_block:(b + 1) * frames_per_block].mean() for b in range(nb)]
    means = np.array(means)
    if len(means) < 2:
        return float(np.mean(np.concatenate(series_per_seed))), float("nan"), len(means)
    return float(means.mean()), float(means.std(ddof=1) / math.sqrt(len(means))), len(means)


def stats(series_per_seed, fpp):
    """Mean and error: the largest of the block errors (1, 2, 4 periods) and, with >= 3 seeds, the
    standard error of the seed means (the large spheres decorrelate over more than 4 periods, which
    only the seed-to-seed scatter sees)."""
    m, errs = None, []
    for k in (1, 2, 4):
        mk, ek, nb = block_stats(series_per_seed, k * fpp)
        if k == 1:
            m = mk
        if nb >= 4:
            errs.append(ek)
    if len(series_per_seed) >= 3:
        sm = np.array([s.mean() for s in series_per_seed])
        errs.append(float(sm.std(ddof=1) / math.sqrt(len(sm))))
    return m, max(errs), errs


def rel(a, b):
    return (a - b) / b if b else float("nan")


def zscore(d, e):
    return abs(d) / e if e > 0 else float("nan")


def verdict(z):
    if not np.isfinite(z):
        return "n/a"
    return "agree" if z < 2 else ("tension" if z < 3 else "DIFFER")


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--vm", default=common.DEFAULT_VM, help="vibrated_mixture binary")
    ap.add_argument("--out", default="/tmp/lammps_crosscheck", help="work directory (overwritten)")
    ap.add_argument("--L", type=float, default=0.05)
    ap.add_argument("--phi-large", type=float, default=0.2)
    ap.add_argument("--phi-small", type=float, default=1.0)
    ap.add_argument("--d-small", type=float, default=1e-3)
    ap.add_argument("--t-end", type=float, default=0.15, help="shaking time [s]")
    ap.add_argument("--t-sample", type=float, default=0.05, help="start of the sampling window [s]")
    ap.add_argument("--frames-per-period", type=int, default=20)
    ap.add_argument("--seeds", type=int, nargs="+", default=[1, 2])
    ap.add_argument("--jobs", type=int, default=2, help="simulations run at once")
    ap.add_argument("--nstyle", default="bin", help="LAMMPS neighbor style")
    ap.add_argument("--reuse", action="store_true", help="analyse existing runs in --out")
    ap.add_argument("--granular-args", default="", help="more vibrated_mixture options, e.g. '--free-flight skip'")
    args = ap.parse_args()
    scene_keys = ("L", "phi_large", "phi_small", "d_small", "t_end", "t_sample", "frames_per_period", "granular_args")
    pfile = os.path.join(args.out, "params.json")
    if args.reuse:  # analyse the runs with the scene they were made with, whatever the flags say
        for k, v in json.load(open(pfile)).items():
            setattr(args, k, v)
    else:
        os.makedirs(args.out, exist_ok=True)
        json.dump({k: getattr(args, k) for k in scene_keys}, open(pfile, "w"), indent=1)

    t0 = time.time()
    sc = common.Scene(L=args.L, phi_large=args.phi_large, phi_small=args.phi_small, d_small=args.d_small)
    period_steps = sc.period / sc.dt
    every = int(round(period_steps / args.frames_per_period))
    fpp = args.frames_per_period
    nsteps = int(round(args.t_end / sc.dt))
    # Frames sit on multiples of `every` (granular samples on step % every == 0). Keep a whole number
    # of drive periods: the last frame at or before t_end, the first so that nframes = k * fpp.
    last = (nsteps // every) * every
    first_min = int(math.ceil((args.t_sample / sc.dt - 0.5) / every)) * every
    periods = ((last - first_min) // every + 1) // fpp
    if periods < 2:
        raise SystemExit("the sampling window holds fewer than 2 drive periods: lengthen t_end - t_sample")
    first = last - (periods * fpp - 1) * every
    t_sample = first * sc.dt
    os.makedirs(args.out, exist_ok=True)
    if args.reuse:
        vm_desc = open(os.path.join(args.out, "binary.txt")).read().strip()
    else:
        args.vm, vm_desc = common.snapshot_vm(args.vm, args.out)
        open(os.path.join(args.out, "binary.txt"), "w").write(vm_desc + "\n")
    print(f"granular: {vm_desc}", flush=True)
    if args.granular_args:
        print(f"granular options: {args.granular_args}", flush=True)
    print(f"machine: {common.machine()}; LAMMPS {common.lammps_version()}; load {common.loadavg()}", flush=True)
    print(f"scene: L = {sc.L} m, (phi_l, phi_s) = ({sc.phi_large}, {sc.phi_small}), d_s = {sc.d_small}, "
          f"{nsteps} steps of {sc.dt} s, frames every {every} steps from step {first} to {last} "
          f"({fpp} frames = {fpp * every} steps per drive period of {period_steps:.1f} steps)", flush=True)

    # 1. initial states
    jobs = []
    for s in args.seeds:
        d = os.path.join(args.out, f"seed{s}")
        os.makedirs(d, exist_ok=True)
        data = os.path.join(d, "init", "initial.data")
        if not args.reuse:
            common.run_vm(args.vm, ["--L", repr(sc.L), "--phi-large", repr(sc.phi_large), "--phi-small",
                                    repr(sc.phi_small), "--d-large", repr(sc.d_large), "--d-small", repr(sc.d_small),
                                    "--seed", str(s), "--init", "random", "--t-end", repr(10 * sc.dt),
                                    "--t-sample", "0", "--sample-every", "10", "--out", os.path.join(d, "init"),
                                    "--overwrite"] + sc.vm_args(), os.path.join(d, "init.log"))
        lmp = common.lmp_cmd(sc, data, nsteps, os.path.join(d, "lammps.log"), nstyle=args.nstyle,
                             dump=os.path.join(d, "lammps.dump"), dfirst=first, devery=every, thermo=20000)
        gvm = ["--init-from", data, "--out", os.path.join(d, "granular"), "--overwrite", "--t-end", repr(args.t_end),
               "--t-sample", repr(t_sample), "--sample-every", str(every), "--dump-every", str(every),
               "--checkpoint-every", str(10 * nsteps)] + sc.vm_args() + shlex.split(args.granular_args)
        jobs.append(("lammps", s, lmp, os.path.join(d, "lammps.log")))
        jobs.append(("granular", s, gvm, os.path.join(d, "granular.log")))

    # 2. both codes, same state, same settings
    if not args.reuse:
        def work(job):
            code, s, cmd, log = job
            t = time.time()
            if code == "lammps":
                common.run_lmp(cmd, log)
            else:
                common.run_vm(args.vm, cmd, log)
            return code, s, time.time() - t
        with cf.ThreadPoolExecutor(args.jobs) as ex:
            for code, s, dt_wall in ex.map(work, jobs):
                print(f"  {code} seed {s}: {dt_wall:.0f} s", flush=True)

    # 3. observables from the dumps, one code for both
    series = {"granular": {}, "lammps": {}}
    summaries = []
    for s in args.seeds:
        d = os.path.join(args.out, f"seed{s}")
        st_l, ob_l = common.dump_series(os.path.join(d, "lammps.dump"), sc)
        st_g, ob_g = common.dump_series(os.path.join(d, "granular", "dump.lammpstrj"), sc)
        if not np.array_equal(st_l, st_g):
            raise SystemExit(f"seed {s}: the two dumps hold different steps: {st_l[:5]}... vs {st_g[:5]}...")
        for k in ob_l:
            series["lammps"].setdefault(k, []).append(ob_l[k])
            series["granular"].setdefault(k, []).append(ob_g[k])
        summaries.append(json.load(open(os.path.join(d, "granular", "summary.json"))))
        nframes = len(st_l)
    phases = (sc.omega * st_l * sc.dt) % (2 * math.pi)
    obs = [(k, label) for k, label in OBS if k in series["lammps"]]  # a scene may hold one species only

    # Our summary.json averages the same frames: it must equal our dump's analysis to rounding
    # (dump velocities have 9 digits); any larger gap is a bug in the program's observers.
    summary_check = {}
    for k, keys in SUMMARY_KEYS.items():
        if k not in series["granular"]:
            continue
        worst = 0.0
        for i, sm in enumerate(summaries):
            v = sm
            for kk in keys:
                v = v[kk]
            ref = float(series["granular"][k][i].mean())
            worst = max(worst, abs(v - ref) / abs(ref) if ref else abs(v))
        summary_check[k] = worst

    lines = []
    p = lines.append
    p(f"Scene: L = {sc.L} m, (phi_l, phi_s) = ({sc.phi_large}, {sc.phi_small}), d_l = {sc.d_large}, d_s = {sc.d_small}, "
      f"{summaries[0]['particles']['large']} + {summaries[0]['particles']['small']} spheres, "
      f"A = {sc.A} m, Omega = {sc.omega} rad/s (wiggle), dt = {sc.dt} s, lammps-2021, "
      f"shaken {nsteps * sc.dt:.4g} s ({nsteps} steps) from a random state; sampled {nframes} frames per seed "
      f"({nframes // fpp} drive periods) from t = {first * sc.dt:.5f} s (step {first}) every {every} steps "
      f"({fpp} frames per period); seeds {args.seeds}.")
    p("")
    p("Mean over all frames and seeds. Error: the largest of the standard errors of block means (blocks of 1, 2, 4 "
      "drive periods, pooled over seeds) and, with 3 or more seeds, of the seed means. Combined error = quadrature "
      "sum. Verdict: abs(diff)/error < 2 agree, < 3 tension, else DIFFER.")
    p("")
    p("| observable | granular (dump) | LAMMPS (dump) | diff (g - L) | rel. diff | combined error | abs(diff)/error | verdict | granular summary.json |")
    p("|---|---|---|---|---|---|---|---|---|")
    result = {}
    for k, label in obs:
        mg, eg, _ = stats(series["granular"][k], fpp)
        ml, el, _ = stats(series["lammps"][k], fpp)
        diff = mg - ml
        err = math.hypot(eg, el)
        z = zscore(diff, err)
        sj = ""
        if k in SUMMARY_KEYS:
            vals = []
            for sm in summaries:
                v = sm
                for kk in SUMMARY_KEYS[k]:
                    v = v[kk]
                vals.append(v)
            sj = f"{np.mean(vals):.4g}"
        result[k] = dict(granular=mg, granular_err=eg, lammps=ml, lammps_err=el, diff=diff, err=err, z=z)
        p(f"| {label} | {mg:.4g} ± {eg:.2g} | {ml:.4g} ± {el:.2g} | {diff:+.3g} | {rel(mg, ml):+.1%} | {err:.2g} | "
          f"{z:.2f} | {verdict(z)} | {sj} |")
    zm = np.array([result[k]["z"] for k, _ in obs])
    zm = zm[np.isfinite(zm)]
    p("")
    p(f"{len(zm)} comparisons: {np.count_nonzero(zm > 2)} beyond 2 sigma, {np.count_nonzero(zm > 3)} beyond 3 sigma; "
      f"chi^2/n = {np.mean(zm ** 2):.2f} (about 1 if the codes agree and the errors are right).")
    p("")
    p("granular summary.json against the same frames of granular's dump, largest relative difference over seeds: " +
      ", ".join(f"{k} {v:.1e}" for k, v in summary_check.items()) + ".")
    p("")
    # Per-seed means (a check of the error estimate: seeds are fully independent runs)
    p("Per-seed means (granular / LAMMPS):")
    p("")
    p("| observable | " + " | ".join(f"seed {s}" for s in args.seeds) + " |")
    p("|---|" + "---|" * len(args.seeds))
    for k, label in obs:
        cells = [f"{series['granular'][k][i].mean():.4g} / {series['lammps'][k][i].mean():.4g}"
                 for i in range(len(args.seeds))]
        p(f"| {label} | " + " | ".join(cells) + " |")
    p("")
    # Phase-resolved: the drive modulates T_z strongly; compare the cycle, not only its mean.
    nbins = 4
    p(f"Phase-resolved means (wall phase Omega t mod 2 pi in {nbins} bins; error as above, from blocks of 1, 2 and 4 "
      "periods of the frames in the bin):")
    p("")
    p("| observable | phase bin | granular | LAMMPS | diff/LAMMPS | abs(diff)/error |")
    p("|---|---|---|---|---|---|")
    bins = np.floor(phases / (2 * math.pi) * nbins).astype(int)
    fpb = max(fpp // nbins, 1)  # frames of one bin per period
    zs = []
    for k in ("T_z_small", "T_z_large", "T_h_small", "T_h_large", "contacts_per_particle", "wall_contacts_per_particle"):
        if k not in series["lammps"]:
            continue
        for b in range(nbins):
            m = bins == b
            mg, eg, _ = stats([a[m] for a in series["granular"][k]], fpb)
            ml, el, _ = stats([a[m] for a in series["lammps"][k]], fpb)
            z = zscore(mg - ml, math.hypot(eg, el))
            zs.append(z)
            lo, hi = 360 * b / nbins, 360 * (b + 1) / nbins
            p(f"| {k} | {lo:.0f}-{hi:.0f} deg | {mg:.4g} ± {eg:.2g} | {ml:.4g} ± {el:.2g} | {rel(mg, ml):+.1%} | {z:.2f} |")
    zs = np.array(zs)
    zs = zs[np.isfinite(zs)]
    p("")
    p(f"Phase-resolved: {len(zs)} comparisons, {np.count_nonzero(zs > 2)} beyond 2 sigma "
      f"(expected {0.0455 * len(zs):.1f} if all agree), {np.count_nonzero(zs > 3)} beyond 3 sigma "
      f"(expected {0.0027 * len(zs):.2f}); chi^2/n = {np.mean(zs ** 2):.2f}.")
    p("")
    p(f"granular: {vm_desc}.")
    p("")
    p(f"Machine: {common.machine()}. LAMMPS: {common.lammps_version()} ({common.LMP}). "
      f"Total script time {time.time() - t0:.0f} s.")
    report = "\n".join(lines)
    print()
    print(report)
    with open(os.path.join(args.out, "crosscheck_report.md"), "w") as f:
        f.write(report + "\n")
    with open(os.path.join(args.out, "crosscheck.json"), "w") as f:
        json.dump(result, f, indent=1)


if __name__ == "__main__":
    main()
