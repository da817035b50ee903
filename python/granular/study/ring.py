"""ring frames|banks: the angular harmonics of S(k) on its first ring, per species: does the
scattering pattern have six-, eight-, ten- or twelve-fold symmetry, and how far above a disordered
set of the same size?

    granular.study ring frames RUN_OR_DUMP ... --out ring.csv        # the last frame of each
    granular.study ring banks --series finding2 ratio4 --out docs/reproduction/long/ring_harmonics.csv

S(k) is the static structure factor of the sphere centres projected on the periodic xy plane
(Hansen & McDonald, Theory of Simple Liquids, 4th ed. (2013), section 4.1, S(k) = <rho_k rho_-k> / N;
as in include/granular/analysis/structure_factor.hpp):

    S(k) = |rho(k)|^2 / N,   rho(k) = sum_j exp(-i k.r_j),   k = 2 pi (n_x / L_x, n_y / L_y),

summed directly at every allowed k of the box with |k| <= k_hi (integer n; the sum factorises,
rho(n_x, n_y) = sum_j exp(-2 pi i n_x x_j / L_x) exp(-2 pi i n_y y_j / L_y), one matrix product).
k is in units of 1/d, d the mean diameter of the species in the frame.

The first ring: the radial profile of S (the mean of S over the allowed k in bins of width
dk = 2 pi / min(L_x, L_y), the grid spacing, from k_lo d) has its largest value in the bin
centred at k0; the ring is every allowed k with abs(|k| - k0) <= w / 2 (w: --ring-width, in 1/d).
Its angular harmonics are the normalised Fourier coefficients of the intensity round the ring
(the angular analysis of a diffraction ring, as in Wochner et al., PNAS 106, 11511 (2009)):

    A_m = abs(sum_ring S(k) exp(i m theta_k)) / sum_ring S(k),

1 for a pattern of m equal spots 360/m degrees apart (and for their multiples), about
2 / sqrt(ring points) for an isotropic speckle. Odd m are zero: S(-k) = S(k) (Friedel's law), so
a five-fold pattern shows as m = 10. The null level is that of N uniform random points in the
same box on the same ring (the same k set): the mean and standard deviation of A_m over --draws
such sets (seeded, --seed). Its speckle has the exponential intensities of any liquid, so it is the
level of a disordered set of the same N; it also holds the square grid's own four-fold part.

frames reads the last frame (every frame with --all-frames) of a LAMMPS text dump (a run folder:
its dump.lammpstrj). banks takes the banked states of data/banks (data/README.md): it unpacks each
into a scratch folder, continues it with vibrated_mixture --resume --fresh-outputs to its first
dump frame (the next multiple of its dump_every, or else sample_every, steps: 0.002-0.1 s later in
the banks) and analyses that frame.
"""
import argparse
import math
import os
import subprocess
import sys
import tempfile

import numpy as np

from .bank import banked_state, unpack
from .dump import read_dump
from .options import positive_float, positive_int
from .runs import load_json
from .windows import write_rows

M_ALLOWED = (1, 24)
M_DEFAULT = (4, 6, 8, 10, 12)
K_RANGE = (3.0, 9.0)  # k d: holds the first peak of a liquid or crystal of touching spheres (k d ~ 5.6-7.3)
STATE_COLUMNS = ["source", "series", "point", "seed", "phi_large", "phi_small", "d_large", "d_small",
                 "size_spread", "L", "step", "t"]
RING_COLUMNS = ["species", "n", "d", "k_lo_d", "k_hi_d", "bin_d", "k0_d", "ring_width_d", "ring_points", "S_ring_mean"]


class RefusedInput(ValueError):
    """Input the analysis cannot take (named with the allowed range): exit status 2."""


def harmonic_order(text):
    """An m of --m: a whole number in M_ALLOWED."""
    try:
        m = int(text)
    except ValueError:
        m = None
    if m is None or not M_ALLOWED[0] <= m <= M_ALLOWED[1]:
        raise argparse.ArgumentTypeError(f"{text!r}: m must be a whole number in [{M_ALLOWED[0]}, {M_ALLOWED[1]}]")
    return m


