#!/usr/bin/python3
"""Run Debian's LAMMPS on the granular reference cases and write
tests/data/lammps_reference.json.

Usage:  /usr/bin/python3 tests/lammps/run_references.py [--lmp /usr/bin/lmp] [--out PATH]

Needs only numpy and a serial `lmp` with the GRANULAR package. Every run is
`lmp -in <deck> -var ... -log <tmpdir>/log.lammps -screen none`; dumps go to a
temporary directory that is removed afterwards. All 92 runs take about 40 s on one core.
Decks: impact_pair.in, impact_wall.in, probe_pair.in, probe_wall.in, probe_rerun.in.
Check the formulas against the result with tests/lammps/check_model.py.

Model: pair_style granular / fix wall/gran granular with
  hertz/material E e nu  tangential mindlin NULL 1.0 mu  damping tsuji
E = 3e9 Pa, e = 0.7, nu = 0.34, mu = 0.38, rho = 1000 kg/m^3, dt = 3e-7 s, no gravity,
fix nve/sphere (velocity Verlet for v and omega).

Definitions used below (also written into the JSON under "definitions"):
  step n >= 1 is one velocity-Verlet step: half kick, drift, force evaluation at the
  drifted positions, half kick. The dump of step n holds the drifted positions x_n,
  the force f_n evaluated at x_n (with the half-step velocities), and the velocities
  after the second half kick.
  contact_steps = number of steps n >= 1 whose positions x_n overlap
  (pair: |x1 - x2| < R1 + R2; wall: z < R), i.e. the number of force evaluations
  with a non-zero contact force.
"""

import argparse
import json
import math
import os
import subprocess
import sys
import tempfile
try:  # the first python3 on the PATH may lack them: name the interpreter instead of a traceback
    import numpy as np
except ModuleNotFoundError as missing:
    print(f"{sys.argv[0]}: {sys.executable} has no {missing.name}; run it with /usr/bin/python3 "
          f"(Debian's python3-numpy: scripts/install_deps.sh)", file=sys.stderr)
    sys.exit(2)

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(os.path.dirname(HERE))

E, COR, NU, MU, RHO, DT = 3.0e9, 0.7, 0.34, 0.38, 1000.0, 3.0e-7
SPEED = 0.3
T0_STEPS = 10.5   # contact would begin 10.5 steps after t = 0 (free flight to first touch)
MAT = dict(E=E, e=COR, nu=NU, mu=MU, rho=RHO, dt=DT)


def fmt(x):
    return x if isinstance(x, str) else repr(float(x)) if isinstance(x, float) else str(x)


class Runner:
    def __init__(self, lmp, tmp):
        self.lmp, self.tmp, self.count, self.version, self.commands = lmp, tmp, 0, None, []

    def run(self, deck, **var):
        self.count += 1
        d = os.path.join(self.tmp, "run%03d" % self.count)
        os.makedirs(d)
        v = dict(MAT)
        v.update(var)
        v["dumpfile"] = os.path.join(d, "dump.txt")
        cmd = [self.lmp, "-in", os.path.join(HERE, deck), "-log", os.path.join(d, "log.lammps"),
               "-screen", "none"]
        for k, x in v.items():
            cmd += ["-var", k, fmt(x)]
        r = subprocess.run(cmd, capture_output=True, text=True)
        log = open(os.path.join(d, "log.lammps")).read() if os.path.exists(os.path.join(d, "log.lammps")) else ""
        if r.returncode != 0:
            sys.stderr.write(log[-3000:] + r.stdout[-2000:] + r.stderr[-2000:])
            raise SystemExit("lmp failed on %s" % deck)
        if self.version is None:
            self.version = log.splitlines()[0].strip() if log else "unknown"
        self.commands.append(" ".join(["lmp"] + cmd[1:2] + [os.path.basename(cmd[2])] +
                                      [c for kv in v.items() if kv[0] != "dumpfile"
                                       for c in ("-var", kv[0], fmt(kv[1]))]))
        return parse_dump(v["dumpfile"])


def parse_dump(fn):
    """Return {step: {column: np.array over atoms sorted by id}}; a re-dumped step keeps the last."""
    frames = {}
    lines = open(fn).read().split("\n")
    i = 0
    while i < len(lines):
        if lines[i].startswith("ITEM: TIMESTEP"):
            step = int(lines[i + 1])
            n = int(lines[i + 3])
            cols = lines[i + 8].split()[2:]
            rows = np.array([[float(t) for t in lines[i + 9 + k].split()] for k in range(n)])
            frames[step] = {c: rows[:, j] for j, c in enumerate(cols)}
            i += 9 + n
        else:
            i += 1
    return frames


def poly_alpha(e):
    return (1.2728 - 4.2783 * e + 11.087 * e**2 - 22.348 * e**3 + 27.467 * e**4
            - 18.022 * e**5 + 4.8218 * e**6)


# lammps-2021 constants (what we expect; the probes measure them)
KN_PAIR = 4.0 / 3.0 * E / (2.0 * (1.0 - NU**2))          # 2E/(3(1-nu^2))
KT_PAIR = 8.0 * E / (4.0 * (2.0 - NU) * (1.0 + NU))      # 8 G_eff = 2E/((2-nu)(1+nu))
KN_WALL = 4.0 / 3.0 * E / (2.0 * (1.0 - NU))             # (sic) 1-nu, not 1-nu^2
KT_WALL = E * (2.0 - NU) * (1.0 + NU) / 4.0              # (sic) E/4*(2-nu)(1+nu)
ALPHA = poly_alpha(COR)


