#!/usr/bin/python3
"""Run LAMMPS and both granular engines from one banked state (a dense, ordered or disordered
state of a long run), for the statistics of docs/lammps-crosscheck.md ("Dense states").

  1. The bank (a .tar.xz of a run folder with checkpoint.bin and config.json, or such a folder)
     is continued for --t-resume (default 0.1 s, one dump interval of the study's runs) with
     `vibrated_mixture --resume DIR --fresh-outputs`; its last dump frame becomes the shared
     LAMMPS data file (common.dump_to_data): z shifted by -A sin(Omega t), so that the paper's
     wall V(t) = A sin(Omega t) sits at 0 as LAMMPS's wiggle A (1 - cos Omega t) starts; wall
     overlaps kept; spins and tangential histories zero (both codes start them so; the set-up
     evaluation is LAMMPS's: docs/model.md, "The set-up evaluation").
  2. Realisation k > 0 moves sphere id k by 1e-9 m along x (k = 0 is the frame as it is).
  3. LAMMPS (scene.in, ONE run command) and vibrated_mixture --init-from (--free-flight step
     and skip; --convention lammps-2021 --wall-motion lammps-wiggle, the bank's dt) run for
     --t-run simulated seconds and dump on the same steps, every --dump-every steps.
  4. timing.json: wall and CPU (user + system) seconds, and both per simulated second, for each
     code, with the machine and its load (CPU seconds are the figure to plan with on a shared
     machine). The observables and their comparison with errors come from the dumps:
     `PYTHONPATH=build/python /usr/bin/python3 -m granular.study dense RUNS --out DIR`, for
     RUNS/<state>/r<k>/<code>/ = this script's --out of each realisation and code.

Usage:
  /usr/bin/python3 benchmarks/lammps_scene/banked_state.py BANK --out DIR [--t-run 0.05]
      [--realisation 0] [--codes lammps step skip] [--dump-every 25000] [--vm PATH]
  /usr/bin/python3 benchmarks/lammps_scene/banked_state.py --from-data DATA --config CONFIG --out DIR ...

With --from-data, step 1 is skipped: the data file (for example a run's initial.data, for the
formation of order from a disordered start) is used as it is, with the scene of CONFIG (the
config.json of the run it comes from).

Runs one code after another (one core each). Use /usr/bin/python3 (numpy, scipy).
"""
from __future__ import annotations

import argparse
import json
import math
import os
import shutil
import subprocess
import sys
import tarfile
import time

import interpreter_check  # noqa: F401,E402 (first: numpy or the interpreter to use)
import common  # noqa: E402

PERTURBATION = 1e-9  # m, along x, of sphere id k in realisation k


def unpack(bank: str, work: str) -> str:
    """The bank as a run folder of its own under work (a folder bank is copied, never touched)."""
    dst = os.path.join(work, "bank")
    if os.path.exists(dst):
        shutil.rmtree(dst)
    if os.path.isdir(bank):
        os.makedirs(dst)
        for name in ("checkpoint.bin", "config.json"):
            shutil.copy2(os.path.join(bank, name), dst)
    else:
        with tarfile.open(bank) as t:
            if hasattr(tarfile, "data_filter"):
                t.extractall(dst, filter="data")
            else:  # Python before 3.11.4
                t.extractall(dst)
        if not os.path.exists(os.path.join(dst, "checkpoint.bin")):  # a tarball of the folder itself
            inner = [d for d in os.listdir(dst) if os.path.isdir(os.path.join(dst, d))]
            if len(inner) != 1:
                raise ValueError(f"{bank}: no checkpoint.bin at its top or in one folder")
            dst = os.path.join(dst, inner[0])
    for name in os.listdir(dst):  # --fresh-outputs starts the outputs empty
        if name not in ("checkpoint.bin", "config.json"):
            os.remove(os.path.join(dst, name))
    return dst


