"""long states, compare, meet, table, plot on synthetic banked windows; rdf-tail on a synthetic g(R)."""
import math
import os

import numpy as np
import pandas as pd
import pytest

from conftest import constant_run, read_rows, write_windows


def two_seeds(store, name="seeds"):
    """pl0.2_ps0.8, two seeds: Psi6 0.3 and 0.4 over 0-10 s; a second point with one seed."""
    write_windows(store, name, {"pl0.2_ps0.8": constant_run(0.2, 0.8, 1, 0, 10, psi6=0.3),
                                "pl0.2_ps0.8_s2": constant_run(0.2, 0.8, 2, 0, 10, psi6=0.4),
                                "pl0.55_ps0.6": constant_run(0.55, 0.6, 1, 0, 10, psi6=0.7)})


def test_states_pools_seeds_per_state_point(tmp_path, study):
    store = str(tmp_path)
    two_seeds(store)
    rc, out, _ = study("long", "states", "--series", "seeds", "--store", store, "--from", 2, "--to", 5)
    assert rc == 0 and "| (0.2, 0.8) | 2 | 0.350 +- 0.050 |" in out
    rows = {(r["phi_l"], r["phi_s"]): r for r in read_rows(os.path.join(store, "states_seeds_2-5.csv"))}
    a, b = rows[("0.2", "0.8")], rows[("0.55", "0.6")]
    assert a["seeds"] == "2" and float(a["psi6"]) == pytest.approx(0.35) and float(a["psi6_err"]) == pytest.approx(0.05)
    assert b["seeds"] == "1" and float(b["psi6"]) == pytest.approx(0.7) and b["psi6_err"] == "nan" and b["psi6_n"] == "1"
    assert os.path.getsize(os.path.join(store, "states_seeds_2-5.png")) > 0


def test_states_groups_by_value_whatever_the_names(tmp_path, study):
    # pl0.2_ps1 and pl0.2_ps1.0 name one state point (phi_s = 1): pooled as two seeds of it
    store = str(tmp_path)
    write_windows(store, "s", {"pl0.2_ps1": constant_run(0.2, 1.0, 1, 0, 4, psi6=0.2),
                               "pl0.2_ps1.0_s2": constant_run(0.2, 1.0, 2, 0, 4, psi6=0.4)})
    rc, out, _ = study("long", "states", "--series", "s", "--store", store, "--from", 0, "--to", 4)
    assert rc == 0
    (row,) = read_rows(os.path.join(store, "states_s_0-4.csv"))
    assert row["seeds"] == "2" and float(row["psi6"]) == pytest.approx(0.3)


def test_states_leaves_out_a_seed_that_does_not_cover_the_span(tmp_path, study):
    store = str(tmp_path)
    write_windows(store, "s", {"a": constant_run(0.2, 0.8, 1, 0, 10), "b": constant_run(0.2, 0.8, 2, 0, 4)})
    rc, out, _ = study("long", "states", "--series", "s", "--store", store, "--from", 2, "--to", 8)
    assert rc == 0 and "s/b: 2 of 6 windows in 2-8 s; left out" in out
    (row,) = read_rows(os.path.join(store, "states_s_2-8.csv"))
    assert row["seeds"] == "1"


def test_states_refuses_rows_without_a_state_point(tmp_path, study):
    os.makedirs(tmp_path / "old")
    (tmp_path / "old" / "windows.csv").write_text("point,t0,t1,psi6\npl0.2_ps0.8,0,1,0.1\n")
    rc, _, err = study("long", "states", "--series", "old", "--store", tmp_path, "--from", 0, "--to", 1)
    assert rc == 1 and "have no phi_large, phi_small, seed" in err


def test_states_refuses_two_runs_under_one_name(tmp_path, study):
    store = str(tmp_path)
    write_windows(store, "a", {"p": constant_run(0.2, 0.8, 1, 0, 4, psi6=0.1)})
    write_windows(store, "b", {"p": constant_run(0.2, 0.8, 1, 0, 4, psi6=0.2)})
    rc, _, err = study("long", "states", "--series", "a", "b", "--store", store, "--from", 0, "--to", 4)
    assert rc == 1 and "two runs under one name (their windows differ)" in err
    # the same run banked in two series counts once
    write_windows(store, "c", {"p": constant_run(0.2, 0.8, 1, 0, 4, psi6=0.1)})
    rc, _, _ = study("long", "states", "--series", "a", "c", "--store", store, "--from", 0, "--to", 4)
    (row,) = read_rows(os.path.join(store, "states_a_c_0-4.csv"))
    assert rc == 0 and row["seeds"] == "1" and row["series"] == "a c"


