"""granular.study dense: the per-frame observables on frames whose values are known, the block
errors of an AR(1) series against the exact variance of its mean, the pooling of realisations
and the gaps, the command on a synthetic runs folder, and its refusals.

The Psi6 tests and the command's end-to-end test need the compiled module (granular._core:
PYTHONPATH=build/python); without it they are skipped, the rest runs on the sources alone."""
import json
import math
import os
import shutil

import numpy as np
import pandas as pd
import pytest
from scipy import stats as scipy_stats
from scipy.signal import lfilter

from granular.study import dense
from granular.study.observables import contact_pairs

L = 0.05
R_LARGE, R_SMALL = 1.5e-3, 0.5e-3
COLUMNS = ("id", "type", "radius", "x", "y", "z", "vx", "vy", "vz")


def needs_core():
    pytest.importorskip("granular._core", reason="the compiled module (PYTHONPATH=build/python) computes Psi6")


def frame(types, xyz, v=None):
    """A frame's columns (ids 1.., radii from the types)."""
    types = np.asarray(types, dtype=float)
    xyz = np.asarray(xyz, dtype=float)
    v = np.zeros_like(xyz) if v is None else np.asarray(v, dtype=float)
    return {"id": np.arange(1.0, len(types) + 1), "type": types, "radius": np.where(types == 1, R_LARGE, R_SMALL),
            "x": xyz[:, 0], "y": xyz[:, 1], "z": xyz[:, 2], "vx": v[:, 0], "vy": v[:, 1], "vz": v[:, 2]}


def triangular_lattice(nx=12, ny=14, a=4e-3):
    """A triangular lattice of nx x ny sites (ny even) filling its periodic box exactly: (xy, box)."""
    i, j = np.meshgrid(np.arange(nx), np.arange(ny), indexing="ij")
    x = a * (i + 0.5 * (j % 2)) + 1e-4
    y = a * math.sqrt(3) / 2 * j + 1e-4
    return np.column_stack([x.ravel(), y.ravel()]), (a * nx, a * math.sqrt(3) / 2 * ny)


def box_of(sides, z=(0.0, 3.5e-3)):
    return [(0.0, sides[0]), (0.0, sides[1]), z]


# --- Psi6 --------------------------------------------------------------------------------------

def test_psi6_of_a_triangular_lattice_is_one():
    needs_core()
    xy, sides = triangular_lattice()
    c = frame(np.ones(len(xy)), np.column_stack([xy, np.full(len(xy), R_LARGE)]))
    got = dense.hexatic_order(c, box_of(sides), dense.new_hexatic())
    assert got["psi6"] == pytest.approx(1.0, abs=1e-9)
    assert got["psi6_local"] == pytest.approx(1.0, abs=1e-9)


def test_psi6_of_random_points_is_small_and_small_spheres_are_left_out():
    needs_core()
    rng = np.random.default_rng(7)
    n = 400
    xyz = np.column_stack([rng.uniform(0, L, n), rng.uniform(0, L, n), np.full(n, R_LARGE)])
    got = dense.hexatic_order(frame(np.ones(n), xyz), box_of((L, L)), dense.new_hexatic())
    assert got["psi6"] < 0.15  # |sum of n unit phasors of random phase| / n ~ 1 / sqrt(n) = 0.05
    assert got["psi6_local"] < 0.7
    # the lattice with random small spheres added: Psi6 is still that of the large ones alone
    xy, sides = triangular_lattice()
    small = np.column_stack([rng.uniform(0, sides[0], 300), rng.uniform(0, sides[1], 300), np.full(300, R_SMALL)])
    c = frame(np.r_[np.ones(len(xy)), np.full(300, 2.0)], np.r_[np.column_stack([xy, np.full(len(xy), R_LARGE)]), small])
    assert dense.hexatic_order(c, box_of(sides), dense.new_hexatic())["psi6"] == pytest.approx(1.0, abs=1e-9)


# --- contacts ----------------------------------------------------------------------------------

