"""skip-compare pairs the finished step and skip runs of a series by the state point of each run's
config.json (by value: 0.8 and 0.80 are one point), in the order the folders sort."""
import json
import os

from granular.study.skip_compare import paired_series


def _run(base, name, phi_l, phi_s, mode, finished=True):
    folder = os.path.join(base, name)
    os.makedirs(folder)
    json.dump({"phi_large": phi_l, "phi_small": phi_s, "seed": 1, "free_flight": mode},
              open(os.path.join(folder, "config.json"), "w"))
    if finished:
        open(os.path.join(folder, "summary.json"), "w").write("{}")
    return folder


def test_runs_paired_by_point_and_mode(tmp_path):
    base = str(tmp_path / "skip_check")
    a = _run(base, "a", 0.55, 0.6, "skip")
    b = _run(base, "b", 0.2, 0.8, "step")
    c = _run(base, "c", 0.2, 0.80, "skip")
    _run(base, "d", 0.2, 0.8, "step", finished=False)  # unfinished: left out
    _run(base, "e", 0.2, 0.8, "auto")  # neither path named: left out
    f = _run(base, "f", 0.55, 0.6, "step")
    groups = paired_series(str(tmp_path), "skip_check")
    assert list(groups) == ["pl0.55_ps0.6", "pl0.2_ps0.8"]
    assert groups["pl0.55_ps0.6"] == {"step": [f], "skip": [a]}
    assert groups["pl0.2_ps0.8"] == {"step": [b], "skip": [c]}
    assert paired_series(str(tmp_path), "nosuch") == {}
