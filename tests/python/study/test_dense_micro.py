"""granular.study dense-micro: the per-frame heights, wall contacts, overlaps and flatness on a
hand-built frame whose values are known, and the command on a synthetic runs folder whose codes
differ by a known shift of the small spheres' heights."""
import json
import math
import os

import numpy as np
import pandas as pd
import pytest

from granular.study import dense, dense_micro
from test_dense import R_LARGE, R_SMALL, frame, write_dump

A, OMEGA, H = 3.1e-4, 890.0, 3.5e-3


def test_a_hand_built_frame():
    side = 0.01
    t = math.pi / (2 * OMEGA)  # the lower wall at A (1 - cos pi/2) = A
    z_lo = A
    xyz = [[0.002, 0.002, z_lo + R_LARGE - 1e-9],       # on the lower wall
           [0.005, 0.005, z_lo + H - R_LARGE - 1e-5],   # 10 um below the upper wall
           [0.008, 0.008, z_lo + H - R_LARGE + 1e-9],   # on the upper wall
           [0.0002, 0.001, z_lo + 1.5e-3],              # two small spheres across the periodic boundary:
           [side - 0.0007, 0.001, z_lo + 1.5e-3],       # 0.9 mm apart, an overlap of 0.1 mm
           [0.005, 0.0085, z_lo + 1.5e-3]]
    v = np.zeros((6, 3))
    v[:3, 2] = [-1.0, 0.0, 1.0]
    v[3:, 2] = 2.0
    c = frame([1, 1, 1, 2, 2, 2], xyz, v)
    box = [(0.0, side), (0.0, side), (-0.001, 0.00512)]
    m = dense_micro.frame_micro(c, box, t, A, OMEGA, H)
    assert m["height_large"] == pytest.approx((R_LARGE + H - R_LARGE - 1e-5 + H - R_LARGE) / 3, abs=1e-9)
    assert m["wall_lo_large"] == pytest.approx(1 / 3) and m["wall_hi_large"] == pytest.approx(1 / 3)
    assert m["height_small"] == pytest.approx(1.5e-3)
    assert m["wall_lo_small"] == 0 and m["wall_hi_small"] == 0
    assert m["ss_contacts"] == pytest.approx(2 / 3)
    assert m["overlap_ss"] == pytest.approx(1e-4, rel=1e-9)
    assert math.isnan(m["overlap_ll"]) and math.isnan(m["overlap_ls"])
    assert m["flatness_vz_large"] == pytest.approx(1.5)  # -1, 0, 1: <v^4> / <v^2>^2 = (2/3) / (4/9)
    assert math.isnan(m["flatness_vz_small"])  # no spread


def write_run(root, state, k, code, shift, seed, n_frames=20, dt=4e-7, every=250000):
    """A run folder of the dense layout: 16 large spheres on the lower wall and 30 small ones at
    heights drawn about 1.5 mm + shift above it, following the wall's wiggle."""
    folder = os.path.join(root, state, f"r{k}", code)
    rng = np.random.default_rng(seed)
    side = 0.02
    g = (np.arange(4) + 0.5) * side / 4
    large = np.array([[x, y] for x in g for y in g])
    frames = []
    for s in range(1, n_frames + 1):
        t = s * every * dt
        z_lo = A * (1 - math.cos(OMEGA * t))
        small = rng.uniform(0, side, (30, 2))
        z = np.r_[np.full(16, z_lo + R_LARGE - 1e-9), z_lo + 1.5e-3 + shift + rng.normal(0, 1e-4, 30)]
        xyz = np.column_stack([np.r_[large[:, 0], small[:, 0]], np.r_[large[:, 1], small[:, 1]], z])
        frames.append((s * every, frame(np.r_[np.ones(16), np.full(30, 2.0)], xyz, rng.normal(0, 0.05, (46, 3)))))
    write_dump(dense.run_dump(folder, code), frames, (side, side))
    cfg_dir = os.path.join(folder, "bank" if code == "lammps" else f"granular_{code}")
    os.makedirs(cfg_dir, exist_ok=True)
    with open(os.path.join(cfg_dir, "config.json"), "w") as f:
        json.dump({"dt": dt, "amplitude": A, "omega": OMEGA, "H": H}, f)
    with open(os.path.join(folder, "timing.json"), "w") as f:
        json.dump({"wall_s": 1.0}, f)


def test_command_finds_a_shift_of_the_small_spheres_and_nothing_else(tmp_path, study):
    root = tmp_path / "runs"
    for state in ("a", "b"):
        for k in range(4):
            write_run(str(root), state, k, "lammps", -2e-5, seed=100 * k + (state == "b"))
            for j, code in enumerate(("skip", "step")):
                write_run(str(root), state, k, code, 0.0, seed=1000 + 100 * k + 10 * j + (state == "b"))
    rc, out, err = study("dense-micro", root, "--out", tmp_path / "out", "--settle", "1")
    assert rc == 0, err
    runs = pd.read_csv(tmp_path / "out" / "micro_runs.csv")
    assert len(runs) == 2 * 12 * len(dense_micro.OBSERVABLES) and set(runs["frames"]) == {11}  # 1.0-2.0 s
    s = pd.read_csv(tmp_path / "out" / "micro_summary.csv")
    pooled = s[s["kind"] == "pooled"].set_index("observable")
    # the large spheres sit on the lower wall in every code: heights R, all touching it
    large = s[(s["kind"] == "code") & (s["observable"] == "wall_lo_large")]
    assert np.allclose(large["value"], 1.0)
    # the small spheres of LAMMPS lie 20 um lower; per state the error is the scatter of 4 + 8 runs
    h = pooled.loc["height_small"]
    assert h["value"] == pytest.approx(-2e-5, abs=4 * h["err"]) and h["err"] < 5e-6 and h["p"] < 1e-3
    # the velocities are drawn alike in every code: their flatness shows no gap
    assert abs(pooled.loc["flatness_vz_small", "z"]) < 4
    assert "| height_small [um] |" in out and "| overlap_ss [nm] |" in out and (tmp_path / "out" / "micro_summary.md").exists()


def test_a_folder_without_runs_is_refused(tmp_path, study):
    (tmp_path / "empty").mkdir()
    rc, out, err = study("dense-micro", tmp_path / "empty", "--out", tmp_path / "out")
    assert rc == 2 and "no finished run" in err
