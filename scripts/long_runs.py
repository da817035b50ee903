#!/usr/bin/env python3
"""Runs longer than a session (docs/workflow.md, "Runs longer than a session").

A machine lives for one session, a run of 100 s of shaking for several. Between sessions a run
is kept in the repository as its bank: the state it reached (checkpoint.bin, config.json and
workflow_args.txt, compressed: a few hundred kB, in data/banks/<series>/) and the analysis of
every window of its dump so far (one CSV row per window). The dumps themselves are never kept.

    python3 scripts/long_runs.py restore --series finding2     # before the runs: bank -> runs/
    timeout -s INT 2h snakemake -c2 all_finding2 ...            # the runs go on from there
    python3 scripts/long_runs.py bank --series finding2 --analyse BUILD/.../structure_analysis
    python3 scripts/long_runs.py bank --series seeds --windows-only ...  # finished runs: their windows, no state
    python3 scripts/long_runs.py status --series finding2       # how far, and levelled off yet?
    python3 scripts/long_runs.py plot --series finding2 [--mark 22]  # Psi6, g(R) peak, contacts against time
    python3 scripts/long_runs.py plot --series bidisperse_separated --against bidisperse  # two starts, one figure
    python3 scripts/long_runs.py table --series finding2 [--from 100 --to 150]  # the Psi6 table of docs/reproduction.md
    python3 scripts/long_runs.py states --series seeds finding2 --from 3 --to 5   # seeds pooled, against phi_s
    python3 scripts/long_runs.py rdf --series finding2 --from 80 --to 100 --analyse ...  # g(R) families, seeds pooled
    python3 scripts/long_runs.py snapshots --series seeds --from 28 --to 30 --analyse ...  # last frames, S(k) maps
    python3 scripts/long_runs.py adopt --series finding2 --from-series seeds --points pl0.55_ps0.6_s1 ...
                                                                # a finished run goes on in another series
    python3 scripts/long_runs.py compare --series L100 --against seeds --from 5 --to 10   # same state as the seeds?
    python3 scripts/long_runs.py meet --series bidisperse_separated --against bidisperse --from 10 --to 30
                                                                # when does the separated start reach the random one?

restore unpacks a banked state into runs/<series>/<point>/ where the run there is older or
missing; workflow/scripts/run_point.sh then continues it with --resume --fresh-outputs (the
outputs start at the banked step). bank analyses the windows [k W, (k + 1) W) that lie wholly
in a run's dump and are not yet banked (structure_analysis of the large spheres; large-large
contacts; the series.csv means), appends them to <store>/<series>/windows.csv and replaces the
point's banked state with the run's newest checkpoint; it records each run's cost (wall time
since the run started, times its threads) in <store>/<series>/costs.csv. status prints, per point,
the time reached, the windows banked, Psi6 in the last two fifths of the run and its core-hours, and per state point
(the seeds of a point pooled, all banked over the same span) whether Psi6 has levelled off: the
change from the fourth to the fifth fifth, seed by seed, is within its seed error (issue 12's
criterion). states pools, for each state point of one or more series, every seed's mean over
the windows inside [--from, --to] into a mean and its seed error (the scatter between seeds),
and draws Psi6 (with the patch null), the contact peak of g(R) and the large-large contacts
against phi_s, one line per phi_l. rdf does the same for the whole g(R) curve, from the dumps of
the runs still on disk (this session's). adopt banks runs of another series (on disk, their
windows banked) as points of this one, where the two series files give them the same parameters
apart from t_end and free_flight: restored, the workflow continues them in this series; states
and rdf count a run that two series hold once. A run stopped in the middle of a window loses that window (its next session's dump
starts after it): let the runs end on a whole window, as a t_end in whole seconds does.
"""
import argparse
import collections
import itertools
import csv
import json
import math
import os
import re
import statistics
import struct
import sys
import tarfile

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import reproduction as rp  # noqa: E402
from run_names import SEED_SUFFIX, point_of, seed_of  # noqa: E402

# what a bank holds of a run: what a continuation needs (data/README.md); no summary, so that a
# restored run is one the workflow continues, not one it takes as done
BANKED_FILES = ("checkpoint.bin", "config.json", "workflow_args.txt")
COLUMNS = ["point", "t0", "t1", "frames", "psi6", "psi6_local", "psi6_null_p95", "S_max", "g_contact", "g_outer",
           "R_outer", "ll_contacts", "T_h_large", "T_z_large", "T_h_small", "contacts_per_particle"]
# <store>/<series>/costs.csv: per run, what it cost to reach the time banked (issue 12's bookkeeping)
COST_COLUMNS = ["point", "t_reached", "steps", "particles", "threads", "free_flight", "wall_seconds", "core_hours",
                "ns_per_particle_step"]


CHECKPOINT_MAGIC = b"GRNCKPT2"  # include/granular/io/checkpoint.hpp


def header_step(head, where):
    """The step in the first 32 bytes of a vibrated_mixture checkpoint: the payload starts with
    the particle count and the step (simulation::save, after the magic and the payload size)."""
    if len(head) < 32 or head[:8] != CHECKPOINT_MAGIC:
        raise ValueError(f"{where}: not a granular checkpoint (layout {CHECKPOINT_MAGIC.decode()})")
    return struct.unpack_from("<q", head, 24)[0]


def checkpoint_step(path):
    with open(path, "rb") as f:
        return header_step(f.read(32), path)


# A run as the bank sees it: the step and time of its checkpoint, dt, where its outputs start
# (outputs_from_step in config.json, in seconds) and where its sampling starts (t_sample).
class RunState(collections.namedtuple("RunState", "steps time dt outputs_from t_sample")):
    @property
    def dump_from(self):
        """Where the run's dump starts: its outputs' start or the sampling start, the later."""
        return max(self.outputs_from, self.t_sample)

    @property
    def reach(self):
        """The time the run has reached, for comparing with times in seconds: a run of t_end
        takes round(t_end / dt) steps, so where dt does not divide t_end (--dt auto) it ends up to
        half a step before or after t_end. Half a step is added: a run of 10 s at dt = 3.283e-7 s
        (9.99999994 s) has reached 10 s, and holds the window 9-10 s."""
        return self.time + 0.5 * self.dt

    def ends_at(self, t):
        """Whether the run's last step is the step nearest to time t."""
        return abs(self.time - t) <= 0.5 * self.dt


def whole_windows(t_from, t_to, width):
    """The indices k of the windows [k W, (k + 1) W) that lie wholly inside [t_from, t_to]."""
    return range(math.ceil(t_from / width - 1e-9), math.floor(t_to / width + 1e-9))


def rows_inside(rows, t_from=None, t_to=None):
    """The banked window rows that lie wholly inside [t_from, t_to] (an end given as None is open)."""
    lo = -math.inf if t_from is None else t_from - 1e-9
    hi = math.inf if t_to is None else t_to + 1e-9
    return [r for r in rows if float(r["t0"]) >= lo and float(r["t1"]) <= hi]


def run_state(folder):
    """The RunState of the run in folder, from its checkpoint and config.json (both always
    current, unlike a summary after a hard kill), or None."""
    ckpt, cfg_path = os.path.join(folder, "checkpoint.bin"), os.path.join(folder, "config.json")
    if not (os.path.exists(ckpt) and os.path.exists(cfg_path)):
        return None
    cfg = rp.load_json(cfg_path)
    dt, steps = float(cfg["dt"]), checkpoint_step(ckpt)
    return RunState(steps, steps * dt, dt, int(cfg.get("outputs_from_step", 0)) * dt, float(cfg["t_sample"]))


def banked_state(tar_path):
    """(steps, time) of a banked state, from the checkpoint and config inside the archive."""
    with tarfile.open(tar_path) as t:
        steps = header_step(t.extractfile("checkpoint.bin").read(32), f"{tar_path}: checkpoint.bin")
        cfg = json.load(t.extractfile("config.json"))
    return steps, steps * float(cfg["dt"])


