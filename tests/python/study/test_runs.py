import struct

import pytest

from granular.study import runs
from conftest import write_run


def test_a_run_whose_dt_does_not_divide_t_end_reaches_t_end():
    dt = 3.283e-7
    steps = round(10 / dt)
    s = runs.RunState(steps, steps * dt, dt, 0.0, 1.0)
    assert s.time < 10 and s.reach >= 10
    from granular.study.windows import whole_windows
    assert list(whole_windows(s.dump_from, s.reach, 1.0)) == list(range(1, 10))
    assert s.ends_at(10) and not s.ends_at(10 - dt)
    mid = runs.RunState(steps - 1, (steps - 1) * dt, dt, 0.0, 1.0)  # one step short: 9-10 s not yet whole
    assert list(whole_windows(mid.dump_from, mid.reach, 1.0)) == list(range(1, 9))


def test_a_run_continued_from_the_step_nearest_a_whole_second_holds_that_window():
    # the bank of 45 s at dt = 3.7185e-7 s is step 121016539, at 45.000000027 s: the continuation's
    # dump starts there and holds 45-46 s (the step nearest 45 s is the window's first frame)
    dt = 3.7185e-7
    banked = round(45 / dt)
    assert banked * dt > 45
    steps = round(47 / dt)
    s = runs.RunState(steps, steps * dt, dt, banked * dt, 1.0)
    from granular.study.windows import whole_windows
    assert list(whole_windows(s.begins, s.reach, 1.0)) == [45, 46]
    later = runs.RunState(steps, steps * dt, dt, (banked + 1) * dt, 1.0)  # one step after it: 45-46 s is not whole
    assert list(whole_windows(later.begins, later.reach, 1.0)) == [46]


def test_state_point_and_seed_come_from_config_json(tmp_path):
    # the folder's name says another point and seed: the config is what counts
    folder = write_run(str(tmp_path / "pl0.2_ps0.8_s1"), 0.55, 0.45, 151, steps=250000, dt=4e-7)
    assert runs.run_point(folder) == (0.55, 0.45, 151)
    state = runs.run_state(folder)
    assert state.steps == 250000 and state.time == pytest.approx(0.1)
    assert runs.run_point(str(tmp_path / "nothing")) is None


def test_a_file_that_is_not_a_checkpoint_is_refused(tmp_path):
    p = tmp_path / "checkpoint.bin"
    p.write_bytes(b"NOTACKPT" + struct.pack("<qqq", 0, 0, 5))
    with pytest.raises(ValueError, match="not a granular checkpoint"):
        runs.checkpoint_step(str(p))
    p.write_bytes(b"GRN")
    with pytest.raises(ValueError, match="not a granular checkpoint"):
        runs.checkpoint_step(str(p))


def test_run_cost_from_a_summary():
    c = runs.run_cost({"wall_seconds": 7200.0, "threads": 2, "particles": {"large": 10, "small": 30},
                       "time": 12.0, "steps": 100, "free_flight": {"mode": "skip"}, "ns_per_particle_step": 3.21})
    assert c["core_hours"] == "4" and c["particles"] == 40 and c["free_flight"] == "skip" and c["steps"] == 100