def structure_factor(xy, box, k_hi):
    """(kx, ky, S) on every allowed k with |n_x| <= k_hi L_x / 2 pi, |n_y| likewise (the direct sum
    of the module's formula); xy an (N, 2) array, box (L_x, L_y)."""
    lx, ly = box
    nx = np.arange(-int(k_hi * lx / (2 * np.pi)), int(k_hi * lx / (2 * np.pi)) + 1)
    ny = np.arange(-int(k_hi * ly / (2 * np.pi)), int(k_hi * ly / (2 * np.pi)) + 1)
    ex = np.exp(-2j * np.pi * np.outer(xy[:, 0] / lx, nx))
    ey = np.exp(-2j * np.pi * np.outer(xy[:, 1] / ly, ny))
    rho = ex.T @ ey
    kx, ky = np.meshgrid(2 * np.pi * nx / lx, 2 * np.pi * ny / ly, indexing="ij")
    return kx, ky, np.abs(rho) ** 2 / len(xy)


def ring_peak(k, S, k_lo, k_hi, dk):
    """k0: the centre of the radial bin [k_lo + i dk, k_lo + (i + 1) dk) below k_hi with the
    largest mean S (bins without an allowed k are skipped); None where no bin holds one."""
    edges = np.arange(k_lo, k_hi + 1e-12, dk)
    idx = np.digitize(k, edges) - 1
    means = [S[idx == i].mean() if np.any(idx == i) else -np.inf for i in range(len(edges) - 1)]
    if not means or max(means) == -np.inf:
        return None
    i = int(np.argmax(means))
    return 0.5 * (edges[i] + edges[i + 1])


def angular_harmonics(theta, S, ms):
    """{m: A_m} of the intensities S at the angles theta (the module's formula)."""
    total = S.sum()
    return {m: float(abs((S * np.exp(1j * m * theta)).sum()) / total) for m in ms}


def null_harmonics(n, box, k_hi, ring, theta, ms, draws, rng):
    """{m: (mean, standard deviation)} of A_m of n uniform random points in the box, on the same
    ring (a mask of structure_factor's grid), over `draws` sets."""
    values = {m: [] for m in ms}
    for _ in range(draws):
        _, _, S = structure_factor(rng.uniform(0, 1, (n, 2)) * np.asarray(box), box, k_hi)
        for m, a in angular_harmonics(theta, S[ring], ms).items():
            values[m].append(a)
    return {m: (float(np.mean(v)), float(np.std(v, ddof=1)) if draws > 1 else math.nan) for m, v in values.items()}


def ring_row(xy, d, box, opts, rng):
    """The ring and its harmonics (with their null) of one species: a dict of RING_COLUMNS and
    A<m>, null<m>, null_sd<m>."""
    k_lo, k_hi = opts.k_range[0] / d, opts.k_range[1] / d
    kx, ky, S = structure_factor(xy, box, k_hi)
    k = np.hypot(kx, ky)
    dk = 2 * np.pi / min(box)
    k0 = ring_peak(np.where(k > 0, k, -1.0), S, k_lo, k_hi, dk)
    ring = (k > 0) & (np.abs(k - k0) <= 0.5 * opts.ring_width / d) if k0 is not None else np.zeros(k.shape, bool)
    if not ring.any():
        raise RefusedInput(f"--k-range {opts.k_range[0]:g} {opts.k_range[1]:g}: no allowed k of the box in it (grid step "
                           f"{dk * d:.3g} in k d); needs a range of k d that holds the first peak, e.g. 3 9")
    theta = np.arctan2(ky[ring], kx[ring])
    row = {"n": len(xy), "d": f"{d:.6g}", "k_lo_d": f"{opts.k_range[0]:g}", "k_hi_d": f"{opts.k_range[1]:g}",
           "bin_d": f"{dk * d:.4g}", "k0_d": f"{k0 * d:.4g}", "ring_width_d": f"{opts.ring_width:g}",
           "ring_points": int(ring.sum()), "S_ring_mean": f"{S[ring].mean():.4g}"}
    null = null_harmonics(len(xy), box, k_hi, ring, theta, opts.m, opts.draws, rng)
    for m, a in angular_harmonics(theta, S[ring], opts.m).items():
        row.update({f"A{m}": f"{a:.4f}", f"null{m}": f"{null[m][0]:.4f}", f"null_sd{m}": f"{null[m][1]:.4f}"})
    return row


