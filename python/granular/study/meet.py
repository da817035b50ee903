"""long meet: when does each run of one series (e.g. the separated start) reach the state of
another (the random start) at the same state point (docs/reproduction.md, finding 5)?"""
import math
import os

import numpy as np
import pandas as pd

from .stats import mean_err
from .windows import in_span, merged_runs, whole_windows, window_widths, write_rows


def blocks(run, width, key, t_from=None, t_to=None):
    """(t0, t1, mean of key) over the successive blocks [k B, (k + 1) B) of width B whose windows
    are all banked with a finite value (inside [t_from, t_to] where given), in time order."""
    w = run[in_span(run, t_from, t_to)]
    k = np.floor(w["t0"] / width + 1e-9)
    w = w[(w["t1"] <= (k + 1) * width + 1e-9) & np.isfinite(w[key])]
    span = w["t1"] - w["t0"]
    # Python's sum over each block in time order, as the table has always been summed
    per_block = pd.DataFrame({"k": k[w.index], "span": span, "weighted": span * w[key]}).groupby("k", sort=True)
    sums = per_block.agg(lambda v: sum(v))
    whole = sums[(sums["span"] - width).abs() < 1e-6]  # whole blocks only
    return [(k * width, (k + 1) * width, x / width) for k, x in zip(whole.index.astype(int), whole["weighted"])]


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
    several series counts once), grouped by the state columns of its rows."""
    runs = merged_runs(store, series_list, "compared")[0]
    if runs.empty:
        return {}
    runs = runs.assign(label=runs["names"].map("+".join) + "/" + runs["point"])
    return {state: dict(tuple(of_state.groupby("label", sort=True)))
            for state, of_state in runs.groupby(["phi_large", "phi_small"], sort=True)}


def check_block(width, runs):
    """A block must be a whole number of every run's windows."""
    for run, r in runs.items():
        for w in window_widths(r):
            if abs(width / w - round(width / w)) > 1e-6:
                raise SystemExit(f"granular.study: --block {width:g} s is not a whole number of {run}'s {w:g} s windows")


def meet_state(args, state, runs, refs, need):
    """The rows of one state point's runs of --series against its reference range, and (where
    two or more runs) the pooled (state, runs, runs met, mean met-from, its error, mean last
    block, its error); ([], None) where no reference run has all its blocks."""
    key, width, tol = args.key, args.block, args.tolerance
    ref_blocks = {run: blocks(r, width, key, args.t_from, args.t_to) for run, r in sorted(refs.get(state, {}).items())}
    ref_blocks = {run: b for run, b in ref_blocks.items() if len(b) == need}
    if not ref_blocks:
        print(f"({state[0]:g}, {state[1]:g}): no run of {', '.join(args.against)} has its {need} blocks of {width:g} s "
              f"in {args.t_from:g}-{args.t_to:g} s; left out")
        return [], None
    values = [v for b in ref_blocks.values() for _, _, v in b]
    lo, hi = min(values) - tol * abs(min(values)), max(values) + tol * abs(max(values))
    rows, met, last = [], [], []
    for run, r in sorted(runs.items()):
        b = blocks(r, width, key)
        if not b:
            print(f"{run}: no whole block of {width:g} s; left out")
            continue
        t = met_from(b, lo, hi)
        rows.append({"phi_l": state[0], "phi_s": state[1], "run": run, "ref_runs": len(ref_blocks),
                     "ref_min": min(values), "ref_max": max(values), "lo": lo, "hi": hi,
                     "first_block": b[0][0], "t_reached": b[-1][1], "last_block": b[-1][2],
                     "met_from": t if t is not None else math.nan,
                     "blocks_after": sum(1 for t0, _, _ in b if t is not None and t0 >= t)})
        met.append(t)
        last.append(b[-1][2])
    if len(last) < 2:
        return rows, None
    m_last, e_last, _ = mean_err(last)
    m_met, e_met, _ = mean_err(met) if all(t is not None for t in met) else (math.nan, math.nan, 0)
    return rows, (state, len(last), sum(t is not None for t in met), m_met, e_met, m_last, e_last)


def meet_markdown(args, rows, pooled):
    width = args.block
    print(f"{args.key} over {width:g} s blocks; reference: the blocks of {', '.join(args.against)} over "
          f"{args.t_from:g}-{args.t_to:g} s, widened by {args.tolerance:g}; met from the first block after which every block lies inside")
    print("| (phi_l, phi_s) | run | reference range (runs) | last block (to) | met from |")
    print("|---|---|---|---|---|")
    for r in rows:
        after = r["blocks_after"]
        met_text = (f"{r['met_from']:g}-{r['met_from'] + width:g} s ({after} block{'s' if after != 1 else ''})"
                    if math.isfinite(r["met_from"]) else "not met")
        print(f"| ({r['phi_l']:g}, {r['phi_s']:g}) | {r['run']} | {r['ref_min']:.3f}-{r['ref_max']:.3f} ({r['ref_runs']}) | "
              f"{r['last_block']:.3f} ({r['t_reached']:g} s) | {met_text} |")
    if pooled:
        print("\nseeds pooled: mean +- seed error")
        for state, n, n_met, m_met, e_met, m_last, e_last in pooled:
            met_text = f"met from {m_met:.1f} +- {e_met:.1f} s" if math.isfinite(m_met) else f"{n_met} of {n} met"
            print(f"({state[0]:g}, {state[1]:g}): {n} runs, last block {m_last:.3f} +- {e_last:.3f}, {met_text}")


def meet(args):
    """When does each run of --series (e.g. the separated start) reach the state of --against (the
    random start) at the same state point? The reference is the range of --key (large-large
    contacts per large sphere by default) over the --block s blocks of every run of --against
    inside [--from, --to], widened by --tolerance of its ends on each side; a run has met it from
    the first block after which all its blocks lie inside. Per state point with two or more runs
    of --series: the mean meeting time and the mean of the last block, each with its seed error.
    Writes <store>/meet_<series>_vs_<against>_<from>-<to>.csv, prints a markdown table."""
    tests, refs = runs_by_state(args.store, args.series), runs_by_state(args.store, args.against)
    for runs in list(tests.values()) + list(refs.values()):
        check_block(args.block, runs)
    need = len(whole_windows(args.t_from, args.t_to, args.block))
    rows, pooled = [], []
    for state, runs in sorted(tests.items()):
        r, p = meet_state(args, state, runs, refs, need)
        rows += r
        pooled += [p] if p else []
    if not rows:
        raise SystemExit(f"granular.study: no state point of {', '.join(args.series)} has a reference in "
                         f"{', '.join(args.against)} over {args.t_from:g}-{args.t_to:g} s")
    base = os.path.join(args.store, f"meet_{'_'.join(args.series)}_vs_{'_'.join(args.against)}_{args.t_from:g}-{args.t_to:g}")
    write_rows(base + ".csv", list(rows[0]), rows)
    meet_markdown(args, rows, pooled)
    print(f"wrote {base}.csv")
    return 0