def mass(d):
    return RHO * math.pi * d**3 / 6.0


def sig(x):
    return float("%.10g" % x)


def vec(fr, key, i):
    return [float(fr[key + "x"][i]), float(fr[key + "y"][i]), float(fr[key + "z"][i])]


def atom_state(fr, i):
    return {"x": [float(fr["x"][i]), float(fr["y"][i]), float(fr["z"][i])],
            "v": [float(fr["vx"][i]), float(fr["vy"][i]), float(fr["vz"][i])],
            "omega": [float(fr["omegax"][i]), float(fr["omegay"][i]), float(fr["omegaz"][i])]}


# --------------------------------------------------------------------------- impacts

def pair_impact(runner, d1, d2, theta_deg, nsteps):
    """Relative velocity SPEED at angle theta from the line of centres at first touch.
    v1 = +SPEED/2 (cos, sin, 0), v2 = -v1; at t0 = T0_STEPS*dt the spheres would just
    touch with centres on the x axis (sphere 1 at x = -R1, sphere 2 at x = +R2)."""
    R1, R2 = d1 / 2, d2 / 2
    th = math.radians(theta_deg)
    v1 = (0.5 * SPEED * math.cos(th), 0.5 * SPEED * math.sin(th))
    v2 = (-v1[0], -v1[1])
    t0 = T0_STEPS * DT
    x1 = (-R1 - v1[0] * t0, -v1[1] * t0)
    x2 = (R2 - v2[0] * t0, -v2[1] * t0)
    init = dict(d1=d1, d2=d2, x1=x1[0], y1=x1[1], x2=x2[0], y2=x2[1],
                vx1=v1[0], vy1=v1[1], vx2=v2[0], vy2=v2[1], nsteps=nsteps)
    fr = runner.run("impact_pair.in", **init)
    steps = sorted(fr)
    contact = []
    for s in steps[1:]:
        f = fr[s]
        r = math.dist((f["x"][0], f["y"][0], f["z"][0]), (f["x"][1], f["y"][1], f["z"][1]))
        ov = R1 + R2 - r
        if ov > 0:
            n = np.array([f["x"][0] - f["x"][1], f["y"][0] - f["y"][1], f["z"][0] - f["z"][1]]) / r
            F1 = np.array([f["fx"][0], f["fy"][0], f["fz"][0]])
            contact.append((s, ov, float(F1 @ n)))
    last = fr[steps[-1]]
    assert contact and contact[-1][0] < steps[-1] - 5, "collision not finished"
    v1f = np.array([last["vx"][0], last["vy"][0], last["vz"][0]])
    v2f = np.array([last["vx"][1], last["vy"][1], last["vz"][1]])
    rel0 = np.array(v1) - np.array(v2)
    relf = v1f - v2f
    ov_max = max(c[1] for c in contact)
    fn_max = max(c[2] for c in contact)
    out = {
        "d1": d1, "d2": d2, "theta_deg": theta_deg,
        "initial": {"x1": [x1[0], x1[1], 0.0], "x2": [x2[0], x2[1], 0.0],
                    "v1": [v1[0], v1[1], 0.0], "v2": [v2[0], v2[1], 0.0],
                    "omega1": [0.0, 0.0, 0.0], "omega2": [0.0, 0.0, 0.0]},
        "mass1": float(fr[0]["mass"][0]), "mass2": float(fr[0]["mass"][1]),
        "nsteps": nsteps,
        "contact_steps": len(contact),
        "first_contact_step": contact[0][0], "last_contact_step": contact[-1][0],
        "contiguous": contact[-1][0] - contact[0][0] + 1 == len(contact),
        "max_overlap": ov_max,
        "max_overlap_step": [c[0] for c in contact if c[1] == ov_max][0],
        "max_normal_force": fn_max,
        "max_normal_force_step": [c[0] for c in contact if c[2] == fn_max][0],
        "min_normal_force_in_contact": min(c[2] for c in contact),
        "final": {"atom1": atom_state(last, 0), "atom2": atom_state(last, 1)},
        # relative normal velocity after / before (normal = initial x axis)
        "restitution": float(-relf[0] / rel0[0]),
    }
    if theta_deg != 0:
        R = R1
        vt0 = v1[1]
        out["e_n"] = out["restitution"]
        out["vn_rebound_rel"] = float(-relf[0])
        out["vt_rebound_rel"] = float(relf[1])
        out["e_t_sphere1"] = float(last["vy"][0] / vt0)           # v1y' / v1y
        out["omega_R_over_vt_sphere1"] = float(last["omegaz"][0] * R / vt0)
        # contact-point slip velocity (relative, tangential y): v_rel,y - (R1 w1 + R2 w2) x n, n = -x
        slip0 = rel0[1]
        # (w_sum z) x n with n = -x gives -w_sum y, so slip_y = (v1-v2)_y + R1 w1z + R2 w2z
        wsum = R1 * last["omegaz"][0] + R2 * last["omegaz"][1]
        slipf = relf[1] + wsum
        out["contact_slip_ratio"] = float(slipf / slip0)
    series_cols = ["x", "y", "vx", "vy", "fx", "fy", "omegaz", "tqz"] if theta_deg != 0 else ["x", "vx", "fx"]
    lo, hi = contact[0][0] - 1, contact[-1][0] + 1
    out["series"] = {"steps": list(range(lo, hi + 1)),
                     "columns": series_cols,
                     "atom1": [[float(fr[s][c][0]) for c in series_cols] for s in range(lo, hi + 1)],
                     "atom2": [[float(fr[s][c][1]) for c in series_cols] for s in range(lo, hi + 1)]}
    return out


