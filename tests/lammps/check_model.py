#!/usr/bin/python3
"""Independent re-implementation (numpy, no LAMMPS) of what LAMMPS 29Sep2021 computes for
pair_style granular / fix wall/gran granular with
  hertz/material E e nu  tangential mindlin NULL 1.0 mu  damping tsuji
integrated by fix nve/sphere, replayed on the cases in tests/data/lammps_reference.json.

It is the executable form of docs/lammps-reference.md: if it agrees with the LAMMPS
dumps to round-off, the formulas written there are the ones LAMMPS uses.

Usage: /usr/bin/python3 tests/lammps/check_model.py [path/to/lammps_reference.json]
Exit status 0 when every case agrees within 1e-9 (relative to the velocity scale).
"""

import json
import math
import os
import sys
try:  # the first python3 on the PATH may lack them: name the interpreter instead of a traceback
    import numpy as np
except ModuleNotFoundError as missing:
    print(f"{sys.argv[0]}: {sys.executable} has no {missing.name}; run it with /usr/bin/python3 "
          f"(Debian's python3-numpy: scripts/install_deps.sh)", file=sys.stderr)
    sys.exit(2)

HERE = os.path.dirname(os.path.abspath(__file__))
REF = os.path.join(os.path.dirname(HERE), "data", "lammps_reference.json")
EPS = 1e-10


def poly_alpha(e):
    return (1.2728 - 4.2783 * e + 11.087 * e**2 - 22.348 * e**3 + 27.467 * e**4
            - 18.022 * e**5 + 4.8218 * e**6)


class Model:
    def __init__(self, s):
        E, nu = s["E"], s["nu"]
        self.dt, self.mu, self.rho = s["dt"], s["mu"], s["rho"]
        self.alpha = poly_alpha(s["e"])                      # Tsuji, no sqrt(2)
        self.kn_pair = 4.0 / 3.0 / ((1 - nu * nu) / E + (1 - nu * nu) / E)   # (4/3) E_eff
        self.kt_pair = 8.0 / (2 * (2 - nu) * (1 + nu) / E * 2)               # 8 G_eff
        self.kn_wall = 4.0 / 3.0 * E / (2 * (1 - nu))                        # sic
        self.kt_wall = E * (2 - nu) * (1 + nu) / 4.0                         # sic

    def tangential(self, h, n, vtr, kt, damp, fscrit, update=True):
        """Mindlin history: rotate (project + keep length), add vtr dt, force, Coulomb clamp."""
        if update:
            rsht = h @ n
            if abs(rsht) * kt > EPS * fscrit:
                shrmag = np.linalg.norm(h)
                h = h - rsht * n
                prj = np.linalg.norm(h)
                h = h * (shrmag / prj if prj > 0 else 0.0)
            h = h + vtr * self.dt
        fs = -kt * h - damp * vtr
        mag = np.linalg.norm(fs)
        if mag > fscrit:
            if np.linalg.norm(h) != 0.0:
                h = -(fscrit * fs / mag + damp * vtr) / kt
                fs = fs * (fscrit / mag)
            else:
                fs = np.zeros(3)
        return h, fs

    def pair(self, P, hist, update=True):
        """P: list of two sphere dicts; returns forces, torques; hist is the (i=0, j=1) history."""
        xi, xj = P[0]["x"], P[1]["x"]
        Ri, Rj = P[0]["R"], P[1]["R"]
        dx = xi - xj
        r = np.linalg.norm(dx)
        F = [np.zeros(3), np.zeros(3)]
        T = [np.zeros(3), np.zeros(3)]
        if r >= Ri + Rj:
            return F, T, np.zeros(3)
        n = dx / r
        delta = Ri + Rj - r
        reff = Ri * Rj / (Ri + Rj)
        meff = P[0]["m"] * P[1]["m"] / (P[0]["m"] + P[1]["m"])
        a = math.sqrt(reff * delta)
        knfac = self.kn_pair * a
        fne = knfac * delta
        vr = P[0]["v"] - P[1]["v"]
        vnnr = vr @ n
        eta = self.alpha * math.sqrt(meff * knfac)
        fntot = fne - eta * vnnr
        vt = vr - vnnr * n
        wr = Ri * P[0]["w"] + Rj * P[1]["w"]
        vtr = vt - np.cross(wr, n)
        fscrit = self.mu * abs(fntot)
        hist, fs = self.tangential(hist, n, vtr, self.kt_pair * a, 1.0 * eta, fscrit, update)
        f = fntot * n + fs
        tor = np.cross(n, fs)
        F = [f, -f]
        T = [-(Ri - 0.5 * delta) * tor, -(Rj - 0.5 * delta) * tor]
        return F, T, hist

    def wall(self, p, hist, zw=0.0, vw=0.0, update=True):
        dz = p["x"][2] - zw
        if dz > p["R"]:
            return np.zeros(3), np.zeros(3), np.zeros(3)
        n = np.array([0.0, 0.0, 1.0])
        R = p["R"]
        delta = R - dz
        a = math.sqrt(R * delta)               # R_eff = R (flat wall)
        knfac = self.kn_wall * a
        fne = knfac * delta
        vr = p["v"] - np.array([0.0, 0.0, vw])
        vnnr = vr @ n
        eta = self.alpha * math.sqrt(p["m"] * knfac)   # m_eff = m
        fntot = fne - eta * vnnr
        vt = vr - vnnr * n
        vtr = vt - np.cross(R * p["w"], n)
        fscrit = self.mu * abs(fntot)
        hist, fs = self.tangential(hist, n, vtr, self.kt_wall * a, 1.0 * eta, fscrit, update)
        f = fntot * n + fs
        tq = -R * np.cross(n, fs)              # lever arm R, not R - delta/2
        return f, tq, hist


