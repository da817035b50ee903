"""granular.VibratedMixture against the program vibrated_mixture: the same options give the same
outputs byte for byte, however the run is cut into run() calls, checkpoints and resumes; Ctrl-C,
callbacks, sentinels and every refusal."""
import json
import os
import signal
import threading

import numpy as np
import pytest

import granular
from conftest import SHORT_RUN, cli_options, run_program

SAME_BYTES = ["dump.lammpstrj", "series.csv", "initial.data"]


def assert_same_outputs(run_dir, program_dir):
    for name in SAME_BYTES:
        assert (run_dir / name).read_bytes() == (program_dir / name).read_bytes(), name
    mine, theirs = (json.loads((d / "config.json").read_text()) for d in (run_dir, program_dir))
    mine.pop("out"), theirs.pop("out")
    assert mine == theirs


def test_a_run_writes_the_program_outputs(short_run, tmp_path):
    m = granular.VibratedMixture(**SHORT_RUN, out=tmp_path / "run")
    assert m.time == 0.0 and m.step == 0
    assert m.run() is m
    assert m.step == 20000 and m.time == pytest.approx(0.006, rel=1e-12)
    assert_same_outputs(tmp_path / "run", short_run)
    summary = json.loads((tmp_path / "run" / "summary.json").read_text())
    program = json.loads((short_run / "summary.json").read_text())
    assert summary["finished"] and summary["temperature"] == program["temperature"]
    assert summary["contacts_per_particle"] == program["contacts_per_particle"]


def test_the_state_is_the_dump_last_frame(short_run):
    m = granular.VibratedMixture.resume(short_run)  # at t-end already: no step to make
    last = granular.read_lammps_dump(short_run / "dump.lammpstrj")[-1]
    assert last.step == m.step == 20000
    nine_digits = np.vectorize(lambda x: float("%.9g" % x))  # the dump's format
    np.testing.assert_array_equal(nine_digits(m.positions), last.positions)
    np.testing.assert_array_equal(nine_digits(m.velocities), last.velocities)
    np.testing.assert_array_equal(nine_digits(m.radii), last.radii)
    np.testing.assert_array_equal(m.species + 1, last.types)
    assert m.box == (0.02, 0.02) and m.options["seed"] == 3


def test_runs_in_pieces_with_a_callback_equal_one_run(short_run, tmp_path):
    m = granular.VibratedMixture(**SHORT_RUN, out=tmp_path / "run")
    seen = []
    m.run(steps=7000, callback=lambda s: seen.append((s.step, s.positions.shape)), callback_every=2000)
    assert m.step == 7000 and seen == [(k, (435, 3)) for k in (2000, 4000, 6000)]
    assert (tmp_path / "run" / "summary.partial.json").exists() and not (tmp_path / "run" / "summary.json").exists()
    m.run(t_end=0.004)
    assert m.step == round(0.004 / 3e-7)
    m.run(t_end=0.006)
    assert_same_outputs(tmp_path / "run", short_run)
    assert (tmp_path / "run" / "summary.json").exists()


def test_checkpoint_and_resume_equal_one_run(short_run, tmp_path):
    m = granular.VibratedMixture(**SHORT_RUN, out=tmp_path / "run")
    m.run(steps=12345)
    m.checkpoint(tmp_path / "copy")
    m.run()  # the original goes on
    assert_same_outputs(tmp_path / "run", short_run)
    r = granular.VibratedMixture.resume(tmp_path / "copy")
    assert r.step == 12345
    r.run()
    assert_same_outputs(tmp_path / "copy", short_run)


def test_resume_extends_like_the_program(short_run, tmp_path):
    """A Python run made short and extended on resume equals the program's long run extended the same way."""
    short = dict(SHORT_RUN, t_end=0.003)
    m = granular.VibratedMixture(**short, out=tmp_path / "py")
    m.run()
    granular.VibratedMixture.resume(tmp_path / "py", t_end=0.006).run()
    assert_same_outputs(tmp_path / "py", short_run)


def test_a_callback_pauses_or_raises_with_a_checkpoint(short_run, tmp_path):
    m = granular.VibratedMixture(**SHORT_RUN, out=tmp_path / "run")
    m.run(callback=lambda s: s.step < 4000, callback_every=1000)
    assert m.step == 4000

    def fail(s):
        raise RuntimeError(f"stop at {s.step}")

    with pytest.raises(RuntimeError, match="stop at 9000"):
        m.run(callback=fail, callback_every=9000)
    assert m.step == 9000
    assert granular.VibratedMixture.resume(tmp_path / "run").step == 9000  # the checkpoint is the state
    m.run()
    assert_same_outputs(tmp_path / "run", short_run)


def test_ctrl_c_in_a_callback_stops_with_a_checkpoint(short_run, tmp_path, capfd):
    m = granular.VibratedMixture(**SHORT_RUN, out=tmp_path / "run")
    with pytest.raises(KeyboardInterrupt):
        m.run(callback=lambda s: os.kill(os.getpid(), signal.SIGINT), callback_every=3000)
    assert m.step == 3000
    assert "interrupted at step 3000; checkpoint written" in capfd.readouterr().err
    r = granular.VibratedMixture.resume(tmp_path / "run")
    assert r.step == 3000
    r.run()
    assert_same_outputs(tmp_path / "run", short_run)