def hand_built_frame():
    """Six large and six small spheres with known contacts (d_large 3 mm, d_small 1 mm):
    large-large: A-B (2.9 mm apart), C-D across the periodic x boundary (2.5 mm);
    large-small: E-s1 (1.95 mm, in x), F-s5 (1.9 mm, in z); none: E-s2 (2.05 mm), and the small
    pair s3-s4 (0.9 mm) counts in neither. A large pair 3.1 mm apart in z, G-H, does not touch."""
    z = R_LARGE
    rows = [(1, 0.010, 0.010, z), (1, 0.0129, 0.010, z),  # A, B
            (1, 0.0495, 0.030, z), (1, 0.002, 0.030, z),  # C, D (image distance 0.0005 + 0.002)
            (1, 0.030, 0.030, z), (1, 0.040, 0.010, z),  # E, F
            (2, 0.03195, 0.030, z), (2, 0.030, 0.03205, z),  # s1 (touches E), s2 (misses E)
            (2, 0.020, 0.045, z), (2, 0.0209, 0.045, z),  # s3-s4
            (2, 0.040, 0.010, z + 0.0019), (2, 0.005, 0.005, z)]  # s5 (on F), s6 alone
    t = [r[0] for r in rows]
    return frame(t, [r[1:] for r in rows])


def test_contacts_of_a_hand_built_frame():
    c = hand_built_frame()
    got = dense.contact_numbers(c, box_of((L, L)))
    assert got["ll_contacts"] == pytest.approx(2 * 2 / 6)
    assert got["ls_contacts"] == pytest.approx(2 / 6)
    pairs = {tuple(sorted(p)) for p in contact_pairs(c["x"], c["y"], c["z"], c["radius"], (L, L)).tolist()}
    assert pairs == {(0, 1), (2, 3), (4, 6), (8, 9), (5, 10)}


def test_contacts_do_not_wrap_in_z_and_follow_the_box_origin():
    # two large spheres 3.1 mm apart vertically, another pair 2.9 mm apart: one contact
    c = frame([1, 1, 1, 1], [(0.01, 0.01, 0.0015), (0.01, 0.01, 0.0046), (0.03, 0.03, 0.0015), (0.03, 0.03, 0.0044)])
    assert dense.contact_numbers(c, box_of((L, L)))["ll_contacts"] == pytest.approx(2 * 1 / 4)
    # the same frame in a box whose origin is not 0: the same contacts
    shifted = dict(c, x=c["x"] - 0.02, y=c["y"] + 0.01)
    assert dense.contact_numbers(shifted, [(-0.02, L - 0.02), (0.01, L + 0.01), (0.0, 3.5e-3)])["ll_contacts"] == 0.5


# --- temperatures ------------------------------------------------------------------------------

def test_temperatures_of_velocities_with_known_variance():
    rng = np.random.default_rng(3)
    n = 200_000  # per species; the sample variance has relative s.d. sqrt(2 / n) = 0.32%
    var = {1: (4e-4, 4e-4, 9e-3), 2: (1e-2, 1e-2, 4e-2)}
    types = np.r_[np.ones(n), np.full(n, 2.0)]
    v = np.vstack([rng.normal([0.1, -0.2, 0.3], np.sqrt(var[t]), (n, 3)) for t in (1, 2)])  # drifts subtracted
    c = frame(types, np.zeros((2 * n, 3)), v)
    got = dense.species_temperatures(c)
    tol = 4 * math.sqrt(2 / n)
    for name, t in (("large", 1), ("small", 2)):
        assert got[f"T_h_{name}"] == pytest.approx(var[t][0], rel=tol / math.sqrt(2))  # mean of two variances
        assert got[f"T_z_{name}"] == pytest.approx(var[t][2], rel=tol)


# --- statistics --------------------------------------------------------------------------------

def ar1(phi, n, rng, m=1):
    """m stationary AR(1) series x_t = phi x_{t-1} + e_t, var e = 1."""
    e = rng.standard_normal((m, n))
    e[:, 0] /= math.sqrt(1 - phi * phi)  # x_0 from the stationary law
    return lfilter([1.0], [1.0, -phi], e, axis=1)