def scene_of(config: dict) -> common.Scene:
    """Both codes' parameters from the bank's config.json."""
    return common.Scene(L=config["L"], H=config["H"], d_large=config["d_large"], d_small=config["d_small"],
                        phi_large=config["phi_large"], phi_small=config["phi_small"], E=config["E"], e=config["e"],
                        nu=config["nu"], mu=config["mu"], rho=config["rho"], A=config["amplitude"],
                        omega=config["omega"], g=config["g"], dt=config["dt"], skin=config["skin"])


def shared_state(vm: str, run: str, sc: common.Scene, t_resume: float, realisation: int, work: str) -> dict:
    """Continue the bank, and write its last frame as the data file of this realisation."""
    t_end = json.load(open(os.path.join(run, "config.json")))["t_end"] + t_resume
    common.run_vm(vm, ["--resume", run, "--fresh-outputs", "--t-end", repr(t_end)], os.path.join(work, "resume.log"))
    step, c, box = common.last_dump_frame(os.path.join(run, "dump.lammpstrj"))
    if realisation > 0:
        k = int((c["id"] == realisation).nonzero()[0][0])
        c["x"][k] += PERTURBATION
    data = os.path.join(work, f"state_r{realisation}.data")
    t = step * sc.dt
    info = common.dump_to_data((step, c, box), sc, data, z_shift=-sc.A * math.sin(sc.omega * t), keep_wall_overlaps=True)
    info.update(data=data, time=t, realisation=realisation)
    return info


def data_state(data: str, config: str, realisation: int, work: str) -> tuple[common.Scene, dict]:
    """A data file given as it is (--from-data, e.g. the initial.data of a run at t = 0, for
    the formation of order from disorder): copied as this realisation's data file, sphere id k
    moved by 1e-9 m in realisation k; the run's config.json goes to work/bank/ for the scene and
    for the analysis, as a bank's would."""
    cfg = json.load(open(config))
    os.makedirs(os.path.join(work, "bank"), exist_ok=True)
    shutil.copy2(config, os.path.join(work, "bank", "config.json"))
    out = os.path.join(work, f"state_r{realisation}.data")
    if realisation > 0:
        common.moved_data(data, out, realisation, PERTURBATION)
    else:
        shutil.copy2(data, out)
    return scene_of(cfg), {"data": out, "from_data": os.path.abspath(data), "time": 0.0, "realisation": realisation}


def run_code(code: str, vm: str, sc: common.Scene, data: str, nsteps: int, every: int, work: str) -> dict:
    """One code from the data file; returns its wall and CPU (user + system) times."""
    log = os.path.join(work, f"{code}.log")
    t0 = time.monotonic()
    if code == "lammps":
        tv = common.run_lmp(common.lmp_cmd(sc, data, nsteps, log, dump=os.path.join(work, "lammps.dump"), dfirst=every,
                                           devery=every, thermo=max(every, 10000)), log, timed=True)
    else:
        tv = common.run_vm(vm, common.vm_from_data_args(sc, data, os.path.join(work, f"granular_{code}"), nsteps, every,
                                                        code), log, timed=True)
    wall, sim = time.monotonic() - t0, nsteps * sc.dt
    cpu = tv.get("user_s", float("nan")) + tv.get("sys_s", 0.0)
    return {"wall_s": wall, "cpu_s": cpu, "simulated_s": sim, "wall_s_per_simulated_s": wall / sim,
            "cpu_s_per_simulated_s": cpu / sim}


