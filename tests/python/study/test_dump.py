import numpy as np

from granular.study import regime
from granular.study.dump import read_dump

FRAME = """ITEM: TIMESTEP
{step}
ITEM: NUMBER OF ATOMS
3
ITEM: BOX BOUNDS pp pp ff
0 0.05
0 0.04
0 0.0035
ITEM: ATOMS id type radius x y z vx vy vz
3 2 0.0005 0.03 0.01 0.001 0 0 0
1 1 0.0015 0.01 0.02 0.002 0.1 0 0
2 1 0.0015 0.02 0.03 0.002 0 0.2 0
"""


def test_frames_sorted_by_id_and_a_truncated_last_frame(tmp_path):
    path = tmp_path / "dump.lammpstrj"
    path.write_text(FRAME.format(step=100) + FRAME.format(step=200) + FRAME.format(step=300)[:-40])
    frames = read_dump(str(path))
    step, cols, box = next(frames)
    assert step == 100 and list(cols["id"]) == [1, 2, 3] and list(cols["type"]) == [1, 1, 2]
    assert box[0] == (0.0, 0.05) and cols["vy"][1] == 0.2
    got = list(regime.dump_frames(str(path)))  # regime stops at the truncated frame
    assert [g[0] for g in got] == [100, 200]
    step, (lx, ly), types, xy = got[1]
    assert (lx, ly) == (0.05, 0.04) and list(types) == [1, 1, 2]
    np.testing.assert_array_equal(xy[0], [0.01, 0.02])