def read_windows(path):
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
        t = int(block.split("\n", 2)[1]) * dt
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
                if line.startswith("ITEM: TIMESTEP") and block:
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


def newest_summary(folder):
    """The path of the run's newest summary (summary.json once finished, summary.partial.json after
    a pause or Ctrl-C), or None."""
    paths = [os.path.join(folder, n) for n in ("summary.json", "summary.partial.json")
             if os.path.exists(os.path.join(folder, n))]
    return max(paths, key=os.path.getmtime) if paths else None


def run_cost(summary):
    """A run's cost so far, from its summary: vibrated_mixture's wall_seconds counts every part of
    the run since it started (the checkpoint carries it across --resume, and across sessions
    through the bank), times the threads it ran on. ns_per_particle_step is that of the run's last
    part (since its last start)."""
    wall, threads = float(summary["wall_seconds"]), int(summary.get("threads", 1))
    n = summary.get("particles", {})
    n = sum(int(v) for v in n.values()) if isinstance(n, dict) else int(n)
    return {"t_reached": f"{float(summary['time']):.6g}", "steps": int(summary["steps"]), "particles": n,
            "threads": threads, "free_flight": (summary.get("free_flight") or {}).get("mode", ""),
            "wall_seconds": f"{wall:.3f}", "core_hours": f"{wall * threads / 3600:.4g}",
            "ns_per_particle_step": f"{float(summary.get('ns_per_particle_step', math.nan)):.3g}"}


def read_costs(store):
    return {r["point"]: r for r in read_windows(os.path.join(store, "costs.csv"))}


def bank_cost(folder, point, store):
    """Records the run's cost to its newest summary in <store>/costs.csv, unless the row there is of
    a later step (a summary lags its checkpoint only after a hard kill: the row then says how far
    the cost it gives reaches)."""
    path = newest_summary(folder)
    if path is None:
        return
    row = dict(run_cost(rp.load_json(path)), point=point)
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
    return float(index[0]["core_hours"]) if index else None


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


def bank_windows(folder, point, args, rows, have, state):
    """Analyses the run's windows [k W, (k + 1) W) that lie wholly in its dump (from the start of
    its outputs and t_sample on, up to its checkpoint) and are not yet banked; appends them to rows."""
    dt = state.dt
    todo = [(k * args.window, (k + 1) * args.window) for k in whole_windows(state.dump_from, state.reach, args.window)
            if (point, round(k * args.window, 6)) not in have]
    dump = os.path.join(folder, "dump.lammpstrj")
    if not todo or not os.path.exists(dump):
        return
    files, ll = split_windows(dump, dt, todo, os.path.join(folder, "windows", "frames"))
    series = os.path.join(folder, "series.csv")
    for t0, t1 in todo:
        out = rp.window_analysis(folder, args.analyse, dt, t0, t1, dump=files[(t0, t1)])
        os.remove(files[(t0, t1)])
        a = rp.load_json(os.path.join(out, "summary.json"))
        rec = {"point": point, "t0": f"{t0:g}", "t1": f"{t1:g}", "frames": a.get("frames", ""),
               "psi6": a["psi6"]["mean"], "psi6_local": a.get("psi6_local", {}).get("mean", ""),
               "psi6_null_p95": (a["psi6"].get("patch_null") or {}).get("p95", ""), "S_max": a["sk"]["peak"]["S"],
               "ll_contacts": ll[(t0, t1)]}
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
        raise SystemExit(f"long_runs.py: {table} holds windows of {', '.join(f'{w:g}' for w in sorted(widths))} s; "
                         f"--window {args.window:g} would mix widths")
    have = {(r["point"], round(float(r["t0"]), 6)) for r in rows}
    failed = []
    on_disk = sorted(os.listdir(runs)) if os.path.isdir(runs) else []
    unknown = sorted(set(args.points or []) - set(on_disk))
    if unknown:
        raise SystemExit(f"long_runs.py: no run {', '.join(unknown)} under {runs}")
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
        except Exception as e:  # one broken point must not cost the others their bank
            failed.append(point)
            print(f"{point}: NOT banked: {e}", file=sys.stderr)
        write_windows(table, rows)
    if failed:
        print(f"long_runs.py: {len(failed)} point(s) not banked: {', '.join(failed)}", file=sys.stderr)
        return 1
    return 0


REPO = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


sys.path.insert(0, os.path.join(REPO, "workflow"))
import state_points  # workflow/state_points.py: the Snakefile reads the series with it too


def series_file(series_dir, series):
    try:
        return state_points.series_path(series_dir, series)
    except ValueError as err:
        raise SystemExit(f"long_runs.py: {err}")


def point_args(series_dir, config_path, profile, series, point):
    """The vibrated_mixture options the workflow gives a point, one list item each, rendered by
    the module the Snakefile renders them with (workflow/state_points.py). None where the series
    has no such point."""
    import yaml
    with open(config_path) as f:
        cfg = yaml.safe_load(f) or {}
    try:
        overrides = state_points.profile_overrides(cfg, profile)
        _, points = state_points.load_series(series_file(series_dir, series), cfg.get("defaults"), overrides)
    except ValueError as err:
        raise SystemExit(f"long_runs.py: {err}")
    return state_points.option_list(points[point]) if point in points else None


# what run_point.sh resumes a run across (a longer t_end, the other free-flight path)
RESUMABLE_OPTIONS = ("--t-end", "--free-flight")


def fixed_options(args):
    """{option: value} of a run's options without the resumable ones: what run_point.sh compares."""
    return {args[i]: args[i + 1] for i in range(0, len(args) - 1, 2) if args[i] not in RESUMABLE_OPTIONS}


def run_options(folder):
    stamp = os.path.join(folder, "workflow_args.txt")
    if not os.path.exists(stamp):
        return None
    with open(stamp) as f:
        return fixed_options([line.rstrip("\n") for line in f if line.strip()])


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
        raise SystemExit(f"long_runs.py: the windows of {args.from_series} and {args.series} have different widths "
                         f"({', '.join(f'{w:g}' for w in sorted(widths))} s)")
    have = {(r["point"], round(float(r["t0"]), 6)): r for r in rows}
    for point in args.points:
        want = point_args(args.series_dir, args.config, args.profile, args.series, point)
        if want is None:
            raise SystemExit(f"long_runs.py: {series_file(args.series_dir, args.series)} has no point {point}")
        folder = os.path.join(src_runs, point)
        state, got = run_state(folder), run_options(folder)
        if state is None or got is None:
            raise SystemExit(f"long_runs.py: {folder} holds no run of the workflow (checkpoint.bin, config.json, workflow_args.txt)")
        want = fixed_options(want)
        differ = sorted(k for k in set(want) | set(got) if want.get(k) != got.get(k))
        if differ:
            raise SystemExit(f"long_runs.py: the run {folder} and {point} of {args.series} differ in "
                             + ", ".join(f"{k} ({got.get(k, 'unset')} against {want.get(k, 'unset')})" for k in differ)
                             + ": not the same run, so the workflow would start it afresh")
        mine = [r for r in src_rows if r["point"] == point]
        width = next(iter(widths)) if widths else None
        missing = [k * width for k in whole_windows(state.t_sample, state.reach, width)
                   if not any(abs(float(r["t0"]) - k * width) < 1e-6 for r in mine)] if width else [None]
        if missing:
            raise SystemExit(f"long_runs.py: {args.from_series} has not banked every window of {point} up to its "
                             f"checkpoint at {state.time:g} s (missing from {missing[0]}): bank them first "
                             f"(long_runs.py bank --series {args.from_series} --windows-only ...)")
        for r in mine:
            old = have.get((point, round(float(r["t0"]), 6)))
            if old is not None and old["psi6"] != r["psi6"]:
                raise SystemExit(f"long_runs.py: {args.series} already holds another {point} "
                                 f"(Psi6 {old['psi6']} against {r['psi6']} at {r['t0']} s)")
        kept = bank_state(folder, point, os.path.join(args.banks, args.series), state.steps, state.time)
        if kept is not None and kept[0] > state.steps:
            print(f"{point}: {args.series} holds a newer state (t = {kept[1]:g} s); kept")
        bank_cost(folder, point, store)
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
                raise SystemExit(f"long_runs.py: {old} exists; move it away before restoring {point}")
            os.rename(folder, old)
            print(f"{point}: the older run here moved to {old}")
        os.makedirs(folder, exist_ok=True)
        with tarfile.open(tar_path) as t:
            if hasattr(tarfile, "data_filter"):
                t.extractall(folder, filter="data")
            else:
                t.extractall(folder)
        print(f"{point}: restored at t = {banked[1]:g} s")
    return 0


