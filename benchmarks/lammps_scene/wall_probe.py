#!/usr/bin/python3
"""Deterministic probe of both wiggling walls: one sphere, granular against LAMMPS, step by step.

The statistical cross-check (cross_check.py) cannot tell a small model difference at one wall
from noise. Here one 1 mm sphere starts next to the upper (or lower) wall with a normal and a
tangential velocity, both walls wiggle (A = 0.31 mm, Omega = 890 rad/s), gravity on, and the
sphere bounces between the walls for --steps steps (several impacts, with the spin the friction
builds up). Both codes read the same data file (scene.in for LAMMPS; vibrated_mixture
--init-from, --wall-motion lammps-wiggle, lammps-2021) and dump every step; the script prints the
largest relative difference of z, vx, vy, vz (dumps carry 9-10 digits) and exits 1 above --tol.

A sphere bouncing on a vibrating wall is a chaotic system: the dump-rounding-level difference
(1e-9) grows by 10-200x per impact from the fifth impact on (seen with --steps 100000), so the
default run stops after four impacts (two on each wall in the "lower wall first" case).

Usage: /usr/bin/python3 benchmarks/lammps_scene/wall_probe.py [--steps 45000] [--out /tmp/lammps_wall_probe]
"""
from __future__ import annotations

import argparse
import os
import sys

import interpreter_check  # noqa: F401,E402 (first: numpy or the interpreter to use)
import common  # noqa: E402


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--vm", default=common.DEFAULT_VM)
    ap.add_argument("--out", default="/tmp/lammps_wall_probe")
    ap.add_argument("--steps", type=int, default=45000)
    ap.add_argument("--tol", type=float, default=1e-6)
    args = ap.parse_args()
    os.makedirs(args.out, exist_ok=True)
    vm, desc = common.snapshot_vm(args.vm, args.out)
    sc = common.Scene(L=0.01)
    d, R = 1e-3, 0.5e-3
    cases = {"upper wall first": (sc.H - R - 5e-6, +0.6), "lower wall first": (R + 5e-6, -0.6)}
    print(f"granular: {desc}\nLAMMPS {common.lammps_version()}; {args.steps} steps of {sc.dt} s")
    bad = False
    for name, (z0, vz) in cases.items():
        tag = name.split()[0]
        data = os.path.join(args.out, f"{tag}.data")
        with open(data, "w") as f:
            f.write(f"# wall probe\n\n1 atoms\n1 atom types\n\n0 {sc.L!r} xlo xhi\n0 {sc.L!r} ylo yhi\n0 {sc.H!r} zlo zhi\n\n"
                    f"Atoms # sphere\n\n1 1 {d!r} {sc.rho!r} 0.005 0.005 {z0!r} 0 0 0\n\n"
                    f"Velocities\n\n1 0.1 0.05 {vz!r} 0 0 0\n")
        log = os.path.join(args.out, f"{tag}_lammps.log")
        ldump = os.path.join(args.out, f"{tag}_lammps.dump")
        common.run_lmp(common.lmp_cmd(sc, data, args.steps, log, dump=ldump, dfirst=1, devery=1), log)
        gout = os.path.join(args.out, f"{tag}_granular")
        common.run_vm(vm, ["--init-from", data, "--out", gout, "--overwrite", "--t-end", repr(args.steps * sc.dt),
                           "--t-sample", repr(sc.dt), "--sample-every", "1", "--dump-every", "1", "--phi-small", "0"]
                      + sc.vm_args(), gout + ".log")
        L = {s: c for s, c, _ in common.read_dump(ldump)}
        G = {s: c for s, c, _ in common.read_dump(os.path.join(gout, "dump.lammpstrj"))}
        steps = sorted(set(L) & set(G))
        worst = {k: 0.0 for k in ("z", "vx", "vy", "vz")}
        impacts = {"lower": 0, "upper": 0}
        touching = {"lower": False, "upper": False}
        log_lines = []
        for s in steps:
            for k in worst:
                scale = max(abs(L[s][k][0]), 1e-3)  # m for z, m/s for velocities
                worst[k] = max(worst[k], abs(L[s][k][0] - G[s][k][0]) / scale)
            zlo = sc.wall_lo(s)
            now = {"lower": L[s]["z"][0] - R < zlo, "upper": L[s]["z"][0] + R > zlo + sc.H}
            for w in impacts:
                if now[w] and not touching[w]:
                    impacts[w] += 1
                    log_lines.append(f"    impact on the {w} wall at step {s}: vz = {L[s]['vz'][0]:+.4f} m/s, largest "
                                     f"relative difference so far {max(worst.values()):.1e}")
                touching[w] = now[w]
        ok = max(worst.values()) <= args.tol and len(steps) == args.steps
        bad |= not ok
        print(f"{name}: {len(steps)} steps, impacts lower {impacts['lower']} upper {impacts['upper']}; largest relative "
              f"difference " + ", ".join(f"{k} {v:.1e}" for k, v in worst.items()) + ("  OK" if ok else "  FAIL"))
        print("\n".join(log_lines))
    sys.exit(1 if bad else 0)


if __name__ == "__main__":
    main()
