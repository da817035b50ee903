#!/usr/bin/python3
"""Figures like the paper's (Nakai and Yoshii) from structure_analysis outputs.

Folder layout this script assumes (one folder per simulation run):

    RUNS/<run>/summary.json          the run's own summary; must hold
                                     parameters.phi_large and parameters.phi_small
                                     (2D packing fractions phi_l, phi_s)
    RUNS/<run>/analysis/             outputs of examples/structure_analysis for that run:
        rdf.csv        r_over_d,g,g_err
        sk.csv         kx,ky,S        (k in units of 1/d_l)
        sk_radial.csv  k_d,S,S_err,modes
        psi6.csv       time,psi6
        summary.json   {"psi6": {"mean", "stderr", "floor"}, "frames", "particles", ...}
    RUNS/<run>/*.dump | *.lammpstrj | dump*   a LAMMPS text dump (the snapshot uses the last
                                     frame of the first file in name order); optional.

A run without analysis/ or without the two parameters is skipped with a warning.

One command turns a folder of runs into all figures:

    /usr/bin/python3 -m granular.study plot runs RUNS --out FIGURES

writes FIGURES/rdf_phil<phi_l>.png (g(R) of all runs with that phi_l in one panel, one curve per
phi_s), rdf.png (all phi_l side by side, as the paper's figure), sk_<run>.png and sk_maps.png
(S(k) maps), snapshot_<run>.png and snapshots.png (discs to scale: large yellow, small purple),
psi6.png (Psi6 against phi_s for each phi_l with block-average error bars and the 1/sqrt(N_l)
floor). Single figures: the subcommands snapshot, rdf, sk and psi6 (see --help).

Needs python3 with numpy and matplotlib (Debian python3-matplotlib); use /usr/bin/python3.
"""

import glob
import json
import math
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import pandas as pd  # noqa: E402
from matplotlib.collections import EllipseCollection  # noqa: E402
from matplotlib.colors import LogNorm, Normalize  # noqa: E402

from .options import positive_float  # noqa: E402

LARGE_COLOUR = "#f2c200"  # yellow
SMALL_COLOUR = "#5b2a86"  # purple
DUMP_PATTERNS = ("*.dump", "*.lammpstrj", "dump*")


# ----------------------------------------------------------------------------- reading
def read_csv(path):
    """Columns of a CSV file with a header line, as a dict of numpy arrays."""
    data = np.genfromtxt(path, delimiter=",", names=True, dtype=float, ndmin=1)
    return {name: np.atleast_1d(data[name]) for name in data.dtype.names}


def read_last_dump_frame(path, frame=-1):
    """One frame of a LAMMPS text dump: dict with box (lo, hi), columns, array rows.

    frame: index of the frame (negative counts from the end)."""
    starts = []
    with open(path, "rb") as f:
        offset = 0
        for line in f:
            if line.startswith(b"ITEM: TIMESTEP"):
                starts.append(offset)
            offset += len(line)
    if not starts:
        raise ValueError(f"{path}: no ITEM: TIMESTEP, not a LAMMPS text dump")
    with open(path, "r") as f:
        f.seek(starts[frame])
        header = {}
        item = None
        for line in f:
            if line.startswith("ITEM:"):
                item = line[5:].strip()
                if item.startswith("TIMESTEP") and header.get("timestep") is not None:
                    break
                if item.startswith("ATOMS"):
                    header["columns"] = item.split()[1:]
                    header["rows"] = []
                if item.startswith("BOX BOUNDS"):
                    header["box"] = []
                continue
            if item == "TIMESTEP":
                header["timestep"] = int(line)
            elif item == "NUMBER OF ATOMS":
                header["atoms"] = int(line)
            elif item.startswith("BOX BOUNDS"):
                header["box"].append([float(v) for v in line.split()[:2]])
            elif item.startswith("ATOMS"):
                header["rows"].append(line.split())
                if len(header["rows"]) == header["atoms"]:
                    break
    if len(header.get("rows", [])) != header.get("atoms", -1):
        raise ValueError(f"{path}: truncated last frame")
    header["data"] = np.array(header.pop("rows"), dtype=float).reshape(-1, len(header["columns"]))
    return header


