"""long bank, restore, adopt, status: runs longer than a sitting (docs/workflow.md, "Runs longer
than a session").

A run of 100 s of shaking outlives the machine it runs on. Between sittings it is kept as its
bank: the state it reached (checkpoint.bin, config.json and workflow_args.txt, compressed, in
<banks>/<series>/<point>.tar.xz; data/README.md) and the analysis of every window of its dump so
far (one row per window in <store>/<series>/windows.csv). The dumps themselves are never kept.

restore unpacks a banked state into <runs>/<series>/<point>/ where the run there is older or
missing; workflow/scripts/run_point.sh then continues it with --resume --fresh-outputs. bank
analyses the windows [k W, (k + 1) W) that lie wholly in a run's dump and are not yet banked,
appends them to windows.csv with the run's state point and seed (from its config.json), replaces
the point's banked state with the run's newest checkpoint, records the run's cost in
<store>/<series>/costs.csv and writes the bank's row of <banks>/index.csv. adopt banks runs of
another series as points of this one, where the two series files give them the same options
apart from t_end and free_flight. status prints, per run,
the span banked, Psi6 in the last two fifths and the cost, and per state point whether Psi6 has
levelled off (the change from the fourth to the fifth fifth within its seed error). A run stopped
in the middle of a window loses that window: let runs end on a whole window.
"""
import json
import math
import os
import statistics
import sys
import tarfile

import pandas as pd
import yaml

from . import reproduction as rp
from . import series as state_points
from .runs import checkpoint_step, fixed_options, header_step, load_json, newest_summary, run_cost, run_options, \
    run_point, run_state
from .stats import mean_err
from .windows import COLUMNS, COST_COLUMNS, check_states, read_costs, read_windows, split_windows, \
    whole_windows, window_frame, write_rows, write_windows

# what a bank holds of a run: what a continuation needs (data/README.md); no summary, so that a
# restored run is one the workflow continues, not one it takes as done
BANKED_FILES = ("checkpoint.bin", "config.json", "workflow_args.txt")


def banked_step_config(tar_path):
    """(steps, config) of a banked state: the checkpoint's step and the run's config.json."""
    with tarfile.open(tar_path) as t:
        steps = header_step(t.extractfile("checkpoint.bin").read(32), f"{tar_path}: checkpoint.bin")
        return steps, json.load(t.extractfile("config.json"))


def banked_state(tar_path):
    """(steps, time) of a banked state, from the checkpoint and config inside the archive."""
    steps, cfg = banked_step_config(tar_path)
    return steps, steps * float(cfg["dt"])


def unpack(tar_path, folder):
    """Unpacks a banked state into folder (made where missing); members that would land outside
    it are refused (tarfile's data filter, where this Python has it)."""
    os.makedirs(folder, exist_ok=True)
    with tarfile.open(tar_path) as t:
        if hasattr(tarfile, "data_filter"):
            t.extractall(folder, filter="data")
        else:
            t.extractall(folder)


def bank_cost(folder, point, store):
    """Records the run's cost to its newest summary in <store>/costs.csv, unless the row there is of
    a later step (a summary lags its checkpoint only after a hard kill: the row then says how far
    the cost it gives reaches)."""
    path = newest_summary(folder)
    if path is None:
        return
    row = dict(run_cost(load_json(path)), point=point)
    costs = read_costs(store)
    if point in costs and int(costs[point]["steps"]) > row["steps"]:
        return
    costs[point] = row
    write_rows(os.path.join(store, "costs.csv"), COST_COLUMNS, [costs[p] for p in sorted(costs)])


def banked_cost(banks, point, costs):
    """core-hours of a banked run: its row of costs.csv, else its row of the banks' index.csv
    (banks made before costs.csv), else None (windows-only banks from before it)."""
    if point in costs:
        return float(costs[point]["core_hours"])
    index = [r for r in read_windows(os.path.join(os.path.dirname(banks), "index.csv"))
             if r["series"] == os.path.basename(banks) and r["point"] == point]
    return float(index[0]["core_hours"]) if index and index[0].get("core_hours") else None


