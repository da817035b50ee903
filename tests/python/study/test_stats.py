import math
import statistics

import pandas as pd
import pytest

from granular.study.stats import mean_err, seed_stats


def test_mean_standard_error_and_count_over_seeds():
    frame = pd.DataFrame({"phi_l": [0.2, 0.2, 0.2, 0.55], "phi_s": [0.8, 0.8, 0.8, 0.6],
                          "psi6": [0.1, 0.2, 0.6, 0.4]})
    s = seed_stats(frame, ["phi_l", "phi_s"], ["psi6"])
    assert list(zip(s["phi_l"], s["phi_s"])) == [(0.2, 0.8), (0.55, 0.6)]
    a = s.iloc[0]
    assert a["psi6"] == pytest.approx(0.3, abs=1e-15)
    assert a["psi6_err"] == pytest.approx(statistics.stdev([0.1, 0.2, 0.6]) / math.sqrt(3), rel=1e-15)
    assert a["psi6_n"] == 3
    b = s.iloc[1]  # one seed: its value, no error
    assert b["psi6"] == 0.4 and math.isnan(b["psi6_err"]) and b["psi6_n"] == 1


def test_missing_values_are_left_out_of_their_column():
    frame = pd.DataFrame({"k": [1, 1, 1], "a": ["0.1", "", "0.3"], "b": [1.0, float("nan"), float("inf")]})
    s = seed_stats(frame, ["k"], ["a", "b"]).iloc[0]
    assert s["a"] == pytest.approx(0.2) and s["a_n"] == 2 and s["a_err"] == pytest.approx(statistics.stdev([0.1, 0.3]) / math.sqrt(2))
    assert s["b"] == 1.0 and s["b_n"] == 1 and math.isnan(s["b_err"])


def test_cells_parse_as_python_floats():
    # pandas' own parser may round the last bit differently; the tables are Python's reading of the text
    text = "0.014192530405558025"
    s = seed_stats(pd.DataFrame({"k": [0], "v": [text]}), ["k"], ["v"]).iloc[0]
    assert s["v"] == float(text)


def test_mean_err_of_a_list():
    m, e, n = mean_err([1.0, 2.0, 3.0, 4.0])
    assert (m, n) == (2.5, 4) and e == pytest.approx(statistics.stdev([1, 2, 3, 4]) / 2)
    m, e, n = mean_err([])
    assert math.isnan(m) and math.isnan(e) and n == 0
    m, e, n = mean_err([None, 5.0])
    assert (m, n) == (5.0, 1) and math.isnan(e)


def test_groups_by_value_not_by_text():
    # 1 and 1.0 are one state point (the old name-grouping took pl0.2_ps1 and pl0.2_ps1.0 as two)
    frame = pd.DataFrame({"phi_s": ["1", "1.0"], "v": [1.0, 3.0]})
    frame["phi_s"] = frame["phi_s"].astype(float)
    s = seed_stats(frame, ["phi_s"], ["v"])
    assert len(s) == 1 and s.iloc[0]["v_n"] == 2 and s.iloc[0]["v"] == 2.0