def fifths(rows, parts=5):
    """Per point: its banked span and the mean Psi6 over the windows wholly inside the fourth and
    the fifth fifth of it (None when a fifth holds no window)."""
    out = {}
    for point in sorted({r["point"] for r in rows}):
        w = sorted((float(r["t0"]), float(r["t1"]), float(r["psi6"])) for r in rows if r["point"] == point)
        t_first, t_last = w[0][0], w[-1][1]
        span = (t_last - t_first) / parts

        def part(k):
            lo, hi = t_first + k * span, t_first + (k + 1) * span
            v = [p for t0, t1, p in w if lo - 1e-9 <= t0 and t1 <= hi + 1e-9]
            return statistics.fmean(v) if v else None
        out[point] = {"from": t_first, "to": t_last, "windows": len(w), "fourth": part(parts - 2), "fifth": part(parts - 1)}
    return out


def banked_windows(args):
    """The banked windows of the series (saying so when there are none)."""
    rows = read_windows(os.path.join(args.store, args.series, "windows.csv"))
    if not rows:
        print(f"no banked windows for {args.series}")
    return rows


def status(args):
    rows = banked_windows(args)
    if not rows:
        return 0
    per = fifths(rows)
    store = os.path.join(args.store, args.series)
    costs = read_costs(store)
    fmt = lambda v, w=15: f"{v:{w}.3f}" if v is not None else f"{'-':>{w}s}"
    print(f"{'point':28s} {'banked [s]':>12s} {'windows':>7s} {'Psi6 4th fifth':>15s} {'Psi6 5th fifth':>15s} {'core-h':>7s}")
    groups, spent = {}, []
    for point, v in per.items():
        cost = banked_cost(os.path.join(args.banks, args.series), point, costs)
        spent.append(cost)
        print(f"{point:28s} {v['from']:5g}-{v['to']:<6g} {v['windows']:7d} {fmt(v['fourth'])} {fmt(v['fifth'])} {fmt(cost, 7)}")
        groups.setdefault(point_of(point), []).append(v)
    known = [c for c in spent if c is not None]
    print(f"\ncore-hours of the {len(known)} runs with a recorded cost: {sum(known):.2f} (each run's wall time since it "
          f"started, times its threads; {len(spent) - len(known)} without)")
    print("\nstate points, seeds pooled: Psi6 has levelled off when the change from the 4th to the 5th fifth,")
    print("taken seed by seed over the same span, is within its seed error (issue 12's criterion)")
    for g, vs in sorted(groups.items()):
        spans = {(v["from"], v["to"]) for v in vs}
        if len(spans) > 1:
            print(f"{g:28s} seeds banked over different spans ({', '.join(f'{a:g}-{b:g}' for a, b in sorted(spans))}): not compared")
            continue
        if any(v["fourth"] is None or v["fifth"] is None for v in vs):
            print(f"{g:28s} not enough windows")
            continue
        if len(vs) < 2:
            print(f"{g:28s} 1 seed: no seed error")
            continue
        m, e = seed_mean(v["fifth"] - v["fourth"] for v in vs)
        a, ea = seed_mean(v["fifth"] for v in vs)
        print(f"{g:28s} {len(vs)} seeds, {vs[0]['from']:g}-{vs[0]['to']:g} s: Psi6 in the last fifth {a:.3f} +- {ea:.3f}; "
              f"change from the 4th {m:+.3f} +- {e:.3f}: {'levelled off' if abs(m) <= e else 'still moving'}")
    return 0


def seed_mean(values):
    """Mean over seeds and its standard error (the scatter between seeds); needs two or more."""
    v = list(values)
    return statistics.fmean(v), statistics.stdev(v) / math.sqrt(len(v))


def seed_band(seeds, key):
    """Window centres, mean over seeds and its standard error (the scatter between seeds) for
    the windows that every seed has; an empty band for fewer than two seeds."""
    by_window = {}
    for rs in seeds.values():
        for r in rs:
            by_window.setdefault((float(r["t0"]), float(r["t1"])), []).append(float(r[key]))
    mid, mean, err = [], [], []
    for (t0, t1), v in sorted(by_window.items()):
        if len(seeds) < 2 or len(v) != len(seeds):
            continue
        m, e = seed_mean(v)
        mid.append(0.5 * (t0 + t1))
        mean.append(m)
        err.append(e)
    return mid, mean, err


PLOT_ROWS = (("psi6", "Psi6 (dashed: patch null p95)"), ("g_contact", "contact peak of g(R)"),
             ("ll_contacts", "large-large contacts per large sphere"))


AGAINST_COLOURS = ("0.5", "#c08a4a", "#8a7fc0")  # muted: grey, brown, violet


def by_state_point(rows):
    """Windows grouped by state point (the point name without its _s<seed>), then by run."""
    groups = {}
    for r in rows:
        groups.setdefault(point_of(r["point"]), {}).setdefault(r["point"], []).append(r)
    return groups