def bank_state(folder, point, banks, steps, t_now):
    """The run's newest checkpoint (with config.json and workflow_args.txt: what a continuation
    needs) replaces the point's banked state <banks>/<point>.tar.xz when it is newer. Returns the
    banked (steps, time) that it kept instead, or None where it banked the run's."""
    os.makedirs(banks, exist_ok=True)
    tar_path = os.path.join(banks, point + ".tar.xz")
    old = banked_state(tar_path) if os.path.exists(tar_path) else None
    if old is not None and old[0] >= steps:
        return old
    tmp = tar_path + ".tmp"
    with tarfile.open(tmp, "w:xz") as t:
        for name in BANKED_FILES:
            p = os.path.join(folder, name)
            if os.path.exists(p):
                t.add(p, arcname=name)
    os.replace(tmp, tar_path)
    print(f"{point}: banked state at t = {t_now:g} s ({os.path.getsize(tar_path) / 1e3:.0f} kB)")
    return None


# data/banks/index.csv (data/README.md): one row per bank, the state point from the run's config.json
INDEX_COLUMNS = ("series", "point", "seed", "phi_large", "phi_small", "d_large", "d_small", "L", "size_spread", "init",
                 "steps", "t_reached", "core_hours", "size_bytes", "purpose", "restore")
INDEX_FROM_CONFIG = ("seed", "phi_large", "phi_small", "d_large", "d_small", "L", "size_spread", "init")


def series_description(series_dir, series):
    """The `description:` of a series file, or "" where there is none (a bank's purpose until a
    person words it better in the index)."""
    try:
        path = state_points.series_path(series_dir, series)
        with open(path) as f:
            return str((yaml.safe_load(f) or {}).get("description", ""))
    except (OSError, ValueError):
        return ""


def index_bank(banks, series, point, store, runs, purpose):
    """Writes the bank's row of <banks>/index.csv from the archive (its step, time, size), the run's
    config.json (the state point) and its costs.csv row, keeping the row's purpose where it has one
    and the rows' order (a new bank goes last)."""
    path, tar_path = os.path.join(banks, "index.csv"), os.path.join(banks, series, point + ".tar.xz")
    rows = read_windows(path)
    old = next((r for r in rows if r["series"] == series and r["point"] == point), None)
    steps, cfg = banked_step_config(tar_path)
    t_reached = steps * float(cfg["dt"])
    cost = banked_cost(os.path.join(banks, series), point, read_costs(store))
    row = {"series": series, "point": point, **{k: cfg.get(k, "") for k in INDEX_FROM_CONFIG},
           "steps": steps, "t_reached": f"{t_reached:.6g}", "size_bytes": os.path.getsize(tar_path),
           "core_hours": "" if cost is None else f"{cost:.4g}",
           "purpose": (old or {}).get("purpose") or purpose,
           "restore": f"mkdir -p {runs}/{series}/{point} && tar -xJf {tar_path} -C {runs}/{series}/{point}"}
    if old is None:
        rows.append(row)
    else:
        old.update(row)
    write_rows(path, INDEX_COLUMNS, rows)


def bank_windows(folder, point, args, rows, have, state):
    """Analyses the run's windows [k W, (k + 1) W) that lie wholly in its dump (from the start of
    its outputs and t_sample on, up to its checkpoint) and are not yet banked; appends them to rows."""
    dt = state.dt
    todo = [(k * args.window, (k + 1) * args.window) for k in whole_windows(state.begins, state.reach, args.window)
            if (point, round(k * args.window, 6)) not in have]
    dump = os.path.join(folder, "dump.lammpstrj")
    if not todo or not os.path.exists(dump):
        return
    files, ll = split_windows(dump, dt, todo, os.path.join(folder, "windows", "frames"))
    series = os.path.join(folder, "series.csv")
    phi_l, phi_s, seed = run_point(folder)
    for t0, t1 in todo:
        out = rp.window_analysis(folder, args.analyse, dt, t0, t1, dump=files[(t0, t1)])
        os.remove(files[(t0, t1)])
        a = load_json(os.path.join(out, "summary.json"))
        rec = {"point": point, "t0": f"{t0:g}", "t1": f"{t1:g}", "frames": a.get("frames", ""),
               "psi6": a["psi6"]["mean"], "psi6_local": a.get("psi6_local", {}).get("mean", ""),
               "psi6_null_p95": (a["psi6"].get("patch_null") or {}).get("p95", ""), "S_max": a["sk"]["peak"]["S"],
               "ll_contacts": ll[(t0, t1)], "phi_large": phi_l, "phi_small": phi_s, "seed": seed}
        rec.update({k: v for k, v in rp.rdf_peaks(out).items() if k in COLUMNS})
        rec.update({k: v for k, v in rp.series_window(series, t0, t1).items() if k in COLUMNS})
        rows.append(rec)
        have.add((point, round(t0, 6)))
    print(f"{point}: banked windows {todo[0][0]:g}-{todo[-1][1]:g} s")


