#!/usr/bin/python3
"""Plots and markdown tables of the accuracy benchmark (docs/accuracy.md).

Reads benchmarks/accuracy/results/{collisions.csv, scene_errors.csv, scene_runs.csv, scene_meta.json}
(from accuracy_collisions --out and scene_error.py), writes docs/figures/accuracy_collisions.png,
accuracy_gas.png, accuracy_scene.png, accuracy_cost.png, and prints the tables of docs/accuracy.md
as markdown on stdout (or to --md FILE).
"""
import argparse
import csv
import json
import math
import sys
from collections import defaultdict
from pathlib import Path

try:  # the first python3 on the PATH may lack them: name the interpreter instead of a traceback
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt  # noqa: E402
    import numpy as np  # noqa: E402
except ModuleNotFoundError as missing:
    print(f"{sys.argv[0]}: {sys.executable} has no {missing.name}; run it with /usr/bin/python3 "
          f"(Debian's python3-numpy, python3-matplotlib: scripts/install_deps.sh)", file=sys.stderr)
    sys.exit(2)

ROOT = Path(__file__).resolve().parents[2]
CASES = ["1mm-1mm", "3mm-1mm", "1mm-wall"]
E_STYLE = {1.0: ("C0", "-", "o"), 0.1: ("C1", "--", "s"), 0.01: ("C2", ":", "^")}
OBS_LABEL = {"T_h_large": "$T_h$ large", "T_z_large": "$T_z$ large", "T_h_small": "$T_h$ small",
             "T_z_small": "$T_z$ small", "contacts_per_particle": "contacts / particle",
             "g_peak": "g(R) first-peak height", "g_shell": "mean g(R), 0.95-1.6 $d_l$"}


def read_csv(p):
    with open(p) as f:
        return list(csv.DictReader(f))


def num(x):
    try:
        return float(x)
    except (TypeError, ValueError):
        return float("nan")


def pct(x, digits=2):
    return "" if not math.isfinite(x) else f"{100 * x:+.{digits}f}"


