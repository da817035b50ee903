"""dense RUNS_DIR --out DIR: the order and the temperatures of a dense state in LAMMPS and in
granular's two engines, with errors that respect the correlation between frames.

    PYTHONPATH=build/python /usr/bin/python3 -m granular.study dense runs/dense --out OUT \
        [--with-runs docs/lammps-crosscheck/dense_runs.csv]

RUNS_DIR holds <state>/r<k>/<code>/ (benchmarks/lammps_scene/banked_state.py --out, one
realisation k and one code each): lammps.dump for code lammps, granular_<code>/dump.lammpstrj for
skip and step; a run is finished when its timing.json is there (only finished runs are read, unless
--unfinished). The time step comes from granular_<code>/config.json or, for LAMMPS, from the bank's
bank/config.json (both codes run the bank's dt).

Per frame (every frame of the dump, t = step dt):
  psi6         |Psi6| of the large spheres (type 1) projected on xy, Voronoi neighbours
               (granular.Hexatic, the library's analysis/hexatic.hpp, as structure_analysis --type 1)
  psi6_local   (1/N_l) sum_j |psi6_j| of the same spheres (Hexatic.local_order)
  ll_contacts  large-large contacts per large sphere, 2 n_ll / N_l
  ls_contacts  large-small contacts per large sphere, n_ls / N_l
               (a contact: centre distance < R_i + R_j, x and y periodic; observables.contact_pairs)
  T_h_<sp>, T_z_<sp>  (var vx + var vy) / 2 and var vz of species sp = large, small, its mean
               velocity subtracted (observables.temperatures, as common.frame_observables)

Per run: the frames with t >= --settle (default 1 s), and t <= --until where given, are cut
into consecutive blocks of --block seconds (default 2 s; the remainder is dropped at the start,
so the blocks end at the last frame). The run's value is the mean of its block means, its error
the standard error of the block means (stats.standard_error). With --block auto each observable
of each run gets blocks of ceil(4 tau_int) frames, tau_int the integrated autocorrelation time
(Sokal's estimator, below): adjacent block means of an AR(1) series are then correlated by about
tau_int / (2 b) = 1/8. Every run also reports tau_int (seconds) and the ratio block / tau_int,
so that a fixed block shorter than a few tau_int shows. A run still going (--unfinished) that
holds too few frames yet is left out, and said so.

The frames strobe the drive: T_z, the contacts and the heights follow the phase of the wall
(T_z of the large spheres by a factor 4 over a cycle), and a frame interval of 0.1 s is 14.165
drive periods, so the phase comes back to within 0.011 of a period every 6 frames. A block that
is not a whole number of such phase cycles holds the phases in other proportions than its
neighbours, which adds their modulation to the scatter of the block means (the error of T_z
small in a 10 s skip run of the dense state: 0.64e-3 m^2/s^2 with blocks of 2 s, 0.12e-3 with
blocks of 1.8 s). So a block is a whole number of phase cycles, the
one nearest to --block (2 s: 18 frames, 1.8 s), as docs/lammps-crosscheck.md's protocol cuts
blocks of whole periods; the drive frequency is the run's config.json omega. --no-phase-align
takes --block as it is. All codes dump on the same steps, so they see the same phases.

Per code (realisations pooled, K runs): the mean of the run values, with
  err_within  = sqrt(sum_k err_k^2) / K      (the runs' own block errors),
  err_between = stdev(run values) / sqrt(K)  (the scatter of the realisations; K >= 2),
  err         = the larger of the two (the rule of docs/lammps-crosscheck.md's protocol), and
  chi2_dof    = sum_k (m_k - m)^2 / err_k^2 / (K - 1): about 1 when the block errors explain the
               scatter of the realisations.
  dof         = its degrees of freedom: K - 1 when err is err_between, else sum_k (blocks_k - 1).
"granular" is the two engines' realisations pooled as one code's (where both ran): the same model
in other rounding, whose runs from one data file are unrelated after a few milliseconds
(benchmarks/lammps_scene/divergence.py), so its K is the two engines' runs together.
Per pair of codes (a, b), lammps against each engine and against granular, and step against skip:
gap = m_a - m_b, err = sqrt(err_a^2 + err_b^2) (independent runs), z = gap / err, dof by Welch and
Satterthwaite (Welch 1947, Biometrika 34, 28), dof = err^4 / (err_a^4 / dof_a + err_b^4 / dof_b),
and the two-sided p of Student's t with dof degrees of freedom; agree_95 = p >= 0.05 (with one run
of a code and five blocks, dof ~ 4, so the 95 % bound is 2.8 err rather than the normal 2 err).

Pooled over states (--pool STATE...: states to pool, default all those read; kind "pooled", state
"pooled"): where a gap between two codes is a property of the codes it is there in every state,
so the per-state gaps g_s with errors e_s are pooled with inverse-variance weights w_s = 1/e_s^2:
gap = sum w_s g_s / W, err = 1 / sqrt(W), W = sum w_s, dof by Satterthwaite
W^2 / sum (w_s^2 / dof_s), and chi2_dof = sum w_s (g_s - gap)^2 / (S - 1) tests whether the S
states share one gap (p_states, chi-square with S - 1 degrees of freedom: a small p_states says the
gap depends on the state, and the pooled value is only an average over them).

Runs that no longer have their folders (the dumps of a session's runs are not kept) come back
through their rows: --with-runs RUNS_CSV adds every run of an earlier runs.csv (the per-run table
below; docs/lammps-crosscheck/dense_runs.csv is the study's) that RUNS does not hold, as if it had
been read again; a run in both is taken from its folder. Every row of runs.csv names the options
that cut its run (settle, block, until, phase_align), and an earlier run cut otherwise is refused,
as is a table that holds a run twice or without all its observables.

Outputs in --out: frames.csv (every frame of every run), runs.csv (per run and observable),
summary.csv (kind "code": per code; kind "gap": per pair; kind "pooled": per pair, over states),
summary.md (one table per state, and one of the pooled gaps).

tau_int (Sokal, "Monte Carlo methods in statistical mechanics", 1997, section 3; in frames):
tau_int(W) = 1/2 + sum_{t=1..W} rho(t), rho the normalised autocorrelation of the series, at the
first window W >= 5 tau_int(W) (W < N / 2); then var(mean) ~ 2 tau_int var(x) / N.
"""
import math
import os
import sys