def bank(args):
    runs, store = os.path.join(args.runs, args.series), os.path.join(args.store, args.series)
    os.makedirs(store, exist_ok=True)
    table = os.path.join(store, "windows.csv")
    rows = read_windows(table)
    widths = {round(float(r["t1"]) - float(r["t0"]), 9) for r in rows}
    if widths and widths != {round(args.window, 9)}:
        raise SystemExit(f"granular.study: {table} holds windows of {', '.join(f'{w:g}' for w in sorted(widths))} s; "
                         f"--window {args.window:g} would mix widths")
    have = {(r["point"], round(float(r["t0"]), 6)) for r in rows}
    failed = []
    purpose = series_description(args.series_dir, args.series)  # a new bank's purpose in the index
    on_disk = sorted(os.listdir(runs)) if os.path.isdir(runs) else []
    unknown = sorted(set(args.points or []) - set(on_disk))
    if unknown:
        raise SystemExit(f"granular.study: no run {', '.join(unknown)} under {runs}")
    for point in on_disk:
        if args.points and point not in args.points:
            continue
        folder = os.path.join(runs, point)
        try:
            state = run_state(folder)
            if state is None:
                continue
            if not args.windows_only:
                bank_state(folder, point, os.path.join(args.banks, args.series), state.steps, state.time)  # the state first: it is what the next session needs
            bank_windows(folder, point, args, rows, have, state)
            bank_cost(folder, point, store)
            if not args.windows_only:
                index_bank(args.banks, args.series, point, store, args.runs, purpose)
        except Exception as e:  # one broken point must not cost the others their bank
            failed.append(point)
            print(f"{point}: NOT banked: {e}", file=sys.stderr)
        write_windows(table, rows)
    if failed:
        print(f"granular.study: {len(failed)} point(s) not banked: {', '.join(failed)}", file=sys.stderr)
        return 1
    return 0


def series_file(series_dir, series):
    try:
        return state_points.series_path(series_dir, series)
    except ValueError as err:
        raise SystemExit(f"granular.study: {err}")


def point_args(series_dir, config_path, profile, series, point):
    """The vibrated_mixture options the workflow gives a point, one list item each, rendered by
    the module the Snakefile renders them with (granular.study.series). None where the series
    has no such point."""
    with open(config_path) as f:
        cfg = yaml.safe_load(f) or {}
    try:
        overrides = state_points.profile_overrides(cfg, profile)
        _, points = state_points.load_series(series_file(series_dir, series), cfg.get("defaults"), overrides)
    except ValueError as err:
        raise SystemExit(f"granular.study: {err}")
    return state_points.option_list(points[point]) if point in points else None