def collisions(rows, figdir, md):
    col = [r for r in rows if r["test"] == "collision" and num(r["dt_s"]) > 0]
    fig, axes = plt.subplots(1, 3, figsize=(15, 4.6), sharey=True)
    for ax, (key, title) in zip(axes, [("err_restitution_dt", "restitution"), ("err_contact_time_dt", "contact time"),
                                       ("err_overlap_dt", "peak overlap")]):
        for Ef, (c, ls, mk) in E_STYLE.items():
            for case, alpha in zip(CASES, (1.0, 0.7, 0.45)):
                for v, fill in (("0.3", "full"), ("0.6", "none")):
                    sel = [r for r in col if num(r["E_factor"]) == Ef and r["case"] == case and r["speed_m_s"] == v]
                    if not sel:
                        continue
                    dt = np.array([num(r["dt_s"]) for r in sel])
                    e = np.abs([num(r[key]) for r in sel])
                    ax.loglog(dt, e, ls=ls, marker=mk, color=c, alpha=alpha, fillstyle=fill,
                              label=f"E x {Ef:g}, {case}, {v} m/s" if key == "err_restitution_dt" else None)
        ax.axhline(0.01, color="k", lw=0.8)
        ax.text(1.05e-7, 0.0105, "1%", fontsize=8)
        ax.set_title(title)
        ax.set_xlabel("dt [s]")
        ax.grid(True, which="both", alpha=0.3)
    axes[0].set_ylabel("|relative error| vs Boost.Odeint (same E)")
    fig.suptitle("Head-on collisions, frictionless Hertz + Tsuji (lammps-2021): worst |error| over 5 contact phases;"
                 " filled 0.3 m/s, open 0.6 m/s", fontsize=10)
    fig.legend(loc="center right", fontsize=6.5, ncol=1)
    fig.tight_layout(rect=(0, 0, 0.84, 0.95))
    fig.savefig(figdir / "accuracy_collisions.png", dpi=110)
    plt.close(fig)

    # Table: E x 1, worst over cases and speeds of each error, per dt; then the shortcut.
    md.append("### Collisions, E x 1 (time-step error only): worst over the 3 cases, 2 speeds and 5 contact phases\n")
    md.append("| dt [s] | steps per contact (min-max) | restitution [%] | contact time [%] | peak overlap [%] |"
              " largest of the three [%] | phase-mean restitution [%] | phase-mean contact time [%] |")
    md.append("|---|---|---|---|---|---|---|---|")
    for dt in sorted({num(r["dt_s"]) for r in col}):
        sel = [r for r in col if num(r["E_factor"]) == 1.0 and num(r["dt_s"]) == dt]
        if not sel:
            continue
        spc = [num(r["steps_per_contact"]) for r in sel]
        w = {k: max((num(r[k]) for r in sel), key=abs) for k in ("err_restitution_dt", "err_contact_time_dt", "err_overlap_dt")}
        b = {k: max((num(r[k]) for r in sel), key=abs) for k in ("bias_restitution_dt", "bias_contact_time_dt")}
        md.append(f"| {dt:.1e} | {min(spc):.1f}-{max(spc):.1f} | {pct(w['err_restitution_dt'])} | "
                  f"{pct(w['err_contact_time_dt'])} | {pct(w['err_overlap_dt'])} | {100 * max(map(abs, w.values())):.2f} | "
                  f"{pct(b['bias_restitution_dt'])} | {pct(b['bias_contact_time_dt'])} |")
    md.append("")
    md.append("### Collisions, per case (E x 1): worst |error| over the 5 phases [%], restitution / contact time / peak overlap\n")
    dts = sorted({num(r["dt_s"]) for r in col})
    md.append("| case | v [m/s] | " + " | ".join(f"{dt:.1e}" for dt in dts) + " |")
    md.append("|---|---|" + "---|" * len(dts))
    for case in CASES:
        for v in ("0.3", "0.6"):
            cells = []
            for dt in dts:
                r = next((r for r in col if num(r["E_factor"]) == 1.0 and r["case"] == case and r["speed_m_s"] == v
                          and num(r["dt_s"]) == dt), None)
                cells.append("" if r is None else "/".join(f"{100 * abs(num(r[k])):.2f}" for k in
                                                           ("err_restitution_dt", "err_contact_time_dt", "err_overlap_dt")))
            md.append(f"| {case} | {v} | " + " | ".join(cells) + " |")
    md.append("")
    md.append("### Reduced stiffness: the shortcut's own error (dt -> 0, against the E x 1 reference) and the time-step"
              " error at reduced E\n")
    md.append("| E factor | restitution vs E x 1 [%] | contact time vs E x 1 [%] | peak overlap vs E x 1 [%] |"
              " largest dt-error at 3e-7 / 1.2e-6 s (same E) [%] |")
    md.append("|---|---|---|---|---|")
    ref = [r for r in rows if r["test"] == "collision" and num(r["dt_s"]) == 0]
    for Ef in (1.0, 0.1, 0.01):
        s = [r for r in ref if num(r["E_factor"]) == Ef]
        w = {k: max((num(r[k]) for r in s), key=abs) for k in ("err_restitution_E1", "err_contact_time_E1", "err_overlap_E1")}
        dterr = []
        for dt in (3e-7, 1.2e-6):
            sel = [r for r in col if num(r["E_factor"]) == Ef and abs(num(r["dt_s"]) - dt) < 1e-12]
            dterr.append(max(abs(num(r[k])) for r in sel for k in ("err_restitution_dt", "err_contact_time_dt", "err_overlap_dt")))
        md.append(f"| {Ef:g} | {pct(w['err_restitution_E1'], 4)} | {pct(w['err_contact_time_E1'], 1)} | "
                  f"{pct(w['err_overlap_E1'], 1)} | {100 * dterr[0]:.2f} / {100 * dterr[1]:.2f} |")
    md.append("")
    # reference values
    md.append("### Reference collisions (Boost.Odeint, E x 1, lammps-2021)\n")
    md.append("| case | v [m/s] | restitution | contact time [us] | peak overlap [um] |")
    md.append("|---|---|---|---|---|")
    for r in ref:
        if num(r["E_factor"]) == 1.0:
            md.append(f"| {r['case']} | {r['speed_m_s']} | {num(r['restitution_ref']):.5f} | "
                      f"{1e6 * num(r['contact_time_ref_s']):.3f} | {1e6 * num(r['max_overlap_ref_m']):.4f} |")
    md.append("")
    # cost
    c = [num(r["ns_per_step_cpu"]) for r in col if r["case"] != "1mm-wall"]
    md.append(f"Cost of the collision runs (2 spheres, one `step()` call per step): median {np.median(c):.0f} CPU ns per"
              f" step (range {min(c):.0f}-{max(c):.0f}).\n")