def test_block_error_of_ar1_against_the_exact_variance_of_the_mean():
    phi, n, b, m = 0.8, 400, 40, 2000
    k = np.arange(n)
    cov = phi ** np.abs(k[:, None] - k[None, :]) / (1 - phi * phi)  # gamma(t) = phi^|t| / (1 - phi^2)
    var_mean = cov.sum() / n ** 2
    blocks = n // b
    a = np.kron(np.eye(blocks), np.full(b, 1.0 / b))  # block means = a x
    cb = a @ cov @ a.T
    expected_err2 = (np.trace(cb) - cb.sum() / blocks) / (blocks - 1) / blocks  # E[stdev(block means)^2 / n_b]
    # theory: blocks b >> tau_int underestimate var(mean) by about tau_int / b (correlated neighbours)
    tau = 0.5 + phi / (1 - phi)
    assert 0 < 1 - expected_err2 / var_mean < 2 * tau / b
    errs2 = np.array([dense.block_estimate(x, b)[1] ** 2 for x in ar1(phi, n, np.random.default_rng(11), m)])
    assert abs(errs2.mean() - expected_err2) < 4 * errs2.std() / math.sqrt(m)
    means = np.array([dense.block_estimate(x, b)[0] for x in ar1(phi, n, np.random.default_rng(12), m)])
    assert means.var() == pytest.approx(var_mean, rel=4 * math.sqrt(2 / m))  # the estimator's own scatter


def test_integrated_time_of_ar1_and_of_white_noise():
    rng = np.random.default_rng(5)
    phi, n = 0.8, 100_000
    tau = 0.5 + phi / (1 - phi)  # sum of rho(t) = phi^t
    w = dense.SOKAL_WINDOW * tau
    sd = math.sqrt(2 * (2 * w + 1) / n) * tau  # Sokal's variance of the estimate
    assert dense.integrated_time(ar1(phi, n, rng)[0]) == pytest.approx(tau, abs=4 * sd)
    assert dense.integrated_time(rng.standard_normal(n)) == pytest.approx(0.5, abs=0.05)
    assert math.isnan(dense.integrated_time(np.ones(50)))


def test_block_means_drop_the_remainder_at_the_start():
    assert dense.block_means(np.arange(10.0), 4).tolist() == [3.5, 7.5]
    assert dense.block_frames(2.0, 0.1) == 20
    assert dense.block_frames("auto", 0.1, ar1(0.9, 4000, np.random.default_rng(2))[0]) >= 4 * 5


def test_blocks_of_whole_phase_cycles_remove_a_strobed_modulation():
    assert dense.phase_cycle(0.1, 890.0) == 6  # 0.1 s = 14.165 periods: 6 frames = 84.99
    assert dense.phase_cycle(0.1, None) == 1
    assert dense.block_frames(2.0, 0.1, cycle=6) == 18 and dense.block_frames(2.0, 0.1) == 20
    assert dense.block_frames("auto", 0.1, np.random.default_rng(1).standard_normal(90), cycle=6) == 6
    # a quantity modulated over the drive cycle, sampled every 0.1 s, with noise of s.d. 0.01
    t = 0.1 * np.arange(1, 91)
    x = 1 + 0.5 * np.cos(890.0 * t) + np.random.default_rng(4).normal(0, 0.01, len(t))
    aligned, unaligned = dense.block_estimate(x, 18)[1], dense.block_estimate(x, 20)[1]
    assert aligned < 2 * 0.01 / math.sqrt(len(t))  # the noise's own error, not the modulation's
    assert unaligned > 5 * aligned