def dump_discs(frame):
    """(x, y, diameter, is_large) arrays; large = the type (or radius) with the larger size."""
    cols = {c: i for i, c in enumerate(frame["columns"])}
    d = frame["data"]
    (xlo, xhi), (ylo, yhi) = frame["box"][0], frame["box"][1]
    if "x" in cols:
        x, y = d[:, cols["x"]], d[:, cols["y"]]
    elif "xu" in cols:
        x, y = d[:, cols["xu"]], d[:, cols["yu"]]
    elif "xs" in cols:
        x = xlo + d[:, cols["xs"]] * (xhi - xlo)
        y = ylo + d[:, cols["ys"]] * (yhi - ylo)
    else:
        raise ValueError("dump has no x y columns")
    if "radius" in cols:
        diam = 2.0 * d[:, cols["radius"]]
    elif "diameter" in cols:
        diam = d[:, cols["diameter"]]
    else:
        raise ValueError("dump has no radius or diameter column: cannot draw discs to scale")
    if "type" in cols:
        types = d[:, cols["type"]].astype(int)
        mean_d = {t: diam[types == t].mean() for t in np.unique(types)}
        large_type = max(mean_d, key=mean_d.get)
        is_large = types == large_type
    else:
        is_large = diam > 0.5 * (diam.min() + diam.max())
    # wrap into the box
    lx, ly = xhi - xlo, yhi - ylo
    x = xlo + np.mod(x - xlo, lx)
    y = ylo + np.mod(y - ylo, ly)
    return x, y, diam, is_large, (xlo, xhi, ylo, yhi)


def load_runs(runs_dir):
    """List of runs (dicts) with their parameters and analysis outputs, sorted by (phi_l, phi_s)."""
    runs = []
    for folder in sorted(glob.glob(os.path.join(runs_dir, "*"))):
        if not os.path.isdir(folder):
            continue
        name = os.path.basename(folder)
        analysis = os.path.join(folder, "analysis")
        summary = os.path.join(folder, "summary.json")
        if not os.path.isdir(analysis):
            print(f"granular.study plot: skipping {name}: no analysis/ folder", file=sys.stderr)
            continue
        try:
            with open(summary) as f:
                params = json.load(f)["parameters"]
            phi_l, phi_s = float(params["phi_large"]), float(params["phi_small"])
        except (OSError, KeyError, ValueError, TypeError) as e:
            print(f"granular.study plot: skipping {name}: {summary} lacks parameters.phi_large/phi_small ({e})",
                  file=sys.stderr)
            continue
        run = {"name": name, "folder": folder, "analysis": analysis, "phi_l": phi_l, "phi_s": phi_s}
        a_summary = os.path.join(analysis, "summary.json")
        if os.path.exists(a_summary):
            with open(a_summary) as f:
                run["summary"] = json.load(f)
        dumps = sorted({p for pat in DUMP_PATTERNS for p in glob.glob(os.path.join(folder, pat))
                        if os.path.isfile(p)})
        run["dump"] = dumps[0] if dumps else None
        runs.append(run)
    runs.sort(key=lambda r: (r["phi_l"], r["phi_s"], r["name"]))
    return runs


# ----------------------------------------------------------------------------- panels
def draw_snapshot(ax, dump, frame=-1, title=None):
    fr = read_last_dump_frame(dump, frame)
    x, y, diam, is_large, box = dump_discs(fr)
    draw_discs(ax, x, y, diam, is_large, box, title if title is not None else f"timestep {fr['timestep']}")