def gas(rows, figdir, md):
    g = [r for r in rows if r["test"] == "gas"]
    if not g:
        return
    fig, ax = plt.subplots(1, 2, figsize=(11, 4.2))
    for Ef, (c, ls, mk) in E_STYLE.items():
        s = sorted([r for r in g if num(r["E_factor"]) == Ef], key=lambda r: num(r["dt_s"]))
        dt = np.array([num(r["dt_s"]) for r in s])
        ax[0].loglog(dt, [num(r["energy_err_final_rms"]) for r in s], ls=ls, marker=mk, color=c, label=f"E x {Ef:g}: rms over seeds at t_end")
        ax[0].loglog(dt, [num(r["energy_err_max"]) for r in s], ls=ls, marker=mk, color=c, alpha=0.4, fillstyle="none",
                     label=f"E x {Ef:g}: max over t and seeds")
        ax[1].semilogx(dt, [num(r["ns_per_particle_step_cpu"]) for r in s], ls=ls, marker=mk, color=c, label=f"E x {Ef:g}")
    x = np.array([1e-7, 1.2e-6])
    ax[0].loglog(x, 3e-6 * (x / 1e-7) ** 2, "k--", lw=0.8, label="slope 2")
    ax[0].set_xlabel("dt [s]")
    ax[0].set_ylabel("|E(t) - E(0)| / E(0)")
    ax[0].set_title(f"elastic frictionless gas ({g[0]['gas_n']} spheres of 1 mm, t_end = {g[0]['gas_t_end_s']} s)")
    ax[0].legend(fontsize=7)
    ax[0].grid(True, which="both", alpha=0.3)
    ax[1].set_xlabel("dt [s]")
    ax[1].set_ylabel("CPU ns per particle-step")
    ax[1].set_title("cost per particle-step (rebuilds grow with dt)")
    ax[1].legend(fontsize=7)
    ax[1].grid(True, which="both", alpha=0.3)
    fig.tight_layout()
    fig.savefig(figdir / "accuracy_gas.png", dpi=110)
    plt.close(fig)
    md.append(f"### Elastic gas: relative energy error after {g[0]['gas_t_end_s']} s ({g[0]['gas_n']} spheres, "
              f"{g[0]['gas_seeds']} seeds)\n")
    md.append("| dt [s] | " + " | ".join(f"E x {Ef:g}: rms final / max" for Ef in E_STYLE) + " | CPU ns/particle-step (E x 1) |")
    md.append("|---|" + "---|" * (len(E_STYLE) + 1))
    for dt in sorted({num(r["dt_s"]) for r in g}):
        cells = []
        for Ef in E_STYLE:
            r = next((r for r in g if num(r["E_factor"]) == Ef and num(r["dt_s"]) == dt), None)
            cells.append("" if r is None else f"{num(r['energy_err_final_rms']):.1e} / {num(r['energy_err_max']):.1e}")
        r1 = next(r for r in g if num(r["E_factor"]) == 1.0 and num(r["dt_s"]) == dt)
        md.append(f"| {dt:.1e} | " + " | ".join(cells) + f" | {num(r1['ns_per_particle_step_cpu']):.1f} |")
    md.append("")


