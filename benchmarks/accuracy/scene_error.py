#!/usr/bin/python3
"""Time-step (and reduced-stiffness) error of the vibrated scene's observables.

One shared initial state: vibrated_mixture shakes the scene (default L = 50 mm, (0.2, 1.0),
lammps-2021) for a whole number of drive periods at dt = 1e-7 s; its last dump frame becomes a
LAMMPS data file (z relative to the floor, which is at V = 0 again after whole periods). Then, for
every (E factor, dt) of the grid and every replica, vibrated_mixture runs from that file for
--t-end seconds and samples from --t-sample on: per-species granular temperatures T_h, T_z,
contacts per particle (summary.json, series.csv), g(R) of the large spheres (structure_analysis
on the dump frames of the window) and its first-peak height, wall and CPU time.

Statistics. Trajectories at different dt diverge chaotically, so errors are compared
statistically. Replica 0 starts from the file itself; replica k > 0 from the same file with every
velocity component perturbed by a Gaussian of --perturb m/s (1e-5 by default, 1e-4 of the thermal
speed: the "same" initial state; chaos amplifies it to independent fast fluctuations within a few
ms, inside the discarded transient of 9.6 ms). The window is 7 drive periods. For each observable the error of (E, dt) is the mean over replicas of the
paired difference x(E, dt, r) - x(ref, r) divided by the reference mean; its standard error comes
from the spread of these paired differences, pooled over all (E, dt) (each has only a few
replicas). |error| < 2 SE is reported as "within noise". The reference is E x 1, dt = 1e-7 s.

Outputs (--out, default benchmarks/accuracy/results): scene_runs.csv (one row per run),
scene_errors.csv (one row per (E, dt) and observable), scene_meta.json (machine, commands,
choices). Work files (dumps, run folders) go to --work (default /tmp/granular_accuracy).

Runs one vibrated_mixture at a time (single thread by default).
"""
import argparse
import csv
import hashlib
import json
import math
import os
import platform
import shlex
import shutil
import subprocess
import sys
import time
from pathlib import Path
try:  # the first python3 on the PATH may lack them: name the interpreter instead of a traceback
    import numpy as np
except ModuleNotFoundError as missing:
    print(f"{sys.argv[0]}: {sys.executable} has no {missing.name}; run it with /usr/bin/python3 "
          f"(Debian's python3-numpy: scripts/install_deps.sh)", file=sys.stderr)
    sys.exit(2)

ROOT = Path(__file__).resolve().parents[2]
BUILT_VM = ROOT / "build/examples/vibrated_mixture/vibrated_mixture"
BUILT_SA = ROOT / "build/examples/structure_analysis/structure_analysis"
VM, SA = BUILT_VM, BUILT_SA  # replaced by copies in --work/bin, so that one binary runs everything

A, OMEGA, H = 0.31e-3, 890.0, 3.5e-3  # vibrated_mixture's defaults (the paper's Gamma = 25)
PERIOD = 2 * math.pi / OMEGA
SAMPLE_DT = 1.2e-4  # sample interval [s]: a whole number of steps for every dt of the grid
DUMP_DT = 1.2e-3  # dump interval [s]

# dt grids [units of 1e-7 s]: every entry divides SAMPLE_DT. For reduced E the contact time grows
# as E^(-2/5) (x2.51 for E/10, x6.31 for E/100), so the grids extend up to the stability bound
# t_c/5 that vibrated_mixture enforces (4.0e-6 s and 1.0e-5 s).
GRID = {1.0: [1, 2, 3, 5, 8, 12], 0.1: [3, 5, 8, 12, 20, 30, 40], 0.01: [8, 12, 20, 30, 50, 75, 100]}
QUICK_GRID = {1.0: [1, 3, 12], 0.1: [5, 30], 0.01: [20, 100]}

OBSERVABLES = ["T_h_large", "T_z_large", "T_h_small", "T_z_small", "contacts_per_particle", "g_peak", "g_shell"]
G_RANGE = (0.95, 1.6)  # first shell of the large spheres' g(R), R in units of d_l (contact peak and the one beyond)