def plot(args):
    """Psi6, the contact peak of g(R) and the large-large contacts against time, one column per
    state point, a line per seed, the patch null's 95th percentile dashed, and the mean over seeds
    with its standard error (the scatter between seeds) in black and grey: <store>/<series>/
    windows.png. With --against, the runs of the same state points in those series (e.g. the
    random start against the separated one) are drawn thin, in grey, brown, violet, and the figure is
    <store>/<series>/windows_vs_<against>.png."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    rows = banked_windows(args)
    if not rows:
        return 0
    groups = by_state_point(rows)
    others = []
    for series in args.against or []:
        other = read_windows(os.path.join(args.store, series, "windows.csv"))
        if not other:
            raise SystemExit(f"long_runs.py: no banked windows of {series} (--against)")
        others.append((series, by_state_point(other)))
    if others and not any(g in o for g in groups for _, o in others):
        raise SystemExit(f"long_runs.py: {', '.join(s for s, _ in others)} share no state point with {args.series}")

    def mids(rs):
        return [0.5 * (float(r["t0"]) + float(r["t1"])) for r in rs]

    def values(rs, key):
        return [float(r[key]) if r.get(key) not in (None, "") else float("nan") for r in rs]

    fig, axes = plt.subplots(len(PLOT_ROWS), len(groups), figsize=(4.2 * len(groups), 8.5), squeeze=False, sharex="col")
    for c, (g, seeds) in enumerate(sorted(groups.items())):
        for (series, other), colour in zip(others, itertools.cycle(AGAINST_COLOURS)):
            for n, (point, rs) in enumerate(sorted(other.get(g, {}).items())):
                rs = sorted(rs, key=lambda r: float(r["t0"]))
                for row, (key, _) in enumerate(PLOT_ROWS):
                    axes[row][c].plot(mids(rs), values(rs, key), "-", color=colour, lw=1.0,
                                      label=series if row == 0 and n == 0 else None)
        for point, rs in sorted(seeds.items()):
            rs = sorted(rs, key=lambda r: float(r["t0"]))
            seed = SEED_SUFFIX.search(point)
            label = f"seed {seed.group(1)}" if seed else (args.series if others else point)
            line, = axes[0][c].plot(mids(rs), values(rs, "psi6"), "o-", ms=3, label=label)
            axes[0][c].plot(mids(rs), values(rs, "psi6_null_p95"), "--", color=line.get_color(), lw=0.8)
            for row, (key, _) in enumerate(PLOT_ROWS[1:], start=1):
                axes[row][c].plot(mids(rs), values(rs, key), "o-", ms=3, color=line.get_color())
        for row, (key, label) in enumerate(PLOT_ROWS):
            bm, bv, be = seed_band(seeds, key)
            if bm:
                lo, hi = [v - e for v, e in zip(bv, be)], [v + e for v, e in zip(bv, be)]
                axes[row][c].fill_between(bm, lo, hi, color="0.6", alpha=0.5, lw=0)
                axes[row][c].plot(bm, bv, "k-", lw=1.8, label=f"mean of {len(seeds)} seeds +- seed error" if row == 0 else None)
            for t in args.mark or []:
                axes[row][c].axvline(t, color="k", ls=":", lw=1)
            axes[row][c].set_ylabel(label)
        axes[0][c].set_title(g + (f" (dotted: {', '.join(f'{t:g}' for t in args.mark)} s)" if args.mark else ""))
        axes[-1][c].set_xlabel("t [s] (window centre)")
        axes[0][c].legend(fontsize=8)
    fig.tight_layout()
    name = "windows.png" if not others else f"windows_vs_{'_'.join(s for s, _ in others)}.png"
    out = os.path.join(args.store, args.series, name)
    fig.savefig(out, dpi=110)
    print(f"wrote {out}")
    return 0


def table(args):
    """The markdown table of docs/reproduction.md: Psi6 of each run in every --every-th banked
    window from the first, and in the last, with the S(k) peak of the last window; with --from
    and --to, of the windows wholly inside that span only (a long series' later part)."""
    rows = rows_inside(banked_windows(args), args.t_from, args.t_to)
    if not rows:
        if args.t_from is not None or args.t_to is not None:
            span = f"{args.t_from if args.t_from is not None else 0:g}-{args.t_to if args.t_to is not None else math.inf:g}"
            print(f"no banked windows of {args.series} inside {span} s", file=sys.stderr)
            return 1
        return 0
    runs = {}
    for r in rows:
        runs.setdefault(r["point"], {})[(float(r["t0"]), float(r["t1"]))] = r
    spans = sorted({w for ws in runs.values() for w in ws})
    shown = spans[::args.every]
    if spans[-1] not in shown:
        shown.append(spans[-1])
    last = spans[-1]
    print("| point | " + " | ".join(f"{a:g}-{b:g} s" for a, b in shown) + f" | S(k) peak, {last[0]:g}-{last[1]:g} s |")
    print("|---|" + "---|" * (len(shown) + 1))
    for point, ws in sorted(runs.items()):
        cell = lambda w, k, f: f.format(float(ws[w][k])) if w in ws else "-"
        print(f"| {point} | " + " | ".join(cell(w, "psi6", "{:.2f}") for w in shown) + f" | {cell(last, 'S_max', '{:.0f}')} |")
    return 0


STATE_KEYS = ("psi6", "psi6_null_p95", "psi6_local", "S_max", "g_contact", "g_outer", "ll_contacts",
              "T_h_large", "T_z_large", "T_h_small")
POINT_NAME = re.compile(r"^pl([0-9.]+)_ps([0-9.]+)(?:_s\d+)?$")


def against_phi_s(fig, axes, titles, t_from, t_to, suptitle, path, legend_size):
    """Labels panels drawn against phi_s with their titles and the span, and saves the figure."""
    for ax, title in zip(axes, titles):
        ax.set_xlabel("phi_s")
        ax.set_title(f"{title}, {t_from:g}-{t_to:g} s", fontsize=10)
    axes[0].legend(fontsize=legend_size)
    fig.suptitle(suptitle, fontsize=9)
    fig.tight_layout()
    fig.savefig(path, dpi=110)


def merged_runs(store, series_list, verb):
    """[(point, the series holding it, its windows)] of every run of the series with a
    pl<phi_l>_ps<phi_s>[_s<seed>] name (others are named and skipped), and the set of window
    widths of every banked row. A point banked in several series (long_runs.py adopt: a run
    continued in another series) is one run when the series share windows of it and agree on
    them: each window counts once. The same name without a shared window, or with windows that
    differ, is two runs: refused (not `verb`)."""
    widths, held = set(), {}
    for series in dict.fromkeys(series_list):  # a series named twice counts once
        for r in read_windows(os.path.join(store, series, "windows.csv")):
            t0, t1 = float(r["t0"]), float(r["t1"])
            widths.add(round(t1 - t0, 9))
            if not POINT_NAME.match(r["point"]):
                print(f"{series}/{r['point']}: not a pl<phi_l>_ps<phi_s>[_s<seed>] name; skipped")
                continue
            held.setdefault(r["point"], {}).setdefault(series, {})[round(t0, 6)] = r
    out = []
    for point, by_series in sorted(held.items()):
        names = list(by_series)
        windows = dict(by_series[names[0]])
        for other in names[1:]:
            shared = set(windows) & set(by_series[other])
            if not shared or any(windows[t]["psi6"] != by_series[other][t]["psi6"] for t in shared):
                raise SystemExit(f"long_runs.py: {names[0]}/{point} and {other}/{point} are two runs under one name "
                                 f"({'no window in common' if not shared else 'their windows differ'}): not {verb}; "
                                 f"name them apart or leave one series out")
            windows.update(by_series[other])
        out.append((point, names, list(windows.values())))
    return out, widths


def pool_states(store, series_list, t_from, t_to):
    """Rows of (phi_l, phi_s, seeds, series, <key>, <key>_err, <key>_n for STATE_KEYS): per state
    point of the series, each seed's mean over its windows inside [t_from, t_to], then the mean
    over seeds and its standard error (NaN for one seed). A seed whose windows do not cover the
    span is left out and named; no result, or two runs under one name, stops the command."""
    groups = {}
    runs, widths = merged_runs(store, series_list, "pooled")
    for point, names, windows in runs:
        m = POINT_NAME.match(point)
        state = (float(m.group(1)), float(m.group(2)))  # by value: pl0.2_ps1 and pl0.2_ps1.0 are one point
        groups.setdefault(state, {})[point] = {  # every seed, to name those left out
            "series": set(names),
            "rows": rows_inside(windows, t_from, t_to)}
    if len(widths) > 1:
        raise SystemExit(f"long_runs.py: the windows of {', '.join(series_list)} have different widths "
                         f"({', '.join(f'{w:g}' for w in sorted(widths))} s): not pooled")
    if not groups:
        raise SystemExit(f"long_runs.py: no banked windows of {', '.join(series_list)}")
    (width,) = widths
    need = len(whole_windows(t_from, t_to, width))
    out_rows = []
    for state, seeds in sorted(groups.items()):
        full = {k: v["rows"] for k, v in seeds.items() if len(v["rows"]) >= need}
        for point, v in sorted(seeds.items()):
            if len(v["rows"]) < need:
                print(f"{'+'.join(sorted(v['series']))}/{point}: {len(v['rows'])} of {need} windows in {t_from:g}-{t_to:g} s; left out")
        if not full:
            continue
        row = {"phi_l": state[0], "phi_s": state[1], "seeds": len(full),
               "series": " ".join(sorted({s for k in full for s in seeds[k]["series"]}))}
        for key in STATE_KEYS:
            per_seed = []
            for v in full.values():
                vals = [x for x in (float(r[key]) for r in v if r.get(key) not in (None, "")) if math.isfinite(x)]
                if vals:
                    per_seed.append(statistics.fmean(vals))
            row[key + "_n"] = len(per_seed)  # seeds with a value: fewer than `seeds` where a column is empty
            if len(per_seed) >= 2:
                row[key], row[key + "_err"] = seed_mean(per_seed)
            else:
                row[key], row[key + "_err"] = (per_seed[0] if per_seed else math.nan), math.nan
        out_rows.append(row)
    if not out_rows:
        raise SystemExit(f"long_runs.py: no run of {', '.join(series_list)} covers {t_from:g}-{t_to:g} s with whole windows")
    return out_rows


def states(args):
    """Per state point (the seeds of a point pooled, pool_states) over the windows inside
    [--from, --to]. Writes <store>/states_<series...>_<from>-<to>.csv and .png, prints a markdown
    table."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    t_from, t_to = args.t_from, args.t_to
    out_rows = pool_states(args.store, args.series, t_from, t_to)
    base = os.path.join(args.store, f"states_{'_'.join(args.series)}_{t_from:g}-{t_to:g}")
    cols = ["phi_l", "phi_s", "seeds", "series"] + [c for k in STATE_KEYS for c in (k, k + "_err", k + "_n")]
    with open(base + ".csv", "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=cols)
        w.writeheader()
        for r in out_rows:
            w.writerow(r)
    fig, axes = plt.subplots(1, 3, figsize=(13, 3.8))
    for phi_l in sorted({r["phi_l"] for r in out_rows}):
        sel = [r for r in out_rows if r["phi_l"] == phi_l]
        xs = [r["phi_s"] for r in sel]
        for ax, key in zip(axes, ("psi6", "g_contact", "ll_contacts")):
            line = ax.errorbar(xs, [r[key] for r in sel], yerr=[0 if math.isnan(r[key + "_err"]) else r[key + "_err"] for r in sel],
                               marker="o", capsize=3, label=f"phi_l = {phi_l:g}")
            if key == "psi6":
                ax.plot(xs, [r["psi6_null_p95"] for r in sel], "--", lw=0.9, color=line[0].get_color(),
                        label=f"phi_l = {phi_l:g}, patch null p95")
    against_phi_s(fig, axes, ("global Psi6", "contact peak of g(R)", "large-large contacts per large sphere"), t_from, t_to,
                  f"{', '.join(args.series)}: mean over seeds, bars = seed error (standard error over seeds)", base + ".png", 7)
    pm = lambda r, k, d=3: f"{r[k]:.{d}f}" + ("" if math.isnan(r[k + "_err"]) else f" +- {r[k + '_err']:.{d}f}")
    print(f"{t_from:g}-{t_to:g} s, mean over seeds +- seed error")
    print("| (phi_l, phi_s) | seeds | Psi6 | Psi6 null p95 | contact peak of g(R) | l-l contacts per large sphere | S(k) peak |")
    print("|---|---|---|---|---|---|---|")
    for r in out_rows:
        print(f"| ({r['phi_l']:g}, {r['phi_s']:g}) | {r['seeds']} | {pm(r, 'psi6')} | {pm(r, 'psi6_null_p95')} | "
              f"{pm(r, 'g_contact', 2)} | {pm(r, 'll_contacts')} | {pm(r, 'S_max', 1)} |")
    print(f"wrote {base}.csv, {base}.png")
    return 0


# global Psi6 and the S(k) peak depend on the number of spheres (1/sqrt(N) for no order; the max of
# S over a finer k grid), local Psi6 (mean |psi6| per sphere) does not: the one to compare across L
COMPARE_KEYS = (("psi6", "Psi6", 3), ("psi6_local", "local Psi6", 3), ("g_contact", "contact peak of g(R)", 2),
                ("ll_contacts", "large-large contacts per large sphere", 3), ("S_max", "S(k) peak", 1))


def compare(args):
    """The state points of --series (one or more seeds each) against the same points of
    --against (two or more seeds each) over the windows inside [--from, --to] (pool_states): for
    Psi6, the contact peak, the contacts and the S(k) peak, the ratio and z = (test - ref) /
    (s_ref sqrt(1/n_ref + 1/n_test)), s_ref the scatter of single runs of --against (the standard
    deviation over its seeds), taken as the scatter of single runs of --series too: a test of "the
    same state" at the reference's run-to-run noise. Writes <store>/compare_<series>_vs_<against>
    _<from>-<to>.csv and .png (and g(R) of both, rdf_compare_...png, where the dumps of both are
    on disk), prints a markdown table."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    t_from, t_to = args.t_from, args.t_to
    tests = pool_states(args.store, args.series, t_from, t_to)
    refs = {(r["phi_l"], r["phi_s"]): r for r in pool_states(args.store, args.against, t_from, t_to)}
    rows = []
    for t in tests:
        ref = refs.get((t["phi_l"], t["phi_s"]))
        if ref is None or ref["seeds"] < 2:
            print(f"({t['phi_l']:g}, {t['phi_s']:g}): {'no' if ref is None else 'one'} run of "
                  f"{', '.join(args.against)} covers {t_from:g}-{t_to:g} s; left out")
            continue
        row = {"phi_l": t["phi_l"], "phi_s": t["phi_s"], "seeds": t["seeds"], "ref_seeds": ref["seeds"]}
        for key, _, _ in COMPARE_KEYS + (("psi6_null_p95", "", 3),):
            sd = ref[key + "_err"] * math.sqrt(ref[key + "_n"]) if ref[key + "_n"] >= 2 else math.nan
            n_test = max(t[key + "_n"], 1)
            se = sd * math.sqrt(1.0 / ref[key + "_n"] + 1.0 / n_test) if math.isfinite(sd) else math.nan
            row.update({key: t[key], key + "_seed_err": t[key + "_err"] if t[key + "_n"] >= 2 else math.nan,
                        key + "_ref": ref[key], key + "_ref_sd": sd,
                        key + "_ratio": t[key] / ref[key] if ref[key] else math.nan,
                        key + "_z": (t[key] - ref[key]) / se if se and math.isfinite(se) and se > 0 else math.nan})
        rows.append(row)
    if not rows:
        raise SystemExit(f"long_runs.py: no state point of {', '.join(args.series)} has two or more runs of "
                         f"{', '.join(args.against)} over {t_from:g}-{t_to:g} s")
    base = os.path.join(args.store, f"compare_{'_'.join(args.series)}_vs_{'_'.join(args.against)}_{t_from:g}-{t_to:g}")
    cols = list(rows[0])
    with open(base + ".csv", "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=cols)
        w.writeheader()
        w.writerows(rows)
    fig, axes = plt.subplots(1, len(COMPARE_KEYS), figsize=(20, 3.8))
    for ax, (key, title, _) in zip(axes, COMPARE_KEYS):
        for k, phi_l in enumerate(sorted({r["phi_l"] for r in rows})):
            sel = sorted((r for r in rows if r["phi_l"] == phi_l), key=lambda r: r["phi_s"])
            xs = [r["phi_s"] for r in sel]
            ax.errorbar(xs, [r[key + "_ref"] for r in sel], yerr=[r[key + "_ref_sd"] for r in sel], fmt="o", capsize=3,
                        color=f"C{k}", mfc="none", label=f"{'+'.join(args.against)}, phi_l = {phi_l:g} (bar: s.d. of one run)")
            ax.plot(xs, [r[key] for r in sel], "s", color=f"C{k}", label=f"{'+'.join(args.series)}, phi_l = {phi_l:g}")
            if key == "psi6":
                ax.plot(xs, [r["psi6_null_p95"] for r in sel], "_", ms=14, color=f"C{k}", label=f"{'+'.join(args.series)} patch null p95")
    against_phi_s(fig, axes, [title for _, title, _ in COMPARE_KEYS], t_from, t_to,
                  f"{', '.join(args.series)} (squares) against {', '.join(args.against)} (circles: mean over seeds)", base + ".png", 6)
    print(f"{', '.join(args.series)} against {', '.join(args.against)}, {t_from:g}-{t_to:g} s: value (mean over its "
          f"seeds +- seed error, where two or more) / reference (mean over its seeds +- s.d. of one run), ratio, z")
    print("| (phi_l, phi_s) | seeds | " + " | ".join(title for _, title, _ in COMPARE_KEYS) + " |")
    print("|---|---|" + "---|" * len(COMPARE_KEYS))
    for r in rows:
        def value(k, d):
            err = r[k + "_seed_err"]
            return f"{r[k]:.{d}f}" + (f" +- {err:.{d}f}" if math.isfinite(err) else "")
        cells = [f"{value(k, d)} / {r[k + '_ref']:.{d}f} +- {r[k + '_ref_sd']:.{d}f} ({r[k + '_ratio']:.2f}, z = {r[k + '_z']:+.1f})"
                 for k, _, d in COMPARE_KEYS]
        print(f"| ({r['phi_l']:g}, {r['phi_s']:g}) | {r['seeds']} vs {r['ref_seeds']} | " + " | ".join(cells) + " |")
    print(f"wrote {base}.csv, {base}.png")
    # g(R) of both where the dumps are here: the reference's mean over seeds with the band of one
    # run's scatter, and the test's runs
    # (the reference first: where its dumps are gone, the test's windows are not analysed for nothing)
    curves = {}
    compared = {(r["phi_l"], r["phi_s"]) for r in rows}
    for which, series in (("ref", args.against), ("test", args.series)):
        sub = argparse.Namespace(**{**vars(args), "series": series})
        for phi_l, phi_s, _, point, _, _, out in runs_covering(sub, t_from, t_to, compared):
            d = rp.read_csv(os.path.join(out, "rdf.csv"))
            curves.setdefault((phi_l, phi_s), {}).setdefault(which, []).append((f"{series}/{point}", d["r_over_d"], d["g"]))
        if which == "ref":
            compared = {k for k, v in curves.items() if len(v.get("ref", [])) >= 2}
            if not compared:
                break
    both = {k: v for k, v in sorted(curves.items()) if len(v.get("ref", [])) >= 2 and v.get("test")}
    if not both:
        print("g(R): the dumps of both series over the span are not here; no g(R) figure")
        return 0
    fig, axes = plt.subplots(1, len(both), figsize=(4.6 * len(both), 3.6), squeeze=False)
    for ax, ((phi_l, phi_s), v) in zip(axes[0], both.items()):
        r, g = curves_on_one_grid(v["ref"] + v["test"], (phi_l, phi_s))
        ref, test = g[:len(v["ref"])], g[len(v["ref"]):]
        mean, sd = ref.mean(axis=0), ref.std(axis=0, ddof=1)
        ax.plot(r, mean, color="C0", lw=1.2, label=f"{'+'.join(args.against)} ({len(ref)} seeds)")
        ax.fill_between(r, mean - sd, mean + sd, color="C0", alpha=0.25, lw=0)
        for i, gt in enumerate(test):
            ax.plot(r, gt, color="C3", lw=1.0, label=f"{'+'.join(args.series)}" if i == 0 else None)
        ax.axhline(1.0, color="0.5", lw=0.6)
        ax.set_xlim(0, 6)
        ax.set_xlabel("R / d_l")
        ax.set_title(f"({phi_l:g}, {phi_s:g}), {t_from:g}-{t_to:g} s (band: s.d. of one run)", fontsize=9)
        ax.legend(fontsize=7)
    axes[0][0].set_ylabel("g(R) of the large spheres (xy)")
    fig.tight_layout()
    path = os.path.join(args.store, f"rdf_compare_{'_'.join(args.series)}_vs_{'_'.join(args.against)}_{t_from:g}-{t_to:g}.png")
    fig.savefig(path, dpi=110)
    print(f"wrote {path}")
    return 0


def blocks(rows, width, key, t_from=None, t_to=None):
    """(t0, t1, mean of key) over the successive blocks [k B, (k + 1) B) of width B whose windows
    are all banked with a finite value (inside [t_from, t_to] where given), in time order."""
    by_block = {}
    for r in rows_inside(rows, t_from, t_to):
        t0, t1 = float(r["t0"]), float(r["t1"])
        k = math.floor(t0 / width + 1e-9)
        value = float(r[key]) if r.get(key) not in (None, "") else math.nan
        if t1 <= (k + 1) * width + 1e-9 and math.isfinite(value):
            by_block.setdefault(k, []).append((t1 - t0, value))
    out = []
    for k, v in sorted(by_block.items()):
        if abs(sum(w for w, _ in v) - width) < 1e-6:  # whole blocks only
            out.append((k * width, (k + 1) * width, sum(w * x for w, x in v) / width))
    return out


def met_from(test_blocks, lo, hi):
    """The start of the first block from which every block of the run lies in [lo, hi], without a
    missing block between, or None."""
    start, previous_end = None, None
    for t0, t1, v in test_blocks:
        if previous_end is not None and abs(t0 - previous_end) > 1e-9:
            start = None  # a block is missing: what it held is not known
        if lo <= v <= hi:
            start = t0 if start is None else start
        else:
            start = None
        previous_end = t1
    return start


def runs_by_state(store, series_list):
    """{(phi_l, phi_s): {label: windows}} of every run of the series (merged_runs: a run banked in
    several series counts once)."""
    out = {}
    for point, names, windows in merged_runs(store, series_list, "compared")[0]:
        m = POINT_NAME.match(point)
        out.setdefault((float(m.group(1)), float(m.group(2))), {})[f"{'+'.join(names)}/{point}"] = windows
    return out


def meet(args):
    """When does each run of --series (e.g. the separated start) reach the state of --against (the
    random start) at the same state point? The reference is the range of --key (large-large
    contacts per large sphere by default) over the --block s blocks of every run of --against
    inside [--from, --to], widened by --tolerance of its ends on each side; a run has met it from
    the first block after which all its blocks lie inside (docs/reproduction.md, finding 5). Per
    state point with two or more runs of --series: the mean meeting time and the mean of the last
    block, each with its seed error. Writes <store>/meet_<series>_vs_<against>_<from>-<to>.csv,
    prints a markdown table."""
    key, width, tol = args.key, args.block, args.tolerance
    tests, refs = runs_by_state(args.store, args.series), runs_by_state(args.store, args.against)
    for runs in list(tests.values()) + list(refs.values()):
        for run, r in runs.items():
            for w in {round(float(x["t1"]) - float(x["t0"]), 9) for x in r}:
                if abs(width / w - round(width / w)) > 1e-6:
                    raise SystemExit(f"long_runs.py: --block {width:g} s is not a whole number of {run}'s {w:g} s windows")
    need = len(whole_windows(args.t_from, args.t_to, width))
    rows, pooled = [], []
    for state, runs in sorted(tests.items()):
        ref_blocks = {run: blocks(r, width, key, args.t_from, args.t_to) for run, r in sorted(refs.get(state, {}).items())}
        ref_blocks = {run: b for run, b in ref_blocks.items() if len(b) == need}
        if not ref_blocks:
            print(f"({state[0]:g}, {state[1]:g}): no run of {', '.join(args.against)} has its {need} blocks of {width:g} s "
                  f"in {args.t_from:g}-{args.t_to:g} s; left out")
            continue
        values = [v for b in ref_blocks.values() for _, _, v in b]
        lo, hi = min(values) - tol * abs(min(values)), max(values) + tol * abs(max(values))
        met, last = [], []
        for run, r in sorted(runs.items()):
            b = blocks(r, width, key)
            if not b:
                print(f"{run}: no whole block of {width:g} s; left out")
                continue
            t = met_from(b, lo, hi)
            rows.append({"phi_l": state[0], "phi_s": state[1], "run": run, "ref_runs": len(ref_blocks),
                         "ref_min": min(values), "ref_max": max(values), "lo": lo, "hi": hi,
                         "first_block": b[0][0], "t_reached": b[-1][1], "last_block": b[-1][2],
                         "met_from": t if t is not None else math.nan, "blocks_after": sum(1 for t0, _, _ in b if t is not None and t0 >= t)})
            met.append(t)
            last.append(b[-1][2])
        if len(last) >= 2:
            m_last, e_last = seed_mean(last)
            m_met, e_met = seed_mean(met) if all(t is not None for t in met) else (math.nan, math.nan)
            pooled.append((state, len(last), sum(t is not None for t in met), m_met, e_met, m_last, e_last))
    if not rows:
        raise SystemExit(f"long_runs.py: no state point of {', '.join(args.series)} has a reference in "
                         f"{', '.join(args.against)} over {args.t_from:g}-{args.t_to:g} s")
    base = os.path.join(args.store, f"meet_{'_'.join(args.series)}_vs_{'_'.join(args.against)}_{args.t_from:g}-{args.t_to:g}")
    write_rows(base + ".csv", list(rows[0]), rows)
    print(f"{key} over {width:g} s blocks; reference: the blocks of {', '.join(args.against)} over {args.t_from:g}-{args.t_to:g} s, "
          f"widened by {tol:g}; met from the first block after which every block lies inside")
    print("| (phi_l, phi_s) | run | reference range (runs) | last block (to) | met from |")
    print("|---|---|---|---|---|")
    for r in rows:
        met_text = (f"{r['met_from']:g}-{r['met_from'] + width:g} s ({r['blocks_after']} block{'s' if r['blocks_after'] != 1 else ''})" if math.isfinite(r["met_from"])
                    else "not met")
        print(f"| ({r['phi_l']:g}, {r['phi_s']:g}) | {r['run']} | {r['ref_min']:.3f}-{r['ref_max']:.3f} ({r['ref_runs']}) | "
              f"{r['last_block']:.3f} ({r['t_reached']:g} s) | {met_text} |")
    if pooled:
        print("\nseeds pooled: mean +- seed error")
        for state, n, n_met, m_met, e_met, m_last, e_last in pooled:
            met_text = f"met from {m_met:.1f} +- {e_met:.1f} s" if math.isfinite(m_met) else f"{n_met} of {n} met"
            print(f"({state[0]:g}, {state[1]:g}): {n} runs, last block {m_last:.3f} +- {e_last:.3f}, {met_text}")
    print(f"wrote {base}.csv")
    return 0


def curves_on_one_grid(curves, state):
    """(R grid, array of g, one row per run) of the (name, R, g) curves of one state point; runs
    whose g(R) lie on different R grids stop the command."""
    r = curves[0][1]
    if any(len(c[1]) != len(r) or not np.allclose(c[1], r) for c in curves):
        raise SystemExit(f"long_runs.py: the runs of ({state[0]:g}, {state[1]:g}) have g(R) on different R grids")
    return r, np.array([c[2] for c in curves])


def runs_covering(args, t_from, t_to, states=None):
    """The runs of the series still on disk whose dump covers [t_from, t_to], one per point name,
    as (phi_l, phi_s, series, point, folder, RunState, window analysis folder); names those left
    out. Only the state points in `states` ({(phi_l, phi_s)}), where given: the others' windows are
    not analysed. A point in two series (adopt) is one run where both give it the same options,
    and two runs under one name (other options) stop the command."""
    found, counted = [], {}
    for series in dict.fromkeys(args.series):  # a series named twice counts once
        runs = os.path.join(args.runs, series)
        for point in sorted(os.listdir(runs)) if os.path.isdir(runs) else []:
            folder, m = os.path.join(runs, point), POINT_NAME.match(point)
            if m and states is not None and (float(m.group(1)), float(m.group(2))) not in states:
                continue
            state = run_state(folder) if m else None
            if state is None or not os.path.exists(os.path.join(folder, "dump.lammpstrj")):
                continue
            if state.dump_from > t_from + 1e-9 or state.reach < t_to - 1e-9:
                print(f"{series}/{point}: its dump covers {state.dump_from:g}-{state.time:g} s, "
                      f"not {t_from:g}-{t_to:g} s; left out")
                continue
            if point in counted:  # the same run continued in another series (adopt) covers the span once
                first = counted[point]
                if run_options(folder) != run_options(os.path.join(args.runs, first, point)):
                    raise SystemExit(f"long_runs.py: {first}/{point} and {series}/{point} are two runs under one name "
                                     f"(their options differ): not pooled")
                print(f"{series}/{point}: the same run as {first}/{point}, which covers {t_from:g}-{t_to:g} s; counted once")
                continue
            counted[point] = series
            out = rp.window_analysis(folder, args.analyse, state.dt, t_from, t_to, last=state.ends_at(t_to))
            found.append((float(m.group(1)), float(m.group(2)), series, point, folder, state, out))
    return found


def rdf(args):
    """g(R) of the large spheres over [--from, --to] for every run of the series still here (its
    dump must cover the span: runs of this session), pooled per state point: the mean over seeds
    and its standard error in every bin. Writes <store>/rdf_<series...>_<from>-<to>.csv and .png
    (a panel per phi_l, a curve per phi_s with its seed band)."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    t_from, t_to = args.t_from, args.t_to
    curves = {}
    for phi_l, phi_s, series, point, folder, state, out in runs_covering(args, t_from, t_to):
        d = rp.read_csv(os.path.join(out, "rdf.csv"))
        curves.setdefault((phi_l, phi_s), []).append((f"{series}/{point}", d["r_over_d"], d["g"]))
    if not curves:
        print(f"long_runs.py: no run of {', '.join(args.series)} under {args.runs} covers {t_from:g}-{t_to:g} s", file=sys.stderr)
        return 1
    base = os.path.join(args.store, f"rdf_{'_'.join(args.series)}_{t_from:g}-{t_to:g}")
    pooled = {}
    with open(base + ".csv", "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(["phi_l", "phi_s", "seeds", "r_over_d", "g", "g_err"])
        for (phi_l, phi_s), cs in sorted(curves.items()):
            r, g = curves_on_one_grid(cs, (phi_l, phi_s))
            mean = g.mean(axis=0)
            err = g.std(axis=0, ddof=1) / math.sqrt(len(cs)) if len(cs) > 1 else np.full_like(mean, np.nan)
            pooled[(phi_l, phi_s)] = (r, mean, err, len(cs))
            for ri, gi, ei in zip(r, mean, err):
                w.writerow([f"{phi_l:g}", f"{phi_s:g}", len(cs), f"{ri:g}", f"{gi:.6g}", f"{ei:.6g}"])
    rows = sorted({k[0] for k in pooled})
    fig, axes = plt.subplots(1, len(rows), figsize=(5.5 * len(rows), 3.8), squeeze=False)
    for ax, phi_l in zip(axes[0], rows):
        for (pl, ps), (r, mean, err, n) in sorted(pooled.items()):
            if pl != phi_l:
                continue
            line, = ax.plot(r, mean, lw=1.2, label=f"phi_s = {ps:g} ({n} seed{'s' if n > 1 else ''})")
            if n > 1:
                ax.fill_between(r, mean - err, mean + err, color=line.get_color(), alpha=0.3, lw=0)
        ax.axhline(1.0, color="0.5", lw=0.6)
        ax.set_xlim(0, 6)
        ax.set_xlabel("R / d_l")
        ax.set_ylabel("g(R) of the large spheres (xy)")
        ax.set_title(f"phi_l = {phi_l:g}, {t_from:g}-{t_to:g} s (band: seed error)", fontsize=10)
        ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(base + ".png", dpi=110)
    print(f"wrote {base}.csv, {base}.png ({sum(len(c) for c in curves.values())} runs, {len(pooled)} state points)")
    return 0


def snapshots(args):
    """The runs still on disk whose dump covers [--from, --to] and ends at --to: each one's last
    frame (discs to scale, large yellow, small purple) and its S(k) map over the span, a column
    per state point and a row per seed. Writes <store>/snapshots_<series...>[_<suffix>]_<to>s.png and
    sk_maps_<series...>[_<suffix>]_<from>-<to>s.png (--suffix: runs drawn in a later session, whose
    figure must not overwrite the committed one of the runs no longer on disk)."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from plot_structure import draw_sk, draw_snapshot
    t_from, t_to = args.t_from, args.t_to
    if args.suffix is not None and not re.fullmatch(r"[A-Za-z0-9][A-Za-z0-9._-]*", args.suffix):
        print(f"long_runs.py: --suffix {args.suffix!r}: letters, digits, '.', '_' and '-' only, "
              f"starting with a letter or digit (it becomes part of a file name)", file=sys.stderr)
        return 2
    runs = []
    for r in runs_covering(args, t_from, t_to):
        if not r[5].ends_at(t_to):
            print(f"{r[2]}/{r[3]}: its dump ends at {r[5].time:g} s, not at {t_to:g} s; left out")
        else:
            runs.append(r)
    if not runs:
        print(f"long_runs.py: no run of {', '.join(args.series)} under {args.runs} ends at {t_to:g} s "
              f"with a dump from {t_from:g} s", file=sys.stderr)
        return 1
    states_ = sorted({(r[0], r[1]) for r in runs})
    seeds = sorted({seed_of(r[3]) for r in runs})
    tag = '_'.join(args.series) + (f"_{args.suffix}" if args.suffix else "")
    figs = {}
    for kind in ("snapshots", "sk_maps"):
        figs[kind] = plt.subplots(len(seeds), len(states_), figsize=(2.6 * len(states_), 2.7 * len(seeds)), squeeze=False)
        for ax in figs[kind][1].flat:
            ax.axis("off")
    for phi_l, phi_s, series, point, folder, state, out in runs:
        i, j = seeds.index(seed_of(point)), states_.index((phi_l, phi_s))
        title = f"({phi_l:g}, {phi_s:g}) seed {seed_of(point)}"
        ax = figs["snapshots"][1][i][j]
        ax.axis("on")
        draw_snapshot(ax, os.path.join(folder, "dump.lammpstrj"), title=f"{title}, {t_to:g} s")
        ax = figs["sk_maps"][1][i][j]
        ax.axis("on")
        draw_sk(ax, out, title=title, k_lim=12)
        ax.set_xlabel("")
        ax.set_ylabel("")
    paths = (os.path.join(args.store, f"snapshots_{tag}_{t_to:g}s.png"),
             os.path.join(args.store, f"sk_maps_{tag}_{t_from:g}-{t_to:g}s.png"))
    names = ("snapshots", "sk_maps")
    for kind, path in zip(names, paths):
        fig = figs[kind][0]
        fig.suptitle(f"{', '.join(args.series)}: " + (f"last frame, t = {t_to:g} s" if kind == "snapshots" else
                     f"S(k) of the large spheres over {t_from:g}-{t_to:g} s (log colour, k d_l in [-12, 12])"), fontsize=10)
        fig.tight_layout()
        fig.savefig(path, dpi=90)
        plt.close(fig)
    print(f"wrote {paths[0]}, {paths[1]} ({len(runs)} runs, {len(states_)} state points)")
    return 0


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("command", choices=("bank", "restore", "adopt", "status", "plot", "table", "states", "rdf", "snapshots",
                                        "compare", "meet"))
    ap.add_argument("--series", required=True, nargs="+", help="one series; states, rdf, snapshots and compare take several")
    ap.add_argument("--from", dest="t_from", type=float, help="states, rdf, snapshots, compare (and table, optionally): start of the span [s]")
    ap.add_argument("--to", dest="t_to", type=float, help="states, rdf, snapshots, compare (and table, optionally): end of the span [s]")
    ap.add_argument("--store", default="docs/reproduction/long", help="where the windows and costs of each series live")
    ap.add_argument("--banks", default="data/banks", help="where the banked states live: <banks>/<series>/<point>.tar.xz")
    ap.add_argument("--window", type=float, default=1.0, help="window width W [s] (bank)")
    ap.add_argument("--mark", type=float, action="append", help="plot: a dotted line at this time [s] (e.g. where the runs changed path); repeatable")
    ap.add_argument("--windows-only", action="store_true",
                    help="bank: keep the windows only, not the state (runs that finished and will not be continued)")
    ap.add_argument("--every", type=int, default=4, help="table: every n-th window from the first (and the last)")
    ap.add_argument("--from-series", help="adopt: the series whose runs (on disk, windows banked) become points of --series")
    ap.add_argument("--points", nargs="+", help="adopt: the points to adopt; bank: only these points (default: all on disk)")
    ap.add_argument("--series-dir", default=os.path.join(REPO, "workflow", "series"), help="adopt: the series files")
    ap.add_argument("--config", default=os.path.join(REPO, "workflow", "config.yaml"),
                    help="adopt: the workflow's configuration (its defaults and profiles)")
    ap.add_argument("--profile", help="adopt: the workflow profile the runs ran under (e.g. toy)")
    ap.add_argument("--against", nargs="+", help="compare: the reference series (two or more seeds per state point); "
                    "plot: series whose runs of the same state points are drawn beside")
    ap.add_argument("--key", default="ll_contacts", help="meet: the window column compared (default: large-large contacts)")
    ap.add_argument("--block", type=float, default=5.0, help="meet: block width [s], a whole number of windows")
    ap.add_argument("--suffix", help="snapshots: appended to the figures' names (e.g. seed2), so that they do not "
                    "overwrite an earlier figure of the same series and time")
    ap.add_argument("--tolerance", type=float, default=0.1, help="meet: the reference range widened by this fraction on each side")
    rp.add_run_arguments(ap)
    args = ap.parse_args(argv)
    if args.window <= 0:
        ap.error(f"--window {args.window} must be > 0")
    if args.every < 1:
        ap.error(f"--every {args.every} must be >= 1")
    if args.command in ("states", "rdf", "snapshots", "compare", "meet"):
        if args.t_from is None or args.t_to is None or not args.t_to > args.t_from >= 0:
            ap.error(f"{args.command} needs --from and --to with 0 <= from < to (got {args.t_from}, {args.t_to})")
        if args.command in ("compare", "meet") and (not args.against or set(args.against) & set(args.series)):
            ap.error(f"{args.command} needs --against: reference series other than --series")
        if args.command == "meet" and not (args.block > 0 and 0 <= args.tolerance < 1):
            ap.error(f"meet needs --block > 0 and 0 <= --tolerance < 1 (got {args.block}, {args.tolerance})")
        if args.command == "meet" and not whole_windows(args.t_from, args.t_to, args.block):
            ap.error(f"meet: no whole block of {args.block:g} s lies in {args.t_from:g}-{args.t_to:g} s")
        return {"states": states, "rdf": rdf, "snapshots": snapshots, "compare": compare, "meet": meet}[args.command](args)
    if len(args.series) != 1:
        ap.error(f"{args.command} takes one --series (got {len(args.series)})")
    args.series = args.series[0]
    if args.against and (args.command != "plot" or args.series in args.against):
        ap.error("--against is for compare and plot, and names series other than --series")
    if args.command == "adopt" and (not args.from_series or not args.points or args.from_series == args.series):
        ap.error("adopt needs --from-series (another series than --series) and --points")
    return {"bank": bank, "restore": restore, "adopt": adopt, "status": status, "plot": plot, "table": table}[args.command](args)


if __name__ == "__main__":
    sys.exit(main())
