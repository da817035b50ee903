#!/usr/bin/python3
"""Tables and figures of the reproduction study (docs/reproduction.md).

Reads the state-point folders of a sweep (workflow/Snakefile: RUNS/<series>/<point>/ with the
run's summary.json, series.csv, dump.lammpstrj and analysis/), and writes to --out:

    results.csv        one row per point: parameters, counts, cost (wall seconds, ns per
                       particle-step), temperatures and contacts, Psi6 (mean, error, 1/sqrt(N_l)
                       floor, the patch null's 95th percentile where the analysis has it), the
                       local order <|psi6_i|>, g(R) contact peak and the largest peak beyond
                       contact, S(k) maximum
    windows.csv        Psi6 and the g(R) peaks in successive time windows of every point
                       (structure_analysis --from/--to over the same dump; convergence evidence)
    convergence.png    g(R) per window and Psi6 against window for the points of --converge
    convergence_extended.png  the same over the whole run for the points continued for longer;
    sk_extended.png    their S(k) maps at 3-5 s and at the end
                       (RUNS/extended/, workflow/scripts/extend_point.sh)
    psi6_windows.png   Psi6 against window time for every point of the main series
    peaks.png          g(R) contact peak, outer peak and large-large contacts per large sphere
                       against phi_s for each phi_l (finding 1)
    convention.png     g(R) of the points of the convention series against the same points of the
                       main series over the same window (physical e = 0.70 vs lammps-2021)
    convention.csv     their Psi6 and peaks side by side
    tables.md          the tables of docs/reproduction.md, in markdown

Usage (from the repository root, after `snakemake -c2 all_ratio3 all_convention`):

    /usr/bin/python3 -m granular.study reproduction --runs runs/sweep \
        --analyse build/examples/structure_analysis/structure_analysis --out docs/reproduction

Window analyses are cached in <point>/windows/ (delete them to recompute).
"""

import csv
import math
import os
import subprocess
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from .dump import read_dump  # noqa: E402
from .plot import draw_discs, draw_sk, draw_snapshot, read_csv  # noqa: E402
from .options import positive_float  # noqa: E402
from .runs import load_json  # noqa: E402


def add_run_arguments(ap):
    """The options every script over the sweep takes: where the runs are, the analysis program."""
    ap.add_argument("--runs", default="runs/sweep")
    ap.add_argument("--analyse", default="build/examples/structure_analysis/structure_analysis")


def rdf_peaks(folder):
    """Contact peak: max g over R/d_l in [0.9, 1.2]; outer peak: the max over (1.2, 2.5] and its R."""
    d = read_csv(os.path.join(folder, "rdf.csv"))
    r, g = d["r_over_d"], d["g"]
    near = (r >= 0.9) & (r <= 1.2)
    far = (r > 1.2) & (r <= 2.5)
    i = np.argmax(np.where(far, g, -np.inf))
    tail = (r > 3.0)
    return {"g_contact": float(g[near].max()), "g_outer": float(g[i]), "R_outer": float(r[i]),
            "g_tail_dev": float(np.abs(g[tail] - 1.0).mean()) if tail.any() else float("nan")}


def series_means(path, t_from):
    """Means of the series.csv columns over time >= t_from."""
    d = read_csv(path)
    sel = d["time"] >= t_from - 1e-12
    return {k: float(np.mean(v[sel])) for k, v in d.items() if k != "time" and sel.any()}


def points_of(runs, series):
    base = os.path.join(runs, series)
    if not os.path.isdir(base):
        return []
    out = []
    for name in sorted(os.listdir(base)):
        folder = os.path.join(base, name)
        if os.path.exists(os.path.join(folder, "analysis", "summary.json")):
            out.append(folder)
    return out


def is_program(path):
    """Whether path is an executable file (the structure_analysis of --analyse)."""
    return os.path.isfile(path) and os.access(path, os.X_OK)