def scene(errs, runs, meta, figdir, md, collision_rows=None):
    obs = list(dict.fromkeys(r["observable"] for r in errs))
    # cost: CPU seconds per simulated second of the scene, median over replicas
    cost = defaultdict(list)
    nsps = defaultdict(list)
    for r in runs:
        if r["status"] == "ok":
            key = (num(r["E_factor"]), num(r["dt_s"]))
            cost[key].append(num(r["cpu_s_per_simulated_s"]))
            nsps[key].append(num(r["cpu_ns_per_particle_step"]))
    cost = {k: float(np.median(v)) for k, v in cost.items()}
    nsps = {k: float(np.median(v)) for k, v in nsps.items()}
    n = len(obs)
    cols = 4
    rows_ = math.ceil(n / cols)
    fig, axes = plt.subplots(rows_, cols, figsize=(4.2 * cols, 3.6 * rows_), squeeze=False)
    for ax, o in zip(axes.flat, obs):
        for Ef, (c, ls, mk) in E_STYLE.items():
            s = sorted([r for r in errs if r["observable"] == o and num(r["E_factor"]) == Ef and r["status"] == "ok"],
                       key=lambda r: num(r["dt_s"]))
            if not s:
                continue
            x = [cost[(Ef, num(r["dt_s"]))] for r in s]
            y = np.array([num(r["rel_error"]) for r in s]) * 100
            e = np.array([num(r["rel_error_se"]) for r in s]) * 200
            ax.errorbar(x, y, yerr=e, ls=ls, marker=mk, color=c, capsize=2, label=f"E x {Ef:g}")
            for xi, yi, r in zip(x, y, s):
                ax.annotate(f"{num(r['dt_s']) * 1e7:g}", (xi, yi), fontsize=6, xytext=(2, 2), textcoords="offset points")
        ax.axhspan(-1, 1, color="0.85", zorder=0)
        ax.axhline(0, color="k", lw=0.6)
        if o == "contacts_per_particle":  # reduced E multiplies the contacts: +150%, +500%
            ax.set_yscale("symlog", linthresh=3)
        ax.set_xscale("log")
        ax.set_title(OBS_LABEL.get(o, o), fontsize=10)
        ax.set_xlabel("CPU s per simulated s (1 core)")
        ax.set_ylabel("error vs E x 1, dt = 1e-7 [%]")
        ax.grid(True, which="both", alpha=0.3)
    for ax in list(axes.flat)[n:]:
        ax.axis("off")
    axes.flat[0].legend(fontsize=7)
    fig.suptitle(f"Vibrated scene L = {meta['args']['L'] * 1e3:g} mm, (0.2, 1.0), lammps-2021: error (+- 2 SE, "
                 f"{meta['args']['replicas']} replicas) against cost; labels: dt / 1e-7 s; grey: +-1%", fontsize=10)
    fig.tight_layout(rect=(0, 0, 1, 0.96))
    fig.savefig(figdir / "accuracy_scene.png", dpi=110)
    plt.close(fig)

    # Summary figure: error against cost. Scene: the largest |error| of the observables measured to
    # about 1% (small-sphere temperatures, contacts per particle); the others are noise-dominated
    # over a short window. Collisions (E x 1): worst over cases, speeds and phases, and the
    # phase-mean (what a scene with contacts at random phases sees), placed at the scene's cost.
    fig, ax = plt.subplots(figsize=(7.5, 4.8))
    core = ["T_h_small", "T_z_small", "contacts_per_particle"]
    for Ef, (c, ls, mk) in E_STYLE.items():
        dts = [dt for dt in sorted({num(r["dt_s"]) for r in errs if num(r["E_factor"]) == Ef and r["status"] == "ok"})
               if not (Ef == 1.0 and abs(dt - 1e-7) < 1e-12)]
        xs, ys, bs = [], [], []
        for dt in dts:
            s_ = [r for r in errs if num(r["E_factor"]) == Ef and num(r["dt_s"]) == dt and r["observable"] in core]
            k = max(s_, key=lambda r: abs(num(r["rel_error"])))
            xs.append(cost[(Ef, dt)])
            ys.append(abs(num(k["rel_error"])) * 100)
            bs.append(2 * max(num(r["rel_error_se"]) for r in s_) * 100)
        ax.plot(xs, ys, ls=ls, marker=mk, color=c, label=f"scene, E x {Ef:g}: largest |error| of T small, contacts")
        if Ef == 1.0:
            ax.plot(xs, bs, ls="-", color="0.5", lw=3, alpha=0.4, label="scene: 2 SE (noise floor)")
        for xi, yi, dt in zip(xs, ys, dts):
            ax.annotate(f"{dt * 1e7:g}", (xi, yi), fontsize=7, xytext=(2, 2), textcoords="offset points")
    if collision_rows:
        col = [r for r in collision_rows if r["test"] == "collision" and num(r["E_factor"]) == 1.0 and num(r["dt_s"]) > 0]
        dts = sorted({num(r["dt_s"]) for r in col if (1.0, num(r["dt_s"])) in cost})
        worst = [100 * max(abs(num(r[k])) for r in col if num(r["dt_s"]) == dt
                           for k in ("err_restitution_dt", "err_contact_time_dt", "err_overlap_dt")) for dt in dts]
        bias = [100 * max(abs(num(r[k])) for r in col if num(r["dt_s"]) == dt
                          for k in ("bias_restitution_dt", "bias_contact_time_dt")) for dt in dts]
        xs = [cost[(1.0, dt)] for dt in dts]
        ax.plot(xs, worst, "k-", marker="x", label="collisions, E x 1: worst over phases (restitution, t_c, overlap)")
        ax.plot(xs, bias, "k--", marker="+", label="collisions, E x 1: phase-mean (restitution, t_c)")
    ax.axhline(1, color="r", lw=0.8)
    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.set_xlabel("CPU s per simulated s of the L = 50 mm scene (1 core, 3254 spheres)")
    ax.set_ylabel("|relative error| [%]")
    ax.set_title("error against cost (labels: dt / 1e-7 s; red: 1%)", fontsize=10)
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize=6.5, loc="lower left")
    fig.tight_layout()
    fig.savefig(figdir / "accuracy_cost.png", dpi=110)
    plt.close(fig)

    md.append(f"### Scene errors [%] against E x 1, dt = 1e-7 s (mean of {meta['args']['replicas']} paired replicas "
              "+- 1 SE; * = beyond 2 SE, i.e. outside noise)\n")
    md.append("| E | dt [s] | " + " | ".join(OBS_LABEL.get(o, o) for o in obs) + " | CPU ns/particle-step | CPU s per simulated s |")
    md.append("|---|---|" + "---|" * (len(obs) + 2))
    keys = sorted({(num(r["E_factor"]), num(r["dt_s"])) for r in errs}, key=lambda k: (-k[0], k[1]))
    for k in keys:
        cells = []
        for o in obs:
            r = next((r for r in errs if r["observable"] == o and (num(r["E_factor"]), num(r["dt_s"])) == k), None)
            if r is None or r["status"] != "ok":
                cells.append("failed")
            elif k == (1.0, 1e-7):
                cells.append(f"ref {num(r['ref_mean']):.4g}")
            else:
                star = "" if r["within_noise"] == "True" else "*"
                cells.append(f"{100 * num(r['rel_error']):+.2f} +- {100 * num(r['rel_error_se']):.2f}{star}")
        md.append(f"| {k[0]:g} | {k[1]:.1e} | " + " | ".join(cells) +
                  f" | {nsps.get(k, float('nan')):.1f} | {cost.get(k, float('nan')):.0f} |")
    md.append("")
    md.append("Noise of one run (replica spread at the same (E, dt), relative to the reference mean): " +
              ", ".join(f"{OBS_LABEL.get(o, o)} {100 * num(next(r for r in errs if r['observable'] == o)['run_noise_rel']):.2f}%"
                        for o in obs) + ".\n")


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--results", default=str(ROOT / "benchmarks/accuracy/results"))
    ap.add_argument("--figures", default=str(ROOT / "docs/figures"))
    ap.add_argument("--md", help="write the markdown tables here (default: stdout)")
    args = ap.parse_args()
    res, figdir = Path(args.results), Path(args.figures)
    figdir.mkdir(parents=True, exist_ok=True)
    md = []
    if (res / "collisions.csv").exists():
        rows = read_csv(res / "collisions.csv")
        collisions(rows, figdir, md)
        gas(rows, figdir, md)
    else:
        print(f"plot_accuracy: no {res / 'collisions.csv'}", file=sys.stderr)
    if (res / "scene_errors.csv").exists():
        scene(read_csv(res / "scene_errors.csv"), read_csv(res / "scene_runs.csv"),
              json.load(open(res / "scene_meta.json")), figdir, md,
              read_csv(res / "collisions.csv") if (res / "collisions.csv").exists() else None)
    else:
        print(f"plot_accuracy: no {res / 'scene_errors.csv'}", file=sys.stderr)
    text = "\n".join(md) + "\n"
    if args.md:
        Path(args.md).write_text(text)
    else:
        sys.stdout.write(text)


if __name__ == "__main__":
    main()
