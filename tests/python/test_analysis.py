"""granular's readers and analysis against the C++ programs, analytic cases and refusals."""
import json
import math
import pathlib
import shutil
import subprocess
import sys

import numpy as np
import pytest

import granular
from conftest import DATA, SOURCE, run_program


def large_points(frame, large_type=1):
    """The large spheres' xy relative to the box corner, as structure_analysis takes them."""
    sel = frame.types == large_type
    return frame.positions[sel, :2] - frame.box_lo[:2], frame.radii[sel]


def box_of(frame):
    return (frame.box_hi[0] - frame.box_lo[0], frame.box_hi[1] - frame.box_lo[1])


def mean_diameter(radii):
    dsum = 0.0
    for r in radii:  # in the program's order, so that the sum rounds the same
        dsum += 2.0 * r
    return dsum / len(radii)


def g10(x):
    """The program's number format (%.10g)."""
    return "nan" if math.isnan(x) else "%.10g" % x


def csv_rows(path):
    lines = pathlib.Path(path).read_text().splitlines()
    return [line.split(",") for line in lines[1:]]


# --- readers --------------------------------------------------------------------------------

def parse_dump_text(path):
    """An independent reading of a plain `ITEM: ATOMS id ...` dump: per frame, step and rows."""
    frames, lines, i = [], pathlib.Path(path).read_text().splitlines(), 0
    while i < len(lines):
        step, time = None, None
        while not lines[i].startswith("ITEM: ATOMS"):
            if lines[i] == "ITEM: TIMESTEP":
                step = int(lines[i + 1])
            if lines[i] == "ITEM: TIME":
                time = float(lines[i + 1])
            if lines[i] == "ITEM: NUMBER OF ATOMS":
                n = int(lines[i + 1])
            if lines[i].startswith("ITEM: BOX BOUNDS"):
                box = np.array([[float(v) for v in lines[i + 1 + a].split()[:2]] for a in range(3)])
            i += 1
        cols = lines[i].split()[2:]
        rows = np.array([[float(v) for v in lines[i + 1 + k].split()] for k in range(n)])
        rows = rows[np.argsort(rows[:, cols.index("id")], kind="stable")]
        frames.append((step, time, box, dict(zip(cols, rows.T))))
        i += 1 + n
    return frames


@pytest.mark.parametrize("name", ["lammps_dump_fixture.dump", "short_run"])
def test_read_lammps_dump_matches_the_text(name, short_run):
    path = short_run / "dump.lammpstrj" if name == "short_run" else DATA / name
    frames = granular.read_lammps_dump(path)
    expected = parse_dump_text(path)
    assert len(frames) == len(expected) > 0
    for f, (step, time, box, c) in zip(frames, expected):
        assert f.step == step and f.time == time
        np.testing.assert_array_equal(f.box_lo, box[:, 0])
        np.testing.assert_array_equal(f.box_hi, box[:, 1])
        np.testing.assert_array_equal(f.ids, c["id"].astype(np.int64))
        np.testing.assert_array_equal(f.types, c["type"].astype(int))
        np.testing.assert_array_equal(f.radii, c["radius"])
        np.testing.assert_array_equal(f.positions, np.column_stack([c["x"], c["y"], c["z"]]))
        np.testing.assert_array_equal(f.velocities, np.column_stack([c["vx"], c["vy"], c["vz"]]))
        assert len(f) == len(c["id"]) and f.positions.shape == (len(f), 3)


def test_read_lammps_dump_variant_columns():
    """ITEM: TIME, diameter instead of radius, scaled coordinates and no velocities."""
    f = granular.read_lammps_dump(DATA / "lammps_dump_variant.dump")[0]
    assert f.time == 0.0
    assert f.columns[:3] == ["id", "type", "diameter"]
    assert f.radii[0] == 0.0015 and f.velocities is None
    assert f.positions[0, 0] == pytest.approx(0.05 * 0.03, rel=1e-15)


def test_results_are_read_only(short_run):
    f = granular.read_lammps_dump(short_run / "dump.lammpstrj")[0]
    with pytest.raises(ValueError):
        f.positions[0, 0] = 1.0
    xy, _ = large_points(f)
    h = granular.Hexatic().compute(box=box_of(f), points=xy)
    with pytest.raises(ValueError):
        h.particle_order[0] = 0