def draw_discs(ax, x, y, diam, is_large, box, title):
    """Discs to scale in the periodic box (xlo, xhi, ylo, yhi): large yellow over small purple."""
    xlo, xhi, ylo, yhi = box
    # periodic copies of discs that cross the box edges, so the picture is seamless
    lx, ly = xhi - xlo, yhi - ylo
    xs, ys, ds, ls = [x], [y], [diam], [is_large]
    for sx in (-1, 0, 1):
        for sy in (-1, 0, 1):
            if sx == 0 and sy == 0:
                continue
            xx, yy = x + sx * lx, y + sy * ly
            near = (xx + diam / 2 > xlo) & (xx - diam / 2 < xhi) & (yy + diam / 2 > ylo) & (yy - diam / 2 < yhi)
            xs.append(xx[near]); ys.append(yy[near]); ds.append(diam[near]); ls.append(is_large[near])
    x, y, diam, is_large = map(np.concatenate, (xs, ys, ds, ls))
    for sel, colour, z in ((~is_large, SMALL_COLOUR, 1), (is_large, LARGE_COLOUR, 2)):
        if not sel.any():
            continue
        ax.add_collection(EllipseCollection(diam[sel], diam[sel], np.zeros(sel.sum()), units="xy",
                                            offsets=np.column_stack([x[sel], y[sel]]),
                                            offset_transform=ax.transData, facecolors=colour,
                                            edgecolors="none", zorder=z))
    ax.set_xlim(xlo, xhi)
    ax.set_ylim(ylo, yhi)
    ax.set_aspect("equal")
    ax.set_xticks([])
    ax.set_yticks([])
    ax.set_title(title, fontsize=9)


def draw_rdf(ax, curves, title=None):
    """curves: list of (label, folder with rdf.csv, colour)."""
    for label, folder, colour in curves:
        d = read_csv(os.path.join(folder, "rdf.csv"))
        ax.plot(d["r_over_d"], d["g"], color=colour, lw=1.2, label=label)
        err = d["g_err"]
        if np.isfinite(err).any():
            ax.fill_between(d["r_over_d"], d["g"] - err, d["g"] + err, color=colour, alpha=0.25, lw=0)
    ax.axhline(1.0, color="0.5", lw=0.8, ls=":")
    ax.set_xlabel(r"$R/d_l$")
    ax.set_ylabel(r"$g^{\mathrm{2D}}(R)$")
    ax.set_xlim(0, None)
    ax.set_ylim(0, None)
    if title:
        ax.set_title(title, fontsize=10)
    ax.legend(fontsize=8, frameon=False)


def draw_sk(ax, folder, title=None, log=True, k_lim=None):
    d = read_csv(os.path.join(folder, "sk.csv"))
    kx, ky, s = d["kx"], d["ky"], d["S"]
    ux, uy = np.unique(kx), np.unique(ky)
    grid = np.full((ux.size, uy.size), np.nan)
    grid[np.searchsorted(ux, kx), np.searchsorted(uy, ky)] = s
    iz = (np.searchsorted(ux, 0.0), np.searchsorted(uy, 0.0))
    grid[iz] = np.nan  # S(0) = N would dominate the colour scale
    vmax = np.nanmax(grid)
    norm = LogNorm(vmin=max(1e-2, min(0.1, vmax / 10)), vmax=max(vmax, 1.0)) if log else Normalize(0, vmax)
    im = ax.pcolormesh(ux, uy, np.clip(grid.T, norm.vmin, None), norm=norm, cmap="inferno", shading="nearest")
    ax.set_aspect("equal")
    if k_lim:
        ax.set_xlim(-k_lim, k_lim)
        ax.set_ylim(-k_lim, k_lim)
    ax.set_xlabel(r"$k_x d_l$")
    ax.set_ylabel(r"$k_y d_l$")
    if title:
        ax.set_title(title, fontsize=9)
    return im


def draw_psi6(ax, runs):
    psi6 = pd.DataFrame([{"phi_l": r["phi_l"], "phi_s": r["phi_s"],
                          **{k: nan(r["summary"]["psi6"][k]) for k in ("mean", "stderr", "floor")}}
                         for r in runs if "summary" in r], columns=["phi_l", "phi_s", "mean", "stderr", "floor"])
    by_l = psi6.groupby("phi_l", sort=True)
    colours = plt.cm.viridis(np.linspace(0.0, 0.85, max(1, by_l.ngroups)))
    for (phi_l, rs), colour in zip(by_l, colours):
        rs = rs.iloc[np.argsort(rs["phi_s"].to_numpy())]
        ax.errorbar(rs["phi_s"].to_numpy(), rs["mean"].to_numpy(), yerr=np.nan_to_num(rs["stderr"].to_numpy()), marker="o",
                    ms=4, capsize=3, color=colour, label=rf"$\phi_l^{{\mathrm{{2D}}}} = {phi_l:g}$")
        ax.plot(rs["phi_s"].to_numpy(), rs["floor"].to_numpy(), color=colour, ls="--", lw=0.8)
    ax.plot([], [], color="0.4", ls="--", lw=0.8, label=r"floor $1/\sqrt{N_l}$")
    ax.set_xlabel(r"$\phi_s^{\mathrm{2D}}$")
    ax.set_ylabel(r"$\Psi_6$")
    ax.set_ylim(0, None)
    ax.legend(fontsize=8, frameon=False)