import numpy as np
import pandas as pd
from scipy import stats as scipy_stats

from .dump import read_dump
from .observables import contact_pairs, temperatures
from .runs import load_json
from .stats import exact_mean, standard_error

CODES = ("lammps", "skip", "step")
# granular's two engines pooled: the same model in other arithmetic, whose runs from one data
# file part within a few milliseconds (benchmarks/lammps_scene/divergence.py), so their
# realisations are independent draws of one code
GRANULAR = ("granular", ("skip", "step"))
NAMES = CODES + (GRANULAR[0],)
PAIRS = (("lammps", "skip"), ("lammps", "step"), ("step", "skip"), ("lammps", "granular"))
SPECIES = (("large", 1), ("small", 2))
# observable: (label of the markdown table, scale of the table's numbers)
OBSERVABLES = {
    "psi6": ("Psi6 (large)", 1.0),
    "psi6_local": ("local Psi6 (large)", 1.0),
    "ll_contacts": ("large-large contacts per large sphere", 1.0),
    "ls_contacts": ("large-small contacts per large sphere", 1.0),
    "T_h_large": ("T_h large (1e-3 m^2/s^2)", 1e3),
    "T_z_large": ("T_z large (1e-3 m^2/s^2)", 1e3),
    "T_h_small": ("T_h small (1e-3 m^2/s^2)", 1e3),
    "T_z_small": ("T_z small (1e-3 m^2/s^2)", 1e3),
}
AUTO_BLOCK_TAUS = 4  # --block auto: blocks of ceil(4 tau_int) frames
PHASE_TOLERANCE = 0.02  # of a drive period: frames this close in phase count as the same phase
SOKAL_WINDOW = 5  # the window W >= 5 tau_int(W)


# ---------------------------------------------------------------------------------------------
# The runs of a folder

def run_dump(folder, code):
    """Where a code's run folder keeps its dump."""
    return os.path.join(folder, "lammps.dump" if code == "lammps" else os.path.join(f"granular_{code}", "dump.lammpstrj"))


def run_config_json(folder, code, what="the time step"):
    """The config.json that holds a run's options: its own (granular) or the bank's (LAMMPS runs
    the bank's dt and drive); `what` names what was wanted from it in the refusal."""
    for rel in ([] if code == "lammps" else [f"granular_{code}"]) + ["bank"]:
        path = os.path.join(folder, rel, "config.json")
        if os.path.exists(path):
            return load_json(path)
    raise ValueError(f"{folder}: no config.json (in granular_{code}/ or bank/) to take {what} from")


def run_config(folder, code):
    """The run's time step [s] and drive frequency Omega [rad/s] (None where not recorded)."""
    config = run_config_json(folder, code)
    return float(config["dt"]), (float(config["omega"]) if "omega" in config else None)


def find_runs(root, codes=CODES, unfinished=False, none_is_error=True):
    """The runs under root/<state>/r<k>/<code>/ that have a dump (finished ones only, unless
    unfinished): dicts of state, realisation, code, folder, dump, dt, finished. Finding none is
    an error unless none_is_error is false (the runs then come from an earlier table)."""
    if not os.path.isdir(root):
        raise ValueError(f"runs folder {root!r} does not exist (want RUNS_DIR/<state>/r<k>/<code>/)")
    runs = []
    for state in sorted(os.listdir(root)):
        for real in sorted(os.listdir(os.path.join(root, state))) if os.path.isdir(os.path.join(root, state)) else []:
            if not (real.startswith("r") and real[1:].isdigit()):
                continue
            for code in codes:
                folder = os.path.join(root, state, real, code)
                finished = os.path.exists(os.path.join(folder, "timing.json"))
                if os.path.exists(run_dump(folder, code)) and (finished or unfinished):
                    dt, omega = run_config(folder, code)
                    runs.append({"state": state, "realisation": int(real[1:]), "code": code, "folder": folder,
                                 "dump": run_dump(folder, code), "dt": dt, "omega": omega, "finished": finished})
    if not runs and none_is_error:
        raise ValueError(f"no {'' if unfinished else 'finished '}run under {root!r} "
                         f"(want <state>/r<k>/<code>/ with code in {', '.join(codes)}"
                         f"{'' if unfinished else ' and its timing.json; --unfinished reads runs still going'})")
    return runs