def test_read_lammps_data_matches_the_program(short_run):
    d = granular.read_lammps_data(short_run / "initial.data")
    lines = (short_run / "initial.data").read_text().splitlines()
    atoms = lines.index("Atoms # sphere")
    n = len(d)
    rows = np.array([[float(v) for v in line.split()] for line in lines[atoms + 2:atoms + 2 + n]])
    np.testing.assert_array_equal(d.ids, rows[:, 0].astype(np.int64))
    np.testing.assert_array_equal(d.types, rows[:, 1].astype(int))
    np.testing.assert_array_equal(d.radii, 0.5 * rows[:, 2])
    np.testing.assert_array_equal(d.densities, rows[:, 3])
    np.testing.assert_array_equal(d.positions, rows[:, 4:7])
    np.testing.assert_array_equal(d.box_hi[:2], [0.02, 0.02])
    assert d.step == 0 and d.time is None


# --- the analysis against structure_analysis -------------------------------------------------

@pytest.fixture(scope="module")
def program_analysis(short_run, tmp_path_factory):
    out = tmp_path_factory.mktemp("analysis")
    run_program("structure_analysis", "--type", 1, "--local-psi6", "--quiet", "--out", out, short_run / "dump.lammpstrj")
    return out


@pytest.fixture(scope="module")
def module_analysis(short_run):
    """The same work as structure_analysis --type 1, frame by frame from Python."""
    frames = granular.read_lammps_dump(short_run / "dump.lammpstrj")
    d = mean_diameter(large_points(frames[0])[1])
    hex_, rdf, sk = granular.Hexatic(), granular.RDF(bin_width=0.02, diameter=d), granular.StructureFactor(k_max=20.0, diameter=d)
    for k, f in enumerate(frames):
        xy, _ = large_points(f)
        hex_.compute(box=box_of(f), points=xy, reset=k == 0)
        rdf.compute(box=box_of(f), points=xy, reset=k == 0)
        sk.compute(box=box_of(f), points=xy, reset=k == 0)
    return frames, d, hex_, rdf, sk


def test_psi6_equals_the_program(program_analysis, module_analysis):
    frames, d, h, _, _ = module_analysis
    s = json.loads((program_analysis / "summary.json").read_text())
    assert s["frames"] == h.frames == len(frames) and s["diameter"] == d
    assert abs(h.mean_order - s["psi6"]["mean"]) <= 1e-12
    assert abs(h.order_stderr - s["psi6"]["stderr"]) <= 1e-12
    assert h.null.p95 == s["psi6"]["patch_null"]["p95"] and h.null.mean == s["psi6"]["patch_null"]["mean"]
    assert h.particle_null.p95 == s["psi6"]["null"]["p95"]
    assert h.null.fraction_above == s["psi6"]["patch_null"]["fraction_frames_above_p95"]
    assert [r[1] for r in csv_rows(program_analysis / "psi6.csv")] == [g10(v) for v in h.orders]
    # the dump's ITEM: TIME gives the program its times without --dt
    assert s["time_unit"] == "ITEM: TIME"
    assert [r[0] for r in csv_rows(program_analysis / "psi6.csv")] == [g10(f.time) for f in frames]
    assert all(f.time == pytest.approx(f.step * 3e-7, rel=1e-15) for f in frames)
    local = csv_rows(program_analysis / "psi6_local.csv")
    assert [(r[3], r[4], int(r[6])) for r in local] == [
        (g10(z.real), g10(z.imag), n) for z, n in zip(h.particle_order, h.neighbor_counts)]


def test_rdf_equals_the_program(program_analysis, module_analysis):
    _, _, _, rdf, _ = module_analysis
    rows = csv_rows(program_analysis / "rdf.csv")
    assert rows == [[g10(r), g10(g), g10(e)] for r, g, e in zip(rdf.bin_centers, rdf.rdf, rdf.rdf_err)]


def test_structure_factor_equals_the_program(program_analysis, module_analysis):
    _, _, _, _, sk = module_analysis
    rows = csv_rows(program_analysis / "sk.csv")
    assert rows == [[g10(kx), g10(ky), g10(sk.S[i, j])] for i, kx in enumerate(sk.kx) for j, ky in enumerate(sk.ky)]
    radial = csv_rows(program_analysis / "sk_radial.csv")
    assert radial == [[g10(k), g10(s), g10(e), str(m)] for k, s, e, m in
                      zip(sk.k_radial, sk.S_radial, sk.S_radial_err, sk.radial_modes)]
    peak = json.loads((program_analysis / "summary.json").read_text())["sk"]["peak"]
    S = np.where((sk.kx[:, None] == 0) & (sk.ky[None, :] == 0), -1.0, sk.S)
    i, j = np.unravel_index(np.argmax(S), S.shape)
    assert (sk.kx[i], sk.ky[j], S[i, j]) == (peak["kx"], peak["ky"], peak["S"])