def sphere(d, x, v, w, rho):
    R = d / 2
    m = rho * math.pi * d**3 / 6
    return {"R": R, "m": m, "I": 0.4 * m * R * R, "x": np.array(x, float), "v": np.array(v, float),
            "w": np.array(w, float), "f": np.zeros(3), "t": np.zeros(3)}


def integrate(model, P, nsteps, force):
    """fix nve/sphere: v += dt/2 f/m, w += dt/2 t/I, x += dt v, forces, second half kick."""
    dt = model.dt
    frames = {}
    force(P, 0, False)                        # setup: no history update
    for s in range(1, nsteps + 1):
        for p in P:
            p["v"] = p["v"] + 0.5 * dt * p["f"] / p["m"]
            p["x"] = p["x"] + dt * p["v"]
            p["w"] = p["w"] + 0.5 * dt * p["t"] / p["I"]
        force(P, s, True)
        for p in P:
            p["v"] = p["v"] + 0.5 * dt * p["f"] / p["m"]
            p["w"] = p["w"] + 0.5 * dt * p["t"] / p["I"]
        frames[s] = [(p["x"].copy(), p["v"].copy(), p["w"].copy(), p["f"].copy(), p["t"].copy()) for p in P]
    return frames


def replay_pair(model, c, rho):
    ini = c["initial"]
    P = [sphere(c["d1"], ini["x1"], ini["v1"], ini["omega1"], rho),
         sphere(c["d2"], ini["x2"], ini["v2"], ini["omega2"], rho)]
    st = {"h": np.zeros(3)}

    def force(P, s, upd):
        F, T, st["h"] = model.pair(P, st["h"], upd)
        for p, f, t in zip(P, F, T):
            p["f"], p["t"] = f, t
    fr = integrate(model, P, c["nsteps"], force)
    return fr, P


def replay_wall(model, c, rho):
    ini = c["initial"]
    P = [sphere(c["d"], ini["x"], ini["v"], ini["omega"], rho)]
    st = {"h": np.zeros(3)}

    def force(P, s, upd):
        P[0]["f"], P[0]["t"], st["h"] = model.wall(P[0], st["h"], 0.0, 0.0, upd)
    fr = integrate(model, P, c["nsteps"], force)
    return fr, P