def window_analysis(folder, analyse, dt, t0, t1, last=False, dump=None):
    """structure_analysis of the dump frames with t0 <= t < t1 (t <= t1 if last), cached in
    windows/; `dump` (default: the run's dump.lammpstrj) may be a file of those frames alone.
    The program is needed only where the window is not cached; a missing one stops the script."""
    out = os.path.join(folder, "windows", f"t{t0:g}-{t1:g}" + ("-final" if last else ""))
    if not os.path.exists(os.path.join(out, "summary.json")):
        if not is_program(analyse):
            raise SystemExit(f"{os.path.basename(sys.argv[0])}: --analyse {analyse}: no such program; build it "
                             f"(cmake --build BUILD --target structure_analysis) and give its path with --analyse")
        cmd = [analyse, "--type", "1", "--dt", repr(dt), "--from", str(round(t0 / dt)),
               "--to", str(round(t1 / dt) - (0 if last else 1)), "--quiet", "--out", out,
               dump or os.path.join(folder, "dump.lammpstrj")]
        subprocess.run(cmd, check=True)
    return out


def series_window(path, t0, t1):
    """Means of the series.csv columns over t0 <= time < t1."""
    d = read_csv(path)
    sel = (d["time"] >= t0 - 1e-12) & (d["time"] < t1 - 1e-12)
    return {k: float(v[sel].mean()) for k, v in d.items() if k != "time" and sel.any()}


def frame_large_contacts(x, y, z, rad, lx, ly, tol=1.02):
    """Large-large contacts per large sphere in one frame: 3D centre distance < tol (R_i + R_j),
    x and y periodic with box sides lx, ly."""
    dx = x[:, None] - x[None, :]
    dy = y[:, None] - y[None, :]
    dx -= lx * np.round(dx / lx)
    dy -= ly * np.round(dy / ly)
    dz = z[:, None] - z[None, :]
    r = np.sqrt(dx * dx + dy * dy + dz * dz)
    touch = (r < tol * (rad[:, None] + rad[None, :])) & ~np.eye(len(x), dtype=bool)
    return touch.sum() / len(x)


def draw_data_file(ax, path, title):
    """Discs of a LAMMPS data file (atom_style sphere: id type diameter density x y z), to scale."""
    with open(path) as f:
        lines = f.read().splitlines()
    box, atoms, i = {}, [], 0
    while i < len(lines):
        w = lines[i].split()
        if len(w) >= 4 and w[2] in ("xlo", "ylo"):
            box[w[2]] = (float(w[0]), float(w[1]))
        if lines[i].startswith("Atoms"):
            i += 1
            while i < len(lines) and (not lines[i].strip() or lines[i].split()[0].isdigit()):
                if lines[i].strip():
                    atoms.append([float(v) for v in lines[i].split()[:7]])
                i += 1
            break
        i += 1
    a = np.array(atoms)
    diam, x, y = a[:, 2], a[:, 4], a[:, 5]
    large = diam > 0.5 * (diam.min() + diam.max())
    draw_discs(ax, x, y, diam, large, (*box["xlo"], *box["ylo"]), title)


def large_contacts(dump, step_from, step_to=None, tol=1.02):
    """Mean number of large-large contacts per large sphere (3D centre distance < tol * d_l,
    x and y periodic) over the dump frames with step_from <= timestep (<= step_to), and the
    mean height <z> of the large spheres: a direct measure of clustering (docs/model.md §5, 1)."""
    counts, heights = [], []
    for step, cols, box in read_dump(dump):
        if step < step_from or (step_to is not None and step > step_to):
            continue
        large = cols["type"] == 1
        if not large.any():
            continue
        z = cols["z"][large]
        counts.append(frame_large_contacts(cols["x"][large], cols["y"][large], z, cols["radius"][large],
                                           box[0][1] - box[0][0], box[1][1] - box[1][0], tol=tol))
        heights.append(z.mean())
    return (float(np.mean(counts)) if counts else float("nan"),
            float(np.mean(heights)) if heights else float("nan"))