def nan(v):
    return float("nan") if v is None else float(v)


def save(fig, path):
    os.makedirs(os.path.dirname(os.path.abspath(path)), exist_ok=True)
    fig.savefig(path, dpi=150, bbox_inches="tight")
    plt.close(fig)
    print(f"granular.study plot: wrote {path}")


def run_label(r):
    return rf"$\phi_s^{{\mathrm{{2D}}}} = {r['phi_s']:g}$"


# ----------------------------------------------------------------------------- commands
def panel_grid(n, row_height):
    """A figure of n panels, five to a row: (figure, axes, columns)."""
    ncol = min(5, n)
    nrow = math.ceil(n / ncol)
    fig, axes = plt.subplots(nrow, ncol, figsize=(3.0 * ncol, row_height * nrow), squeeze=False)
    return fig, axes, ncol


def panel_title(i, r):
    return rf"({chr(97 + i % 26)}) ({r['phi_l']:g}, {r['phi_s']:g})"


def cmd_runs(args):
    runs = load_runs(args.runs)
    if not runs:
        print(f"granular.study plot: no usable run folder in {args.runs}", file=sys.stderr)
        return 2
    out = args.out
    groups = pd.DataFrame({"phi_l": [r["phi_l"] for r in runs], "run": runs}).groupby("phi_l", sort=True)["run"]
    # g(R): one panel per phi_l and all side by side
    fig_all, axes = plt.subplots(1, groups.ngroups, figsize=(4.5 * groups.ngroups, 3.6), squeeze=False)
    for (phi_l, rs), ax_all, letter in zip(groups, axes[0], "abcdefghij"):
        rs = list(rs)
        colours = plt.cm.viridis(np.linspace(0.0, 0.9, len(rs)))
        curves = [(run_label(r), r["analysis"], c) for r, c in zip(rs, colours)]
        fig, ax = plt.subplots(figsize=(4.5, 3.6))
        draw_rdf(ax, curves, rf"$\phi_l^{{\mathrm{{2D}}}} = {phi_l:g}$")
        save(fig, os.path.join(out, f"rdf_phil{phi_l:g}.png"))
        draw_rdf(ax_all, curves, rf"({letter}) $\phi_l^{{\mathrm{{2D}}}} = {phi_l:g}$")
    save(fig_all, os.path.join(out, "rdf.png"))
    # S(k) maps
    fig_all, axes, ncol = panel_grid(len(runs), 2.9)
    for i, r in enumerate(runs):
        title = panel_title(i, r)
        fig, ax = plt.subplots(figsize=(4.2, 3.6))
        im = draw_sk(ax, r["analysis"], title, log=not args.linear, k_lim=args.k_lim)
        fig.colorbar(im, ax=ax, label=r"$S^{\mathrm{2D}}(\mathbf{k})$")
        save(fig, os.path.join(out, f"sk_{r['name']}.png"))
        im = draw_sk(axes.flat[i], r["analysis"], title, log=not args.linear, k_lim=args.k_lim)
    for i, ax in enumerate(axes.flat):
        if i >= len(runs):
            ax.axis("off")
        elif i % ncol != 0:
            ax.set_ylabel("")
    fig_all.colorbar(im, ax=axes, shrink=0.8, label=r"$S^{\mathrm{2D}}(\mathbf{k})$")
    save(fig_all, os.path.join(out, "sk_maps.png"))
    # snapshots
    with_dump = [r for r in runs if r["dump"]]
    if with_dump:
        fig_all, axes, _ = panel_grid(len(with_dump), 3.0)
        for i, r in enumerate(with_dump):
            title = panel_title(i, r)
            fig, ax = plt.subplots(figsize=(5, 5))
            draw_snapshot(ax, r["dump"], title=title)
            save(fig, os.path.join(out, f"snapshot_{r['name']}.png"))
            draw_snapshot(axes.flat[i], r["dump"], title=title)
        for ax in list(axes.flat)[len(with_dump):]:
            ax.axis("off")
        save(fig_all, os.path.join(out, "snapshots.png"))
    else:
        print("granular.study plot: no dump file in the run folders: no snapshot", file=sys.stderr)
    # Psi6
    fig, ax = plt.subplots(figsize=(4.5, 3.6))
    draw_psi6(ax, runs)
    save(fig, os.path.join(out, "psi6.png"))
    return 0