def test_compare_one_run_against_two_seeds(tmp_path, study):
    # reference: mean m + 0.05 with the s.d. of one run 0.1 / sqrt(2); the test run m + 0.25:
    # z = 0.2 / (0.0707 sqrt(1/2 + 1)) = 2.31
    store = str(tmp_path)
    write_windows(store, "ref", {"p1": constant_run(0.2, 0.8, 1, 0, 6, psi6=0.30),
                                 "p2": constant_run(0.2, 0.8, 2, 0, 6, psi6=0.40)})
    write_windows(store, "test", {"q": constant_run(0.2, 0.8, 1, 0, 6, psi6=0.60)})
    rc, out, _ = study("long", "compare", "--series", "test", "--against", "ref", "--store", store,
                       "--runs", tmp_path / "none", "--from", 1, "--to", 5)
    assert rc == 0
    (c,) = read_rows(os.path.join(store, "compare_test_vs_ref_1-5.csv"))
    assert c["seeds"] == "1" and c["ref_seeds"] == "2"
    assert float(c["psi6_ref"]) == pytest.approx(0.35) and float(c["psi6_ref_sd"]) == pytest.approx(0.1 / math.sqrt(2))
    assert float(c["psi6_ratio"]) == pytest.approx(0.6 / 0.35)
    assert float(c["psi6_z"]) == pytest.approx(0.25 / (0.1 / math.sqrt(2) * math.sqrt(1.5)))
    assert math.isnan(float(c["psi6_seed_err"]))
    assert "no g(R) figure" in out


def test_compare_leaves_out_a_point_with_one_reference_run(tmp_path, study):
    store = str(tmp_path)
    write_windows(store, "ref", {"p1": constant_run(0.2, 0.8, 1, 0, 6)})
    write_windows(store, "test", {"q": constant_run(0.2, 0.8, 1, 0, 6)})
    rc, out, err = study("long", "compare", "--series", "test", "--against", "ref", "--store", store, "--from", 1, "--to", 5)
    assert rc == 1 and "one run of ref covers 1-5 s; left out" in out and "has two or more runs of ref" in err