def analyse_extended(runs, series, analyse, window=2.0):
    """Finished points of the extended series (not Snakemake's): analysed here over their last
    `window` seconds, as the analyse rule does for the others."""
    base = os.path.join(runs, series)
    out = []
    for name in sorted(os.listdir(base)) if os.path.isdir(base) else []:
        folder = os.path.join(base, name)
        try:
            s = load_json(os.path.join(folder, "summary.json"))
        except OSError:
            continue
        if not s.get("finished") or s["time"] < load_json(os.path.join(folder, "config.json"))["t_end"] - 1e-9:
            continue  # still running
        dt = float(s["parameters"]["dt"])
        if not os.path.exists(os.path.join(folder, "analysis", "summary.json")):
            subprocess.run([analyse, "--type", "1", "--dt", repr(dt), "--from", str(round((s["time"] - window) / dt)),
                            "--quiet", "--out", os.path.join(folder, "analysis"),
                            os.path.join(folder, "dump.lammpstrj")], check=True)
        out.append(folder)
    return out


def point_record(series, folder, analyse):
    s = load_json(os.path.join(folder, "summary.json"))
    a = load_json(os.path.join(folder, "analysis", "summary.json"))
    p = s["parameters"]
    dt = float(p["dt"])
    t_from = a["timesteps"]["first"] * dt
    local = a.get("psi6_local")
    if local is None:  # analysed by an older structure_analysis: the same frames again with this one
        local = load_json(os.path.join(window_analysis(folder, analyse, dt, t_from, float(s["time"]), last=True),
                                       "summary.json")).get("psi6_local", {})
    rec = {"series": series, "point": os.path.basename(folder), "phi_l": p["phi_large"], "phi_s": p["phi_small"],
           "d_s": p["d_small"], "convention": s["convention"], "N_l": s["particles"]["large"],
           "N_s": s["particles"]["small"], "dt": dt, "t_end": s["time"], "steps": s["steps"],
           "analysis_from": t_from, "frames": a["frames"], "wall_seconds": s["wall_seconds"],
           "ns_per_particle_step": s["ns_per_particle_step"],
           "psi6": a["psi6"]["mean"], "psi6_err": a["psi6"]["stderr"], "psi6_floor": a["psi6"]["floor"],
           "psi6_null_p95": (a["psi6"].get("patch_null") or {}).get("p95", float("nan")),
           "psi6_local": local.get("mean", float("nan")), "psi6_local_err": local.get("stderr", float("nan")),
           "S_max": a["sk"]["peak"]["S"], "k_max_d": math.hypot(a["sk"]["peak"]["kx"], a["sk"]["peak"]["ky"]),
           "voronoi_mean_neighbors": a["voronoi"]["mean_neighbors_last_frame"]}
    rec.update(rdf_peaks(os.path.join(folder, "analysis")))
    rec["ll_contacts"], rec["z_large"] = large_contacts(os.path.join(folder, "dump.lammpstrj"),
                                                        a["timesteps"]["first"])
    m = series_means(os.path.join(folder, "series.csv"), t_from)
    for k in ("T_h_large", "T_z_large", "T_h_small", "T_z_small", "contacts_per_particle"):
        rec[k] = m.get(k, float("nan"))
    return rec


