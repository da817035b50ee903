"""granular.study ring frames: the angular harmonics of S(k) on its first ring, on synthetic
frames whose symmetry is known (a triangular lattice, 8- and 12-fold density waves, uniform
random points), and its refusals."""
import numpy as np
import pytest

from conftest import read_rows


def write_dump(path, xy, box, radius, types=None, step=1000):
    """A one-frame dump as vibrated_mixture writes it (ITEM: ATOMS id type radius x y z vx vy vz)."""
    n = len(xy)
    types = np.ones(n, int) if types is None else types
    radius = np.broadcast_to(radius, (n,))
    with open(path, "w") as f:
        f.write(f"ITEM: TIMESTEP\n{step}\nITEM: NUMBER OF ATOMS\n{n}\nITEM: BOX BOUNDS pp pp ff\n")
        f.write(f"0 {box[0]:.10g}\n0 {box[1]:.10g}\n0 0.0035\nITEM: ATOMS id type radius x y z vx vy vz\n")
        for i in range(n):
            f.write(f"{i + 1} {types[i]} {radius[i]:.9g} {xy[i, 0]:.9g} {xy[i, 1]:.9g} 0.001 0 0 0\n")
    return path


def triangular(nx, ny, a, jitter, rng):
    """A triangular lattice of spacing a filling a periodic nx a by ny a sqrt(3)/2 box (ny even),
    each point moved by a Gaussian of standard deviation jitter a."""
    i, j = np.meshgrid(np.arange(nx), np.arange(ny), indexing="ij")
    xy = np.column_stack([(i + 0.5 * (j % 2)).ravel() * a, j.ravel() * a * np.sqrt(3) / 2])
    return xy + rng.normal(0, jitter * a, xy.shape), (nx * a, ny * a * np.sqrt(3) / 2)