def species_of(cols):
    """[(name, mask)] of a frame's spheres: 'large' and 'small' for two types (by mean radius),
    'all' for one, 'type<t>' for more."""
    types = cols["type"].astype(int)
    kinds = sorted(np.unique(types), key=lambda t: -cols["radius"][types == t].mean())
    if len(kinds) == 1:
        return [("all", types == kinds[0])]
    names = ["large", "small"] if len(kinds) == 2 else [f"type{t}" for t in kinds]
    return [(name, types == t) for name, t in zip(names, kinds)]


def frame_rows(cols, box, where, opts):
    """One row per species of one frame (ring_row with the species' name); refuses a frame or a
    species with fewer than two spheres, naming it."""
    n = len(cols.get("id", []))
    if n < 2:
        raise RefusedInput(f"{where}: the frame holds {n} spheres; the ring needs N >= 2 per species")
    xy = np.column_stack([cols["x"], cols["y"]])
    lengths = (box[0][1] - box[0][0], box[1][1] - box[1][0])
    rng = np.random.default_rng(opts.seed)
    rows = []
    for name, mask in species_of(cols):
        if mask.sum() < 2:
            raise RefusedInput(f"{where}: {int(mask.sum())} sphere(s) of species {name}; the ring needs N >= 2 per species")
        d = 2 * float(cols["radius"][mask].mean())
        rows.append(dict(ring_row(xy[mask], d, lengths, opts, rng), species=name))
    return rows


def dump_frames(path, every_frame):
    """[(step, columns, box)] of a dump: its last frame, or all of them."""
    frames = []
    for frame in read_dump(path):
        if not every_frame:
            frames.clear()
        frames.append(frame)
    return frames


def state_columns(folder):
    """(the STATE_COLUMNS a run's config.json gives, its dt), or ({}, None) where it has none."""
    path = os.path.join(folder, "config.json")
    if not os.path.exists(path):
        return {}, None
    cfg = load_json(path)
    keys = ("seed", "phi_large", "phi_small", "d_large", "d_small", "size_spread", "L")
    return {k: cfg.get(k, "") for k in keys}, float(cfg["dt"])


def source_rows(dump, label, state, dt, opts):
    """The rows of the frames of one dump: STATE_COLUMNS (state, the step and time) and the rings."""
    frames = dump_frames(dump, opts.all_frames)
    if not frames:
        raise RefusedInput(f"{dump}: no frame (ITEM: TIMESTEP); the ring needs one frame with N >= 2")
    rows = []
    for step, cols, box in frames:
        t = f"{step * dt:.6g}" if dt else ""
        for r in frame_rows(cols, box, f"{dump}, step {step}", opts):
            rows.append({**state, "source": label, "step": step, "t": t, **r})
    return rows


def columns(ms):
    return STATE_COLUMNS + RING_COLUMNS + [f"{p}{m}" for m in ms for p in ("A", "null", "null_sd")]


def frames(args):
    rows = []
    for path in args.paths:
        folder = path if os.path.isdir(path) else os.path.dirname(path) or "."
        dump = os.path.join(path, "dump.lammpstrj") if os.path.isdir(path) else path
        if not os.path.exists(dump):
            raise RefusedInput(f"{path}: no dump ({dump}); give a LAMMPS text dump or a run folder holding dump.lammpstrj")
        state, dt = state_columns(folder)
        rows += source_rows(dump, path, state, dt, args)
    return finish(args, rows)


