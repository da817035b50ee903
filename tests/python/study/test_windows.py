"""split_windows: the frames of a dump go to their time windows whole, ITEM: TIME included; window_frame
reads a windows.csv as Python parses each number."""
import pandas as pd
import pytest
from conftest import constant_run, write_windows

from granular.study.windows import check_states, split_windows, window_frame


def _frame(step, time=None):
    head = f"ITEM: TIME\n{time:.16g}\n" if time is not None else ""
    return (head + f"ITEM: TIMESTEP\n{step}\nITEM: NUMBER OF ATOMS\n2\nITEM: BOX BOUNDS pp pp ff\n"
            "0 0.05\n0 0.05\n0 0.0035\nITEM: ATOMS id type radius x y z vx vy vz\n"
            "1 1 0.0015 0.01 0.01 0.0015 0 0 0\n2 1 0.0015 0.0129 0.01 0.0015 0 0 0\n")


def _split(tmp_path, with_time):
    dump = tmp_path / "dump.lammpstrj"
    frames = [_frame(n, n * 0.5 if with_time else None) for n in range(5)]
    dump.write_text("".join(frames))
    files, contacts = split_windows(str(dump), 0.5, [(0.0, 1.0), (1.0, 2.0)], str(tmp_path / "w"))
    return frames, {w: open(f).read() for w, f in files.items()}, contacts


def test_frames_with_time_stay_whole(tmp_path):
    frames, text, contacts = _split(tmp_path, with_time=True)
    assert text[(0.0, 1.0)] == frames[0] + frames[1]
    assert text[(1.0, 2.0)] == frames[2] + frames[3]
    assert contacts[(0.0, 1.0)] == 1.0  # the two large spheres overlap: one contact each


def test_frames_without_time_as_before(tmp_path):
    frames, text, _ = _split(tmp_path, with_time=False)
    assert text[(0.0, 1.0)] == frames[0] + frames[1]
    assert text[(1.0, 2.0)] == frames[2] + frames[3]


def test_window_frame_parses_as_python_float(tmp_path):
    """Each cell is the float Python parses from its text, bit for bit: pandas' own C parser gives
    0.00651592972722763 one last bit off."""
    text = ["0.00651592972722763", "0.06958328667684435", "0.007215400323407826"]
    path = write_windows(str(tmp_path), "s", {"p": constant_run(0.2, 0.8, 3, 0, 3)})
    rows = open(path).read().splitlines()
    header = rows[0].split(",")
    at = header.index("psi6")
    rows[1:] = [",".join(text[i] if j == at else c for j, c in enumerate(r.split(","))) for i, r in enumerate(rows[1:])]
    open(path, "w").write("\n".join(rows) + "\n")
    frame = window_frame(path)
    assert list(frame["psi6"]) == [float(t) for t in text]
    assert list(pd.read_csv(path)["psi6"]) != [float(t) for t in text]  # why the reader does not use it
    assert frame["seed"].tolist() == [3.0] * 3 and frame["phi_large"].dtype == float
    assert frame["T_h_large"].isna().all()  # a column the file lacks: NaN


def test_window_frame_refuses_rows_without_state(tmp_path):
    path = write_windows(str(tmp_path), "s", {"p": constant_run("", 0.8, 1, 0, 2)})
    with pytest.raises(SystemExit, match="the rows of p have no phi_large"):
        check_states(window_frame(path), path)