def read_frames(path, finished=True):
    """The frames (step, columns, box) of a dump. A run still going may end in a frame being
    written: its complete frames are kept but the last one (it may hold a cut number)."""
    frames = []
    try:
        for frame in read_dump(path):
            frames.append(frame)
    except ValueError:
        if finished:
            raise
    return frames if finished else frames[:-1]


# ---------------------------------------------------------------------------------------------
# One frame

def box_sides(box):
    """(Lx, Ly) of a dump's box."""
    return box[0][1] - box[0][0], box[1][1] - box[1][0]


def large_xy(columns, box):
    """(xy of the large spheres (type 1) in [0, Lx) x [0, Ly), (Lx, Ly)); at least 3 of them."""
    large = columns["type"].astype(int) == 1
    if large.sum() < 3:
        raise ValueError(f"a frame holds {int(large.sum())} large spheres (type 1); Psi6 needs at least 3")
    (xlo, _), (ylo, _) = box[0], box[1]
    lx, ly = box_sides(box)
    return np.column_stack([np.mod(columns["x"][large] - xlo, lx), np.mod(columns["y"][large] - ylo, ly)]), (lx, ly)


def hexatic_order(columns, box, hexatic):
    """Psi6 and local Psi6 of the large spheres on xy (hexatic: a granular.Hexatic, which keeps
    the frame's null where it draws one)."""
    xy, sides = large_xy(columns, box)
    hexatic.compute(box=sides, points=xy)
    return {"psi6": float(hexatic.order), "psi6_local": float(hexatic.local_order)}


def contact_numbers(columns, box):
    """Large-large (2 n_ll / N_l) and large-small (n_ls / N_l) contacts per large sphere."""
    t = columns["type"].astype(int)
    n_large = int(np.count_nonzero(t == 1))
    (xlo, _), (ylo, _) = box[0], box[1]
    pairs = contact_pairs(columns["x"] - xlo, columns["y"] - ylo, columns["z"], columns["radius"], box_sides(box))
    kinds = t[pairs]
    ll = int(np.count_nonzero((kinds == 1).all(axis=1)))
    ls = int(np.count_nonzero((kinds == 1).any(axis=1) & (kinds == 2).any(axis=1)))
    return {"ll_contacts": 2.0 * ll / n_large if n_large else math.nan,
            "ls_contacts": ls / n_large if n_large else math.nan}


def species_temperatures(columns):
    """T_h_<species> and T_z_<species> (NaN for a species absent from the frame)."""
    t = columns["type"].astype(int)
    out = {}
    for name, ty in SPECIES:
        s = t == ty
        th, tz = temperatures(columns["vx"][s], columns["vy"][s], columns["vz"][s]) if s.any() else (math.nan, math.nan)
        out[f"T_h_{name}"], out[f"T_z_{name}"] = float(th), float(tz)
    return out


def frame_observables(columns, box, hexatic):
    """The observables of one frame (module docstring)."""
    return {**hexatic_order(columns, box, hexatic), **contact_numbers(columns, box), **species_temperatures(columns)}


def new_hexatic():
    """granular.Hexatic without its null (only Psi6 itself is used): needs the compiled module."""
    import granular

    return granular.Hexatic(null_draws=0)


def run_frames(run, frames):
    """The per-frame table of one run: state, code, realisation, step, t and the observables."""
    hexatic = new_hexatic()
    rows = []
    for step, columns, box in frames:
        row = {"state": run["state"], "code": run["code"], "realisation": run["realisation"], "step": step,
               "t": step * run["dt"]}
        row.update(frame_observables(columns, box, hexatic))
        rows.append(row)
    return pd.DataFrame(rows)


# ---------------------------------------------------------------------------------------------
# Statistics of one series