COLS = {"x": (0, 0), "y": (0, 1), "z": (0, 2), "vx": (1, 0), "vy": (1, 1), "vz": (1, 2),
        "omegay": (2, 1), "omegaz": (2, 2), "fx": (3, 0), "fy": (3, 1), "fz": (3, 2),
        "tqy": (4, 1), "tqz": (4, 2)}


def compare_series(fr, c, natoms):
    """Max abs deviation per column, normalised by the column's max magnitude."""
    ser = c["series"]
    worst = 0.0
    for ia in range(natoms):
        rows = np.array(ser["atom%d" % (ia + 1)])
        for j, col in enumerate(ser["columns"]):
            k, comp = COLS[col]
            mine = np.array([fr[s][ia][k][comp] for s in ser["steps"]])
            ref = rows[:, j]
            if col in ("x", "y", "z"):
                scale = 1e-6       # compare positions on the overlap scale
            else:
                scale = max(np.max(np.abs(ref)), 1e-300)
            worst = max(worst, float(np.max(np.abs(mine - ref)) / scale))
    return worst


def main():
    path = sys.argv[1] if len(sys.argv) > 1 else REF
    ref = json.load(open(path))
    s = ref["settings"]
    model = Model(s)
    rho = s["rho"]
    worst = 0.0
    for group in ("head_on_pair", "pair_oblique", "pair_oblique_unequal"):
        for c in ref[group]:
            fr, P = replay_pair(model, c, rho)
            dv = max(np.max(np.abs(P[i]["v"] - np.array(c["final"]["atom%d" % (i + 1)]["v"]))) for i in range(2)) / 0.3
            dw = max(np.max(np.abs(P[i]["w"] - np.array(c["final"]["atom%d" % (i + 1)]["omega"])) * P[i]["R"])
                     for i in range(2)) / 0.3
            ds = compare_series(fr, c, 2)
            worst = max(worst, dv, dw, ds)
            print("%-21s d=%g/%g theta=%4.1f  final dv=%.1e  dwR=%.1e  series=%.1e" %
                  (group, c["d1"] * 1e3, c["d2"] * 1e3, c["theta_deg"], dv, dw, ds))
    for group in ("wall_normal", "wall_oblique"):
        for c in ref[group]:
            fr, P = replay_wall(model, c, rho)
            dv = np.max(np.abs(P[0]["v"] - np.array(c["final"]["v"]))) / 0.3
            dw = np.max(np.abs(P[0]["w"] - np.array(c["final"]["omega"]))) * P[0]["R"] / 0.3
            ds = compare_series(fr, c, 1)
            worst = max(worst, dv, dw, ds)
            print("%-21s d=%g theta=%4.1f  final dv=%.1e  dwR=%.1e  series=%.1e" %
                  (group, c["d"] * 1e3, c["theta_deg"], dv, dw, ds))
    # wiggle probe: static sphere, wall moving as A(1 - cos(w n dt)), velocity A w sin(w n dt)
    wp = ref["probes"]["wall"]
    wg = wp["wiggle"]
    A, per = wg["amplitude"], wg["period"]
    om = 2 * math.pi / per
    p = sphere(wp["setup"]["d"], [0, 0, wp["setup"]["z0"]], [0, 0, 0], [0, 0, 0], rho)
    dev = 0.0
    for n, fz in enumerate(wg["Fz_steps_0_to_N"]):
        t = n * model.dt
        f, _, _ = model.wall(p, np.zeros(3), A - A * math.cos(om * t), A * om * math.sin(om * t), n > 0)
        dev = max(dev, abs(f[2] - fz) / fz)
    worst_w = dev
    print("wiggle probe           max rel dev %.1e" % dev)
    ok = worst < 1e-9 and worst_w < 1e-12
    print("worst normalised deviation %.2e -> %s" % (worst, "OK" if ok else "MISMATCH"))
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
