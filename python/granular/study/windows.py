"""The banked windows of a series (<store>/<series>/windows.csv: one row per window [k W, (k + 1) W)
of a run) and the pooling of a state point's seeds over a span of them.

Each row names its run (`point`, the run's folder name) and carries the run's state point and seed
(`phi_large`, `phi_small`, `seed`, from its config.json when it was banked): seeds are grouped by
those values, so pl0.2_ps1 and pl0.2_ps1.0 are one state point."""
import csv
import math
import os

import numpy as np
import pandas as pd

from . import reproduction as rp
from .stats import exact_mean, seed_stats, to_float

COLUMNS = ["point", "t0", "t1", "frames", "psi6", "psi6_local", "psi6_null_p95", "S_max", "g_contact", "g_outer",
           "R_outer", "ll_contacts", "T_h_large", "T_z_large", "T_h_small", "contacts_per_particle",
           "phi_large", "phi_small", "seed"]


# <store>/<series>/costs.csv: per run, what it cost to reach the time banked (issue 12's bookkeeping)
COST_COLUMNS = ["point", "t_reached", "steps", "particles", "threads", "free_flight", "wall_seconds", "core_hours",
                "ns_per_particle_step"]


def whole_windows(t_from, t_to, width):
    """The indices k of the windows [k W, (k + 1) W) that lie wholly inside [t_from, t_to]."""
    return range(math.ceil(t_from / width - 1e-9), math.floor(t_to / width + 1e-9))


def read_windows(path):
    """The rows of a table (dicts of its cells as text; none where no file). For the commands that
    rewrite a table (bank, adopt): a row goes back as it was read. The analyses read windows.csv
    with window_frame."""
    if not os.path.exists(path):
        return []
    with open(path) as f:
        return list(csv.DictReader(f))


