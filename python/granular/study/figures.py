"""long plot, table, states, compare: the banked windows of a series against time, as a table, and
pooled over seeds against phi_s (docs/workflow.md)."""
import argparse
import itertools
import math
import os
import sys

import pandas as pd

from .bank import banked_windows
from .dumps import curve_stats, curves_on_one_grid, rdf_curves
from .stats import seed_stats
from .windows import STATE_KEYS, check_states, in_span, pool_states, window_frame, write_rows

PLOT_ROWS = (("psi6", "Psi6 (dashed: patch null p95)"), ("g_contact", "contact peak of g(R)"),
             ("ll_contacts", "large-large contacts per large sphere"))
AGAINST_COLOURS = ("0.5", "#c08a4a", "#8a7fc0")  # muted: grey, brown, violet


def seed_band(seeds, key):
    """Window centres, mean over seeds and its standard error (the scatter between seeds) for
    the windows that every seed has; an empty band for fewer than two seeds."""
    if len(seeds) < 2:
        return [], [], []
    band = seed_stats(pd.concat([rs[["t0", "t1", key]] for rs in seeds.values()]), ["t0", "t1"], [key])
    band = band[band[key + "_n"] == len(seeds)]
    return list(0.5 * (band["t0"] + band["t1"])), list(band[key]), list(band[key + "_err"])


def by_state_point(frame, where):
    """Windows grouped by state point (phi_large, phi_small of each row), then by run: {state: {run:
    (seed, its windows in time order)}}."""
    check_states(frame, where)
    frame = frame.sort_values(["point", "t0"], kind="stable")
    return {state: {point: (int(run["seed"].iloc[0]), run) for point, run in of_state.groupby("point", sort=True)}
            for state, of_state in frame.groupby(["phi_large", "phi_small"], sort=True)}


def mids(rs):
    return 0.5 * (rs["t0"] + rs["t1"])


def against_series(args, groups):
    """[(series, its by_state_point)] of --against; a series without windows, or sharing no state
    point with --series, stops the command."""
    others = []
    for series in args.against or []:
        path = os.path.join(args.store, series, "windows.csv")
        other = window_frame(path)
        if other.empty:
            raise SystemExit(f"granular.study: no banked windows of {series} (--against)")
        others.append((series, by_state_point(other, path)))
    if others and not any(g in o for g in groups for _, o in others):
        raise SystemExit(f"granular.study: {', '.join(s for s, _ in others)} share no state point with {args.series}")
    return others


def plot_column(axes, c, state, seeds, others, args):
    """One state point's column of the windows figure: the runs of --against thin, each seed's
    line, the patch null dashed, and the mean over seeds with its seed error."""
    for (series, other), colour in zip(others, itertools.cycle(AGAINST_COLOURS)):
        for n, (point, (_, rs)) in enumerate(sorted(other.get(state, {}).items())):
            for row, (key, _) in enumerate(PLOT_ROWS):
                axes[row][c].plot(mids(rs), rs[key], "-", color=colour, lw=1.0,
                                  label=series if row == 0 and n == 0 else None)
    for point, (seed, rs) in sorted(seeds.items()):
        label = f"{args.series}/{point} (seed {seed})" if others else f"{point} (seed {seed})"
        line, = axes[0][c].plot(mids(rs), rs["psi6"], "o-", ms=3, label=label)
        axes[0][c].plot(mids(rs), rs["psi6_null_p95"], "--", color=line.get_color(), lw=0.8)
        for row, (key, _) in enumerate(PLOT_ROWS[1:], start=1):
            axes[row][c].plot(mids(rs), rs[key], "o-", ms=3, color=line.get_color())
    for row, (key, label) in enumerate(PLOT_ROWS):
        bm, bv, be = seed_band({p: rs for p, (_, rs) in seeds.items()}, key)
        if bm:
            lo, hi = [v - e for v, e in zip(bv, be)], [v + e for v, e in zip(bv, be)]
            axes[row][c].fill_between(bm, lo, hi, color="0.6", alpha=0.5, lw=0)
            axes[row][c].plot(bm, bv, "k-", lw=1.8, label=f"mean of {len(seeds)} seeds +- seed error" if row == 0 else None)
        for t in args.mark or []:
            axes[row][c].axvline(t, color="k", ls=":", lw=1)
        axes[row][c].set_ylabel(label)
    marks = f" (dotted: {', '.join(f'{t:g}' for t in args.mark)} s)" if args.mark else ""
    axes[0][c].set_title(f"({state[0]:g}, {state[1]:g}){marks}")
    axes[-1][c].set_xlabel("t [s] (window centre)")
    axes[0][c].legend(fontsize=8)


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
    if rows.empty:
        return 0
    groups = by_state_point(rows, os.path.join(args.store, args.series, "windows.csv"))
    others = against_series(args, groups)
    fig, axes = plt.subplots(len(PLOT_ROWS), len(groups), figsize=(4.2 * len(groups), 8.5), squeeze=False, sharex="col")
    for c, (state, seeds) in enumerate(sorted(groups.items())):
        plot_column(axes, c, state, seeds, others, args)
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
    banked = banked_windows(args)
    rows = banked[in_span(banked, args.t_from, args.t_to)]
    if rows.empty:
        if args.t_from is not None or args.t_to is not None:
            span = f"{args.t_from if args.t_from is not None else 0:g}-{args.t_to if args.t_to is not None else math.inf:g}"
            print(f"no banked windows of {args.series} inside {span} s", file=sys.stderr)
            return 1
        return 0
    rows = rows.drop_duplicates(["point", "t0", "t1"], keep="last")  # a window banked twice: its last row
    spans = sorted({(float(a), float(b)) for a, b in zip(rows["t0"], rows["t1"])})
    shown = spans[::args.every]
    if spans[-1] not in shown:
        shown.append(spans[-1])
    last = spans[-1]
    print("| point | " + " | ".join(f"{a:g}-{b:g} s" for a, b in shown) + f" | S(k) peak, {last[0]:g}-{last[1]:g} s |")
    print("|---|" + "---|" * (len(shown) + 1))
    for point, ws in rows.set_index(["t0", "t1"]).groupby("point", sort=True):
        cell = lambda w, k, f: f.format(ws.loc[w, k]) if w in ws.index else "-"
        print(f"| {point} | " + " | ".join(cell(w, "psi6", "{:.2f}") for w in shown) + f" | {cell(last, 'S_max', '{:.0f}')} |")
    return 0