def wall_impact(runner, d, theta_deg, nsteps):
    """Speed SPEED at angle theta from the wall normal: v = SPEED (sin, 0, -cos); the
    sphere would touch the wall z = 0 at t0 = T0_STEPS*dt."""
    R = d / 2
    th = math.radians(theta_deg)
    vx, vz = SPEED * math.sin(th), -SPEED * math.cos(th)
    t0 = T0_STEPS * DT
    z0 = R - vz * t0
    x0 = 0.0
    fr = runner.run("impact_wall.in", d=d, x0=x0, z0=z0, vx=vx, vz=vz, nsteps=nsteps)
    steps = sorted(fr)
    contact = []
    for s in steps[1:]:
        f = fr[s]
        ov = R - f["z"][0]
        if ov >= 0 and (f["fz"][0] != 0.0 or ov > 0):
            contact.append((s, ov, float(f["fz"][0])))
    last = fr[steps[-1]]
    assert contact and contact[-1][0] < steps[-1] - 5
    ov_max = max(c[1] for c in contact)
    fn_max = max(c[2] for c in contact)
    out = {
        "d": d, "theta_deg": theta_deg,
        "initial": {"x": [x0, 0.0, z0], "v": [vx, 0.0, vz], "omega": [0.0, 0.0, 0.0]},
        "mass": float(fr[0]["mass"][0]),
        "nsteps": nsteps,
        "contact_steps": len(contact),
        "first_contact_step": contact[0][0], "last_contact_step": contact[-1][0],
        "contiguous": contact[-1][0] - contact[0][0] + 1 == len(contact),
        "max_overlap": ov_max,
        "max_overlap_step": [c[0] for c in contact if c[1] == ov_max][0],
        "max_normal_force": fn_max,
        "max_normal_force_step": [c[0] for c in contact if c[2] == fn_max][0],
        "min_normal_force_in_contact": min(c[2] for c in contact),
        "final": atom_state(last, 0),
        "restitution": float(-last["vz"][0] / vz),
    }
    if theta_deg != 0:
        out["e_n"] = out["restitution"]
        out["vn_rebound"] = float(last["vz"][0])
        out["vt_rebound"] = float(last["vx"][0])
        out["omega_rebound"] = float(last["omegay"][0])
        out["e_t"] = float(last["vx"][0] / vx)
        out["omega_R_over_vt"] = float(last["omegay"][0] * R / vx)
        # contact point velocity v + omega x (-R z): x component = vx - R*omega_y
        out["contact_slip_ratio"] = float((last["vx"][0] - R * last["omegay"][0]) / vx)
        # rigid-body (Coulomb, no tangential compliance) prediction with the measured e_n
        en = out["e_n"]
        if math.tan(th) >= 3.5 * MU * (1 + en):
            out["rigid_body_limit"] = {"regime": "sliding", "e_t": 1 - MU * (1 + en) / math.tan(th),
                                       "omega_R_over_vt": 2.5 * MU * (1 + en) / math.tan(th)}
        else:
            out["rigid_body_limit"] = {"regime": "rolling", "e_t": 5 / 7, "omega_R_over_vt": 5 / 7}
    cols = ["x", "z", "vx", "vz", "fx", "fz", "omegay", "tqy"] if theta_deg != 0 else ["z", "vz", "fz"]
    lo, hi = contact[0][0] - 1, contact[-1][0] + 1
    out["series"] = {"steps": list(range(lo, hi + 1)), "columns": cols,
                     "atom1": [[float(fr[s][c][0]) for c in cols] for s in range(lo, hi + 1)]}
    return out


# --------------------------------------------------------------------------- probes

def probe_pair(runner, **kw):
    base = dict(d=1e-3, x1=0.0, x2=0.0, vx1=0.0, vy1=0.0, vx2=0.0, vy2=0.0, wz1=0.0, wz2=0.0,
                nsteps=0, nsteps2=0, x2b=0.0, y2b=0.0, vx1b=0.0, vy1b=0.0, vx2b=0.0, vy2b=0.0)
    base.update(kw)
    return runner.run("probe_pair.in", **base)


def probe_wall(runner, **kw):
    base = dict(d=1e-3, z0=0.0, vx=0.0, vz=0.0, wy=0.0, amp=0.0, period=1.0,
                nsteps=0, nsteps2=0, vxb=0.0, vzb=0.0)
    base.update(kw)
    return runner.run("probe_wall.in", **base)