def test_ctrl_c_while_stepping_stops_with_a_checkpoint(tmp_path, capfd):
    """SIGINT arrives while C++ steps without the GIL: the run stops at its next look (every 1024 steps)."""
    options = dict(SHORT_RUN, t_end=1.0, sample_every=100000, dump_every=1000000)  # 3.3 million steps: far longer than 0.3 s
    m = granular.VibratedMixture(**options, out=tmp_path / "run")
    timer = threading.Timer(0.3, os.kill, (os.getpid(), signal.SIGINT))
    timer.start()
    try:
        with pytest.raises(KeyboardInterrupt):
            m.run()
    finally:
        timer.cancel()
    assert 0 < m.step < round(1.0 / 3e-7) and m.step % 1024 == 0
    assert "interrupted at step %d; checkpoint written" % m.step in capfd.readouterr().err
    assert (tmp_path / "run" / "summary.partial.json").exists()
    assert granular.VibratedMixture.resume(tmp_path / "run").step == m.step  # the checkpoint holds the stopped state


def test_a_sentinel_raises_simulation_error(tmp_path):
    with pytest.warns(UserWarning, match="resolves the shortest contact with only 2.0"):  # the program's warning
        m = granular.VibratedMixture(out=tmp_path / "f", t_end=0.01, t_sample=0, dt=4e-6, unsafe_dt=True)
    with pytest.raises(granular.SimulationError, match=r"at step \d+, particle \d+"):
        m.run()
    assert (tmp_path / "f" / "fault.json").exists() and not (tmp_path / "f" / "summary.json").exists()


def test_options_from_a_config_file_like_the_program(tmp_path):
    (tmp_path / "scene.ini").write_text("L = 0.02\nphi-large = 0.3\nseed = 5\nt-end = 0.001\nt-sample = 0\n")
    granular.VibratedMixture(config=tmp_path / "scene.ini", out=tmp_path / "py")
    run_program("vibrated_mixture", "--config", tmp_path / "scene.ini", "--out", tmp_path / "cli", "--stop-after-steps", 1)
    assert (tmp_path / "py" / "initial.data").read_bytes() == (tmp_path / "cli" / "initial.data").read_bytes()
    assert json.loads((tmp_path / "py" / "config.json").read_text())["phi_large"] == 0.3


@pytest.mark.parametrize("options", [
    {"phi_large": -0.1},
    {"t_sample": 0.5, "t_end": 0.3},
    {"e": 1.5},
    {"convention": "textbook"},
    {"dt": "fast"},
    {"threads": 0},
    {"free_flight": "skip", "spatial_order": 3},
    {"no_such_option": 1},
    {"config": "no_such.ini"},
])
def test_bad_options_raise_the_program_message(options, tmp_path):
    with pytest.raises(ValueError) as e:
        granular.VibratedMixture(**options, out=tmp_path / "py")
    r = run_program("vibrated_mixture", *cli_options(options), "--out", tmp_path / "cli", check=False)
    assert r.returncode == 2
    message = str(e.value).removeprefix("VibratedMixture: ")
    assert message.split("\n")[0] in r.stderr
    assert not (tmp_path / "py" / "config.json").exists()


def test_refusals_of_the_run_folder_and_of_run(tmp_path, short_run):
    with pytest.raises(ValueError, match="already holds a run"):
        granular.VibratedMixture(out=short_run)
    with pytest.raises(ValueError, match="no config.json"):
        granular.VibratedMixture.resume(tmp_path)
    with pytest.raises(ValueError, match="--seed cannot change on resume"):
        granular.VibratedMixture.resume(short_run, seed=2)
    with pytest.raises(ValueError, match=r"VibratedMixture.resume\(dir\)"):
        granular.VibratedMixture(resume=short_run)
    with pytest.raises(ValueError, match=r"run\(steps=n\)"):
        granular.VibratedMixture(stop_after_steps=10, out=tmp_path / "x")
    m = granular.VibratedMixture(**SHORT_RUN, out=tmp_path / "run")
    with pytest.raises(ValueError, match="t_end or steps, not both"):
        m.run(t_end=0.01, steps=10)
    with pytest.raises(ValueError, match="steps = 0 must be >= 1"):
        m.run(steps=0)
    with pytest.raises(ValueError, match="callback must be callable"):
        m.run(steps=10, callback=3)
    with pytest.raises(ValueError, match="callback_every = 0"):
        m.run(steps=10, callback=print, callback_every=0)
    m.run(steps=100)
    with pytest.raises(ValueError, match="is before the run's time"):
        m.run(t_end=1e-6)
    late = granular.VibratedMixture(**dict(SHORT_RUN, t_sample=0.01, t_end=0.02), out=tmp_path / "y")
    with pytest.raises(ValueError, match="t-sample = 0.01 must be in"):
        late.run(t_end=0.005)
    assert late.t_end == 0.02 and json.loads((tmp_path / "y" / "config.json").read_text())["t_end"] == 0.02
    assert m.step == 100