def adopt(args):
    """Banks runs of another series (--from-series, still on disk, their windows banked) as points
    of --series: their state into <banks>/<series>/ and their windows into its
    windows.csv, so that restore and the workflow continue them there (a run of 30 s going on to
    100 s). The point's options in --series, rendered as the workflow renders them, must be the
    run's own (its workflow_args.txt) apart from t_end and free_flight: what run_point.sh checks
    before it resumes a run instead of starting it afresh."""
    src_runs = os.path.join(args.runs, args.from_series)
    src_rows = read_windows(os.path.join(args.store, args.from_series, "windows.csv"))
    store = os.path.join(args.store, args.series)
    table = os.path.join(store, "windows.csv")
    rows = read_windows(table)
    widths = {round(float(r["t1"]) - float(r["t0"]), 9) for r in rows + src_rows}
    if len(widths) > 1:
        raise SystemExit(f"granular.study: the windows of {args.from_series} and {args.series} have different widths "
                         f"({', '.join(f'{w:g}' for w in sorted(widths))} s)")
    have = {(r["point"], round(float(r["t0"]), 6)): r for r in rows}
    purpose = series_description(args.series_dir, args.series)
    for point in args.points:
        want = point_args(args.series_dir, args.config, args.profile, args.series, point)
        if want is None:
            raise SystemExit(f"granular.study: {series_file(args.series_dir, args.series)} has no point {point}")
        folder = os.path.join(src_runs, point)
        state, got = run_state(folder), run_options(folder)
        if state is None or got is None:
            raise SystemExit(f"granular.study: {folder} holds no run of the workflow (checkpoint.bin, config.json, workflow_args.txt)")
        want = fixed_options(want)
        differ = sorted(k for k in set(want) | set(got) if want.get(k) != got.get(k))
        if differ:
            raise SystemExit(f"granular.study: the run {folder} and {point} of {args.series} differ in "
                             + ", ".join(f"{k} ({got.get(k, 'unset')} against {want.get(k, 'unset')})" for k in differ)
                             + ": not the same run, so the workflow would start it afresh")
        mine = [r for r in src_rows if r["point"] == point]
        width = next(iter(widths)) if widths else None
        missing = [k * width for k in whole_windows(state.t_sample, state.reach, width)
                   if not any(abs(float(r["t0"]) - k * width) < 1e-6 for r in mine)] if width else [None]
        if missing:
            raise SystemExit(f"granular.study: {args.from_series} has not banked every window of {point} up to its "
                             f"checkpoint at {state.time:g} s (missing from {missing[0]}): bank them first "
                             f"(granular.study long bank --series {args.from_series} --windows-only ...)")
        for r in mine:
            old = have.get((point, round(float(r["t0"]), 6)))
            if old is not None and old["psi6"] != r["psi6"]:
                raise SystemExit(f"granular.study: {args.series} already holds another {point} "
                                 f"(Psi6 {old['psi6']} against {r['psi6']} at {r['t0']} s)")
        os.makedirs(store, exist_ok=True)
        kept = bank_state(folder, point, os.path.join(args.banks, args.series), state.steps, state.time)
        if kept is not None and kept[0] > state.steps:
            print(f"{point}: {args.series} holds a newer state (t = {kept[1]:g} s); kept")
        bank_cost(folder, point, store)
        index_bank(args.banks, args.series, point, store, args.runs, purpose)
        new = [r for r in mine if (point, round(float(r["t0"]), 6)) not in have]
        rows += new
        have.update({(point, round(float(r["t0"]), 6)): r for r in new})
        write_windows(table, rows)
        print(f"{point}: adopted from {args.from_series} (run at t = {state.time:g} s): {len(new)} of its "
              f"{len(mine)} banked windows added")
    return 0


def restore(args):
    runs, store = os.path.join(args.runs, args.series), os.path.join(args.banks, args.series)
    for name in sorted(os.listdir(store)) if os.path.isdir(store) else []:
        if not name.endswith(".tar.xz"):
            continue
        point, tar_path = name[: -len(".tar.xz")], os.path.join(store, name)
        folder = os.path.join(runs, point)
        banked = banked_state(tar_path)
        ckpt = os.path.join(folder, "checkpoint.bin")
        if os.path.exists(ckpt):
            here = checkpoint_step(ckpt)
            if here >= banked[0]:
                print(f"{point}: the run here (step {here}) is not older than the bank (step {banked[0]}); kept")
                continue
        if os.path.isdir(folder) and os.listdir(folder):
            old = folder + ".before-restore"
            if os.path.exists(old):
                raise SystemExit(f"granular.study: {old} exists; move it away before restoring {point}")
            os.rename(folder, old)
            print(f"{point}: the older run here moved to {old}")
        unpack(tar_path, folder)
        print(f"{point}: restored at t = {banked[1]:g} s")
    return 0