def probes(runner):
    out = {}
    d, R, delta = 1e-3, 0.5e-3, 1e-6
    # ---------------- particle-particle, R_eff = 0.25 mm
    x1, x2 = -(R - delta / 2), (R - delta / 2)
    geo = dict(x1=x1, x2=x2)
    dl = 2 * R - (x2 - x1)                         # exact double overlap
    Reff = R / 2
    a = math.sqrt(Reff * dl)
    meff = mass(d) / 2
    f0 = probe_pair(runner, **geo)[0]
    Fn = -f0["fx"][0]                               # n = -x for atom 1
    vn = 0.1                                        # approach speed
    fv = probe_pair(runner, vx1=vn / 2, vx2=-vn / 2, **geo)[0]
    eta_n = (-fv["fx"][0] - Fn) / vn
    vt = 0.01                                       # relative tangential speed (v1y - v2y)
    ft = probe_pair(runner, vy1=vt / 2, vy2=-vt / 2, nsteps=10, **geo)
    Ft = [float(ft[s]["fy"][0]) for s in range(11)]
    eta_t = -Ft[0] / vt
    slope = np.polyfit(np.arange(1, 11), Ft[1:], 1)[0]      # dF/dstep
    kt_a = -slope / (vt * DT)
    lin_resid = max(abs(Ft[s] - (Ft[0] + s * slope)) for s in range(11)) / abs(Ft[10])
    arm = abs(ft[0]["tqz"][0] / ft[0]["fy"][0])
    fw = probe_pair(runner, wz1=vt / (2 * R), wz2=vt / (2 * R), nsteps=10, **geo)
    spin_equiv = max(abs(fw[s]["fy"][0] - ft[s]["fy"][0]) for s in range(11)) / abs(Ft[10])
    # Coulomb limit then velocity reversal
    N1, N2 = 200, 3
    fc = probe_pair(runner, vy1=vt / 2, vy2=-vt / 2, nsteps=N1, nsteps2=N2, x2b=x2, y2b=0.0,
                    vy1b=-vt / 2, vy2b=vt / 2, **geo)
    Fs = MU * Fn
    slide = [float(fc[s]["fy"][0]) for s in range(N1 + 1)]
    first_slide = next(s for s in range(N1 + 1) if abs(abs(slide[s]) - Fs) < 1e-12 * Fs)
    rev = [float(fc[N1 + k]["fy"][0]) for k in range(1, N2 + 1)]
    # stored elastic part after sliding: k_t a xi = -(F_s dir + eta_t v_t) -> reversed v_t:
    # F_k = -F_s + 2 eta_t v_t + k (k_t a) v_t dt   (force on sphere 1 along y, v_t = v1y - v2y > 0 before)
    rev_pred = [-Fs + 2 * eta_t * vt + k * kt_a * vt * DT for k in range(1, N2 + 1)]
    # history rotation: build xi along y for 5 steps, then rotate the line of centres by phi
    phi = 0.2
    r = x2 - x1
    x2b, y2b = x1 + r * math.cos(phi), r * math.sin(phi)
    fr_ = probe_pair(runner, vy1=vt / 2, vy2=-vt / 2, nsteps=5, nsteps2=1, x2b=x2b, y2b=y2b, **geo)
    xi = np.array([0.0, 5 * vt * DT, 0.0])         # history of pair (1,2) after 5 steps (vr = v1 - v2)
    fa = fr_[6]
    xa = np.array([fa["x"][0], fa["y"][0], fa["z"][0]])
    xb = np.array([fa["x"][1], fa["y"][1], fa["z"][1]])
    n = (xa - xb) / np.linalg.norm(xa - xb)
    dl_b = 2 * R - np.linalg.norm(xa - xb)
    a_b = math.sqrt(Reff * dl_b)
    proj = xi - (xi @ n) * n
    xi_rot = proj * np.linalg.norm(xi) / np.linalg.norm(proj)
    F1 = np.array([fa["fx"][0], fa["fy"][0], fa["fz"][0]])
    Ft_meas = F1 - (F1 @ n) * n
    Ft_pred = -KT_PAIR * a_b * xi_rot
    Ft_pred_noscale = -KT_PAIR * a_b * proj
    out["pair"] = {
        "setup": {"d": d, "x1": [x1, 0, 0], "x2": [x2, 0, 0], "overlap": dl, "R_eff": Reff,
                  "m_eff": meff, "a": a},
        "normal_force_static": Fn,
        "normal_force_approach_0.1": float(-fv["fx"][0]),
        "eta_n": eta_n,
        "alpha_measured": eta_n / math.sqrt(meff * KN_PAIR * a),
        "tangential_vrel_y": vt,
        "tangential_force_steps_0_to_10": Ft,
        "eta_t": eta_t, "eta_t_over_eta_n": eta_t / eta_n,
        "kt_times_a": kt_a, "k_t": kt_a / a,
        "k_n": Fn / (a * dl),
        "tangential_linear_residual": lin_resid,
        "torque_arm": arm, "torque_arm_over_R_minus_half_delta": arm / (R - dl / 2),
        "spin_equivalence_rel_diff": spin_equiv,
        "coulomb": {"steps_stage1": N1, "first_sliding_step": first_slide,
                    "Ft_sliding": slide[-1], "mu_measured": abs(slide[-1]) / Fn,
                    "reversal_Ft_steps_1_to_3": rev, "reversal_Ft_predicted": rev_pred,
                    "reversal_rel_err": max(abs(p - q) for p, q in zip(rev, rev_pred)) / Fs},
        "rotation": {"phi": phi, "Ft_measured": Ft_meas.tolist(), "Ft_predicted_rescaled": Ft_pred.tolist(),
                     "Ft_predicted_projection_only": Ft_pred_noscale.tolist(),
                     "rel_err_rescaled": float(np.linalg.norm(Ft_meas - Ft_pred) / np.linalg.norm(Ft_pred)),
                     "rel_err_projection_only": float(np.linalg.norm(Ft_meas - Ft_pred_noscale)
                                                      / np.linalg.norm(Ft_pred))},
    }
    # ---------------- particle-wall, R_eff = R = 0.5 mm
    z0 = R - delta
    dlw = R - z0
    aw = math.sqrt(R * dlw)
    m = mass(d)
    g = probe_wall(runner, z0=z0)[0]
    Fnw = g["fz"][0]
    gv = probe_wall(runner, z0=z0, vz=-vn)[0]
    eta_nw = (gv["fz"][0] - Fnw) / vn
    gt = probe_wall(runner, z0=z0, vx=vt, nsteps=10)
    Ftw = [float(gt[s]["fx"][0]) for s in range(11)]
    eta_tw = -Ftw[0] / vt
    slope_w = np.polyfit(np.arange(1, 11), Ftw[1:], 1)[0]
    kt_aw = -slope_w / (vt * DT)
    lin_w = max(abs(Ftw[s] - (Ftw[0] + s * slope_w)) for s in range(11)) / abs(Ftw[10])
    armw = abs(gt[0]["tqy"][0] / gt[0]["fx"][0])
    gw = probe_wall(runner, z0=z0, wy=-vt / R, nsteps=10)   # v_t,contact = -R wy = +vt
    spin_w = max(abs(gw[s]["fx"][0] - gt[s]["fx"][0]) for s in range(11)) / abs(Ftw[10])
    N1w = 400
    gc = probe_wall(runner, z0=z0, vx=vt, nsteps=N1w, nsteps2=N2, vxb=-vt)
    Fsw = MU * Fnw
    slidew = [float(gc[s]["fx"][0]) for s in range(N1w + 1)]
    first_slide_w = next(s for s in range(N1w + 1) if abs(abs(slidew[s]) - Fsw) < 1e-12 * Fsw)
    revw = [float(gc[N1w + k]["fx"][0]) for k in range(1, N2 + 1)]
    # the second `run` re-initialises fix wall/gran, whose init() maps the damping
    # coefficient through poly() again: alpha_run2 = poly(poly(e)) (see probe 'rerun')
    eta_tw2 = eta_tw * poly_alpha(ALPHA) / ALPHA
    revw_pred = [-Fsw + eta_tw * vt + eta_tw2 * vt + k * kt_aw * vt * DT for k in range(1, N2 + 1)]
    revw_pred_naive = [-Fsw + 2 * eta_tw * vt + k * kt_aw * vt * DT for k in range(1, N2 + 1)]
    # wiggle: static sphere, wall z = A (1 - cos(w t)), t = (step - step_at_fix_definition) dt
    A, P, NW = 1e-6, 60 * DT, 40
    gg = probe_wall(runner, z0=z0, amp=A, period=P, nsteps=NW)
    w = 2 * math.pi / P

    def wall_force(t):
        zw = A - A * math.cos(w * t)
        vw = A * w * math.sin(w * t)
        dd = R - (z0 - zw)
        aa = math.sqrt(R * dd)
        return KN_WALL * aa * dd + ALPHA * math.sqrt(m * KN_WALL * aa) * vw

    hyp = {}
    for name, off in (("t=n*dt", 0.0), ("t=(n-1)*dt", -1.0), ("t=(n-1/2)*dt", -0.5)):
        hyp[name] = max(abs(wall_force((s + off) * DT) - gg[s]["fz"][0]) / gg[s]["fz"][0]
                        for s in range(1, NW + 1))
    out["wall"] = {
        "setup": {"d": d, "z0": z0, "wall": "zplane 0.0 NULL", "overlap": dlw, "R_eff": R, "m_eff": m, "a": aw},
        "normal_force_static": Fnw,
        "normal_force_approach_0.1": float(gv["fz"][0]),
        "eta_n": eta_nw,
        "alpha_measured": eta_nw / math.sqrt(m * KN_WALL * aw),
        "tangential_v_x": vt,
        "tangential_force_steps_0_to_10": Ftw,
        "eta_t": eta_tw, "eta_t_over_eta_n": eta_tw / eta_nw,
        "kt_times_a": kt_aw, "k_t": kt_aw / aw,
        "k_n": Fnw / (aw * dlw),
        "tangential_linear_residual": lin_w,
        "torque_arm": armw, "torque_arm_over_R": armw / R,
        "spin_equivalence_rel_diff": spin_w,
        "coulomb": {"steps_stage1": N1w, "first_sliding_step": first_slide_w,
                    "Ft_sliding": slidew[-1], "mu_measured": abs(slidew[-1]) / Fnw,
                    "reversal_Ft_steps_1_to_3": revw,
                    "reversal_Ft_predicted_alpha_run2_poly_poly_e": revw_pred,
                    "reversal_Ft_predicted_if_alpha_unchanged": revw_pred_naive,
                    "reversal_rel_err": max(abs(p - q) for p, q in zip(revw, revw_pred)) / Fsw,
                    "note": "stage 2 is a second `run`; fix wall/gran re-maps its Tsuji coefficient on init"},
        "wiggle": {"amplitude": A, "period": P, "steps": NW,
                   "Fz_steps_0_to_N": [float(gg[s]["fz"][0]) for s in range(NW + 1)],
                   "max_rel_err_by_time_hypothesis": hyp},
    }
    # ---------------- damping alone above the Coulomb limit with zero history
    zw = probe_wall(runner, z0=z0, vx=1.0, nsteps=2)
    zp = probe_pair(runner, vy1=0.5, vy2=-0.5, nsteps=2, **geo)
    out["zero_history_over_limit"] = {
        "what": "v_t = 1 m/s so that eta_t v_t > mu |F_n| already at the first evaluation",
        "wall_Fx_steps_0_1_2": [float(zw[s]["fx"][0]) for s in range(3)],
        "pair_Fy_steps_0_1_2": [float(zp[s]["fy"][0]) for s in range(3)],
        "finding": "when the limit is exceeded and the stored history is exactly zero (only possible in the "
                   "setup evaluation, which does not update the history) LAMMPS sets F_t = 0; once the history "
                   "is non-zero the force is clamped to mu |F_n|",
    }
    # ---------------- several `run` commands: is alpha stable?
    fr3 = runner.run("probe_rerun.in", d=d, z0=z0, x3=R - delta / 2, vn=vn)
    Fw = [float(fr3[s]["fz"][0]) for s in range(5)]
    Fp = [float(-fr3[s]["fx"][1]) for s in range(5)]     # atom 2 at -x: n = -x
    aw_w = [(F - Fnw) / vn / math.sqrt(m * KN_WALL * aw) for F in Fw]
    aw_p = [(F - Fn) / vn / math.sqrt(meff * KN_PAIR * a) for F in Fp]
    out["rerun"] = {
        "sequence": "step 0 = setup of run 1; steps 1..4 = run 1, run 1, run 1 pre no, run 1",
        "wall_alpha_by_step": aw_w, "pair_alpha_by_step": aw_p,
        "poly(e), poly(poly(e)), poly(poly(poly(e)))": [ALPHA, poly_alpha(ALPHA), poly_alpha(poly_alpha(ALPHA))],
        "finding": "fix wall/gran converts e -> poly(e) in init(), in place, so every `run` without "
                   "`pre no` maps the wall coefficient again; pair_style granular converts once in pair_coeff",
    }
    return out