def test_pooling_of_realisations_and_the_gaps():
    mean, err, within, between, chi2, k = dense.pooled([1.0, 2.0, 3.0], [0.1, 0.1, 0.1])
    assert (mean, k) == (2.0, 3)
    assert within == pytest.approx(math.sqrt(0.03) / 3)
    assert between == pytest.approx(1 / math.sqrt(3))
    assert err == between  # the larger
    assert chi2 == pytest.approx((1 + 0 + 1) / 0.01 / 2)
    mean, err, within, between, chi2, k = dense.pooled([0.5], [0.02])
    assert (mean, err, within, k) == (0.5, 0.02, 0.02, 1) and math.isnan(between) and math.isnan(chi2)
    runs = pd.DataFrame([{"state": "s", "code": c, "realisation": r, "observable": "psi6", "mean": v, "err": 0.01,
                          "blocks": 5}
                         for c, vals in (("lammps", (0.80, 0.80)), ("skip", (0.70, 0.70)), ("step", (0.74, 0.76)))
                         for r, v in enumerate(vals)])
    codes = dense.code_rows(runs)
    gaps = {g["name"]: g for g in dense.gap_rows(codes)}
    assert set(gaps) == {"lammps-skip", "lammps-step", "step-skip", "lammps-granular"}
    assert gaps["lammps-skip"]["value"] == pytest.approx(0.10)
    assert gaps["lammps-skip"]["err"] == pytest.approx(math.hypot(0.01 / math.sqrt(2), 0.01 / math.sqrt(2)))
    assert gaps["lammps-skip"]["agree_95"] is False
    # lammps and skip: scatter 0 < within, so dof = 2 runs x 4 = 8 each; Welch: 16 for equal errors
    assert gaps["lammps-skip"]["dof"] == pytest.approx(16)
    assert gaps["lammps-skip"]["p"] == pytest.approx(2 * scipy_stats.t.sf(0.10 / gaps["lammps-skip"]["err"], 16))
    step = next(c for c in codes if c["name"] == "step")
    assert gaps["step-skip"]["value"] == pytest.approx(0.05)
    assert step["err"] == pytest.approx(0.01)  # between: stdev 0.01414 / sqrt 2 = 0.01 > within 0.00707
    assert step["dof"] == 1  # its error is the scatter of 2 realisations
    # granular: the four runs of both engines as one code's
    both = next(c for c in codes if c["name"] == "granular")
    assert both["realisations"] == 4 and both["realisation_ids"] == "skip:0 skip:1 step:0 step:1"
    assert both["value"] == pytest.approx(0.725)
    assert both["err"] == pytest.approx(np.std([0.70, 0.70, 0.74, 0.76], ddof=1) / 2) and both["dof"] == 3
    assert gaps["lammps-granular"]["value"] == pytest.approx(0.075)
    # with one engine only, there is no granular row
    assert all(c["name"] != "granular" for c in dense.code_rows(runs[runs["code"] != "step"]))


def test_gaps_pooled_over_states_with_inverse_variance_weights():
    def gap(state, value, err, dof, name="lammps-skip"):
        return {"state": state, "kind": "gap", "name": name, "observable": "psi6", "value": value, "err": err,
                "dof": dof}
    gaps = [gap("a", 0.03, 0.01, 4), gap("b", 0.00, 0.02, 10), gap("c", 0.5, 0.1, 3), gap("a", 0.01, 0.01, 4, "step-skip")]
    rows = dense.pooled_gap_rows(gaps, states={"a", "b"})
    assert len(rows) == 1  # step-skip has one state of the two: nothing to pool
    r = rows[0]
    w = (1 / 0.01 ** 2, 1 / 0.02 ** 2)  # 10000, 2500
    assert r["value"] == pytest.approx((w[0] * 0.03 + 0) / sum(w))  # 0.024
    assert r["err"] == pytest.approx(1 / math.sqrt(sum(w)))
    assert r["dof"] == pytest.approx(sum(w) ** 2 / (w[0] ** 2 / 4 + w[1] ** 2 / 10))
    chi2 = w[0] * (0.03 - 0.024) ** 2 + w[1] * 0.024 ** 2
    assert r["chi2_dof"] == pytest.approx(chi2) and r["p_states"] == pytest.approx(scipy_stats.chi2.sf(chi2, 1))
    assert r["states"] == "a b" and r["p"] == pytest.approx(dense.two_sided_p(r["value"] / r["err"], r["dof"]))
    # with state c, whose gap lies 5 sigma off the others: the spread between states shows
    r = {x["name"]: x for x in dense.pooled_gap_rows(gaps)}["lammps-skip"]
    assert r["states"] == "a b c" and r["p_states"] < 1e-4
    # equal gaps in every state: the spread is nothing, and the pooled error shrinks as 1/sqrt(S)
    r = dense.pooled_gap_rows([gap(s, 0.02, 0.01, 5) for s in "abcd"])[0]
    assert r["value"] == pytest.approx(0.02) and r["err"] == pytest.approx(0.005)
    assert r["chi2_dof"] == pytest.approx(0) and r["dof"] == pytest.approx(20)