def density_wave(n, L, q, folds, rng):
    """n points drawn (by rejection) from the density 1 + sum_j cos(q_j.r) / (folds / 2) with the
    folds / 2 wave vectors q_j of length q at angles 360 j / folds degrees, each rounded to the
    box's nearest allowed k: S(k) has `folds` spots on the ring |k| = q."""
    angles = 2 * np.pi * np.arange(folds // 2) / folds
    qs = np.round(np.column_stack([np.cos(angles), np.sin(angles)]) * q * L / (2 * np.pi)) * 2 * np.pi / L
    out = np.empty((0, 2))
    while len(out) < n:
        r = rng.uniform(0, L, (4 * n, 2))
        rho = 1 + np.cos(r @ qs.T).sum(1) / (folds / 2)
        out = np.vstack([out, r[rng.uniform(0, 2, len(r)) < rho]])
    return out[:n]


def harmonics(study, tmp_path, dump, *extra):
    out = tmp_path / "ring.csv"
    rc, stdout, err = study("ring", "frames", dump, "--out", out, "--m", 4, 5, 6, 8, 10, 12, *extra)
    assert rc == 0, err
    return read_rows(out)


def test_a_triangular_lattice_has_six_and_twelve_fold_rings_and_no_eight(tmp_path, study):
    rng = np.random.default_rng(3)
    a = 1e-3
    xy, box = triangular(40, 46, a, 0.03, rng)
    row, = harmonics(study, tmp_path, write_dump(tmp_path / "tri.dump", xy, box, 0.5 * a))
    assert row["species"] == "all" and int(row["n"]) == 40 * 46
    assert abs(float(row["k0_d"]) - 4 * np.pi / np.sqrt(3)) < float(row["bin_d"])  # the first Bragg ring
    assert float(row["A6"]) > 0.95 and float(row["A12"]) > 0.9
    for m in (4, 8, 10):
        assert float(row[f"A{m}"]) < 0.05, (m, row[f"A{m}"])
    assert float(row["A5"]) < 1e-9  # Friedel: S(-k) = S(k)


@pytest.mark.parametrize("folds, high, low", [(12, (12,), (4, 6, 8, 10)), (8, (8,), (4, 6, 10, 12))])
def test_an_n_fold_pattern_shows_its_own_m_and_not_six(folds, high, low, tmp_path, study):
    rng = np.random.default_rng(folds)
    L, d = 0.03, 1e-3
    xy = density_wave(20000, L, 6.0 / d, folds, rng)
    row, = harmonics(study, tmp_path, write_dump(tmp_path / "wave.dump", xy, (L, L), 0.5 * d), "--draws", 10)
    assert abs(float(row["k0_d"]) - 6.0) <= float(row["bin_d"])
    for m in high:
        assert float(row[f"A{m}"]) > 0.5, (m, row[f"A{m}"])
    for m in low:
        null, sd = float(row[f"null{m}"]), float(row[f"null_sd{m}"])
        assert float(row[f"A{m}"]) < null + 4 * sd, (m, row[f"A{m}"], null, sd)


def test_uniform_random_points_lie_at_the_null_level_in_every_harmonic(tmp_path, study):
    rng = np.random.default_rng(11)
    L, d = 0.05, 3e-3
    types = np.where(np.arange(3000) < 200, 1, 2)
    radius = np.where(types == 1, 1.5e-3, 0.5e-3)
    xy = rng.uniform(0, L, (3000, 2))
    rows = harmonics(study, tmp_path, write_dump(tmp_path / "gas.dump", xy, (L, L), radius, types), "--draws", 40)
    assert [r["species"] for r in rows] == ["large", "small"]
    assert [int(r["n"]) for r in rows] == [200, 2800]
    for r in rows:
        for m in (4, 6, 8, 10, 12):
            null, sd = float(r[f"null{m}"]), float(r[f"null_sd{m}"])
            assert sd > 0 and abs(float(r[f"A{m}"]) - null) < 3.5 * sd, (r["species"], m, r[f"A{m}"], null, sd)


def test_a_run_folder_gives_its_state_point_and_time(tmp_path, study):
    import json
    rng = np.random.default_rng(5)
    folder = tmp_path / "run"
    folder.mkdir()
    json.dump({"seed": 7, "phi_large": 0.55, "phi_small": 0.8, "d_large": 3e-3, "d_small": 1e-3, "size_spread": 0,
               "L": 0.05, "dt": 4e-7}, open(folder / "config.json", "w"))
    write_dump(folder / "dump.lammpstrj", rng.uniform(0, 0.05, (300, 2)), (0.05, 0.05), 1.5e-3, step=250000)
    row, = harmonics(study, tmp_path, folder)
    assert (row["seed"], row["phi_small"], row["step"], row["t"]) == ("7", "0.8", "250000", "0.1")


@pytest.mark.parametrize("args, message", [
    (["--m", "0"], "'0': m must be a whole number in [1, 24]"),
    (["--m", "25"], "'25': m must be a whole number in [1, 24]"),
    (["--m", "6.5"], "'6.5': m must be a whole number in [1, 24]"),
    (["--k-range", "9", "3"], "--k-range 9 3: needs 0 < LO < HI"),
    (["--k-range", "0", "3"], "argument --k-range: 0 must be > 0"),
    (["--ring-width", "0"], "argument --ring-width: 0 must be > 0"),
    (["--draws", "0"], "argument --draws: 0 must be >= 1"),
    (["--k-range", "0.1", "0.2"], "--k-range 0.1 0.2: no allowed k of the box in it (grid step 0.628 in k d)"),
])
def test_bad_options_exit_2_naming_the_value_and_range(args, message, tmp_path, study):
    dump = write_dump(tmp_path / "x.dump", np.zeros((3, 2)) + [[0, 0], [1e-3, 0], [0, 1e-3]], (0.01, 0.01), 5e-4)
    rc, _, err = study("ring", "frames", dump, "--out", tmp_path / "o.csv", *args)
    assert rc == 2 and message in err, (rc, err)


def test_an_empty_frame_or_a_lone_sphere_is_refused(tmp_path, study):
    empty = write_dump(tmp_path / "empty.dump", np.zeros((0, 2)), (0.01, 0.01), 5e-4)
    rc, _, err = study("ring", "frames", empty, "--out", tmp_path / "o.csv")
    assert rc == 2 and "the frame holds 0 spheres; the ring needs N >= 2 per species" in err, err
    lone = write_dump(tmp_path / "lone.dump", np.array([[0, 0], [1e-3, 0], [0, 1e-3]]), (0.01, 0.01),
                      np.array([1e-3, 5e-4, 5e-4]), np.array([1, 2, 2]))
    rc, _, err = study("ring", "frames", lone, "--out", tmp_path / "o.csv")
    assert rc == 2 and "1 sphere(s) of species large; the ring needs N >= 2" in err, err
    rc, _, err = study("ring", "frames", tmp_path / "missing", "--out", tmp_path / "o.csv")
    assert rc == 2 and "no dump" in err, err
    assert not (tmp_path / "o.csv").exists()


def test_banks_refuses_a_missing_program_or_series(tmp_path, study):
    rc, _, err = study("ring", "banks", "--series", "s", "--banks", tmp_path, "--program", tmp_path / "none",
                       "--out", tmp_path / "o.csv")
    assert rc == 2 and f"--program {tmp_path / 'none'}: not an executable" in err, err
    rc, _, err = study("ring", "banks", "--series", "s", "--banks", tmp_path, "--program", "/bin/true",
                       "--out", tmp_path / "o.csv")
    assert rc == 2 and f"--series s: no folder {tmp_path / 's'} of banked states" in err, err