def test_meet(tmp_path, study):
    """The reference (two random-start seeds) spans 0.30-0.34 over 10-30 s, so the band is
    0.27-0.374; seed 1 of the separated start dips below it at 15-20 s and stays in from 20 s,
    seed 2 is in from 10 s, a third point's run ends outside; a point without reference is left out."""
    def run(phi_l, phi_s, seed, value):
        return phi_l, phi_s, seed, {t: {"psi6": 0.05, "ll_contacts": value(t)} for t in range(40)}
    store = str(tmp_path)
    write_windows(store, "rnd", {"a": run(0.2, 0.8, 1, lambda t: 0.30), "b": run(0.2, 0.8, 2, lambda t: 0.34),
                                 "c": run(0.55, 0.6, 1, lambda t: 0.70)})
    write_windows(store, "sep", {"a": run(0.2, 0.8, 1, lambda t: [1.0, 0.5, 0.36, 0.25][t // 5] if t < 20 else 0.31),
                                 "b": run(0.2, 0.8, 2, lambda t: [0.8, 0.4][t // 5] if t < 10 else 0.33),
                                 "c": run(0.55, 0.6, 1, lambda t: 0.90), "d": run(0.55, 0.8, 1, lambda t: 0.3)})
    rc, out, _ = study("long", "meet", "--series", "sep", "--against", "rnd", "--store", store, "--from", 10, "--to", 30)
    assert rc == 0 and "(0.55, 0.8): no run of rnd" in out
    assert "last block 0.320 +- 0.010, met from 15.0 +- 5.0 s" in out
    r = {row["run"]: row for row in read_rows(os.path.join(store, "meet_sep_vs_rnd_10-30.csv"))}
    assert set(r) == {"sep/a", "sep/b", "sep/c"}
    a, b, c = r["sep/a"], r["sep/b"], r["sep/c"]
    assert float(a["ref_min"]) == pytest.approx(0.30) and float(a["ref_max"]) == pytest.approx(0.34)
    assert float(a["lo"]) == pytest.approx(0.27) and float(a["met_from"]) == 20 and a["blocks_after"] == "4"
    assert float(b["met_from"]) == 10 and b["blocks_after"] == "6"
    assert math.isnan(float(c["met_from"])) and float(c["last_block"]) == pytest.approx(0.9) and float(c["t_reached"]) == 40
    # the same runs banked in a second series count once
    write_windows(store, "sep2", {"a": run(0.2, 0.8, 1, lambda t: [1.0, 0.5, 0.36, 0.25][t // 5] if t < 20 else 0.31)})
    rc, out, _ = study("long", "meet", "--series", "sep", "sep2", "--against", "rnd", "--store", store, "--from", 10, "--to", 30)
    assert rc == 0 and "(0.2, 0.8): 2 runs" in out and "sep+sep2/a" in out
    rc, _, err = study("long", "meet", "--series", "sep", "--against", "rnd", "--store", store, "--from", 10, "--to", 30,
                       "--block", 2.5)
    assert rc == 1 and "block 2.5 s is not a whole number of" in err


def test_table_every_nth_window(tmp_path, study):
    store = str(tmp_path)
    two_seeds(store)
    rc, out, _ = study("long", "table", "--series", "seeds", "--store", store, "--every", 3, "--from", 2, "--to", 8)
    lines = out.splitlines()
    assert rc == 0 and lines[0].startswith("| point | 2-3 s | 5-6 s | 7-8 s | S(k) peak, 7-8 s |")
    assert "| pl0.2_ps0.8_s2 | 0.40 | 0.40 | 0.40 | 10 |" in lines
    rc, _, err = study("long", "table", "--series", "seeds", "--store", store, "--from", 20, "--to", 30)
    assert rc == 1 and "no banked windows of seeds inside 20-30 s" in err


def test_plot_and_plot_against(tmp_path, study):
    store = str(tmp_path)
    two_seeds(store)
    two_seeds(store, "other")
    rc, out, _ = study("long", "plot", "--series", "seeds", "--store", store, "--mark", 5)
    assert rc == 0 and os.path.getsize(os.path.join(store, "seeds", "windows.png")) > 0
    rc, out, _ = study("long", "plot", "--series", "seeds", "--against", "other", "--store", store)
    assert rc == 0 and os.path.getsize(os.path.join(store, "seeds", "windows_vs_other.png")) > 0
    rc, _, err = study("long", "plot", "--series", "seeds", "--against", "nosuch", "--store", store)
    assert rc == 1 and "no banked windows of nosuch" in err


def test_rdf_tail_is_the_mean_deviation_from_one_at_long_range(tmp_path, study):
    """A liquid-like g = 1 + 0.1 cos(2 pi R) averages abs(g - 1) to 2 (0.1) / pi over whole
    periods; a flat g = 1.3 gives 0.3; bins outside the range do not count."""
    r = np.arange(0.01, 10, 0.02)
    rows = [pd.DataFrame({"phi_l": 0.55, "phi_s": ps, "seeds": 3, "r_over_d": r, "g": g, "g_err": 0.0})
            for ps, g in ((0.6, 1 + 0.1 * np.cos(2 * np.pi * r)), (0.7, np.where(r < 3, 5.0, 1.3)))]
    pd.concat(rows).to_csv(tmp_path / "rdf_s_10-20.csv", index=False)
    args = ("long", "rdf-tail", "--series", "s", "--store", tmp_path, "--from", "10", "--to", "20")
    rc, out, err = study(*args, "--r-from", "3", "--r-to", "8")
    assert rc == 0, err
    tail = pd.read_csv(tmp_path / "rdf_s_10-20_tail.csv").set_index("phi_s")
    assert tail.loc[0.6, "mean_abs_g_minus_1"] == pytest.approx(0.2 / np.pi, rel=0.01)
    assert tail.loc[0.7, "mean_abs_g_minus_1"] == pytest.approx(0.3) and tail.loc[0.7, "bins"] == 250
    rc, _, err = study(*args, "--r-from", "8", "--r-to", "3")
    assert rc == 2 and "--r-from 8 must be below --r-to 3" in err
    rc, _, err = study("long", "rdf-tail", "--series", "t", "--store", tmp_path, "--from", "10", "--to", "20")
    assert rc == 1 and "rdf_t_10-20.csv" in err