def test_student_t_gap_test_against_textbook_values():
    # t_{0.975} = 2.776 at 4 dof, 2.228 at 10, 1.960 for the normal: p = 0.05 there
    assert dense.two_sided_p(2.7764451, 4) == pytest.approx(0.05, rel=1e-6)
    assert dense.two_sided_p(2.2281389, 10) == pytest.approx(0.05, rel=1e-6)
    assert dense.two_sided_p(1.959964, 1e9) == pytest.approx(0.05, rel=1e-5)
    assert math.isnan(dense.two_sided_p(math.nan, 4)) and math.isnan(dense.two_sided_p(1.0, 0))
    # Welch-Satterthwaite: equal errors and dof add; one dominant error keeps its own dof
    assert dense.welch_dof(1.0, 4, 1.0, 4) == pytest.approx(8)
    assert dense.welch_dof(1.0, 4, 1e-3, 100) == pytest.approx(4, rel=1e-5)
    assert dense.pooled_dof(3, 0.2, 0.2, [5, 5, 5]) == 2  # the scatter of 3 runs
    assert dense.pooled_dof(3, 0.3, 0.2, [5, 5, 5]) == 12  # the block errors, 3 x (5 - 1)


def test_format_shows_the_error_to_two_digits():
    assert dense.format_pm(0.78123, 0.0123) == "0.781 ± 0.012"
    assert dense.format_pm(1234.4, 25.0) == "1234 ± 25"
    assert dense.format_pm(0.031, 0.015, signed=True) == "+0.031 ± 0.015"
    assert dense.format_pm(1.1e-3, 2.5e-5, scale=1e3) == "1.100 ± 0.025"
    assert dense.format_pm(0.5, math.nan) == "0.5"
    assert dense.format_pm(0.002051, 0.0) == "0.002051 ± 0"


# --- the command -------------------------------------------------------------------------------

def write_dump(path, frames, sides):
    """A LAMMPS text dump of (step, columns) frames, as both codes write it."""
    os.makedirs(os.path.dirname(path), exist_ok=True)
    with open(path, "w") as f:
        for step, c in frames:
            f.write(f"ITEM: TIMESTEP\n{step}\nITEM: NUMBER OF ATOMS\n{len(c['id'])}\nITEM: BOX BOUNDS pp pp ff\n")
            f.write(f"0 {sides[0]!r}\n0 {sides[1]!r}\n-0.001 0.00512\nITEM: ATOMS {' '.join(COLUMNS)}\n")
            for i in range(len(c["id"])):
                f.write(" ".join(repr(float(c[k][i])) if k not in ("id", "type") else str(int(c[k][i])) for k in COLUMNS) + "\n")


def write_run(root, state, k, code, n_frames, seed, dt=4e-7, every=250000, finished=True):
    """One run folder as banked_state.py leaves it: a lattice of large spheres plus small ones,
    velocities drawn afresh for each frame."""
    folder = os.path.join(root, state, f"r{k}", code)
    rng = np.random.default_rng(seed)
    xy, sides = triangular_lattice(6, 6)
    n_small = 20
    types = np.r_[np.ones(len(xy)), np.full(n_small, 2.0)]
    frames = []
    for s in range(1, n_frames + 1):
        xyz = np.r_[np.column_stack([xy, np.full(len(xy), R_LARGE)]),
                    np.column_stack([rng.uniform(0, sides[0], n_small), rng.uniform(0, sides[1], n_small),
                                     rng.uniform(2.5e-3, 3e-3, n_small)])]
        frames.append((s * every, frame(types, xyz, rng.normal(0, 0.05, (len(types), 3)))))
    dump = dense.run_dump(folder, code)
    write_dump(dump, frames, sides)
    cfg_dir = os.path.join(folder, "bank" if code == "lammps" else f"granular_{code}")
    os.makedirs(cfg_dir, exist_ok=True)
    with open(os.path.join(cfg_dir, "config.json"), "w") as f:
        json.dump({"dt": dt}, f)
    if finished:
        with open(os.path.join(folder, "timing.json"), "w") as f:
            json.dump({"wall_s": 1.0}, f)
    return folder