def integrated_time(x, c=SOKAL_WINDOW):
    """Sokal's integrated autocorrelation time of the series x, in samples (module docstring):
    1/2 for uncorrelated samples; NaN for a constant series or fewer than 4 samples."""
    x = np.asarray(x, dtype=float)
    n = len(x)
    d = x - x.mean()
    var = float(d @ d) / n
    if n < 4 or not var > 0:
        return math.nan
    f = np.fft.rfft(d, 2 * n)  # zero-padded: the circular correlation is the linear one
    rho = np.fft.irfft(f * np.conj(f), 2 * n)[:n] / (n * var)  # rho[t] = (1/N) sum_i d_i d_{i+t} / var
    tau = 0.5
    for w in range(1, n // 2):
        tau += rho[w]
        if w >= c * tau:
            break
    return max(float(tau), 0.5)


def block_means(x, b):
    """Means of consecutive blocks of b samples, the remainder dropped at the start."""
    x = np.asarray(x, dtype=float)
    n = len(x) // b
    return x[len(x) - n * b:].reshape(n, b).mean(axis=1) if n else np.empty(0)


def block_estimate(x, b):
    """(mean, standard error, number of blocks) of x from its blocks of b samples."""
    means = block_means(x, b)
    return exact_mean(means), standard_error(means), len(means)


def frame_interval(t):
    """The spacing of a run's frames [s] (they must be evenly spaced)."""
    dt = np.diff(np.asarray(t, dtype=float))
    if len(dt) == 0 or not np.allclose(dt, dt[0], rtol=1e-6):
        raise ValueError(f"frames are not evenly spaced (intervals {sorted(set(np.round(dt, 9)))[:4]} s)")
    return float(dt[0])


def phase_cycle(interval, omega, tol=PHASE_TOLERANCE, most=60):
    """The fewest frames n after which the drive's phase is back to within tol of a cycle,
    |n interval Omega / 2 pi - round(...)| < tol (frames strobe the drive: 0.1 s is 14.165 periods,
    so every 6th frame has nearly the same phase); 1 without Omega or without such an n <= most."""
    if not omega:
        return 1
    for n in range(1, most + 1):
        cycles = n * interval * omega / (2 * math.pi)
        if abs(cycles - round(cycles)) < tol:
            return n
    return 1


def block_frames(block, interval, x=None, cycle=1):
    """A block length in frames, a whole number of phase cycles (cycle frames each): the nearest
    to --block seconds, or (block 'auto') the first at or above ceil(4 tau_int) of the series x."""
    if block == "auto":
        tau = integrated_time(x)
        return cycle * max(1, math.ceil(AUTO_BLOCK_TAUS * tau / cycle)) if math.isfinite(tau) else cycle
    return cycle * max(1, round(block / interval / cycle))


def run_cycle(run, interval):
    """The run's phase cycle in frames (1 where the drive is not known or not aligned to)."""
    return phase_cycle(interval, run.get("omega"))


def settled_frames(run, t, settle, block):
    """The mask of the frames at t >= settle, refused (ValueError naming the values) when they
    hold fewer than two blocks of a fixed block length (for 'auto': fewer than 4 frames)."""
    t = np.asarray(t, dtype=float)
    if len(t) < 2:
        raise ValueError(f"{run['folder']}: {len(t)} frame(s) in {run['dump']}; needs at least 4 after --settle")
    interval = frame_interval(t)
    keep = t >= settle - 1e-6 * interval
    n = int(keep.sum())
    need = 4 if block == "auto" else 2 * block_frames(block, interval, cycle=run_cycle(run, interval))
    if n < need:
        what = "4 frames" if block == "auto" else f"two blocks of --block {block:g} s ({need // 2} frames of {interval:g} s)"
        raise ValueError(f"{run['folder']}: {n} frames at t >= --settle {settle:g} s (frames up to t = {t.max():g} s); "
                         f"needs at least {what}: lower --settle or --block, or wait for more frames")
    return keep


def run_values(run, table, settle, block):
    """One row per observable of one run (mean, err, blocks, tau_int) from its frame table."""
    keep = settled_frames(run, table["t"], settle, block)
    interval = frame_interval(table["t"])
    rows = []
    for key in OBSERVABLES:
        x = table[key].to_numpy(dtype=float)[keep]
        b = block_frames(block, interval, x, run_cycle(run, interval))
        mean, err, n_blocks = block_estimate(x, b)
        if n_blocks < 2:
            raise ValueError(f"{run['folder']}: {key}: tau_int = {integrated_time(x):.3g} frames gives blocks of {b} "
                             f"frames, {n_blocks} in {len(x)} frames after --settle {settle:g} s; needs 2 or more "
                             f"(give --block SECONDS)")
        tau = integrated_time(x) * interval
        rows.append({"state": run["state"], "code": run["code"], "realisation": run["realisation"], "observable": key,
                     "mean": mean, "err": err, "blocks": n_blocks, "block_s": b * interval,
                     "frames": n_blocks * b, "t_from": float(table["t"][keep].iloc[len(x) - n_blocks * b]),
                     "t_to": float(table["t"].max()), "tau_int_s": tau, "block_over_tau": b * interval / tau,
                     "phase_cycle_frames": run_cycle(run, interval), "finished": run["finished"]})
    return rows


# ---------------------------------------------------------------------------------------------
# Realisations pooled, and the gaps between codes

def pooled(means, errs):
    """(mean, err, err_within, err_between, chi2_dof, K) of K run values and their errors."""
    means, errs = list(map(float, means)), list(map(float, errs))
    k = len(means)
    mean = exact_mean(means)
    within = math.sqrt(math.fsum(e * e for e in errs)) / k if k else math.nan
    between = standard_error(means)
    err = max((e for e in (within, between) if math.isfinite(e)), default=math.nan)
    ok = k >= 2 and all(e > 0 for e in errs)
    chi2 = math.fsum((m - mean) ** 2 / e ** 2 for m, e in zip(means, errs)) / (k - 1) if ok else math.nan
    return mean, err, within, between, chi2, k


def pooled_dof(k, err, between, blocks):
    """Degrees of freedom of a pooled error: K - 1 when it is the realisations' scatter, else
    those of the runs' block errors, sum_k (blocks_k - 1)."""
    if k >= 2 and err == between:
        return k - 1
    return int(sum(int(b) - 1 for b in blocks))


def welch_dof(err_a, dof_a, err_b, dof_b):
    """Welch-Satterthwaite degrees of freedom of sqrt(err_a^2 + err_b^2)."""
    den = (err_a ** 4 / dof_a if dof_a > 0 else math.inf) + (err_b ** 4 / dof_b if dof_b > 0 else math.inf)
    return (err_a ** 2 + err_b ** 2) ** 2 / den if den > 0 else math.nan


def two_sided_p(z, dof):
    """Two-sided p of Student's t with dof degrees of freedom (NaN where either is not finite)."""
    if not (math.isfinite(z) and math.isfinite(dof) and dof > 0):
        return math.nan
    return float(2 * scipy_stats.t.sf(abs(z), dof))


def code_row(state, name, key, g):
    """kind 'code' row of the runs g of one state, code (or both engines) and observable."""
    g = g.sort_values(["code", "realisation"])
    mean, err, within, between, chi2, k = pooled(g["mean"], g["err"])
    dof = pooled_dof(k, err, between, g["blocks"])
    ids = [str(r) if name != GRANULAR[0] else f"{c}:{r}" for c, r in zip(g["code"], g["realisation"])]
    return {"state": state, "kind": "code", "name": name, "observable": key, "value": mean, "err": err,
            "err_within": within, "err_between": between, "chi2_dof": chi2, "realisations": k, "dof": dof,
            "realisation_ids": " ".join(ids)}


def code_rows(runs_table):
    """kind 'code' rows: per state, code and observable, the realisations pooled; and, where
    both engines ran, 'granular': the realisations of both pooled."""
    rows = [code_row(state, code, key, g)
            for (state, code, key), g in runs_table.groupby(["state", "code", "observable"], sort=True)]
    engines = runs_table[runs_table["code"].isin(GRANULAR[1])]
    for (state, key), g in engines.groupby(["state", "observable"], sort=True):
        if set(g["code"]) == set(GRANULAR[1]):
            rows.append(code_row(state, GRANULAR[0], key, g))
    return rows


def gap_rows(codes):
    """kind 'gap' rows: for each pair of codes present, gap = a - b, its error and z."""
    rows = []
    by = {(r["state"], r["name"], r["observable"]): r for r in codes}
    for (state, a, key) in sorted(by):
        for first, second in PAIRS:
            if a != first or (state, second, key) not in by:
                continue
            ra, rb = by[(state, first, key)], by[(state, second, key)]
            gap = ra["value"] - rb["value"]
            err = math.hypot(ra["err"], rb["err"])
            z = gap / err if err > 0 else math.nan
            dof = welch_dof(ra["err"], ra["dof"], rb["err"], rb["dof"])
            p = two_sided_p(z, dof)
            rows.append({"state": state, "kind": "gap", "name": f"{first}-{second}", "observable": key, "value": gap,
                         "err": err, "z": z, "dof": dof, "p": p,
                         "agree_95": bool(p >= 0.05) if math.isfinite(p) else None})
    return rows


def pooled_gap_rows(gaps, states=None):
    """kind 'pooled' rows: per pair and observable, the gaps of the given states (default: all)
    pooled with inverse-variance weights, and the chi-square of their spread (module docstring)."""
    rows = []
    chosen = [g for g in gaps if states is None or g["state"] in states]
    keys = sorted({(g["name"], g["observable"]) for g in chosen})
    for name, key in keys:
        g = [r for r in chosen if r["name"] == name and r["observable"] == key and r["err"] > 0]
        if len(g) < 2:
            continue
        w = [1.0 / r["err"] ** 2 for r in g]
        total = math.fsum(w)
        gap = math.fsum(wi * r["value"] for wi, r in zip(w, g)) / total
        err = 1.0 / math.sqrt(total)
        den = math.fsum(wi * wi / r["dof"] for wi, r in zip(w, g)) if all(r["dof"] > 0 for r in g) else math.nan
        dof = total * total / den if den > 0 else math.nan
        chi2 = math.fsum(wi * (r["value"] - gap) ** 2 for wi, r in zip(w, g))
        z = gap / err
        p = two_sided_p(z, dof)
        rows.append({"state": "pooled", "kind": "pooled", "name": name, "observable": key, "value": gap, "err": err,
                     "z": z, "dof": dof, "p": p, "agree_95": bool(p >= 0.05) if math.isfinite(p) else None,
                     "chi2_dof": chi2 / (len(g) - 1), "p_states": float(scipy_stats.chi2.sf(chi2, len(g) - 1)),
                     "states": " ".join(r["state"] for r in g)})
    return rows


# ---------------------------------------------------------------------------------------------
# Tables

def decimals(err):
    """Decimals that show an error to two significant digits (0 for errors of 10 or more)."""
    return max(0, 1 - math.floor(math.log10(err))) if math.isfinite(err) and err > 0 else None


def format_pm(value, err, scale=1.0, signed=False):
    """'value ± err', both to the error's second significant digit; the value alone (4 digits)
    without an error (and with ' ± 0' for an error of exactly 0)."""
    v, e = value * scale, err * scale
    d = decimals(e)
    sign = "+" if signed else ""
    if d is None:
        return f"{v:{sign}.4g}" + (" ± 0" if e == 0 else "")
    return f"{v:{sign}.{d}f} ± {e:.{d}f}"


def markdown(summary):
    """One table per state: the codes' values and the gaps, z in units of the gap's error and
    Student's two-sided p (bold below 0.05)."""
    out = []
    for state, s in summary[summary["kind"] != "pooled"].groupby("state", sort=True):
        codes = [c for c in NAMES if c in set(s.loc[s["kind"] == "code", "name"])]
        pairs = [f"{a}-{b}" for a, b in PAIRS if f"{a}-{b}" in set(s.loc[s["kind"] == "gap", "name"])]
        counts = {c: int(s[(s["kind"] == "code") & (s["name"] == c)]["realisations"].iloc[0]) for c in codes}
        head = [f"{c} ({counts[c]} run{'s' * (counts[c] != 1)})" for c in codes] + [p.replace("-", " − ") for p in pairs]
        out += [f"### {state}", "", "| observable | " + " | ".join(head) + " |", "|---" * (1 + len(head)) + "|"]
        for key, (label, scale) in OBSERVABLES.items():
            cells = []
            for kind, names in (("code", codes), ("gap", pairs)):
                for name in names:
                    r = s[(s["kind"] == kind) & (s["name"] == name) & (s["observable"] == key)].iloc[0]
                    cells.append(gap_cell(r, scale) if kind == "gap" else format_pm(r["value"], r["err"], scale))
            out.append(f"| {label} | " + " | ".join(cells) + " |")
        out.append("")
    return "\n".join(out + pooled_markdown(summary[summary["kind"] == "pooled"]))


def gap_cell(r, scale):
    """'gap ± err (z σ, p P)', bold where the codes disagree at 95 %."""
    cell = format_pm(r["value"], r["err"], scale, signed=True)
    if math.isfinite(r["z"]):
        cell += f" ({r['z']:+.1f}σ, p {r['p']:.2g})" if math.isfinite(r["p"]) else f" ({r['z']:+.1f}σ)"
        cell = f"**{cell}**" if r["agree_95"] is False else cell
    return cell


def pooled_markdown(pooled_rows):
    """The table of the gaps pooled over states, with the chi-square p of their spread."""
    if pooled_rows.empty:
        return []
    pairs = [f"{a}-{b}" for a, b in PAIRS if f"{a}-{b}" in set(pooled_rows["name"])]
    states = pooled_rows["states"].iloc[0]
    out = [f"### pooled over states ({states})", "",
           "| observable | " + " | ".join(f"{p.replace('-', ' − ')} (p of the states' spread)" for p in pairs) + " |",
           "|---" * (1 + len(pairs)) + "|"]
    for key, (label, scale) in OBSERVABLES.items():
        cells = []
        for name in pairs:
            r = pooled_rows[(pooled_rows["name"] == name) & (pooled_rows["observable"] == key)]
            cells.append(f"{gap_cell(r.iloc[0], scale)} ({r.iloc[0]['p_states']:.2g})" if len(r) else "")
        out.append(f"| {label} | " + " | ".join(cells) + " |")
    out.append("")
    return out


def write_tables(out, frames, runs_table, summary):
    os.makedirs(out, exist_ok=True)
    frames.to_csv(os.path.join(out, "frames.csv"), index=False, float_format="%.9g")
    runs_table.to_csv(os.path.join(out, "runs.csv"), index=False, float_format="%.9g")  # read back by --with-runs
    summary.to_csv(os.path.join(out, "summary.csv"), index=False, float_format="%.6g")
    text = markdown(summary)
    with open(os.path.join(out, "summary.md"), "w") as f:
        f.write(text)
    return text


# ---------------------------------------------------------------------------------------------
# The command

def run_table(run, settle, block, until, log):
    """The frame table of one run, frames after until dropped; None for a run still going that
    is too short yet (said on log), a refusal (ValueError) for a finished one."""
    dump_frames = [f for f in read_frames(run["dump"], run["finished"]) if f[0] * run["dt"] <= until * (1 + 1e-9)]
    try:
        settled_frames(run, [step * run["dt"] for step, _, _ in dump_frames], settle, block)  # refuse before the work
    except ValueError as err:
        if run["finished"]:
            raise
        if log:
            print(f"left out (still running): {err}", file=log)
        return None
    table = run_frames(run, dump_frames)
    if log:
        print(f"{run['folder']}: {len(table)} frames to t = {table['t'].max():g} s"
              f"{'' if run['finished'] else ' (still running)'}", file=log)
    return table


RUN_KEY = ["state", "code", "realisation"]
CUT = ["settle", "block", "until", "phase_align"]  # the options that cut a run into blocks, per row of runs.csv


def cut_of(settle, block, until, phase_align):
    """The CUT columns' values of these options (block as its text: 'auto' or seconds)."""
    return {"settle": float(settle), "block": "auto" if block == "auto" else f"{float(block):g}",
            "until": float(until), "phase_align": bool(phase_align)}


def earlier_runs(path, codes, unfinished):
    """The rows of an earlier runs.csv (--with-runs) of the codes read, finished runs only unless
    unfinished; refuses a file that is not such a table, or holds a run twice or in part."""
    try:
        table = pd.read_csv(path, dtype={"state": str, "code": str, "block": str})
    except (OSError, pd.errors.ParserError, pd.errors.EmptyDataError) as err:
        raise ValueError(f"--with-runs {path}: cannot be read as a runs.csv ({err})") from None
    missing = [c for c in RUN_KEY + ["observable", "mean", "err", "blocks", "block_s", "t_from", "t_to", "finished"]
               + CUT if c not in table.columns]
    if missing:
        raise ValueError(f"--with-runs {path}: not a runs.csv of granular.study dense (no column {', '.join(missing)})")
    unknown = sorted(set(table["observable"]) - set(OBSERVABLES))
    if unknown:
        raise ValueError(f"--with-runs {path}: unknown observable {', '.join(unknown)} (known: {', '.join(OBSERVABLES)})")
    twice = table[table.duplicated(RUN_KEY + ["observable"])]
    if not twice.empty:
        r = twice.iloc[0]
        raise ValueError(f"--with-runs {path}: run {r['state']} r{r['realisation']} {r['code']} holds "
                         f"{r['observable']} twice")
    counts = table.groupby(RUN_KEY)["observable"].count()
    part = counts[counts != len(OBSERVABLES)]
    if not part.empty:
        (state, code, real), n = part.index[0], part.iloc[0]
        raise ValueError(f"--with-runs {path}: run {state} r{real} {code} holds {n} of the {len(OBSERVABLES)} "
                         f"observables")
    for column in ("finished", "phase_align"):
        table[column] = table[column].astype(str).str.lower() == "true"
    keep = table["code"].isin(codes) & (table["finished"] | unfinished)
    return table[keep]


def with_earlier_runs(runs_table, earlier, cut, path, log=None):
    """runs_table with the earlier table's runs that it does not hold (a run read again from its
    folder replaces its earlier rows). The earlier runs must have been cut by the same options
    (the CUT columns equal cut)."""
    for key, value in cut.items():
        same = np.isclose(earlier[key], value) if key in ("settle", "until") else earlier[key] == value
        other = earlier[~same]
        if not other.empty:
            r = other.iloc[0]
            raise ValueError(f"--with-runs {path}: run {r['state']} r{r['realisation']} {r['code']} was cut with "
                             f"{key} = {r[key]}, here {value}; analyse with the options that made the table")
    if earlier.empty:
        return runs_table
    read = set(map(tuple, runs_table[RUN_KEY].itertuples(index=False))) if not runs_table.empty else set()
    again = earlier[RUN_KEY].apply(tuple, axis=1).isin(read)
    if log:
        kept = earlier[~again].drop_duplicates(RUN_KEY)
        replaced = earlier[again].drop_duplicates(RUN_KEY)
        print(f"--with-runs {path}: {len(kept)} earlier runs kept, {len(replaced)} replaced by their folders' frames",
              file=log)
    return pd.concat([runs_table, earlier[~again]], ignore_index=True) if not runs_table.empty else earlier[~again]


def analyse(root, settle=1.0, block=2.0, codes=CODES, unfinished=False, until=math.inf, phase_align=True, log=None,
            pool=None, with_runs=None):
    """(frames, runs table, summary) of every run under root (module docstring), with the runs of
    an earlier runs.csv (with_runs) that root does not hold."""
    earlier = earlier_runs(with_runs, codes, unfinished) if with_runs else None
    runs = find_runs(root, codes, unfinished, none_is_error=earlier is None)
    states = {r["state"] for r in runs} | (set(earlier["state"]) if earlier is not None else set())
    check_pool(pool, states)  # before the frames are read: a mistyped state fails at once
    frames, rows = [], []
    for run in runs:
        run["omega"] = run["omega"] if phase_align else None
        table = run_table(run, settle, block, until, log)
        if table is None:
            continue
        try:
            values = run_values(run, table, settle, block)
        except ValueError as err:  # --block auto on a run still too short: left out, as above
            if run["finished"]:
                raise
            if log:
                print(f"left out (still running): {err}", file=log)
            continue
        frames.append(table)
        rows += values
    cut = cut_of(settle, block, until, phase_align)
    runs_table = pd.DataFrame([{**row, **cut} for row in rows])
    if earlier is not None:
        runs_table = with_earlier_runs(runs_table, earlier, cut, with_runs, log)
    if runs_table.empty:
        if earlier is not None and not runs:
            raise ValueError(f"no {'' if unfinished else 'finished '}run under {root!r}, and none of code "
                             f"{', '.join(codes)} in --with-runs {with_runs}")
        raise ValueError(f"no run under {root!r} is long enough yet for --settle {settle:g} s and --block {block}")
    codes_found = code_rows(runs_table)
    gaps = gap_rows(codes_found)
    check_pool(pool, set(runs_table["state"]))  # a state whose runs were all too short is not read
    summary = pd.DataFrame(codes_found + gaps + pooled_gap_rows(gaps, pool))
    frames = pd.concat(frames, ignore_index=True) if frames else pd.DataFrame(columns=["state", "code", "realisation", "t"])
    return frames, runs_table, in_table_order(summary)


def check_pool(pool, states):
    """Refuses --pool of fewer than two states, or of a state with no run among states."""
    if pool is None:
        return
    if len(set(pool)) < 2:
        raise ValueError(f"--pool {' '.join(pool)}: pooling needs two or more states")
    missing = sorted(set(pool) - states)
    if missing:
        raise ValueError(f"--pool: no run of state {', '.join(missing)} (states read: {', '.join(sorted(states))})")


def in_table_order(summary):
    """Rows by state, then the codes and the pairs in the order of NAMES and PAIRS, then the
    observables in the order of OBSERVABLES."""
    names = list(NAMES) + [f"{a}-{b}" for a, b in PAIRS]
    kinds = ["code", "gap", "pooled"]
    key = {"kind": kinds.index, "name": names.index, "observable": list(OBSERVABLES).index}
    return summary.sort_values(["state", "kind", "name", "observable"], key=lambda c: c.map(key[c.name]) if c.name in key else c,
                               kind="stable").reset_index(drop=True)


def block_option(text):
    """--block: seconds (> 0) or 'auto'."""
    import argparse

    if text == "auto":
        return text
    try:
        value = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"{text!r} is neither a number of seconds nor 'auto'") from None
    if not (math.isfinite(value) and value > 0):
        raise argparse.ArgumentTypeError(f"{text} must be > 0 seconds, or 'auto'")
    return value