def dt_convergence(runner):
    """Head-on 1 mm pair and 1 mm wall impact at several dt (T0 = 10.5 steps each)."""
    out = []
    for dt in (3e-7, 1e-7, 3e-8, 1e-8):
        row = {"dt": dt}
        R = 0.5e-3
        t0 = T0_STEPS * dt
        nst = int(round(160 * 3e-7 / dt))
        fr = runner.run("impact_pair.in", dt=dt, d1=1e-3, d2=1e-3, x1=-R - 0.15 * t0, y1=0.0, x2=R + 0.15 * t0,
                        y2=0.0, vx1=0.15, vy1=0.0, vx2=-0.15, vy2=0.0, nsteps=nst)
        last = fr[max(fr)]
        row["pair_restitution"] = float(-(last["vx"][0] - last["vx"][1]) / SPEED)
        row["pair_contact_steps"] = sum(1 for s in fr if s > 0 and 2 * R - (fr[s]["x"][1] - fr[s]["x"][0]) > 0)
        fr = runner.run("impact_wall.in", dt=dt, d=1e-3, x0=0.0, z0=R + SPEED * t0, vx=0.0, vz=-SPEED, nsteps=nst)
        last = fr[max(fr)]
        row["wall_restitution"] = float(last["vz"][0] / SPEED)
        row["wall_contact_steps"] = sum(1 for s in fr if s > 0 and R - fr[s]["z"][0] > 0)
        out.append(row)
    return out


