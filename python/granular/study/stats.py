"""The statistics over seeds, written once.

A state point is run with several seeds (each its own random placement of the spheres). Its value
is the mean over the seeds, and its error the standard error of that mean: the standard deviation
between the seeds (n - 1 in the denominator) over sqrt(n). With one seed there is no error (NaN).
Means and standard deviations are correctly rounded (statistics.fmean, statistics.stdev), so a
table does not depend on the order of its rows.
"""
import math
import statistics

import pandas as pd


def to_float(x):
    """A table cell as a float (Python's correctly rounded parse; pandas' own parser may differ
    in the last bit); an empty or non-numeric cell is NaN."""
    try:
        return float(x) if x is not None and x != "" else math.nan
    except (TypeError, ValueError):
        return math.nan


def exact_mean(values):
    """The mean of the finite values (NaN for none), correctly rounded."""
    v = [x for x in map(to_float, values) if math.isfinite(x)]
    return statistics.fmean(v) if v else math.nan


def standard_error(values):
    """The standard error of the mean of the finite values (NaN for fewer than two)."""
    v = [x for x in map(to_float, values) if math.isfinite(x)]
    return statistics.stdev(v) / math.sqrt(len(v)) if len(v) >= 2 else math.nan


def seed_stats(frame, by, columns):
    """Mean, standard error and count over the rows of `frame` (one row per seed) for each group
    of the `by` columns: a DataFrame with <col>, <col>_err and <col>_n for every column of
    `columns`, one row per group (sorted by `by`; `by` empty: a single row). NaN values are left
    out of their column's statistics; <col>_err is NaN where <col>_n < 2."""
    columns = list(columns)
    data = frame[list(by) + columns].copy()
    for c in columns:
        data[c] = data[c].map(to_float).astype(float)
    grouped = data.groupby(list(by), sort=True) if by else data.assign(_all=0).groupby("_all")
    out = pd.DataFrame(index=grouped.size().index)
    for c in columns:
        out[c] = grouped[c].agg(exact_mean)
        out[c + "_err"] = grouped[c].agg(standard_error)
        out[c + "_n"] = grouped[c].agg(lambda v: sum(math.isfinite(x) for x in v)).astype(int)
    return out.reset_index(drop=not by)


def mean_err(values):
    """(mean, standard error, count) of one list of per-seed values (seed_stats of one column)."""
    values = list(values)
    if not values:
        return math.nan, math.nan, 0
    row = seed_stats(pd.DataFrame({"v": values}), [], ["v"]).iloc[0]
    return float(row["v"]), float(row["v_err"]), int(row["v_n"])