def write_rows(path, columns, rows):
    """Writes rows (dicts; missing keys empty) as a CSV, atomically."""
    tmp = path + ".tmp"
    with open(tmp, "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=columns)
        w.writeheader()
        for r in rows:
            w.writerow({k: r.get(k, "") for k in columns})
    os.replace(tmp, path)


def write_windows(path, rows):
    write_rows(path, COLUMNS, sorted(rows, key=lambda r: (r["point"], float(r["t0"]))))


def large_contacts(block):
    """Large-large contacts per large sphere (type 1) in one dump frame's text."""
    lines = block.split("\n")
    heads = {l.split(":", 1)[1].strip(): i for i, l in enumerate(lines) if l.startswith("ITEM:")}
    box_at = next(i for k, i in heads.items() if k.startswith("BOX"))
    atoms_key = next(k for k in heads if k.startswith("ATOMS"))
    cols = {c: i for i, c in enumerate(atoms_key.split()[1:])}
    lx, ly = (float(lines[box_at + 1 + a].split()[1]) - float(lines[box_at + 1 + a].split()[0]) for a in (0, 1))
    rows = [l.split() for l in lines[heads[atoms_key] + 1:] if l.strip()]
    a = np.array([(r[cols["x"]], r[cols["y"]], r[cols["z"]], r[cols["radius"]]) for r in rows if r[cols["type"]] == "1"],
                 dtype=float)
    return rp.frame_large_contacts(*a.T, lx, ly) if len(a) else float("nan")


def split_windows(dump, dt, windows, out_dir):
    """One pass over the dump: the frames of each window [t0, t1) go to out_dir/<t0>-<t1>.lammpstrj,
    and their large-large contacts are averaged. Reading stops at the first frame at or past the
    last window's end, so the part of a dump that a running program is still writing is never
    read. Returns ({window: file}, {window: mean contacts})."""
    os.makedirs(out_dir, exist_ok=True)
    files = {w: os.path.join(out_dir, f"t{w[0]:g}-{w[1]:g}.lammpstrj") for w in windows}
    handles = {w: open(f, "w") for w, f in files.items()}
    counts = {w: [] for w in windows}
    end = max(w[1] for w in windows)

    def finish(block):
        if not block:
            return True
        t = int(block.split("ITEM: TIMESTEP\n", 1)[1].split("\n", 1)[0]) * dt
        if t >= end - 1e-9:
            return False
        w = next((w for w in windows if w[0] - 1e-9 <= t < w[1] - 1e-9), None)
        if w is not None:
            handles[w].write(block)
            counts[w].append(large_contacts(block))
        return True

    try:
        block = []
        with open(dump) as f:
            for line in f:
                # a frame opens with ITEM: TIME (dumps since it was added) or with ITEM: TIMESTEP
                opens = line == "ITEM: TIME\n" or (line.startswith("ITEM: TIMESTEP") and block[-2:-1] != ["ITEM: TIME\n"])
                if opens and block:
                    if not finish("".join(block)):
                        block = []
                        break
                    block = []
                block.append(line)
        if block:
            finish("".join(block))
    finally:
        for h in handles.values():
            h.close()
    return files, {w: (float(np.mean(c)) if c else float("nan")) for w, c in counts.items()}


def read_costs(store):
    return {r["point"]: r for r in read_windows(os.path.join(store, "costs.csv"))}


STATE_KEYS = ("psi6", "psi6_null_p95", "psi6_local", "S_max", "g_contact", "g_outer", "ll_contacts",
              "T_h_large", "T_z_large", "T_h_small")


STATE_COLUMNS = ("phi_large", "phi_small", "seed")


def window_frame(path):
    """The banked windows at path (a windows.csv) as a DataFrame, read once: `point` a string, every other
    column a float parsed by Python's float (stats.to_float: pandas' own parser may change the last
    bit), an empty cell or a column of COLUMNS that the file lacks NaN. No file: an empty frame of COLUMNS."""
    if not os.path.exists(path):
        return pd.DataFrame({c: pd.Series(dtype=str if c == "point" else float) for c in COLUMNS})
    frame = pd.read_csv(path, dtype=str, keep_default_na=False)
    frame = frame.reindex(columns=list(dict.fromkeys([*frame.columns, *COLUMNS])), fill_value="")  # absent: NaN
    for c in frame.columns.drop("point"):
        frame[c] = frame[c].map(to_float).astype(float)
    return frame


def check_states(frame, where):
    """A window frame whose rows lack their state point or seed (banked before the state columns
    were written) stops the command, naming the file and the run."""
    bad = frame[frame[list(STATE_COLUMNS)].isna().any(axis=1)]
    if len(bad):
        row = bad.iloc[0]
        missing = [c for c in STATE_COLUMNS if math.isnan(row[c])]
        raise SystemExit(f"granular.study: {where}: the rows of {row['point']} have no {', '.join(missing)} "
                         f"(columns {', '.join(STATE_COLUMNS)}: the run's state point and seed, from its config.json)")


def in_span(frame, t_from=None, t_to=None):
    """The mask of the window rows that lie wholly inside [t_from, t_to] (an end given as None is open)."""
    lo = -math.inf if t_from is None else t_from - 1e-9
    hi = math.inf if t_to is None else t_to + 1e-9
    return (frame["t0"] >= lo) & (frame["t1"] <= hi)


def window_widths(frame):
    return set((frame["t1"] - frame["t0"]).map(lambda w: round(w, 9)))


def series_windows(store, series_list):
    """The windows of every series (each named once) in one frame, with its `series` and the
    window's start rounded to 1e-6 s (`t0_key`: the window's name within a run); a window banked
    twice in one series counts once (the last row)."""
    frames = []
    for series in dict.fromkeys(series_list):  # a series named twice counts once
        path = os.path.join(store, series, "windows.csv")
        frame = window_frame(path)
        check_states(frame, path)
        frames.append(frame.assign(series=series, t0_key=frame["t0"].map(lambda t: round(t, 6))))
    return pd.concat(frames, ignore_index=True).drop_duplicates(["point", "series", "t0_key"], keep="last")


def merged_runs(store, series_list, verb):
    """(frame, widths): every window of every run of the series, one row per window, with `names`
    (the series holding the run, in the order given), sorted by run and time; and the set of
    window widths of every banked row. A point banked in several series (long adopt: a run
    continued in another series) is one run when the series share windows of it and agree on
    them: each window counts once. The same name without a shared window, or with windows that
    differ, is two runs: refused (not `verb`)."""
    held = series_windows(store, series_list)
    names = held.groupby("point", sort=False)["series"].agg(lambda s: tuple(dict.fromkeys(s)))
    for point, by in names.items():
        run = held[held["point"] == point]
        first = run[run["series"] == by[0]].set_index("t0_key")["psi6"]
        for other in by[1:]:
            theirs = run[run["series"] == other].set_index("t0_key")["psi6"]
            shared = first.index.intersection(theirs.index)
            if shared.empty or not first[shared].equals(theirs[shared]):
                raise SystemExit(f"granular.study: {by[0]}/{point} and {other}/{point} are two runs under one name "
                                 f"({'no window in common' if shared.empty else 'their windows differ'}): not {verb}; "
                                 f"name them apart or leave one series out")
    merged = held.drop_duplicates(["point", "t0_key"], keep="last").sort_values(["point", "t0"], kind="stable")
    merged = merged.assign(names=merged["point"].map(names)).drop(columns="t0_key").reset_index(drop=True)
    return merged, window_widths(held)


def seed_means(runs, t_from, t_to, need):
    """One row per run (its state point, seed, series and the mean of each of STATE_KEYS over its
    windows inside [t_from, t_to]) of the runs with all `need` windows there; names the others."""
    per_run = runs.groupby("point", sort=False)
    first = per_run.first()
    order = first.sort_values(["phi_large", "phi_small"], kind="stable").index  # point order within a state
    inside = runs[in_span(runs, t_from, t_to)].groupby("point")
    counts = inside.size().reindex(order, fill_value=0)
    for point in order[counts < need]:
        print(f"{'+'.join(sorted(first.at[point, 'names']))}/{point}: {counts[point]} of {need} windows in "
              f"{t_from:g}-{t_to:g} s; left out")
    kept = order[counts >= need]
    if kept.empty:
        return pd.DataFrame()
    means = inside[list(STATE_KEYS)].agg(exact_mean).loc[kept]
    head = pd.DataFrame({"phi_l": first.loc[kept, "phi_large"], "phi_s": first.loc[kept, "phi_small"],
                         "seed": first.loc[kept, "seed"].astype(int),
                         "series": first.loc[kept, "names"].map(lambda n: " ".join(sorted(n)))})
    return head.join(means).reset_index(drop=True)


def pool_states(store, series_list, t_from, t_to):
    """Rows of (phi_l, phi_s, seeds, series, <key>, <key>_err, <key>_n for STATE_KEYS): per state
    point of the series, each seed's mean over its windows inside [t_from, t_to], then the mean
    over seeds and its standard error (NaN for one seed; stats.seed_stats). A seed whose windows
    do not cover the span is left out and named; no result, or two runs under one name, stops
    the command."""
    runs, widths = merged_runs(store, series_list, "pooled")
    if len(widths) > 1:
        raise SystemExit(f"granular.study: the windows of {', '.join(series_list)} have different widths "
                         f"({', '.join(f'{w:g}' for w in sorted(widths))} s): not pooled")
    if runs.empty:
        raise SystemExit(f"granular.study: no banked windows of {', '.join(series_list)}")
    (width,) = widths
    per_seed = seed_means(runs, t_from, t_to, len(whole_windows(t_from, t_to, width)))
    if per_seed.empty:
        raise SystemExit(f"granular.study: no run of {', '.join(series_list)} covers {t_from:g}-{t_to:g} s with whole windows")
    by = ["phi_l", "phi_s"]
    pooled = seed_stats(per_seed, by, STATE_KEYS)
    groups = per_seed.groupby(by, sort=True)
    pooled.insert(2, "seeds", groups.size().to_numpy())
    pooled.insert(3, "series", groups["series"].agg(lambda s: " ".join(sorted({x for v in s for x in v.split()}))).to_numpy())
    return pooled.to_dict("records")