def phase_scan(runner):
    """Restitution and contact steps vs. the free-flight time to first touch, T0 = t0/dt."""
    out = []
    t0s = [10.0 + k / 10 for k in range(10)]
    for kind, d1, d2 in (("pair", 1e-3, 1e-3), ("pair", 3e-3, 3e-3), ("pair", 3e-3, 1e-3),
                         ("wall", 1e-3, None), ("wall", 3e-3, None)):
        rows = []
        for T0 in t0s:
            nst = 160 if d1 < 2e-3 else 300
            if kind == "pair":
                R1, R2 = d1 / 2, d2 / 2
                x1, x2 = -R1 - 0.5 * SPEED * T0 * DT, R2 + 0.5 * SPEED * T0 * DT
                fr = runner.run("impact_pair.in", d1=d1, d2=d2, x1=x1, y1=0.0, x2=x2, y2=0.0,
                                vx1=0.5 * SPEED, vy1=0.0, vx2=-0.5 * SPEED, vy2=0.0, nsteps=nst)
                last = fr[max(fr)]
                e = -(last["vx"][0] - last["vx"][1]) / SPEED
                n = sum(1 for s in fr if s > 0 and R1 + R2 - (fr[s]["x"][1] - fr[s]["x"][0]) > 0)
                rows.append({"T0": T0, "x1": x1, "x2": x2, "restitution": float(e), "contact_steps": n})
            else:
                R = d1 / 2
                z0 = R + SPEED * T0 * DT
                fr = runner.run("impact_wall.in", d=d1, x0=0.0, z0=z0, vx=0.0, vz=-SPEED, nsteps=nst)
                last = fr[max(fr)]
                n = sum(1 for s in fr if s > 0 and R - fr[s]["z"][0] > 0)
                rows.append({"T0": T0, "z0": z0, "restitution": float(last["vz"][0] / SPEED), "contact_steps": n})
        es = [r["restitution"] for r in rows]
        out.append({"kind": kind, "d1": d1, "d2": d2, "rows": rows,
                    "restitution_min": min(es), "restitution_max": max(es),
                    "restitution_mean": float(np.mean(es)),
                    "contact_steps_range": [min(r["contact_steps"] for r in rows),
                                            max(r["contact_steps"] for r in rows)]})
    return out