def test_command_on_a_synthetic_runs_folder(tmp_path, study):
    needs_core()
    root = tmp_path / "runs"
    for k in range(2):
        for j, code in enumerate(dense.CODES):
            write_run(str(root), "lattice", k, code, 30, seed=10 * k + j)
    write_run(str(root), "lattice", 2, "skip", 30, seed=99, finished=False)  # still running: not read
    rc, out, err = study("dense", root, "--out", tmp_path / "out", "--settle", "0.5", "--block", "0.5")
    assert rc == 0, err
    runs = pd.read_csv(tmp_path / "out" / "runs.csv")
    assert len(runs) == 6 * len(dense.OBSERVABLES)
    psi6 = runs[runs["observable"] == "psi6"]
    assert np.allclose(psi6["mean"], 1.0) and np.allclose(psi6["err"], 0.0, atol=1e-9)
    assert set(runs["blocks"]) == {5} and set(runs["t_from"]) == {0.6}  # 26 frames from 0.5 s: 5 blocks of 5
    summary = pd.read_csv(tmp_path / "out" / "summary.csv")
    gaps = summary[(summary["kind"] == "gap") & (summary["observable"] == "T_h_small")]
    assert set(gaps["name"]) == {"lammps-skip", "lammps-step", "step-skip", "lammps-granular"}
    # velocities all drawn with variance 0.05^2: every gap in T_h_small is noise, and its error is honest
    assert (gaps["z"].abs() < 4).all()
    t_h = summary[(summary["kind"] == "code") & (summary["observable"] == "T_h_small")]
    assert np.allclose(t_h["value"], 0.05 ** 2, rtol=0.15) and t_h.set_index("name")["realisations"].to_dict() == {
        "lammps": 2, "skip": 2, "step": 2, "granular": 4}
    frames = pd.read_csv(tmp_path / "out" / "frames.csv")
    assert len(frames) == 6 * 30 and frames["t"].max() == pytest.approx(3.0)
    assert "| Psi6 (large) | 1 ± 0 | 1 ± 0 | 1 ± 0 | 1 ± 0 | +0 ± 0 | +0 ± 0 | +0 ± 0 | +0 ± 0 |" in out
    assert "granular (4 runs)" in out
    assert (tmp_path / "out" / "summary.md").read_text() in out + "\n"


def test_command_pools_the_gaps_of_two_states(tmp_path, study):
    needs_core()
    root = tmp_path / "runs"
    for state in ("one", "two", "three"):
        for j, code in enumerate(("lammps", "skip")):
            write_run(str(root), state, 0, code, 30, seed=len(state) * 7 + j)
    args = ("dense", root, "--out", tmp_path / "out", "--settle", "0.5", "--block", "0.5")
    rc, out, err = study(*args, "--pool", "one", "two")
    assert rc == 0, err
    summary = pd.read_csv(tmp_path / "out" / "summary.csv")
    pooled = summary[summary["kind"] == "pooled"]
    assert set(pooled["name"]) == {"lammps-skip"} and set(pooled["states"]) == {"one two"}
    t = summary[summary["observable"] == "T_h_small"]
    g = t[t["kind"] == "gap"].set_index("state")
    w = 1 / g.loc[["one", "two"], "err"] ** 2
    p = t[t["kind"] == "pooled"].iloc[0]
    assert p["value"] == pytest.approx((w * g.loc[["one", "two"], "value"]).sum() / w.sum(), rel=1e-5)
    assert "### pooled over states (one two)" in out
    rc, _, err = study(*args, "--pool", "one")
    assert rc == 2 and "two or more states" in err
    rc, _, err = study(*args, "--pool", "one", "four")
    assert rc == 2 and "four" in err and "states read: one, three, two" in err


def test_unfinished_runs_are_read_on_request_without_their_last_frame(tmp_path, study):
    needs_core()
    root = tmp_path / "runs"
    write_run(str(root), "s", 0, "lammps", 12, seed=1, finished=False)
    write_run(str(root), "s", 1, "lammps", 3, seed=2, finished=False)  # too short yet: left out
    write_run(str(root), "s", 0, "skip", 30, seed=3)
    args = ("dense", root, "--out", tmp_path / "out", "--settle", "0", "--block", "0.5")
    rc, _, err = study(*args, "--unfinished", "--until", "1.2")
    assert rc == 0, err
    assert "r0/lammps: 11 frames to t = 1.1 s (still running)" in err
    assert "left out (still running)" in err and "r1/lammps: 2 frames" in err
    frames = pd.read_csv(tmp_path / "out" / "frames.csv")
    assert frames.groupby("code")["t"].max().to_dict() == pytest.approx({"lammps": 1.1, "skip": 1.2})
    assert set(pd.read_csv(tmp_path / "out" / "runs.csv")["finished"]) == {True, False}
    rc, _, err = study(*args)  # without --unfinished: the finished skip run alone
    assert rc == 0 and set(pd.read_csv(tmp_path / "out" / "runs.csv")["code"]) == {"skip"}