def test_cross_rdf_equals_the_program(short_run, tmp_path):
    run_program("structure_analysis", "--type", 1, "--pair", "ls", "--quiet", "--out", tmp_path, short_run / "dump.lammpstrj")
    frames = granular.read_lammps_dump(short_run / "dump.lammpstrj")
    d = mean_diameter(large_points(frames[0])[1])
    rdf = granular.RDF(bin_width=0.02, diameter=d)
    for k, f in enumerate(frames):
        small = f.positions[f.types != 1, :2] - f.box_lo[:2]
        rdf.compute(box=box_of(f), points=large_points(f)[0], query_points=small, reset=k == 0)
    assert csv_rows(tmp_path / "rdf.csv") == [[g10(r), g10(g), g10(e)] for r, g, e in
                                              zip(rdf.bin_centers, rdf.rdf, rdf.rdf_err)]


# --- analytic cases ---------------------------------------------------------------------------

def triangular_lattice(nx, ny, a=1.0):
    """nx x ny points of a triangular lattice filling a periodic (nx a) x (ny a sqrt(3)/2) box."""
    h = a * math.sqrt(3.0) / 2.0
    pts = [((i + 0.5 * (j % 2)) * a, j * h) for j in range(ny) for i in range(nx)]
    return np.array(pts), (nx * a, ny * h)


def test_triangular_lattice_has_psi6_one():
    pts, box = triangular_lattice(12, 14)
    h = granular.Hexatic().compute(box=box, points=pts + 0.1)
    assert abs(h.order - 1.0) < 1e-12
    np.testing.assert_allclose(np.abs(h.particle_order), 1.0, atol=1e-12)
    assert (h.neighbor_counts == 6).all()
    assert h.order > h.null.p95  # a perfect lattice is ordered against its null


def test_square_lattice_has_psi6_zero():
    pts = np.array([(i + 0.5, j + 0.5) for i in range(10) for j in range(10)], dtype=float)
    h = granular.Hexatic().compute(box=(10.0, 10.0), points=pts)
    assert h.order < 1e-12 and (h.neighbor_counts == 4).all()


def test_uniform_random_points_have_g_one_within_their_error():
    rng = np.random.default_rng(7)
    n, frames = 400, 64
    rdf = granular.RDF(bin_width=0.02, r_max=0.5)
    for k in range(frames):
        rdf.compute(box=(1.0, 1.0), points=rng.random((n, 2)), reset=k == 0)
    ideal = (n - 1) / n  # ordered pairs i != j over N^2 (rdf.hpp)
    z = (rdf.rdf[5:] - ideal) / rdf.rdf_err[5:]  # bins with r > 0.1: enough pairs per frame
    assert np.mean(np.abs(z) < 3.0) >= 0.95
    assert abs(np.mean(z)) < 3.0 / math.sqrt(len(z))
    assert np.all(np.isfinite(rdf.rdf_err[5:])) and rdf.frames == frames


def test_structure_factor_equals_the_direct_sum():
    rng = np.random.default_rng(3)
    pts, box, n_max = rng.random((50, 2)) * [2.0, 1.5], (2.0, 1.5), 6
    sk = granular.StructureFactor(n_max=n_max).compute(box=box, points=pts)
    kx = 2 * np.pi * np.arange(-n_max, n_max + 1) / box[0]
    ky = 2 * np.pi * np.arange(-n_max, n_max + 1) / box[1]
    np.testing.assert_allclose(sk.kx, kx, rtol=1e-15)
    phase = kx[:, None, None] * pts[None, None, :, 0] + ky[None, :, None] * pts[None, None, :, 1]
    direct = np.abs(np.exp(-1j * phase).sum(axis=2)) ** 2 / len(pts)
    assert np.max(np.abs(sk.S - direct)) / np.max(direct) < 1e-9  # 2 exp(-2 pi 12 / 3) ~ 2e-11


def test_uniform_random_points_have_s_one():
    rng = np.random.default_rng(11)
    sk = granular.StructureFactor(n_max=10)
    for k in range(32):
        sk.compute(box=(1.0, 1.0), points=rng.random((500, 2)), reset=k == 0)
    z = (sk.S_radial - 1.0) / sk.S_radial_err
    assert np.mean(np.abs(z) < 3.0) >= 0.9


# --- refusals ---------------------------------------------------------------------------------

