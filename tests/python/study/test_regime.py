import json

import numpy as np
import pandas as pd
import pytest

from granular.study import regime


def test_phase_balanced_temperature_against_a_known_time_average(tmp_path):
    """T_h = T0 (1 + 0.8 cos 3 Omega t) sampled every 0.04 s at Omega = 890 rad/s (three phases of
    the drive, drifting through the cycle by one period in ~53 s). Over 1-25 s every phase bin is
    sampled, unevenly: a plain mean reads 0.84 T0, the balanced one T0 within 5%; over 1-4.5 s only
    some bins are sampled, and the balanced mean says so."""
    t = 0.04 * np.arange(25, 626)
    T = 1e-3 * (1 + 0.8 * np.cos(3 * 890.0 * t - 0.6 * np.pi))
    path = tmp_path / "series.csv"

    def balanced(sel):
        with open(path, "w") as f:
            f.write("time,T_h_large,T_h_small\n")
            f.writelines(f"{a!r},{b!r},{2 * b!r}\n" for a, b in zip(t[sel], T[sel]))
        return regime.phase_balanced(regime.read_series(str(path)), 1.0, 890.0)

    pb = balanced(t > 0)
    assert pb["bins_covered"] == 10 and abs(pb["large"] / 1e-3 - 1) < 0.05 and abs(pb["small"] / 2e-3 - 1) < 0.05
    assert abs(T.mean() / 1e-3 - 1) > 0.1  # uneven sampling: what the balancing corrects
    short = t <= 4.5 + 1e-9
    assert abs(T[short].mean() / 1e-3 - 1) > 0.5
    assert balanced(short)["bins_covered"] < 10


def result(run, phi_l, phi_s, seed, drift, t_end=10.0):
    return {"run": run, "phi_l": phi_l, "phi_s": phi_s, "seed": seed, "N_s": 0, "t_end": t_end, "init_speed": 0.0,
            "start_displacement_large": 0.0,
            "windows": [{"T_h_large": 1e-3, "T_h_small": 0.0}], "displacement": [{"drift": drift, "rms_rel_1": 0.1}],
            "verdict": "fluid", "D_large": float("nan"), "contact_peak": None}


def test_seeds_pool_by_state_point_value_and_seed(tmp_path):
    # the names would have put pl0.2_ps1 and pl0.2_ps1.0_s2 apart; their values are one point
    g = regime.pooled([result("pl0.2_ps1", 0.2, 1, 1, 0.1), result("pl0.2_ps1.0_s2", 0.2, 1.0, 2, 0.3),
                       result("x", 0.55, 0.6, 1, 0.5)])
    assert [(x["point"], x["seeds"]) for x in g] == [("pl0.2_ps1", 2), ("pl0.55_ps0.6", 1)]
    assert g[0]["drift_end"]["mean"] == pytest.approx(0.2) and g[0]["drift_end"]["seed_error"] == pytest.approx(0.1)
    assert g[1]["drift_end"]["seed_error"] is None


def test_two_runs_of_one_seed_are_refused():
    with pytest.raises(ValueError, match="two runs of the same seed"):
        regime.pooled([result("a", 0.2, 0.8, 1, 0.1), result("a_copy", 0.2, 0.8, 1, 0.1)])
    with pytest.raises(ValueError, match="end at different times"):
        regime.pooled([result("a", 0.2, 0.8, 1, 0.1), result("b", 0.2, 0.8, 2, 0.1, t_end=5.0)])


def test_pooled_from_earlier_results_alone(tmp_path, study):
    path = tmp_path / "r.json"
    path.write_text(json.dumps([result("a", 0.2, 0.8, 1, 0.1), result("b", 0.2, 0.8, 2, 0.3)]))
    rc, out, _ = study("regime", "--add-results", path, "--pooled-json", tmp_path / "p.json")
    (g,) = json.loads((tmp_path / "p.json").read_text())
    assert rc == 0 and "Seeds pooled" in out and g["seeds"] == 2 and g["runs"] == ["a", "b"]


def quartered(r, rel, drift):
    """r with two windows of T_h and a displacement at the first frame and at each window's end."""
    r["windows"] = [{"window": "1-5", "T_h_large": 1e-3, "T_h_small": 0.0},
                    {"window": "5-10", "T_h_large": 2e-3, "T_h_small": 0.0}]
    r["displacement"] = [{"t": 1.0, "drift": 0.0, "rms_rel_1": 0.0}, {"t": 5.0, "drift": drift / 2, "rms_rel_1": rel / 2},
                         {"t": 10.0, "drift": drift, "rms_rel_1": rel}]
    return r


def test_tables_as_csv_from_earlier_results(tmp_path, study):
    a, b = quartered(result("a", 0.2, 0.8, 1, 0), 0.1, 0.1), quartered(result("b", 0.2, 0.8, 2, 0), 0.2, 0.3)
    kicked = dict(quartered(result("k", 0.2, 0.8, None, 0), 0.4, 0.7), init_speed=0.2)  # written before seeds were kept
    del kicked["seed"]
    path = tmp_path / "r.json"
    path.write_text(json.dumps([a, b, kicked]))
    rc, out, err = study("regime", "--add-results", path, "--csv", tmp_path / "runs.csv", "--pooled-csv", tmp_path / "p.csv")
    assert rc == 0, err
    runs = pd.read_csv(tmp_path / "runs.csv")
    assert list(runs["run"]) == ["a", "a", "b", "b", "k", "k"]
    assert list(runs["T_h_large"][:4]) == [1e-3, 2e-3, 1e-3, 2e-3] and list(runs["rms_rel_large"][:4]) == [0.05, 0.1, 0.1, 0.2]
    assert list(runs["t_displacement"][:4]) == [5.0, 10.0, 5.0, 10.0]
    pooled = pd.read_csv(tmp_path / "p.csv").set_index(["point", "quantity"])
    assert pooled.loc[("pl0.2_ps0.8", "rms_rel_large_end"), "mean"] == pytest.approx(0.15)
    assert pooled.loc[("pl0.2_ps0.8", "rms_rel_large_end"), "seed_error"] == pytest.approx(0.05)
    assert pooled.loc[("pl0.2_ps0.8", "drift_end"), "n"] == 2
    # the kicked start is a point of its own, not a third seed of the first
    assert pooled.loc[("pl0.2_ps0.8_kick0.2", "drift_end"), "mean"] == pytest.approx(0.7)
    assert pooled.loc[("pl0.2_ps0.8_kick0.2", "drift_end"), "init_speed"] == 0.2
    assert "| (0.2, 0.8), kick 0.2 m/s | 1 |" in out and "| (0.2, 0.8) | 2 |" in out  # the kick in the label


def test_tables_refuse_what_cannot_be_told_apart(tmp_path, study):
    short = result("s", 0.2, 0.8, 1, 0.1)  # one window, but no displacement at its end
    path = tmp_path / "short.json"
    path.write_text(json.dumps([short]))
    rc, _, err = study("regime", "--add-results", path, "--csv", tmp_path / "runs.csv", "--json", tmp_path / "r.json")
    assert rc == 2 and "s: 1 windows of T_h but 1 displacements" in err
    assert not (tmp_path / "r.json").exists()  # refused before any output is written
    unseeded = [quartered(result(name, 0.2, 0.8, None, 0), 0.1, 0.1) for name in ("u", "u_again")]
    for r in unseeded:
        del r["seed"]
    path = tmp_path / "unseeded.json"
    path.write_text(json.dumps(unseeded))
    rc, _, err = study("regime", "--add-results", path)
    assert rc == 2 and "2 runs (u, u_again), not all with a seed" in err
