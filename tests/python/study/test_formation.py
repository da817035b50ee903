"""granular.study formation on synthetic runs whose large spheres jump from random places onto a
triangular lattice at a known time per code: the windows, the span's values, the S(k) peak of
the lattice (N_l, its Bragg peak) and the gap between codes. Needs the compiled module."""
import json
import os

import numpy as np
import pandas as pd
import pytest

from granular.study import dense
from test_dense import R_LARGE, frame, needs_core, triangular_lattice, write_dump

EVERY, DT = 250000, 4e-7  # frames 0.1 s apart


def write_run(root, state, k, code, t_order, seed, n_frames=30):
    """36 large spheres at random places until t_order, on a lattice from then on."""
    folder = os.path.join(root, state, f"r{k}", code)
    rng = np.random.default_rng(seed)
    xy, sides = triangular_lattice(6, 6)
    frames = []
    for s in range(1, n_frames + 1):
        t = s * EVERY * DT
        pts = xy if t >= t_order - 1e-9 else rng.uniform(0, 1, xy.shape) * sides
        frames.append((s * EVERY, frame(np.ones(len(pts)), np.column_stack([pts, np.full(len(pts), R_LARGE)]))))
    write_dump(dense.run_dump(folder, code), frames, sides)
    cfg_dir = os.path.join(folder, "bank" if code == "lammps" else f"granular_{code}")
    os.makedirs(cfg_dir, exist_ok=True)
    with open(os.path.join(cfg_dir, "config.json"), "w") as f:
        json.dump({"dt": DT}, f)
    with open(os.path.join(folder, "timing.json"), "w") as f:
        json.dump({"wall_s": 1.0}, f)


def test_formation_times_windows_and_the_lattice_peak(tmp_path, study):
    needs_core()
    root = tmp_path / "runs"
    for k in range(3):
        write_run(str(root), "l35", k, "lammps", 1.0, seed=k)
        for j, code in enumerate(("skip", "step")):
            write_run(str(root), "l35", k, code, 1.5, seed=10 + 2 * k + j)
    rc, out, err = study("formation", root, "--out", tmp_path / "out", "--window", "0.5", "--from", "2", "--to", "3")
    assert rc == 0, err
    codes = pd.read_csv(tmp_path / "out" / "formation_codes.csv").set_index(["code", "t0"])
    # 1.0-1.5 s: LAMMPS's lattice (Psi6 = 1 in every frame), the engines still random
    assert codes.loc[("lammps", 1.0), "psi6"] == pytest.approx(1.0, abs=1e-9)
    assert codes.loc[("lammps", 1.0), "runs"] == 3 and codes.loc[("granular", 1.0), "runs"] == 6
    assert codes.loc[("granular", 1.0), "psi6"] < 0.5 and codes.loc[("granular", 1.5), "psi6"] == pytest.approx(1.0, abs=1e-9)
    assert codes.loc[("lammps", 1.0), "above_null"] == 1.0
    runs = pd.read_csv(tmp_path / "out" / "formation_runs.csv")
    assert len(runs) == 9 and set(runs["frames"]) == {11}  # 2.0 to 3.0 s
    # the lattice's Bragg peak: S = |sum_j exp(i k r_j)|^2 / N = N at a reciprocal lattice vector
    assert np.allclose(runs["S_max"], 36.0, rtol=1e-9)
    assert (runs.loc[runs["code"] == "lammps", "first_above_null"] <= 1.0 + 1e-9).all()
    s = pd.read_csv(tmp_path / "out" / "formation_span.csv").set_index("code")
    assert s.loc["lammps - granular", "psi6"] == pytest.approx(0.0, abs=1e-9)
    assert s.loc["granular", "psi6"] == pytest.approx(1.0, abs=1e-9) and str(s.loc["granular", "runs"]) == "6"
    assert "| l35 | lammps - granular | 3 / 6 |" in out
    for name in ("formation_psi6.png", "formation_sk.png", "summary.md", "formation_frames.csv"):
        assert (tmp_path / "out" / name).exists()


def test_an_empty_span_and_a_folder_without_runs_are_refused(tmp_path, study):
    needs_core()
    (tmp_path / "empty").mkdir()
    rc, _, err = study("formation", tmp_path / "empty", "--out", tmp_path / "out")
    assert rc == 2 and "no finished run" in err
    write_run(str(tmp_path / "runs"), "a", 0, "lammps", 1.0, seed=1)
    rc, _, err = study("formation", tmp_path / "runs", "--out", tmp_path / "out", "--from", "2", "--to", "1")
    assert rc == 2 and "--from must lie below --to" in err