def first_dump_frame(program, folder, cfg, steps):
    """Continues the run unpacked in folder to its first dump frame (vibrated_mixture --resume
    --fresh-outputs); returns the dump's path."""
    every = int(cfg.get("dump_every") or 0) or int(cfg["sample_every"])
    t_end = (steps // every + 1) * every * float(cfg["dt"])
    cmd = [program, "--resume", folder, "--fresh-outputs", "--t-end", repr(t_end)]
    done = subprocess.run(cmd, capture_output=True, text=True)
    if done.returncode != 0:
        raise SystemExit(f"granular.study: {' '.join(cmd)} failed ({done.returncode}): {done.stderr.strip()[-400:]}")
    return os.path.join(folder, "dump.lammpstrj")


def bank_rows(args, series, name):
    """The rows of one banked state (series/<name>.tar.xz), from its first dump frame."""
    tar_path = os.path.join(args.banks, series, name)
    point = name[: -len(".tar.xz")]
    steps, _ = banked_state(tar_path)
    with tempfile.TemporaryDirectory(prefix="ring_") as scratch:
        unpack(tar_path, scratch)
        dump = first_dump_frame(args.program, scratch, load_json(os.path.join(scratch, "config.json")), steps)
        state, dt = state_columns(scratch)
        rows = source_rows(dump, f"{series}/{point}", dict(state, series=series, point=point), dt, args)
    print(f"{series}/{point}: " + ", ".join(f"{r['species']} A6 {r.get('A6', '-')} A8 {r.get('A8', '-')} "
                                             f"A12 {r.get('A12', '-')}" for r in rows), flush=True)
    return rows


def banks(args):
    if not os.access(args.program, os.X_OK):
        raise RefusedInput(f"--program {args.program}: not an executable (build it: cmake --build build --target vibrated_mixture)")
    rows = []
    for series in dict.fromkeys(args.series):
        folder = os.path.join(args.banks, series)
        if not os.path.isdir(folder):
            raise RefusedInput(f"--series {series}: no folder {folder} of banked states")
        for name in sorted(n for n in os.listdir(folder) if n.endswith(".tar.xz")):
            rows += bank_rows(args, series, name)
    return finish(args, rows)


def finish(args, rows):
    write_rows(args.out, columns(args.m), rows)
    print(f"wrote {args.out} ({len(rows)} rows)")
    return 0


def common(p):
    p.add_argument("--out", required=True, help="the CSV written: one row per frame and species")
    p.add_argument("--m", type=harmonic_order, nargs="+", default=list(M_DEFAULT),
                   help=f"the harmonics, whole numbers in [{M_ALLOWED[0]}, {M_ALLOWED[1]}] (default: 4 6 8 10 12)")
    p.add_argument("--k-range", type=positive_float, nargs=2, default=list(K_RANGE), metavar=("LO", "HI"),
                   help="where the first peak is looked for, in k d (default: 3 9)")
    p.add_argument("--ring-width", type=positive_float, default=1.0, help="the ring's full width w, in 1/d (default: 1)")
    p.add_argument("--draws", type=positive_int, default=20, help="uniform random sets of the null (default: 20)")
    p.add_argument("--seed", type=int, default=1, help="seed of the null's random sets")
    p.add_argument("--all-frames", action="store_true", help="every frame of a dump, not only its last")


def add_arguments(p):
    sub = p.add_subparsers(dest="command", required=True, metavar="command")
    f = sub.add_parser("frames", help="the ring harmonics of dump frames (a dump, or a run folder's dump.lammpstrj)")
    f.add_argument("paths", nargs="+", help="LAMMPS text dumps or run folders")
    common(f)
    f.set_defaults(cmd=frames)
    b = sub.add_parser("banks", help="the ring harmonics of banked states, each continued to its first dump frame")
    b.add_argument("--series", nargs="+", required=True, help="the series whose banks are analysed")
    b.add_argument("--banks", default="data/banks", help="where the banks are: <banks>/<series>/<point>.tar.xz")
    b.add_argument("--program", default="build/examples/vibrated_mixture/vibrated_mixture", help="vibrated_mixture")
    common(b)
    b.set_defaults(cmd=banks)


def run(args):
    lo, hi = args.k_range
    if not lo < hi:
        print(f"granular.study: --k-range {lo:g} {hi:g}: needs 0 < LO < HI (in k d)", file=sys.stderr)
        return 2
    args.m = list(dict.fromkeys(args.m))  # an m given twice is one column
    try:
        return args.cmd(args)
    except RefusedInput as err:
        print(f"granular.study: {err}", file=sys.stderr)
        return 2