@pytest.mark.parametrize("make, message", [
    (lambda: granular.RDF(bin_width=0.0), "bin_width must be positive"),
    (lambda: granular.RDF(bin_width=0.1, r_max=-1.0), "r_max must be >= 0"),
    (lambda: granular.RDF(bin_width=0.1, diameter=0.0), "diameter must be positive"),
    (lambda: granular.StructureFactor(), "exactly one of n_max"),
    (lambda: granular.StructureFactor(n_max=4, k_max=3.0), "exactly one of n_max"),
    (lambda: granular.StructureFactor(n_max=0), "n_max = 0 must be >= 1"),
    (lambda: granular.StructureFactor(n_max=4, spread=40), "spread must be in"),
    (lambda: granular.StructureFactor(k_max=-2.0), "must be positive"),
])
def test_bad_options_are_refused(make, message):
    with pytest.raises(ValueError, match=message):
        make()


@pytest.mark.parametrize("box, points, message", [
    ((1.0, -1.0), np.zeros((3, 2)), "finite and positive"),
    ((1.0, float("nan")), np.zeros((3, 2)), "finite and positive"),
    ((1.0, 1.0, 1.0), np.zeros((3, 2)), r"box must be \(Lx, Ly\)"),
    ((1.0, 1.0), np.zeros((3, 4)), r"shape \(3, 4\)"),
    ((1.0, 1.0), np.zeros(3), "got 1 dimensions"),
    ((1.0, 1.0), np.zeros((0, 2)), "empty"),
    ((1.0, 1.0), np.array([[0.1, 0.2], [np.nan, 0.3]]), "non-finite position"),
])
@pytest.mark.parametrize("make", [lambda: granular.Hexatic(), lambda: granular.RDF(bin_width=0.05),
                                  lambda: granular.StructureFactor(n_max=3)])
def test_bad_points_and_boxes_are_refused(make, box, points, message):
    with pytest.raises(ValueError, match=message):
        make().compute(box=box, points=points)


def test_rdf_range_beyond_half_the_box_is_refused():
    with pytest.raises(ValueError, match="r_max exceeds half the box side"):
        granular.RDF(bin_width=0.01, r_max=0.6).compute(box=(1.0, 1.0), points=np.random.rand(10, 2))


def test_structure_factor_refuses_a_changed_box():
    sk = granular.StructureFactor(n_max=3).compute(box=(1.0, 1.0), points=np.random.rand(10, 2))
    with pytest.raises(ValueError, match="the box changed"):
        sk.compute(box=(2.0, 1.0), points=np.random.rand(10, 2), reset=False)


@pytest.mark.parametrize("obj, attr", [(granular.Hexatic(), "order"), (granular.RDF(bin_width=0.1), "rdf"),
                                       (granular.StructureFactor(n_max=2), "S")])
def test_results_before_compute_are_refused(obj, attr):
    with pytest.raises(ValueError, match="call compute"):
        getattr(obj, attr)


def test_missing_and_malformed_files_are_refused(tmp_path):
    with pytest.raises(FileNotFoundError):
        granular.read_lammps_dump(tmp_path / "no_such.dump")
    with pytest.raises(FileNotFoundError):
        granular.read_lammps_data(tmp_path / "no_such.data")
    lines = (DATA / "lammps_dump_fixture.dump").read_text().splitlines()
    (tmp_path / "truncated.dump").write_text("\n".join(lines[:34]) + "\n")
    with pytest.raises(ValueError, match=r"truncated.dump:34:.*truncated"):
        granular.read_lammps_dump(tmp_path / "truncated.dump")
    (tmp_path / "empty.dump").write_text("")
    with pytest.raises(ValueError, match="no frame"):
        granular.read_lammps_dump(tmp_path / "empty.dump")
    (tmp_path / "bad.data").write_text("title\n\n2 atoms\n\nAtoms # sphere\n\n1 1 x 1000 0 0 0\n")
    with pytest.raises(ValueError, match="bad.data"):
        granular.read_lammps_data(tmp_path / "bad.data")


def test_package_imports_without_the_extension(tmp_path):
    """granular.study must work without _core: compiled names fail only when used, naming the build."""
    shutil.copytree(pathlib.Path(granular.__file__).parent, tmp_path / "granular",
                    ignore=shutil.ignore_patterns("_core*", "__pycache__"))
    code = ("import granular\n"
            "try:\n    granular.Hexatic\nexcept ImportError as e:\n    print('ImportError:', e)\n")
    r = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, cwd=tmp_path,
                       env={"PYTHONPATH": str(tmp_path)})
    assert r.returncode == 0, r.stderr
    assert "ImportError:" in r.stdout and "cmake --build build --target granular_python" in r.stdout