def add_arguments(p):
    from .options import nonnegative_float, positive_float

    p.add_argument("runs", help="folder of <state>/r<k>/<code>/ runs (banked_state.py --out)")
    p.add_argument("--out", required=True, help="folder for frames.csv, runs.csv, summary.csv and summary.md")
    p.add_argument("--settle", type=nonnegative_float, default=1.0, help="frames before this time are dropped [s] (default 1)")
    p.add_argument("--block", type=block_option, default=2.0,
                   help="block length [s], or 'auto': ceil(4 tau_int) frames per run and observable; either "
                        "rounded to whole cycles of the frames' drive phase (default 2: 1.8 s for 0.1 s frames)")
    p.add_argument("--codes", nargs="+", choices=CODES, default=list(CODES), help="codes to read (default: all three)")
    p.add_argument("--unfinished", action="store_true",
                   help="also read runs without timing.json (their complete frames but the last; a run too short yet "
                        "is left out)")
    p.add_argument("--no-phase-align", dest="phase_align", action="store_false",
                   help="blocks of exactly --block, not rounded to whole cycles of the frames' drive phase")
    p.add_argument("--pool", nargs="+", metavar="STATE",
                   help="states whose gaps are pooled (default: every state read; two or more are needed)")
    p.add_argument("--until", type=positive_float, default=math.inf,
                   help="frames after this time are dropped [s] (default: none), e.g. to compare codes over one span")
    p.add_argument("--with-runs", metavar="RUNS_CSV",
                   help="also the runs of an earlier runs.csv (e.g. docs/lammps-crosscheck/dense_runs.csv) that RUNS "
                        "does not hold, made with the same --settle, --block and --until; frames.csv has only the "
                        "runs read from RUNS")


def run(args):
    try:
        frames, runs_table, summary = analyse(args.runs, args.settle, args.block, tuple(args.codes), args.unfinished,
                                              args.until, args.phase_align, log=sys.stderr, pool=args.pool,
                                              with_runs=args.with_runs)
    except ValueError as err:
        print(f"granular.study dense: {err}", file=sys.stderr)
        return 2
    except ImportError as err:  # Psi6 needs the compiled module
        print(f"granular.study dense: {err}", file=sys.stderr)
        return 1
    print(write_tables(args.out, frames, runs_table, summary))
    return 0