def first_steps(vm: str, sc: common.Scene, data: str, n: int, work: str) -> dict:
    """Every code for n steps, dumped at every step: max |v - v_LAMMPS| over all spheres after 1,
    10 and n steps, per engine (granular's dump has 9 digits: about 5e-10 m/s is its floor)."""
    sub = os.path.join(work, "first_steps")
    os.makedirs(sub, exist_ok=True)
    log = os.path.join(sub, "lammps.log")
    cmd = common.lmp_cmd(sc, data, n, log, dump=os.path.join(sub, "lammps.dump"), dfirst=1, devery=1, thermo=n)
    common.run_lmp(cmd + ["-var", "dumpfloat", "%.17g"], log)
    want = sorted({1, min(10, n), n})
    ref = {st: c for st, c, _ in common.read_dump(os.path.join(sub, "lammps.dump")) if st in want}
    out = {}
    for engine in ("step", "skip"):
        d = os.path.join(sub, engine)
        common.run_vm(vm, common.vm_from_data_args(sc, data, d, n, 1, engine), os.path.join(sub, f"{engine}.log"))
        got = {st: c for st, c, _ in common.read_dump(os.path.join(d, "dump.lammpstrj")) if st in want}
        out[engine] = {str(st): max(float(abs(got[st][k] - ref[st][k]).max()) for k in ("vx", "vy", "vz")) for st in want}
    return out


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("bank", nargs="?", help="banked run: .tar.xz of a run folder, or the folder")
    ap.add_argument("--from-data", metavar="DATA", help="instead of a bank: start every code from this LAMMPS data "
                    "file as it is (with --config, the config.json of the run it comes from)")
    ap.add_argument("--config", help="with --from-data: the config.json that gives the scene")
    ap.add_argument("--out", required=True, help="work folder (created)")
    ap.add_argument("--t-resume", type=float, default=0.1, help="continue the bank this long first [s] (default 0.1)")
    ap.add_argument("--t-run", type=float, default=0.05, help="simulated time of each code's run [s] (default 0.05)")
    ap.add_argument("--realisation", type=int, default=0, help="k > 0: sphere id k moved by 1e-9 m (default 0)")
    ap.add_argument("--codes", nargs="+", default=["lammps", "step", "skip"], choices=["lammps", "step", "skip"])
    ap.add_argument("--dump-every", type=int, default=25000, help="steps between dump frames (default 25000)")
    ap.add_argument("--vm", default=common.DEFAULT_VM, help="vibrated_mixture binary")
    ap.add_argument("--first-steps", type=int, default=0,
                    help="N > 0: instead of the timed runs, compare every sphere's velocity after 1, 10 and N steps")
    a = ap.parse_args()
    if a.realisation < 0:
        raise ValueError(f"realisation = {a.realisation} must be >= 0")
    if not (a.t_run > 0 and a.t_resume > 0):
        raise ValueError(f"t-run = {a.t_run} and t-resume = {a.t_resume} must be > 0")
    if (a.bank is None) == (a.from_data is None) or (a.from_data is None) != (a.config is None):
        ap.error("give either BANK, or --from-data DATA with --config CONFIG")
    os.makedirs(a.out, exist_ok=True)
    vm, vm_desc = common.snapshot_vm(a.vm, a.out)
    if a.from_data:
        sc, state = data_state(a.from_data, a.config, a.realisation, a.out)
    else:
        run = unpack(a.bank, a.out)
        sc = scene_of(json.load(open(os.path.join(run, "config.json"))))
        state = shared_state(vm, run, sc, a.t_resume, a.realisation, a.out)
    if a.first_steps > 0:
        res = {"state": state, "max_abs_dv_m_per_s": first_steps(vm, sc, state["data"], a.first_steps, a.out)}
        print(json.dumps(res["max_abs_dv_m_per_s"]))
        with open(os.path.join(a.out, "first_steps.json"), "w") as f:
            json.dump(res, f, indent=2)
            f.write("\n")
        return
    nsteps = round(a.t_run / sc.dt)
    out = {"bank": a.bank or a.from_data, "state": state, "vibrated_mixture": vm_desc, "lammps": common.lammps_version(),
           "machine": common.machine(), "dt": sc.dt, "steps": nsteps, "dump_every": a.dump_every, "codes": {}}
    for code in a.codes:
        load = common.loadavg()
        out["codes"][code] = run_code(code, vm, sc, state["data"], nsteps, a.dump_every, a.out)
        out["codes"][code]["loadavg_before"] = load
        r = out["codes"][code]
        print(f"{code}: {r['wall_s']:.1f} s wall, {r['cpu_s']:.1f} s CPU: {r['wall_s_per_simulated_s']:.0f} wall s "
              f"({r['cpu_s_per_simulated_s']:.0f} CPU s) per simulated s", flush=True)
    with open(os.path.join(a.out, "timing.json"), "w") as f:
        json.dump(out, f, indent=2)
        f.write("\n")


if __name__ == "__main__":
    main()