def cmd_snapshot(args):
    fig, ax = plt.subplots(figsize=(5, 5))
    draw_snapshot(ax, args.dump, frame=args.frame, title=args.title)
    save(fig, args.out)
    return 0


def cmd_rdf(args):
    labels = args.labels or [os.path.basename(os.path.normpath(f)) for f in args.folders]
    if len(labels) != len(args.folders):
        print("granular.study plot: --labels needs one label per folder", file=sys.stderr)
        return 2
    colours = plt.cm.viridis(np.linspace(0.0, 0.9, len(args.folders)))
    fig, ax = plt.subplots(figsize=(4.5, 3.6))
    draw_rdf(ax, list(zip(labels, args.folders, colours)), args.title)
    save(fig, args.out)
    return 0


def cmd_sk(args):
    fig, ax = plt.subplots(figsize=(4.2, 3.6))
    im = draw_sk(ax, args.folder, args.title, log=not args.linear, k_lim=args.k_lim)
    fig.colorbar(im, ax=ax, label=r"$S^{\mathrm{2D}}(\mathbf{k})$")
    save(fig, args.out)
    return 0


def cmd_psi6(args):
    runs = load_runs(args.runs)
    if not runs:
        print(f"granular.study plot: no usable run folder in {args.runs}", file=sys.stderr)
        return 2
    fig, ax = plt.subplots(figsize=(4.5, 3.6))
    draw_psi6(ax, runs)
    save(fig, args.out)
    return 0


def add_arguments(p):
    sub = p.add_subparsers(dest="command", required=True)
    r = sub.add_parser("runs", help="all figures from a folder of run folders")
    r.add_argument("runs", help="folder holding one sub-folder per run")
    r.add_argument("--out", default="figures", help="output folder (default: figures)")
    r.add_argument("--linear", action="store_true", help="linear colour scale for S(k) (default: log)")
    r.add_argument("--k-lim", type=positive_float, default=None, help="S(k) maps: show |k_x|, |k_y| d_l <= K (> 0)")
    r.set_defaults(cmd=cmd_runs)
    s = sub.add_parser("snapshot", help="discs to scale from a LAMMPS dump frame")
    s.add_argument("dump")
    s.add_argument("--out", required=True)
    s.add_argument("--frame", type=int, default=-1, help="frame index, negative from the end (default: last)")
    s.add_argument("--title", default=None)
    s.set_defaults(cmd=cmd_snapshot)
    g = sub.add_parser("rdf", help="g(R) of several analysis folders in one panel")
    g.add_argument("folders", nargs="+", help="folders holding rdf.csv")
    g.add_argument("--labels", nargs="+")
    g.add_argument("--title", default=None)
    g.add_argument("--out", required=True)
    g.set_defaults(cmd=cmd_rdf)
    k = sub.add_parser("sk", help="S(k) map of one analysis folder")
    k.add_argument("folder", help="folder holding sk.csv")
    k.add_argument("--out", required=True)
    k.add_argument("--title", default=None)
    k.add_argument("--linear", action="store_true")
    k.add_argument("--k-lim", type=positive_float, default=None, help="show |k_x|, |k_y| d_l <= K (> 0)")
    k.set_defaults(cmd=cmd_sk)
    q = sub.add_parser("psi6", help="Psi6 against phi_s for each phi_l")
    q.add_argument("runs")
    q.add_argument("--out", required=True)
    q.set_defaults(cmd=cmd_psi6)



def run(args):
    return args.cmd(args)