# --------------------------------------------------------------------------- main

def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--lmp", default=os.environ.get("LMP", "/usr/bin/lmp"))
    ap.add_argument("--out", default=os.path.join(ROOT, "tests", "data", "lammps_reference.json"))
    args = ap.parse_args()

    with tempfile.TemporaryDirectory(prefix="lammps_ref_") as tmp:
        rn = Runner(args.lmp, tmp)
        head_on = [pair_impact(rn, d1, d2, 0.0, 300) for d1, d2 in ((1e-3, 1e-3), (3e-3, 3e-3), (3e-3, 1e-3))]
        wall_normal = [wall_impact(rn, d, 0.0, 300) for d in (1e-3, 3e-3)]
        angles = [5.0, 10.0, 20.0, 30.0, 45.0, 60.0, 75.0]
        wall_obl = [wall_impact(rn, 1e-3, th, 200) for th in angles]
        pair_obl = [pair_impact(rn, 1e-3, 1e-3, th, 200) for th in angles]
        pr = probes(rn)
        scan = phase_scan(rn)
        conv = dt_convergence(rn)
        pair_obl_unequal = [pair_impact(rn, 3e-3, 1e-3, th, 300) for th in (30.0, 60.0)]

    ref = {
        "generator": "tests/lammps/run_references.py",
        "lammps": {"binary": args.lmp, "version": rn.version, "runs": rn.count,
                   "debian_package": "lammps 20220106.git7586adbb6a+ds1-2+b2 (bookworm)"},
        "settings": {
            "units": "si", "atom_style": "sphere", "boundary": "f f f", "comm_modify": "vel yes",
            "pair_coeff": "* * hertz/material E e nu tangential mindlin NULL 1.0 mu damping tsuji",
            "wall": "fix wall/gran granular hertz/material E e nu tangential mindlin NULL 1.0 mu damping tsuji zplane 0.0 NULL",
            "integrator": "fix nve/sphere (none in the probes)",
            "E": E, "e": COR, "nu": NU, "mu": MU, "rho": RHO, "dt": DT, "gravity": 0.0,
            "impact_speed": SPEED, "free_flight_steps_to_touch": T0_STEPS,
        },
        "definitions": {
            "step": "step n >= 1 = half kick, drift, force evaluation at drifted positions x_n with half-step velocities, half kick; dumps of step n hold x_n, f_n and the end-of-step velocities",
            "contact_steps": "number of steps n >= 1 whose positions x_n overlap (pair: |x1-x2| < R1+R2, wall: z < R); equals the number of force evaluations with a contact force; contact is contiguous",
            "restitution": "pair: -(v1-v2)_x after / (v1-v2)_x before (x = line of centres at first touch); wall: -v_z after / v_z before; 'after' = end of the run, long after separation",
            "max_normal_force": "max over contact steps of the total (elastic + damping) normal force on sphere 1 (pair: projected on the current unit normal from 2 to 1) or on the sphere (wall: f_z)",
            "max_overlap": "max over contact steps of the overlap of the dumped positions x_n",
            "initial_conditions": "t = 0 state; the spheres would first touch at t0 = 10.5 dt. Pair: v1 = +0.15(cos th, sin th, 0), v2 = -v1, touching at x = -R1 and +R2 at t0. Wall: v = 0.3(sin th, 0, -cos th), z(t0) = R",
            "e_t (wall)": "v_x after / v_x before; omega_R_over_vt = omega_y after * R / v_x before (positive = rolling sense); contact_slip_ratio = (v_x - R omega_y) after / v_x before",
            "e_t_sphere1 (pair)": "v1_y after / v1_y before; omega_R_over_vt_sphere1 = omega1_z after * R / v1_y before (negative = rolling sense, the contact is on the +x side of sphere 1); vt_rebound_rel = (v1-v2)_y after; contact_slip_ratio = [(v1-v2)_y + R1 w1z + R2 w2z] after / (v1-v2)_y before",
            "series": "per-step dumped values from one step before first contact to one step after last contact; rows follow 'steps', values follow 'columns'",
            "probes": "no integrator: geometry and velocities stay fixed; step 0 is the setup evaluation (no history update), step k the k-th history update + evaluation",
        },
        "expected_constants_lammps_2021": {
            "k_n_pair = 2E/(3(1-nu^2))": KN_PAIR,
            "k_t_pair = 2E/((2-nu)(1+nu))": KT_PAIR,
            "k_n_wall = (4/3) E/(2(1-nu))": KN_WALL,
            "k_t_wall = E(2-nu)(1+nu)/4": KT_WALL,
            "alpha = poly(e)": ALPHA,
        },
        "model_lammps_2021": {
            "pair_normal": "F_ne = k_n a delta, a = sqrt(R_eff delta), k_n = (4/3)/((1-nu_i^2)/E_i + (1-nu_j^2)/E_j)",
            "wall_normal": "F_ne = k_n a delta, a = sqrt(R delta), R_eff = R, m_eff = m, k_n = (4/3) E/(2(1-nu))",
            "damping": "F_nd = -eta v_n, eta = poly(e) sqrt(m_eff k_n a) (no sqrt 2); eta_t = 1.0 eta",
            "pair_tangential": "k_t = 8/(2(2-nu_i)(1+nu_i)/E_i + 2(2-nu_j)(1+nu_j)/E_j); F_t = -k_t a xi - eta_t v_tr",
            "wall_tangential": "k_t = E(2-nu)(1+nu)/4; F_t = -k_t a xi - eta_t v_tr",
            "v_tr": "pair: v_t - (R_i w_i + R_j w_j) x n; wall: v_t - R w x n, with v_rel = v - v_wall",
            "history_order": "rotate xi into the tangent plane keeping |xi| (if |xi.n| k_t a > 1e-10 F_s), xi += v_tr dt, then force; no update in the setup call",
            "coulomb": "F_s = mu |F_ne + F_nd|; if |F_t| > F_s and |xi| != 0: xi = -(F_s F_t/|F_t| + eta_t v_tr)/(k_t a), F_t scaled to F_s; if |xi| == 0: F_t = 0",
            "torque": "pair: T_i = -(R_i - delta/2) n x F_t, T_j = -(R_j - delta/2) n x F_t; wall: T = -R n x F_t",
            "wiggle": "z_wall = lo + A - A cos(Omega t_n), v_wall = A Omega sin(Omega t_n), t_n = (step - step_at_fix_definition) dt at the force call of that step",
            "integrator": "nve/sphere: v += dt/2 f/m, w += dt/2 T/(0.4 m R^2), x += dt v, pair forces, wall forces, second half kick",
            "quirk_rerun": "fix wall/gran maps its Tsuji coefficient through poly() again on every run without 'pre no'",
        },
        "head_on_pair": head_on,
        "wall_normal": wall_normal,
        "wall_oblique": wall_obl,
        "pair_oblique": pair_obl,
        "pair_oblique_unequal": pair_obl_unequal,
        "probes": pr,
        "phase_scan": scan,
        "dt_convergence": conv,
        "commands": rn.commands,
    }
    os.makedirs(os.path.dirname(args.out), exist_ok=True)
    with open(args.out, "w") as fh:
        json.dump(ref, fh, indent=1)
        fh.write("\n")

    # ---- summary
    def p(*a):
        print(*a)
    p(rn.version, "-", rn.count, "runs ->", args.out)
    for c in head_on:
        p("head-on %g-%g mm: e=%.8f contact_steps=%d max_overlap=%.8g max_Fn=%.8g" %
          (c["d1"] * 1e3, c["d2"] * 1e3, c["restitution"], c["contact_steps"], c["max_overlap"], c["max_normal_force"]))
    for c in wall_normal:
        p("wall %g mm: e=%.8f contact_steps=%d max_overlap=%.8g max_Fn=%.8g" %
          (c["d"] * 1e3, c["restitution"], c["contact_steps"], c["max_overlap"], c["max_normal_force"]))
    for c in wall_obl:
        p("wall oblique %4.1f deg: e_n=%.7f e_t=%.7f wR/vt=%.7f vn'=%.7g vt'=%.7g w'=%.7g steps=%d" %
          (c["theta_deg"], c["e_n"], c["e_t"], c["omega_R_over_vt"], c["vn_rebound"], c["vt_rebound"],
           c["omega_rebound"], c["contact_steps"]))
    for c in pair_obl:
        p("pair oblique %4.1f deg: e_n=%.7f e_t1=%.7f w1R/vt1=%.7f slip=%.7f steps=%d" %
          (c["theta_deg"], c["e_n"], c["e_t_sphere1"], c["omega_R_over_vt_sphere1"], c["contact_slip_ratio"],
           c["contact_steps"]))
    for k in ("pair", "wall"):
        q = pr[k]
        p("%s probe: Fn=%.10g k_n=%.10g eta_n=%.10g alpha=%.10g eta_t/eta_n=%.10g k_t=%.10g arm=%.10g "
          "spin_eq=%.2g mu=%.10g rev_err=%.2g" %
          (k, q["normal_force_static"], q["k_n"], q["eta_n"], q["alpha_measured"], q["eta_t_over_eta_n"], q["k_t"],
           q["torque_arm"], q["spin_equivalence_rel_diff"], q["coulomb"]["mu_measured"], q["coulomb"]["reversal_rel_err"]))
    p("pair rotation rel err (rescaled / projection only):", pr["pair"]["rotation"]["rel_err_rescaled"],
      pr["pair"]["rotation"]["rel_err_projection_only"])
    p("wiggle:", pr["wall"]["wiggle"]["max_rel_err_by_time_hypothesis"])
    for c in pair_obl_unequal:
        p("pair oblique 3-1 mm %4.1f deg: e_n=%.7f e_t1=%.7f w1R/vt1=%.7f slip=%.7f steps=%d" %
          (c["theta_deg"], c["e_n"], c["e_t_sphere1"], c["omega_R_over_vt_sphere1"], c["contact_slip_ratio"],
           c["contact_steps"]))
    for c in conv:
        p("dt %.0e: pair e=%.7f (%d steps)  wall e=%.7f (%d steps)" %
          (c["dt"], c["pair_restitution"], c["pair_contact_steps"], c["wall_restitution"], c["wall_contact_steps"]))
    p("rerun alpha wall:", pr["rerun"]["wall_alpha_by_step"], "pair:", pr["rerun"]["pair_alpha_by_step"])
    for c in scan:
        p("phase scan %s %g/%s mm: e in [%.6f, %.6f] mean %.6f, contact steps %s" %
          (c["kind"], c["d1"] * 1e3, c["d2"] and c["d2"] * 1e3, c["restitution_min"], c["restitution_max"],
           c["restitution_mean"], c["contact_steps_range"]))


if __name__ == "__main__":
    main()