def log(*a):
    print("scene_error:", *a, file=sys.stderr, flush=True)


def run_timed(cmd, cwd=None):
    """Run a command; return (returncode, wall seconds, stderr + stdout text). CPU time: ChildCPU."""
    t0 = time.monotonic()
    p = subprocess.Popen(cmd, cwd=cwd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    out, err = p.communicate()
    wall = time.monotonic() - t0
    return p.returncode, wall, err + out


class ChildCPU:
    """CPU time (user + system) of finished children, as differences of RUSAGE_CHILDREN."""

    def __init__(self):
        self.last = self._now()

    @staticmethod
    def _now():
        import resource
        r = resource.getrusage(resource.RUSAGE_CHILDREN)
        return r.ru_utime + r.ru_stime

    def lap(self):
        now = self._now()
        d, self.last = now - self.last, now
        return d


def shake(args, work):
    """The shared initial state: shake --shake-periods drive periods at dt = 1e-7 s."""
    d = work / "shake"
    steps = int(round(args.shake_periods * PERIOD / 1e-7))
    t_end = steps * 1e-7
    cmd = [str(VM), "--L", str(args.L), "--phi-large", "0.2", "--phi-small", "1.0", "--convention", "lammps-2021",
           "--dt", "1e-7", "--t-end", repr(t_end), "--t-sample", repr(t_end - 1e-4), "--sample-every", str(steps),
           "--dump-every", str(steps), "--checkpoint-every", "1000000000", "--seed", str(args.seed),
           "--threads", str(args.threads), "--out", str(d), "--overwrite"]
    if args.reuse and (d / "summary.json").exists() and json.load(open(d / "summary.json"))["steps"] == steps:
        log("reusing", d)
    else:
        log("shaking:", " ".join(shlex.quote(c) for c in cmd))
        rc, wall, err = run_timed(cmd)
        if rc != 0:
            sys.exit("scene_error: shake run failed:\n" + err)
        log(f"shake done in {wall:.0f} s")
    return d, steps, t_end, cmd


def read_last_frame(path):
    with open(path) as f:
        lines = f.read().split("\n")
    starts = [i for i, l in enumerate(lines) if l.startswith("ITEM: TIMESTEP")]
    i = starts[-1]
    step = int(lines[i + 1])
    n = int(lines[i + 3])
    bounds = [list(map(float, lines[i + 5 + k].split())) for k in range(3)]
    cols = lines[i + 8].split()[2:]
    a = np.loadtxt(lines[i + 9:i + 9 + n])
    return step, bounds, cols, a


def write_data(path, a, cols, L, z_shift, rng=None, perturb=0.0):
    """Dump frame -> LAMMPS data file (atom_style sphere) with velocities. Returns #clamped."""
    c = {k: j for j, k in enumerate(cols)}
    ids, types, r = a[:, c["id"]].astype(int), a[:, c["type"]].astype(int), a[:, c["radius"]]
    x = np.mod(a[:, c["x"]], L)
    y = np.mod(a[:, c["y"]], L)
    z = a[:, c["z"]] - z_shift
    # vibrated_mixture --init-from refuses spheres that overlap a wall (z - r < 0 or z + r > H);
    # a running state has a few in contact with the floor (overlap ~1 um): lift them to touching.
    lo, hi = r * (1 + 1e-12), H - r * (1 + 1e-12)
    clamped = int(np.sum((z < lo) | (z > hi)))
    z = np.clip(z, lo, hi)
    v = a[:, [c["vx"], c["vy"], c["vz"]]].copy()
    if rng is not None and perturb > 0:
        v += rng.normal(0.0, perturb, v.shape)
    with open(path, "w") as f:
        f.write("# granular accuracy benchmark: shared initial state\n\n")
        f.write(f"{len(ids)} atoms\n{types.max()} atom types\n\n")
        f.write(f"0 {L!r} xlo xhi\n0 {L!r} ylo yhi\n0 {H!r} zlo zhi\n\nAtoms # sphere\n\n")
        for k in range(len(ids)):
            f.write(f"{ids[k]} {types[k]} {2 * r[k]!r} 1000 {x[k]!r} {y[k]!r} {z[k]!r} 0 0 0\n")
        f.write("\nVelocities\n\n")
        for k in range(len(ids)):
            f.write(f"{ids[k]} {v[k, 0]!r} {v[k, 1]!r} {v[k, 2]!r} 0 0 0\n")
    return clamped


def g_peak(rdf_csv, r_lo, r_hi):
    """First-peak height of g(R): the largest g with bin centre in [r_lo, r_hi] (units of d_l), its g_err
    and R; and the mean g over the same range (a steadier measure of the first shell)."""
    d = np.genfromtxt(rdf_csv, delimiter=",", names=True)
    m = (d["r_over_d"] >= r_lo) & (d["r_over_d"] <= r_hi)
    k = np.argmax(d["g"][m])
    return float(d["g"][m][k]), float(d["g_err"][m][k]), float(d["r_over_d"][m][k]), float(d["g"][m].mean())


def startup_cpu(args, work, data, cpu):
    """CPU seconds of a vibrated_mixture run without steps worth counting (reading the data file,
    building the lists, writing initial.data and the PNG snapshots): subtracted from each run's
    CPU time so that the cost is per simulated second."""
    d = work / "startup"
    cmd = [str(VM), "--init-from", str(data), "--dt", "1e-7", "--t-end", "1e-6", "--t-sample", "0",
           "--sample-every", "10", "--checkpoint-every", "1000000000", "--threads", str(args.threads),
           "--out", str(d), "--overwrite"]
    cpu.lap()
    best = float("inf")
    for _ in range(3):
        rc, wall, err = run_timed(cmd)
        c = cpu.lap()
        if rc != 0:
            sys.exit("scene_error: start-up probe failed:\n" + err)
        best = min(best, c)
    shutil.rmtree(d, ignore_errors=True)
    return best


def one_run(args, work, data, Ef, dt_units, rep, cpu):
    dt = dt_units * 1e-7
    name = f"E{Ef:g}_dt{dt_units:g}e-7_r{rep}"
    d = work / "runs" / name
    sample_every = int(round(SAMPLE_DT / dt))
    dump_every = int(round(DUMP_DT / dt))
    cmd = [str(VM), "--init-from", str(data), "--E", repr(3e9 * Ef), "--dt", repr(dt), "--t-end", repr(args.t_end),
           "--t-sample", repr(args.t_sample), "--sample-every", str(sample_every), "--dump-every", str(dump_every),
           "--checkpoint-every", "1000000000", "--threads", str(args.threads), "--out", str(d), "--overwrite"]
    row = {"E_factor": Ef, "dt_s": dt, "replica": rep, "status": "ok"}
    if not (args.reuse and (d / "summary.json").exists() and (d / "cpu_seconds").exists()):
        rc, wall, err = run_timed(cmd)
        c = cpu.lap()
        if rc != 0 or not (d / "summary.json").exists():
            row["status"] = "failed: " + (err.strip().splitlines() or ["?"])[-1][:200]
            log(name, row["status"])
            return row, cmd
        (d / "cpu_seconds").write_text(f"{c}\n")
    s = json.load(open(d / "summary.json"))
    row["cpu_seconds"] = float((d / "cpu_seconds").read_text())
    row["wall_seconds"] = s["wall_seconds"]
    row["ns_per_particle_step"] = s["ns_per_particle_step"]
    n = s["particles"]["large"] + s["particles"]["small"]
    row["particles"] = n
    row["steps"] = s["steps"]
    row["frames"] = s["frames"]
    row["T_h_large"] = s["temperature"]["large"]["horizontal"]
    row["T_z_large"] = s["temperature"]["large"]["vertical"]
    row["T_h_small"] = s["temperature"]["small"]["horizontal"]
    row["T_z_small"] = s["temperature"]["small"]["vertical"]
    row["contacts_per_particle"] = s["contacts_per_particle"]
    sa = d / "structure"
    if not (sa / "rdf.csv").exists():
        r = subprocess.run([str(SA), "--type", "1", "--rdf-bin", str(args.rdf_bin), "--quiet", "--out", str(sa),
                            str(d / "dump.lammpstrj")], capture_output=True, text=True)
        if r.returncode != 0:
            row["status"] = "structure_analysis failed: " + r.stderr.strip()[-200:]
            return row, cmd
    row["g_peak"], row["g_peak_err"], row["g_peak_R"], row["g_shell"] = g_peak(sa / "rdf.csv", *G_RANGE)
    # Block standard errors inside the run (series.csv), for comparison with the replica spread.
    ser = np.genfromtxt(d / "series.csv", delimiter=",", names=True)
    w = ser[ser["time"] >= args.t_sample - 0.5 * dt]
    nb = args.blocks
    for k in ["T_h_large", "T_z_large", "T_h_small", "T_z_small", "contacts_per_particle"]:
        blocks = np.array([b.mean() for b in np.array_split(w[k], nb)])
        row[k + "_block_se"] = float(blocks.std(ddof=1) / math.sqrt(nb))
    if not args.keep_dumps:
        (d / "dump.lammpstrj").unlink(missing_ok=True)
        for f in ["checkpoint.bin", "snapshot_start.png", "snapshot_end.png", "initial.data"]:
            (d / f).unlink(missing_ok=True)
    return row, cmd


def aggregate(rows, replicas):
    """Paired errors against the reference (E x 1, dt = 1e-7), pooled replica noise."""
    ok = [r for r in rows if r["status"] == "ok"]
    ref = {r["replica"]: r for r in ok if r["E_factor"] == 1.0 and abs(r["dt_s"] - 1e-7) < 1e-12}
    configs = sorted({(r["E_factor"], r["dt_s"]) for r in rows}, key=lambda c: (-c[0], c[1]))
    out = []
    for o in OBSERVABLES:
        ref_mean = np.mean([ref[k][o] for k in ref])
        # pooled variance of paired differences over all configs but the reference itself
        diffs, dof = 0.0, 0
        per = {}
        for c in configs:
            rs = {r["replica"]: r for r in ok if (r["E_factor"], r["dt_s"]) == c}
            pairs = [rs[k][o] - ref[k][o] for k in rs if k in ref]
            per[c] = (pairs, [rs[k][o] for k in rs])
            if c != (1.0, 1e-7) and len(pairs) > 1:
                diffs += np.var(pairs, ddof=1) * (len(pairs) - 1)
                dof += len(pairs) - 1
        var_d = diffs / dof if dof else float("nan")
        # spread between replicas at the same (E, dt): the noise of one run
        vs, vdof = 0.0, 0
        for c in configs:
            vals = per[c][1]
            if len(vals) > 1:
                vs += np.var(vals, ddof=1) * (len(vals) - 1)
                vdof += len(vals) - 1
        var_run = vs / vdof if vdof else float("nan")
        for c in configs:
            pairs, vals = per[c]
            if not vals:
                out.append({"E_factor": c[0], "dt_s": c[1], "observable": o, "n": 0, "status": "failed"})
                continue
            mean = float(np.mean(vals))
            if c == (1.0, 1e-7):
                err, se = 0.0, 0.0
            elif pairs:
                err = float(np.mean(pairs) / ref_mean)
                se = float(math.sqrt(var_d / len(pairs)) / abs(ref_mean))
            else:
                err, se = float("nan"), float("nan")
            out.append({"E_factor": c[0], "dt_s": c[1], "observable": o, "n": len(vals), "mean": mean,
                        "ref_mean": float(ref_mean), "rel_error": err, "rel_error_se": se,
                        "run_noise_rel": float(math.sqrt(var_run) / abs(ref_mean)),
                        "within_noise": bool(abs(err) < 2 * se) if c != (1.0, 1e-7) else True,
                        "status": "ok"})
    return out


def dt_auto_choice(Ef, L):
    """What --dt auto picks for this scene at stiffness E x Ef (from its stderr line)."""
    with_tmp = Path(os.environ.get("TMPDIR", "/tmp")) / f"granular_accuracy_dtauto_{os.getpid()}"
    cmd = [str(VM), "--L", repr(L), "--E", repr(3e9 * Ef), "--dt", "auto", "--t-end", "2e-5", "--t-sample", "0",
           "--out", str(with_tmp), "--overwrite"]
    r = subprocess.run(cmd, capture_output=True, text=True)
    shutil.rmtree(with_tmp, ignore_errors=True)
    line = next((l for l in r.stderr.splitlines() if "--dt auto" in l), r.stderr.strip()[-300:])
    try:
        dt = float(line.split("dt = ")[1].split(" s")[0])
    except (IndexError, ValueError):
        dt = None
    return dt, line, cmd


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--L", type=float, default=0.05, help="box side [m] (0.025 or 0.05)")
    ap.add_argument("--replicas", type=int, default=4)
    ap.add_argument("--perturb", type=float, default=1e-5, help="velocity perturbation of replicas > 0 [m/s]")
    ap.add_argument("--shake-periods", type=int, default=7, help="drive periods of shaking at dt = 1e-7 s")
    ap.add_argument("--t-sample", type=float, default=80 * SAMPLE_DT, help="start of the window [s]")
    ap.add_argument("--t-end", type=float, default=80 * SAMPLE_DT + 7 * PERIOD,
                    help="end of the run [s] (default: a window of 7 drive periods)")
    ap.add_argument("--blocks", type=int, default=7, help="blocks per run for the in-run standard error")
    ap.add_argument("--rdf-bin", type=float, default=0.1, help="g(R) bin width [d_l]")
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--threads", type=int, default=1)
    ap.add_argument("--quick", action="store_true", help="a few grid points only (a smoke test)")
    ap.add_argument("--reuse", action="store_true", help="keep finished runs found in --work")
    ap.add_argument("--keep-dumps", action="store_true")
    ap.add_argument("--work", default="/tmp/granular_accuracy")
    ap.add_argument("--out", default=str(ROOT / "benchmarks/accuracy/results"))
    args = ap.parse_args()
    global VM, SA
    for exe in (BUILT_VM, BUILT_SA):
        if not exe.exists():
            sys.exit(f"scene_error: {exe} not built (cmake --build build --target {exe.name})")
    work, out = Path(args.work), Path(args.out)
    work.mkdir(parents=True, exist_ok=True)
    out.mkdir(parents=True, exist_ok=True)
    # Run copies: a rebuild of build/ during the ~20 minutes must not mix two binaries.
    (work / "bin").mkdir(exist_ok=True)
    binaries = {}
    for exe in (BUILT_VM, BUILT_SA):
        dst = work / "bin" / exe.name
        if not (args.reuse and dst.exists()):
            shutil.copy2(exe, dst)
        binaries[exe.name] = {"sha256": hashlib.sha256(dst.read_bytes()).hexdigest(),
                              "built": time.strftime("%Y-%m-%d %H:%M:%S", time.gmtime(exe.stat().st_mtime)) + " UTC"}
    VM, SA = work / "bin" / BUILT_VM.name, work / "bin" / BUILT_SA.name
    git = subprocess.run(["git", "-C", str(ROOT), "rev-parse", "HEAD"], capture_output=True, text=True).stdout.strip()
    t_script = time.monotonic()
    cpu = ChildCPU()

    shake_dir, shake_steps, t_shake, shake_cmd = shake(args, work)
    cpu.lap()
    step, bounds, cols, frame = read_last_frame(shake_dir / "dump.lammpstrj")
    assert step == shake_steps, (step, shake_steps)
    z_shift = A * math.sin(OMEGA * t_shake)  # the floor's height at the end of the shake
    rng = np.random.default_rng(12345)
    datas, clamped = [], None
    for rep in range(args.replicas):
        p = work / f"initial_r{rep}.data"
        c = write_data(p, frame, cols, args.L, z_shift, rng if rep > 0 else None, args.perturb)
        clamped = c if clamped is None else clamped
        datas.append(p)
    log(f"initial state: step {step} (t = {t_shake:.7f} s = {t_shake / PERIOD:.5f} periods), floor at "
        f"{z_shift:.3g} m, {clamped} spheres lifted off the walls to contact")

    startup = startup_cpu(args, work, datas[0], cpu)
    log(f"start-up CPU time of one run (subtracted from each run's CPU time): {startup:.2f} s")

    grid = QUICK_GRID if args.quick else GRID
    rows, cmds = [], {}
    jobs = [(Ef, dtu, rep) for Ef in grid for dtu in grid[Ef] for rep in range(args.replicas)]
    for k, (Ef, dtu, rep) in enumerate(jobs):
        t0 = time.monotonic()
        row, cmd = one_run(args, work, datas[rep], Ef, dtu, rep, cpu)
        if row["status"] == "ok":
            row["cpu_seconds_stepping"] = max(row["cpu_seconds"] - startup, 0.0)
            row["cpu_s_per_simulated_s"] = row["cpu_seconds_stepping"] / args.t_end
            row["cpu_ns_per_particle_step"] = row["cpu_seconds_stepping"] * 1e9 / (row["particles"] * row["steps"])
        rows.append(row)
        cmds[(Ef, dtu)] = cmd
        log(f"[{k + 1}/{len(jobs)}] E x {Ef:g}, dt = {dtu:g}e-7, replica {rep}: {row['status']}"
            + (f", T_h_small {row['T_h_small']:.5g}, g_peak {row['g_peak']:.3f}, cpu {row['cpu_seconds']:.1f} s"
               if row["status"] == "ok" else "") + f" ({time.monotonic() - t0:.0f} s)")

    errs = aggregate(rows, args.replicas)
    keys = sorted({k for r in rows for k in r}, key=lambda k: (k not in ("E_factor", "dt_s", "replica", "status"), k))
    with open(out / "scene_runs.csv", "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=keys)
        w.writeheader()
        w.writerows(rows)
    ekeys = ["E_factor", "dt_s", "observable", "n", "mean", "ref_mean", "rel_error", "rel_error_se", "run_noise_rel",
             "within_noise", "status"]
    with open(out / "scene_errors.csv", "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=ekeys)
        w.writeheader()
        w.writerows(errs)

    auto = {}
    for Ef in grid:
        dt, line, cmd = dt_auto_choice(Ef, args.L)
        auto[str(Ef)] = {"dt_s": dt, "message": line, "command": " ".join(cmd)}
    try:
        model = next(l.split(":", 1)[1].strip() for l in open("/proc/cpuinfo") if l.startswith("model name"))
    except (OSError, StopIteration):
        model = platform.processor()
    lscpu = subprocess.run(["lscpu"], capture_output=True, text=True).stdout
    lscpu_model = next((l.split(":", 1)[1].strip() for l in lscpu.splitlines() if l.startswith("Model name")), model)
    meta = {"script": "benchmarks/accuracy/scene_error.py", "argv": sys.argv, "args": vars(args),
            "git_head": git, "binaries": binaries, "startup_cpu_seconds": startup,
            "machine": {"lscpu_model_name": lscpu_model, "cpus": os.cpu_count(), "load_average_at_end": os.getloadavg()},
            "shake_command": " ".join(shlex.quote(c) for c in shake_cmd), "shake_steps": shake_steps,
            "t_shake_s": t_shake, "floor_shift_m": z_shift, "spheres_lifted_off_walls": clamped,
            "run_command_example": " ".join(shlex.quote(c) for c in cmds.get((1.0, 1), next(iter(cmds.values())))),
            "grid_dt_units_1e-7": {str(k): v for k, v in grid.items()}, "observables": OBSERVABLES,
            "g_range_over_d": list(G_RANGE), "dt_auto": auto,
            "script_wall_seconds": time.monotonic() - t_script}
    json.dump(meta, open(out / "scene_meta.json", "w"), indent=2)
    log(f"done in {time.monotonic() - t_script:.0f} s; results in {out}/")


if __name__ == "__main__":
    main()
