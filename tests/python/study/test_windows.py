"""split_windows: the frames of a dump go to their time windows whole, ITEM: TIME included."""
from granular.study.windows import split_windows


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