def test_refusals(tmp_path, study):
    rc, _, err = study("dense", tmp_path / "nowhere", "--out", tmp_path / "out")
    assert rc == 2 and "nowhere" in err and "does not exist" in err
    root = tmp_path / "runs"
    write_run(str(root), "s", 0, "skip", 25, seed=1, finished=False)
    rc, _, err = study("dense", root, "--out", tmp_path / "out")
    assert rc == 2 and "no finished run" in err and "--unfinished" in err
    write_run(str(root), "s", 0, "step", 25, seed=2)  # frames 0.1-2.5 s: 16 after 1 s, blocks of 2 s need 40
    rc, _, err = study("dense", root, "--out", tmp_path / "out")
    assert rc == 2 and "16 frames at t >= --settle 1 s" in err and "--block 2 s (20 frames of 0.1 s)" in err
    rc, _, err = study("dense", root, "--out", tmp_path / "out", "--settle", "2.4", "--block", "auto")
    assert rc == 2 and "2 frames at t >= --settle 2.4 s" in err and "4 frames" in err
    for bad in ("0", "-1", "soon"):
        rc, _, err = study("dense", root, "--out", tmp_path / "out", "--block", bad)
        assert rc == 2 and bad in err
    rc, _, err = study("dense", root, "--out", tmp_path / "out", "--settle", "-1")
    assert rc == 2 and "-1" in err
    rc, _, err = study("dense", root, "--out", tmp_path / "out", "--until", "0")
    assert rc == 2 and "0 must be > 0" in err
    rc, _, err = study("dense", root, "--out", tmp_path / "out", "--until", "2", "--settle", "1.5", "--block", "1")
    assert rc == 2 and "6 frames at t >= --settle 1.5 s (frames up to t = 2 s)" in err  # the step run, cut at 2 s
    assert not (tmp_path / "out").exists()


def same_to_the_table_digits(merged, suffix):
    """Values and errors equal to the digits of runs.csv: within 1e-5 of each observable's largest
    code value (a gap between two codes carries the rounding of both)."""
    scale = merged[merged["kind"] == "code"].groupby("observable")["value"].apply(lambda v: v.abs().max())
    tol = 1e-5 * merged["observable"].map(scale) + 1e-15
    return bool(((merged["value"] - merged["value" + suffix]).abs() <= tol).all()
                and ((merged["err"] - merged["err" + suffix]).abs() <= tol).all())


def test_earlier_runs_come_back_through_their_rows(tmp_path, study):
    needs_core()
    root = tmp_path / "runs"
    for k in range(2):
        for j, code in enumerate(("lammps", "skip")):
            write_run(str(root), "s", k, code, 30, seed=10 * k + j)
    args = ("--settle", "0.5", "--block", "0.5")
    rc, _, err = study("dense", root, "--out", tmp_path / "all", *args)
    assert rc == 0, err
    everything = pd.read_csv(tmp_path / "all" / "summary.csv")
    earlier = tmp_path / "all" / "runs.csv"
    # the first realisation's folders are gone; its rows stay in the earlier table
    for code in ("lammps", "skip"):
        shutil.rmtree(root / "s" / "r0" / code)
    rc, _, err = study("dense", root, "--out", tmp_path / "again", *args, "--with-runs", earlier)
    assert rc == 0, err
    assert "2 earlier runs kept, 2 replaced by their folders' frames" in err
    again = pd.read_csv(tmp_path / "again" / "summary.csv")
    key = ["state", "kind", "name", "observable"]
    merged = everything.merge(again, on=key, suffixes=("", "_again"))
    assert len(merged) == len(everything) == len(again)
    assert same_to_the_table_digits(merged, "_again")
    assert set(pd.read_csv(tmp_path / "again" / "frames.csv")["realisation"]) == {1}
    # from the table alone, with no run left in the folder
    for code in ("lammps", "skip"):
        shutil.rmtree(root / "s" / "r1" / code)
    rc, _, err = study("dense", root, "--out", tmp_path / "alone", *args, "--with-runs", earlier)
    assert rc == 0, err
    alone = pd.read_csv(tmp_path / "alone" / "summary.csv").merge(everything, on=key, suffixes=("", "_all"))
    assert len(alone) == len(everything) and same_to_the_table_digits(alone, "_all")


