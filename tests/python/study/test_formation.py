"""granular.study formation on synthetic runs whose large spheres jump from random places onto a
triangular lattice at a known time per code: the windows, the span's values, the S(k) peak of
the lattice (N_l, its Bragg peak) and the gap between codes. Needs the compiled module."""
import json
import os

import numpy as np
import pandas as pd
import pytest
from scipy import stats as scipy_stats

from granular.study import dense
from test_dense import R_LARGE, frame, needs_core, triangular_lattice, write_dump

EVERY, DT = 250000, 4e-7  # frames 0.1 s apart


def write_run(root, state, k, code, t_order, seed, n_frames=30, jitter=2e-4, from_zero=False):
    """36 large spheres at random places until t_order, from then on on a lattice, each site moved
    by a Gaussian of jitter [m] per axis (its Bragg peak then lies below N, S(0) = N)."""
    folder = os.path.join(root, state, f"r{k}", code)
    rng = np.random.default_rng(seed)
    xy, sides = triangular_lattice(6, 6)
    frames = []
    for s in range(0 if from_zero else 1, n_frames + 1):
        t = s * EVERY * DT
        pts = xy + rng.normal(0, jitter, xy.shape) if t >= t_order - 1e-9 else rng.uniform(0, 1, xy.shape) * sides
        frames.append((s * EVERY, frame(np.ones(len(pts)), np.column_stack([np.mod(pts, sides), np.full(len(pts), R_LARGE)]))))
    write_dump(dense.run_dump(folder, code), frames, sides)
    cfg_dir = os.path.join(folder, "bank" if code == "lammps" else f"granular_{code}")
    os.makedirs(cfg_dir, exist_ok=True)
    with open(os.path.join(cfg_dir, "config.json"), "w") as f:
        json.dump({"dt": DT}, f)
    with open(os.path.join(folder, "timing.json"), "w") as f:
        json.dump({"wall_s": 1.0}, f)


LAMMPS_ORDERS, ENGINES_ORDER = (1.0, 1.5, 2.0), (1.5, 2.0, 2.5)


def test_formation_times_windows_and_the_lattice_peak(tmp_path, study):
    needs_core()
    root = tmp_path / "runs"
    for k in range(3):
        write_run(str(root), "l35", k, "lammps", LAMMPS_ORDERS[k], seed=k, from_zero=True)  # LAMMPS dumps t = 0 too
        for j, code in enumerate(("skip", "step")):
            write_run(str(root), "l35", k, code, ENGINES_ORDER[k], seed=10 + 2 * k + j)
    rc, out, err = study("formation", root, "--out", tmp_path / "out", "--window", "0.5", "--from", "2.5", "--to", "3")
    assert rc == 0, err
    windows = pd.read_csv(tmp_path / "out" / "formation_windows.csv")
    # the t = 0 frame is left out (0-0.5 s: 4 frames), the last frame, at 3.0 s, opens no full window
    assert set(windows.loc[windows["t0"] == 0, "frames"]) == {4} and set(windows.loc[windows["t0"] > 0, "frames"]) == {5}
    assert windows["t1"].max() == 3.0
    codes = pd.read_csv(tmp_path / "out" / "formation_codes.csv").set_index(["code", "t0"])
    # 1.0-1.5 s: one LAMMPS run on the lattice, the others random; the engines all random
    assert codes.loc[("lammps", 1.0), "above_null"] == pytest.approx(1 / 3)
    assert codes.loc[("lammps", 1.0), "runs"] == 3 and codes.loc[("granular", 1.0), "runs"] == 6
    assert codes.loc[("granular", 1.0), "above_null"] == 0 and codes.loc[("granular", 2.5), "above_null"] == 1
    runs = pd.read_csv(tmp_path / "out" / "formation_runs.csv")
    assert len(runs) == 9 and set(runs["windows"]) == {1}
    # the first window above the null is when each run jumped onto the lattice
    want = {("lammps", k): LAMMPS_ORDERS[k] for k in range(3)} | {(c, k): ENGINES_ORDER[k] for c in ("skip", "step") for k in range(3)}
    assert {(r.code, r.realisation): r.first_above_null for r in runs.itertuples()} == want
    assert {(r.code, r.realisation): r.stays_above_null for r in runs.itertuples()} == want  # and stayed there
    # the jittered lattice's Bragg peak: below N = 36 (a Debye-Waller factor), far above the liquid's
    assert (runs["S_max"] < 36).all() and (runs["S_max"] > 25).all()
    s = pd.read_csv(tmp_path / "out" / "formation_span.csv").set_index("code")
    gap = s.loc["lammps - granular"]
    assert gap["first_above_null"] == pytest.approx(-0.5)
    a = runs.loc[runs["code"] == "lammps", "first_above_null"]
    b = runs.loc[runs["code"] != "lammps", "first_above_null"]
    assert gap["first_above_null_p"] == pytest.approx(scipy_stats.ttest_ind(a, b, equal_var=False).pvalue, rel=1e-6)
    assert gap["psi6_local"] == pytest.approx(0.0, abs=0.05)
    assert s.loc["granular", "ll_contacts"] == pytest.approx(runs.loc[runs["code"] != "lammps", "ll_contacts"].mean(), rel=1e-6)
    assert "| l35 | lammps - granular | 3 / 6 |" in out
    for name in ("formation_psi6.png", "formation_sk.png", "summary.md", "formation_frames.csv"):
        assert (tmp_path / "out" / name).exists()


def test_a_short_run_loses_its_partial_window_and_the_span(tmp_path, study):
    needs_core()
    root = tmp_path / "runs"
    write_run(str(root), "a", 0, "lammps", 0.5, seed=1)
    write_run(str(root), "a", 1, "lammps", 0.5, seed=2)
    write_run(str(root), "a", 0, "skip", 0.5, seed=3, n_frames=12)  # to 1.2 s: 1.0-1.5 s is not full
    rc, out, err = study("formation", root, "--out", tmp_path / "out", "--window", "0.5")
    assert rc == 0, err
    windows = pd.read_csv(tmp_path / "out" / "formation_windows.csv")
    assert windows[windows["code"] == "skip"]["t1"].max() == 1.0
    assert "the span ends at 1 s" in err  # the default span: the shortest run's full windows
    s = pd.read_csv(tmp_path / "out" / "formation_span.csv").set_index("code")
    assert "granular" not in s.index  # one engine only: no pooled code
    rc, _, err = study("formation", root, "--out", tmp_path / "out2", "--window", "0.5", "--from", "1", "--to", "2")
    assert rc == 0 and "does not hold every window of 1-2 s" in err
    assert "skip" not in set(pd.read_csv(tmp_path / "out2" / "formation_runs.csv")["code"])


def test_refusals(tmp_path, study):
    needs_core()
    (tmp_path / "empty").mkdir()
    rc, _, err = study("formation", tmp_path / "empty", "--out", tmp_path / "out")
    assert rc == 2 and "no finished run" in err
    write_run(str(tmp_path / "runs"), "a", 0, "lammps", 1.0, seed=1)
    for args, message in ((("--from", "2", "--to", "1"), "--from must lie below --to"),
                          (("--from", "0.3", "--to", "1"), "--from 0.3 is not a whole number of windows of 0.5 s"),
                          (("--from", "1", "--to", "10"), "no run holds every window of 1-10 s")):
        rc, _, err = study("formation", tmp_path / "runs", "--out", tmp_path / "out", "--window", "0.5", *args)
        assert rc == 2 and message in err, err