def fifths(frame, parts=5):
    """Per point (a frame indexed by point, sorted): its banked span, its windows and the mean Psi6
    over the windows wholly inside the fourth and the fifth fifth of it (NaN when a fifth holds
    none), and its state point (phi_l, phi_s)."""
    out = {}
    for point, w in frame.sort_values(["t0", "t1", "psi6"]).groupby("point", sort=True):
        t_first, t_last = float(w["t0"].iloc[0]), float(w["t1"].iloc[-1])
        span = (t_last - t_first) / parts

        def part(k):
            lo, hi = t_first + k * span, t_first + (k + 1) * span
            v = w.loc[(lo - 1e-9 <= w["t0"]) & (w["t1"] <= hi + 1e-9), "psi6"]
            return statistics.fmean(v) if len(v) else math.nan
        out[point] = {"from": t_first, "to": t_last, "windows": len(w), "fourth": part(parts - 2),
                      "fifth": part(parts - 1), "phi_l": w["phi_large"].iloc[0], "phi_s": w["phi_small"].iloc[0]}
    return pd.DataFrame.from_dict(out, orient="index")


def banked_windows(args):
    """The banked windows of the series as a frame (windows.window_frame; saying so when there are none)."""
    rows = window_frame(os.path.join(args.store, args.series, "windows.csv"))
    if rows.empty:
        print(f"no banked windows for {args.series}")
    return rows


def status_points(per):
    """Per state point (its seeds from the rows' state columns): has Psi6 levelled off? The change
    from the 4th to the 5th fifth, seed by seed over the same span, within its seed error."""
    print("\nstate points, seeds pooled: Psi6 has levelled off when the change from the 4th to the 5th fifth,")
    print("taken seed by seed over the same span, is within its seed error")
    for (phi_l, phi_s), vs in per.groupby(["phi_l", "phi_s"], sort=True):
        g = f"({phi_l:g}, {phi_s:g})"
        spans = set(zip(vs["from"], vs["to"]))
        if len(spans) > 1:
            print(f"{g:28s} seeds banked over different spans ({', '.join(f'{a:g}-{b:g}' for a, b in sorted(spans))}): not compared")
        elif vs[["fourth", "fifth"]].isna().any(axis=None):
            print(f"{g:28s} not enough windows")
        elif len(vs) < 2:
            print(f"{g:28s} 1 seed: no seed error")
        else:
            m, e, _ = mean_err(vs["fifth"] - vs["fourth"])
            a, ea, _ = mean_err(vs["fifth"])
            print(f"{g:28s} {len(vs)} seeds, {vs['from'].iloc[0]:g}-{vs['to'].iloc[0]:g} s: Psi6 in the last fifth {a:.3f} +- {ea:.3f}; "
                  f"change from the 4th {m:+.3f} +- {e:.3f}: {'levelled off' if abs(m) <= e else 'still moving'}")


def status(args):
    rows = banked_windows(args)
    if rows.empty:
        return 0
    check_states(rows, os.path.join(args.store, args.series, "windows.csv"))
    per = fifths(rows)
    costs = read_costs(os.path.join(args.store, args.series))
    fmt = lambda v, w=15: f"{v:{w}.3f}" if v is not None and not math.isnan(v) else f"{'-':>{w}s}"
    print(f"{'point':28s} {'banked [s]':>12s} {'windows':>7s} {'Psi6 4th fifth':>15s} {'Psi6 5th fifth':>15s} {'core-h':>7s}")
    spent = []
    for point, v in per.to_dict("index").items():
        cost = banked_cost(os.path.join(args.banks, args.series), point, costs)
        spent.append(cost)
        print(f"{point:28s} {v['from']:5g}-{v['to']:<6g} {v['windows']:7d} {fmt(v['fourth'])} {fmt(v['fifth'])} {fmt(cost, 7)}")
    known = [c for c in spent if c is not None]
    print(f"\ncore-hours of the {len(known)} runs with a recorded cost: {sum(known):.2f} (each run's wall time since it "
          f"started, times its threads; {len(spent) - len(known)} without)")
    status_points(per)
    return 0