def test_earlier_runs_cut_otherwise_are_refused(tmp_path, study):
    needs_core()
    root = tmp_path / "runs"
    write_run(str(root), "s", 0, "skip", 30, seed=1)
    rc, _, err = study("dense", root, "--out", tmp_path / "first", "--settle", "0.5", "--block", "0.5")
    assert rc == 0, err
    earlier = tmp_path / "first" / "runs.csv"
    runs = pd.read_csv(earlier)
    assert set(runs["settle"]) == {0.5} and set(runs["block"].astype(str)) == {"0.5"} and np.isinf(runs["until"]).all()
    shutil.rmtree(root / "s" / "r0" / "skip")
    write_run(str(root), "s", 1, "skip", 30, seed=2)
    cases = {("--settle", "0.5", "--block", "1"): "block = 0.5, here 1",
             ("--settle", "0.5", "--block", "auto"): "block = 0.5, here auto",
             ("--settle", "0.4", "--block", "0.5"): "settle = 0.5, here 0.4",  # a later start is refused too
             ("--settle", "0.5", "--block", "0.5", "--until", "2.5"): "until = inf, here 2.5",
             ("--settle", "0.5", "--block", "0.5", "--no-phase-align"): "phase_align = True, here False"}
    for options, message in cases.items():
        rc, _, err = study("dense", root, "--out", tmp_path / "o", *options, "--with-runs", earlier)
        assert rc == 2 and "run s r0 skip was cut with " + message in err, (options, err)
    # from the table alone: the options are checked all the same
    shutil.rmtree(root / "s" / "r1" / "skip")
    rc, _, err = study("dense", root, "--out", tmp_path / "o", "--settle", "0.5", "--block", "5", "--with-runs", earlier)
    assert rc == 2 and "block = 0.5, here 5" in err
    rc, _, err = study("dense", root, "--out", tmp_path / "o", "--settle", "0.5", "--block", "0.5", "--codes", "lammps",
                       "--with-runs", earlier)
    assert rc == 2 and "no finished run under" in err and "none of code lammps in --with-runs" in err
    # a broken run folder is an error, not a reason to read the table alone
    broken = write_run(str(root), "s", 2, "skip", 30, seed=3)
    os.remove(os.path.join(broken, "granular_skip", "config.json"))
    rc, _, err = study("dense", root, "--out", tmp_path / "o", "--settle", "0.5", "--block", "0.5", "--with-runs", earlier)
    assert rc == 2 and "no config.json" in err
    shutil.rmtree(broken)
    # tables that are not one run per row group
    pd.concat([runs, runs]).to_csv(tmp_path / "twice.csv", index=False)
    rc, _, err = study("dense", root, "--out", tmp_path / "o", "--with-runs", tmp_path / "twice.csv")
    assert rc == 2 and "run s r0 skip holds psi6 twice" in err
    runs[runs["observable"] != "T_z_small"].to_csv(tmp_path / "part.csv", index=False)
    rc, _, err = study("dense", root, "--out", tmp_path / "o", "--with-runs", tmp_path / "part.csv")
    assert rc == 2 and f"run s r0 skip holds {len(dense.OBSERVABLES) - 1} of the {len(dense.OBSERVABLES)}" in err
    (tmp_path / "bad.csv").write_text("state,code\ns,skip\n")
    rc, _, err = study("dense", root, "--out", tmp_path / "o", "--with-runs", tmp_path / "bad.csv")
    assert rc == 2 and "no column realisation" in err
    rc, _, err = study("dense", root, "--out", tmp_path / "o", "--with-runs", tmp_path / "none.csv")
    assert rc == 2 and "none.csv" in err


def test_a_state_named_like_a_number_keeps_its_name(tmp_path, study):
    needs_core()
    root = tmp_path / "runs"
    write_run(str(root), "0.50", 0, "skip", 30, seed=1)
    args = ("--settle", "0.5", "--block", "0.5")
    rc, _, err = study("dense", root, "--out", tmp_path / "first", *args)
    assert rc == 0, err
    rc, _, err = study("dense", root, "--out", tmp_path / "again", *args, "--with-runs", tmp_path / "first" / "runs.csv")
    assert rc == 0 and "0 earlier runs kept, 1 replaced" in err