def against_phi_s(fig, axes, titles, t_from, t_to, suptitle, path, legend_size):
    """Labels panels drawn against phi_s with their titles and the span, and saves the figure."""
    for ax, title in zip(axes, titles):
        ax.set_xlabel("phi_s")
        ax.set_title(f"{title}, {t_from:g}-{t_to:g} s", fontsize=10)
    axes[0].legend(fontsize=legend_size)
    fig.suptitle(suptitle, fontsize=9)
    fig.tight_layout()
    fig.savefig(path, dpi=110)


def hard_disc_contact(phi):
    """g(sigma) of equilibrium hard discs at area fraction phi, Henderson's equation of state
    (Mol. Phys. 30, 971 (1975)): (1 - 7 phi / 16) / (1 - phi)^2; the reference for the contact
    peak of the large spheres' g(R) at their phi_l."""
    return (1 - 7 * phi / 16) / (1 - phi) ** 2


def states(args):
    """Per state point (the seeds of a point pooled, pool_states) over the windows inside
    [--from, --to]. Writes <store>/states_<series...>_<from>-<to>.csv (with the hard-disc contact
    value at each phi_l) and .png, prints a markdown table."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    t_from, t_to = args.t_from, args.t_to
    out_rows = pool_states(args.store, args.series, t_from, t_to)
    base = os.path.join(args.store, f"states_{'_'.join(args.series)}_{t_from:g}-{t_to:g}")
    for r in out_rows:
        r["g_contact_hard_disc"] = hard_disc_contact(r["phi_l"])
    cols = (["phi_l", "phi_s", "seeds", "series"] + [c for k in STATE_KEYS for c in (k, k + "_err", k + "_n")]
            + ["g_contact_hard_disc"])
    write_rows(base + ".csv", cols, out_rows)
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


def compare_row(t, ref):
    """One state point of --series (t) against --against (ref): per key the value, its own seed
    error, the reference, the standard deviation of one reference run, the ratio and z."""
    row = {"phi_l": t["phi_l"], "phi_s": t["phi_s"], "seeds": t["seeds"], "ref_seeds": ref["seeds"]}
    for key, _, _ in COMPARE_KEYS + (("psi6_null_p95", "", 3),):
        sd = ref[key + "_err"] * math.sqrt(ref[key + "_n"]) if ref[key + "_n"] >= 2 else math.nan
        n_test = max(t[key + "_n"], 1)
        se = sd * math.sqrt(1.0 / ref[key + "_n"] + 1.0 / n_test) if math.isfinite(sd) else math.nan
        row.update({key: t[key], key + "_seed_err": t[key + "_err"] if t[key + "_n"] >= 2 else math.nan,
                    key + "_ref": ref[key], key + "_ref_sd": sd,
                    key + "_ratio": t[key] / ref[key] if ref[key] else math.nan,
                    key + "_z": (t[key] - ref[key]) / se if se and math.isfinite(se) and se > 0 else math.nan})
    return row


def compare_rows(args):
    """compare_row of every state point of --series with two or more runs of --against over the
    span; the others are named and left out."""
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
        rows.append(compare_row(t, ref))
    if not rows:
        raise SystemExit(f"granular.study: no state point of {', '.join(args.series)} has two or more runs of "
                         f"{', '.join(args.against)} over {t_from:g}-{t_to:g} s")
    return rows


def compare_figure(args, rows, path):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, axes = plt.subplots(1, len(COMPARE_KEYS), figsize=(20, 3.8))
    test, ref = "+".join(args.series), "+".join(args.against)
    for ax, (key, title, _) in zip(axes, COMPARE_KEYS):
        if all(math.isnan(r[key]) and math.isnan(r[key + "_ref"]) for r in rows):
            continue  # a column these series did not bank
        for k, phi_l in enumerate(sorted({r["phi_l"] for r in rows})):
            sel = sorted((r for r in rows if r["phi_l"] == phi_l), key=lambda r: r["phi_s"])
            xs = [r["phi_s"] for r in sel]
            ax.errorbar(xs, [r[key + "_ref"] for r in sel], yerr=[r[key + "_ref_sd"] for r in sel], fmt="o", capsize=3,
                        color=f"C{k}", mfc="none", label=f"{ref}, phi_l = {phi_l:g} (bar: s.d. of one run)")
            ax.plot(xs, [r[key] for r in sel], "s", color=f"C{k}", label=f"{test}, phi_l = {phi_l:g}")
            if key == "psi6":
                ax.plot(xs, [r["psi6_null_p95"] for r in sel], "_", ms=14, color=f"C{k}", label=f"{test} patch null p95")
    against_phi_s(fig, axes, [title for _, title, _ in COMPARE_KEYS], args.t_from, args.t_to,
                  f"{', '.join(args.series)} (squares) against {', '.join(args.against)} (circles: mean over seeds)", path, 6)


def compare_markdown(args, rows):
    print(f"{', '.join(args.series)} against {', '.join(args.against)}, {args.t_from:g}-{args.t_to:g} s: value (mean over its "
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


def compare_rdf(args, rows):
    """g(R) of both where the dumps are here: the reference's mean over seeds with the band of one
    run's scatter, and the test's runs (the reference first: where its dumps are gone, the test's
    windows are not analysed for nothing)."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    curves, compared = {}, {(r["phi_l"], r["phi_s"]) for r in rows}
    for which, series in (("ref", args.against), ("test", args.series)):
        sub = argparse.Namespace(**{**vars(args), "series": series})
        for state, cs in rdf_curves(sub, args.t_from, args.t_to, compared).items():
            curves.setdefault(state, {})[which] = cs
        compared = {k for k, v in curves.items() if len(v.get("ref", [])) >= 2}
        if not compared:
            break
    both = {k: v for k, v in sorted(curves.items()) if len(v.get("ref", [])) >= 2 and v.get("test")}
    if not both:
        print("g(R): the dumps of both series over the span are not here; no g(R) figure")
        return
    fig, axes = plt.subplots(1, len(both), figsize=(4.6 * len(both), 3.6), squeeze=False)
    for ax, ((phi_l, phi_s), v) in zip(axes[0], both.items()):
        r, g = curves_on_one_grid(v["ref"] + v["test"], (phi_l, phi_s))
        ref, test = g[:len(v["ref"])], g[len(v["ref"]):]
        mean, err, n = curve_stats(ref)
        sd = err * n ** 0.5  # the scatter of one run
        ax.plot(r, mean, color="C0", lw=1.2, label=f"{'+'.join(args.against)} ({len(ref)} seeds)")
        ax.fill_between(r, mean - sd, mean + sd, color="C0", alpha=0.25, lw=0)
        for i, gt in enumerate(test):
            ax.plot(r, gt, color="C3", lw=1.0, label=f"{'+'.join(args.series)}" if i == 0 else None)
        ax.axhline(1.0, color="0.5", lw=0.6)
        ax.set_xlim(0, 6)
        ax.set_xlabel("R / d_l")
        ax.set_title(f"({phi_l:g}, {phi_s:g}), {args.t_from:g}-{args.t_to:g} s (band: s.d. of one run)", fontsize=9)
        ax.legend(fontsize=7)
    axes[0][0].set_ylabel("g(R) of the large spheres (xy)")
    fig.tight_layout()
    path = os.path.join(args.store, f"rdf_compare_{'_'.join(args.series)}_vs_{'_'.join(args.against)}_{args.t_from:g}-{args.t_to:g}.png")
    fig.savefig(path, dpi=110)
    print(f"wrote {path}")


def compare(args):
    """The state points of --series (one or more seeds each) against the same points of
    --against (two or more seeds each) over the windows inside [--from, --to] (pool_states): for
    Psi6, the contact peak, the contacts and the S(k) peak, the ratio and z = (test - ref) /
    (s_ref sqrt(1/n_ref + 1/n_test)), s_ref the scatter of single runs of --against (the standard
    deviation over its seeds), taken as the scatter of single runs of --series too: a test of "the
    same state" at the reference's run-to-run noise. Writes <store>/compare_<series>_vs_<against>
    _<from>-<to>.csv and .png (and g(R) of both, rdf_compare_...png, where the dumps of both are
    on disk), prints a markdown table."""
    rows = compare_rows(args)
    base = os.path.join(args.store, f"compare_{'_'.join(args.series)}_vs_{'_'.join(args.against)}_{args.t_from:g}-{args.t_to:g}")
    write_rows(base + ".csv", list(rows[0]), rows)
    compare_figure(args, rows, base + ".png")
    compare_markdown(args, rows)
    print(f"wrote {base}.csv, {base}.png")
    compare_rdf(args, rows)
    return 0