def write_csv(path, rows):
    if not rows:
        return
    keys = list(rows[0].keys())
    with open(path, "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=keys)
        w.writeheader()
        for r in rows:
            w.writerow({k: (f"{v:.6g}" if isinstance(v, float) else v) for k, v in r.items()})
    print(f"reproduction: wrote {path}")


def rdf_axes(ax, title):
    ax.axhline(1.0, color="0.5", lw=0.8, ls=":")
    ax.set_xlim(0, 5)
    ax.set_xlabel(r"$R/d_l$")
    ax.set_ylabel(r"$g(R)$")
    ax.set_title(title, fontsize=10)
    ax.legend(fontsize=8, frameon=False)


def save(fig, path):
    fig.savefig(path, dpi=130, bbox_inches="tight")
    plt.close(fig)
    print(f"reproduction: wrote {path}")


def add_arguments(ap):
    add_run_arguments(ap)
    ap.add_argument("--out", default="docs/reproduction")
    ap.add_argument("--series", default="ratio3", help="main series (default: ratio3)")
    ap.add_argument("--convention-series", default="convention")
    ap.add_argument("--extended-series", default="extended",
                    help="folder of points continued for longer (workflow/scripts/extend_point.sh)")
    ap.add_argument("--window", type=positive_float, default=1.0, help="convergence window length [s] (> 0)")
    ap.add_argument("--converge", nargs="+", default=["pl0.2_ps0.8", "pl0.55_ps0.7", "pl0.55_ps0.8"],
                    help="points of the main series drawn in convergence.png")


def window_rows(args, main_pts, conv_pts, ext_pts):
    """The successive windows of every point (windows.csv): its rows and {(series, point, t0): analysis folder}."""
    wrows, wfolders = [], {}
    for series, pts in ((args.series, main_pts), (args.convention_series, conv_pts),
                        (args.extended_series, ext_pts)):
        for folder in pts:
            s = load_json(os.path.join(folder, "summary.json"))
            p = s["parameters"]
            dt, t_s, t_e = float(p["dt"]), float(p["t_sample"]), float(s["time"])
            n = int(math.floor((t_e - t_s) / args.window + 1e-9))
            for k in range(n):
                t0, t1 = t_s + k * args.window, t_s + (k + 1) * args.window
                wf = window_analysis(folder, args.analyse, dt, t0, t1)
                wfolders[(series, os.path.basename(folder), t0)] = wf
                a = load_json(os.path.join(wf, "summary.json"))
                row = {"series": series, "point": os.path.basename(folder), "phi_l": p["phi_large"],
                       "phi_s": p["phi_small"], "t0": t0, "t1": t1, "frames": a["frames"],
                       "psi6": a["psi6"]["mean"], "psi6_err": a["psi6"]["stderr"],
                       "psi6_local": a.get("psi6_local", {}).get("mean", float("nan"))}
                row.update(rdf_peaks(wf))
                wrows.append(row)
    write_csv(os.path.join(args.out, "windows.csv"), wrows)
    return wrows, wfolders


def convergence_figure(args, wrows, wfolders):
    """convergence.png: g(R) per window for the chosen points, Psi6 per window."""
    conv = [c for c in args.converge if any(r["point"] == c and r["series"] == args.series for r in wrows)]
    if conv:
        fig, axes = plt.subplots(1, len(conv) + 1, figsize=(4.5 * (len(conv) + 1), 3.6), squeeze=False)
        for ax, name in zip(axes[0], conv):
            rows = [r for r in wrows if r["series"] == args.series and r["point"] == name]
            colours = plt.cm.plasma(np.linspace(0.0, 0.85, len(rows)))
            for r, c in zip(rows, colours):
                d = read_csv(os.path.join(wfolders[(args.series, name, r["t0"])], "rdf.csv"))
                ax.plot(d["r_over_d"], d["g"], color=c, lw=1.1, label=f"{r['t0']:g}-{r['t1']:g} s")
            rdf_axes(ax, rf"({rows[0]['phi_l']:g}, {rows[0]['phi_s']:g}): g(R) per window")
        ax = axes[0][-1]
        for name, c in zip(conv, ("C0", "C3", "C2", "C1")):
            rows = [r for r in wrows if r["series"] == args.series and r["point"] == name]
            tm = [(r["t0"] + r["t1"]) / 2 for r in rows]
            ax.errorbar(tm, [r["psi6"] for r in rows], yerr=[r["psi6_err"] for r in rows], marker="o", ms=4,
                        capsize=3, color=c, label=f"({rows[0]['phi_l']:g}, {rows[0]['phi_s']:g})")
        ax.set_xlabel("window centre [s]")
        ax.set_ylabel(r"$\Psi_6$")
        ax.set_ylim(0, None)
        ax.set_title(r"$\Psi_6$ per window", fontsize=10)
        ax.legend(fontsize=8, frameon=False)
        save(fig, os.path.join(args.out, "convergence.png"))


def extended_figure(args, wrows, wfolders):
    """convergence_extended.png: the extended points' Psi6 and local order per window over the whole run; returns their names."""
    ext_names = sorted({r["point"] for r in wrows if r["series"] == args.extended_series})
    if ext_names:
        fig, axes = plt.subplots(1, 3, figsize=(13.5, 3.6))
        for name, c in zip(ext_names, ("C0", "C3", "C2", "C1")):
            rows = [r for r in wrows if r["series"] == args.extended_series and r["point"] == name]
            tm = [(r["t0"] + r["t1"]) / 2 for r in rows]
            lab = f"({rows[0]['phi_l']:g}, {rows[0]['phi_s']:g})"
            axes[0].errorbar(tm, [r["psi6"] for r in rows], yerr=[r["psi6_err"] for r in rows], marker="o",
                             ms=3, capsize=2, color=c, label=lab)
            axes[1].plot(tm, [r["psi6_local"] for r in rows], "o-", ms=3, color=c, label=lab)
            last = rows[-1]
            d = read_csv(os.path.join(wfolders[(args.extended_series, name, last["t0"])], "rdf.csv"))
            axes[2].plot(d["r_over_d"], d["g"], color=c, lw=1.1, label=f"{lab}, {last['t0']:g}-{last['t1']:g} s")
            first = rows[0]
            d = read_csv(os.path.join(wfolders[(args.extended_series, name, first["t0"])], "rdf.csv"))
            axes[2].plot(d["r_over_d"], d["g"], color=c, lw=0.8, ls="--", alpha=0.7,
                         label=f"{lab}, {first['t0']:g}-{first['t1']:g} s")
        axes[0].set_ylabel(r"global $\Psi_6$")
        axes[1].set_ylabel(r"local $\langle |\psi_{6,i}| \rangle$")
        for ax in axes[:2]:
            ax.set_xlabel("window centre [s]")
            ax.set_ylim(0, None)
            ax.legend(fontsize=8, frameon=False)
        rdf_axes(axes[2], "g(R): first and last window")
        axes[2].set_xlim(0, 8)
        save(fig, os.path.join(args.out, "convergence_extended.png"))
    return ext_names


def extended_sk_figure(args, ext_names):
    """sk_extended.png: S(k) of the extended points' last 2 s next to the same point's 3-5 s."""
    if not ext_names:
        return
    fig, axes = plt.subplots(1, 2 * len(ext_names), figsize=(4.2 * 2 * len(ext_names), 3.6), squeeze=False)
    for k, name in enumerate(ext_names):
        for m, (series, when) in enumerate(((args.series, "3-5 s"), (args.extended_series, "10-12 s"))):
            im = draw_sk(axes[0][2 * k + m], os.path.join(args.runs, series, name, "analysis"),
                         f"{name}, {when}", k_lim=8)
            fig.colorbar(im, ax=axes[0][2 * k + m], shrink=0.8)
    save(fig, os.path.join(args.out, "sk_extended.png"))


def psi6_windows_figure(args, wrows):
    """psi6_windows.png: Psi6 per window, every point of the main series."""
    fig, ax = plt.subplots(figsize=(6.5, 4.0))
    names = sorted({(r["phi_l"], r["phi_s"], r["point"]) for r in wrows if r["series"] == args.series})
    colours = plt.cm.viridis(np.linspace(0, 0.9, len(names)))
    for (pl, ps, name), c in zip(names, colours):
        rows = [r for r in wrows if r["series"] == args.series and r["point"] == name]
        ax.errorbar([(r["t0"] + r["t1"]) / 2 for r in rows], [r["psi6"] for r in rows],
                    yerr=[r["psi6_err"] for r in rows], color=c, marker="o", ms=3, capsize=2, lw=1,
                    label=f"({pl:g}, {ps:g})")
    ax.set_xlabel("window centre [s]")
    ax.set_ylabel(r"$\Psi_6$")
    ax.set_ylim(0, None)
    ax.legend(fontsize=6, frameon=False, ncol=2, loc="upper left", bbox_to_anchor=(1.0, 1.0))
    save(fig, os.path.join(args.out, "psi6_windows.png"))


def peaks_figure(args, main_rec):
    """peaks.png: the g(R) peaks and contacts against phi_s (finding 1)."""
    fig, axes = plt.subplots(1, 3, figsize=(13.5, 3.6))
    for phi_l, c in zip(sorted({r["phi_l"] for r in main_rec}), ("C0", "C1", "C2", "C3", "C4")):
        rs = sorted([r for r in main_rec if r["phi_l"] == phi_l], key=lambda r: r["phi_s"])
        ps = [r["phi_s"] for r in rs]
        axes[2].plot(ps, [r["ll_contacts"] for r in rs], "o-", color=c, label=rf"$\phi_l = {phi_l:g}$")
        axes[0].plot(ps, [r["g_contact"] for r in rs], "o-", color=c, label=rf"$\phi_l = {phi_l:g}$")
        axes[1].plot(ps, [r["g_outer"] for r in rs], "o-", color=c, label=rf"$\phi_l = {phi_l:g}$")
        for r in rs:
            axes[1].annotate(f"{r['R_outer']:.2f}", (r["phi_s"], r["g_outer"]), fontsize=6,
                             textcoords="offset points", xytext=(2, 3))
    axes[0].set_ylabel(r"contact peak: max $g$ over $0.9 \leq R/d_l \leq 1.2$")
    axes[1].set_ylabel(r"outer peak: max $g$ over $1.2 < R/d_l \leq 2.5$")
    axes[1].set_title(r"labels: position $R/d_l$ of the outer peak", fontsize=9)
    axes[2].set_ylabel("large-large contacts per large sphere")
    for ax in axes:
        ax.set_xlabel(r"$\phi_s$")
        ax.axhline(1.0, color="0.5", lw=0.8, ls=":")
        ax.legend(fontsize=8, frameon=False)
    save(fig, os.path.join(args.out, "peaks.png"))


def snapshot_figures(args, main_rec):
    """snapshots_phil<phi_l>.png: the start (t = 0) and the end of each run, one figure per phi_l."""
    for phi_l in sorted({r["phi_l"] for r in main_rec}):
        rs = sorted([r for r in main_rec if r["phi_l"] == phi_l], key=lambda r: r["phi_s"])
        fig, axes = plt.subplots(2, len(rs), figsize=(2.6 * len(rs), 5.4), squeeze=False)
        for k, r in enumerate(rs):
            folder = os.path.join(args.runs, args.series, r["point"])
            draw_data_file(axes[0][k], os.path.join(folder, "initial.data"), f"({phi_l:g}, {r['phi_s']:g}), t = 0")
            draw_snapshot(axes[1][k], os.path.join(folder, "dump.lammpstrj"),
                          title=f"({phi_l:g}, {r['phi_s']:g}), t = {r['t_end']:g} s")
        save(fig, os.path.join(args.out, f"snapshots_phil{phi_l:g}.png"))


def order_figure(args, main_rec):
    """psi6_global_local.png: global and local hexatic order against phi_s (findings 2 and 3)."""
    fig, axes = plt.subplots(1, 2, figsize=(9, 3.6))
    for phi_l, c in zip(sorted({r["phi_l"] for r in main_rec}), ("C0", "C1", "C2", "C3", "C4")):
        rs = sorted([r for r in main_rec if r["phi_l"] == phi_l], key=lambda r: r["phi_s"])
        ps = [r["phi_s"] for r in rs]
        axes[0].errorbar(ps, [r["psi6"] for r in rs], yerr=[r["psi6_err"] for r in rs], marker="o", ms=4,
                         capsize=3, color=c, label=rf"$\phi_l = {phi_l:g}$")
        axes[0].plot(ps, [null_line(r) for r in rs], ls="--", lw=0.8, color=c)
        axes[1].errorbar(ps, [r["psi6_local"] for r in rs], yerr=[r["psi6_local_err"] for r in rs], marker="o",
                         ms=4, capsize=3, color=c, label=rf"$\phi_l = {phi_l:g}$")
    axes[0].plot([], [], color="0.4", ls="--", lw=0.8, label="patch null p95 (or $1/\\sqrt{N_l}$ where absent)")
    axes[0].set_ylabel(r"global $\Psi_6$")
    axes[1].set_ylabel(r"local $\langle |\psi_{6,i}| \rangle$")
    for ax in axes:
        ax.set_xlabel(r"$\phi_s$")
        ax.set_ylim(0, None)
        ax.legend(fontsize=8, frameon=False)
    save(fig, os.path.join(args.out, "psi6_global_local.png"))


def convention_figure(args, conv_pts, wrows, wfolders):
    """convention.png and convention.csv: the same window of both conventions."""
    crow = []
    if conv_pts:
        fig, axes = plt.subplots(1, len(conv_pts), figsize=(4.5 * len(conv_pts), 3.6), squeeze=False)
        for ax, folder in zip(axes[0], conv_pts):
            name = os.path.basename(folder)
            cw = sorted(t0 for (s, n, t0) in wfolders if s == args.convention_series and n == name)
            if not cw:
                continue
            t0 = cw[-1]  # the last window of the (shorter) convention run
            row = {"point": name}
            for series, colour, label in ((args.series, "C0", "lammps-2021 (e ~ 0.78)"),
                                          (args.convention_series, "C3", "physical (e = 0.70)")):
                key = (series, name, t0)
                if key not in wfolders:
                    continue
                d = read_csv(os.path.join(wfolders[key], "rdf.csv"))
                ax.plot(d["r_over_d"], d["g"], color=colour, lw=1.2, label=label)
                w = next(r for r in wrows if r["series"] == series and r["point"] == name and r["t0"] == t0)
                tag = "lammps2021" if series == args.series else "physical"
                row.update({"window": f"{w['t0']:g}-{w['t1']:g} s", f"psi6_{tag}": w["psi6"],
                            f"psi6_err_{tag}": w["psi6_err"], f"psi6_local_{tag}": w["psi6_local"], f"g_contact_{tag}": w["g_contact"],
                            f"g_outer_{tag}": w["g_outer"], f"R_outer_{tag}": w["R_outer"]})
            crow.append(row)
            rdf_axes(ax, f"{name}, window {t0:g}-{t0 + args.window:g} s")
        save(fig, os.path.join(args.out, "convention.png"))
        write_csv(os.path.join(args.out, "convention.csv"), crow)
    return crow


def run(args):
    if not is_program(args.analyse):
        print(f"reproduction: {args.analyse} is not an executable structure_analysis", file=sys.stderr)
        return 2
    os.makedirs(args.out, exist_ok=True)

    main_pts = points_of(args.runs, args.series)
    conv_pts = points_of(args.runs, args.convention_series)
    ext_pts = analyse_extended(args.runs, args.extended_series, args.analyse)
    if not main_pts:
        print(f"reproduction: no analysed point under {args.runs}/{args.series}", file=sys.stderr)
        return 2
    records = [point_record(args.series, f, args.analyse) for f in main_pts] + \
              [point_record(args.convention_series, f, args.analyse) for f in conv_pts] + \
              [point_record(args.extended_series, f, args.analyse) for f in ext_pts]
    records.sort(key=lambda r: (r["series"] != args.series, r["phi_l"], r["phi_s"]))
    write_csv(os.path.join(args.out, "results.csv"), records)
    wrows, wfolders = window_rows(args, main_pts, conv_pts, ext_pts)
    convergence_figure(args, wrows, wfolders)
    extended_sk_figure(args, extended_figure(args, wrows, wfolders))
    psi6_windows_figure(args, wrows)
    main_rec = [r for r in records if r["series"] == args.series]
    peaks_figure(args, main_rec)
    snapshot_figures(args, main_rec)
    order_figure(args, main_rec)
    crow = convention_figure(args, conv_pts, wrows, wfolders)
    write_tables(os.path.join(args.out, "tables.md"), records, wrows, crow, args)
    return 0


def null_line(r):
    """The reference line of Psi6: the patch null's 95th percentile, else the 1/sqrt(N_l) floor
    (analyses made before structure_analysis had the nulls)."""
    v = r.get("psi6_null_p95", float("nan"))
    return v if v == v else r["psi6_floor"]


def null_text(r):
    v = r.get("psi6_null_p95", float("nan"))
    return f"{null_line(r):.3f}" + ("" if v == v else " (floor)")


def fmt_pm(v, e, digits=3):
    if v != v:
        return "n/a"
    return f"{v:.{digits}f} ± {e:.{digits}f}" if e == e else f"{v:.{digits}f}"


def write_tables(path, records, wrows, crow, args):
    out = ["## State points (analysis window: the last 2 s, or 1-3 s for 3 s runs)", "",
           "| series | (phi_l, phi_s) | N_l + N_s | t_end [s] | wall [min] | ns/particle-step | Psi6 | null p95 (or floor) | "
           "local <psi6> | g contact peak | outer peak (R/d_l) | l-l contacts per large | S_max |",
           "|---|---|---|---|---|---|---|---|---|---|---|---|---|"]
    for r in records:
        out.append(f"| {r['series']} | ({r['phi_l']:g}, {r['phi_s']:g}) | {r['N_l']} + {r['N_s']} | {r['t_end']:g} | "
                   f"{r['wall_seconds'] / 60:.1f} | {r['ns_per_particle_step']:.1f} | "
                   f"{fmt_pm(r['psi6'], r['psi6_err'])} | {null_text(r)} | "
                   f"{fmt_pm(r['psi6_local'], r['psi6_local_err'])} | {r['g_contact']:.2f} | "
                   f"{r['g_outer']:.2f} ({r['R_outer']:.2f}) | {r['ll_contacts']:.3f} | {r['S_max']:.1f} |")
    out += ["", "## Successive windows (convergence)", "",
            "| series | point | window [s] | Psi6 | local <psi6> | g contact peak | outer peak (R/d_l) |",
            "|---|---|---|---|---|---|---|"]
    for w in wrows:
        out.append(f"| {w['series']} | ({w['phi_l']:g}, {w['phi_s']:g}) | {w['t0']:g}-{w['t1']:g} | "
                   f"{fmt_pm(w['psi6'], w['psi6_err'])} | {w['psi6_local']:.3f} | {w['g_contact']:.2f} | "
                   f"{w['g_outer']:.2f} ({w['R_outer']:.2f}) |")
    if crow:
        out += ["", "## Conventions, same window", "",
                "| point | window | Psi6 lammps-2021 | Psi6 physical | local lammps-2021 | local physical | "
                "g contact l/p | outer peak l/p |", "|---|---|---|---|---|---|---|---|"]
        for c in crow:
            g = lambda k: c.get(k, float("nan"))
            out.append(f"| {c['point']} | {c.get('window', '')} | {fmt_pm(g('psi6_lammps2021'), g('psi6_err_lammps2021'))} | "
                       f"{fmt_pm(g('psi6_physical'), g('psi6_err_physical'))} | {g('psi6_local_lammps2021'):.3f} | "
                       f"{g('psi6_local_physical'):.3f} | {g('g_contact_lammps2021'):.2f} / {g('g_contact_physical'):.2f} | "
                       f"{g('g_outer_lammps2021'):.2f} / {g('g_outer_physical'):.2f} |")
    with open(path, "w") as f:
        f.write("\n".join(out) + "\n")
    print(f"reproduction: wrote {path}")

