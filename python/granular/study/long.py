"""The `long` group: runs longer than a sitting, their banks and what their banked windows show.

    granular.study long restore --series finding2          # banked states -> runs/sweep/finding2/
    granular.study long bank --series finding2 --analyse BUILD/.../structure_analysis
    granular.study long status --series finding2           # how far; levelled off yet?
    granular.study long plot --series finding2 [--mark 22] [--against seeds]
    granular.study long table --series finding2 [--from 100 --to 150]
    granular.study long states --series seeds finding2 --from 10 --to 30
    granular.study long compare --series L100 --against seeds --from 5 --to 10
    granular.study long meet --series bidisperse_separated --against bidisperse --from 10 --to 30
    granular.study long rdf|snapshots --series finding2 --from 80 --to 100 --analyse ...
    granular.study long rdf-tail --series finding2 --from 130 --to 150   # mean abs(g - 1), R/d_l 3-8.3
    granular.study long adopt --series finding2 --from-series seeds --points pl0.55_ps0.6_s1
"""

import os

from . import bank, dumps, figures, meet
from .options import fraction_below_one, nonnegative_float, positive_float, positive_int, span_checked


def common(p, several):
    p.add_argument("--series", required=True, nargs="+" if several else None,
                   help="the series (several: pooled)" if several else "the series")
    p.add_argument("--store", default="docs/reproduction/long", help="where the windows and costs of each series live")
    p.add_argument("--banks", default="data/banks", help="where the banked states live: <banks>/<series>/<point>.tar.xz")
    p.add_argument("--runs", default="runs/sweep", help="where the runs are: <runs>/<series>/<point>/")
    p.add_argument("--analyse", default="build/examples/structure_analysis/structure_analysis",
                   help="the structure_analysis program (for windows not analysed yet)")


def span(p, required):
    p.add_argument("--from", dest="t_from", type=nonnegative_float, required=required, help="start of the span [s]")
    p.add_argument("--to", dest="t_to", type=nonnegative_float, required=required, help="end of the span [s]")


def add_bank_commands(sub):
    p = sub.add_parser("bank", help="bank the runs' new windows, their states and their costs")
    common(p, False)
    p.add_argument("--window", type=positive_float, default=1.0, help="window width W [s]")
    p.add_argument("--windows-only", action="store_true",
                   help="keep the windows only, not the state (runs that finished and will not be continued)")
    p.add_argument("--points", nargs="+", help="only these points (default: all on disk)")
    p.add_argument("--series-dir", default="workflow/series",
                   help="the series files (a new bank's purpose in the index is its series' description)")
    p.set_defaults(func=bank.bank)
    p = sub.add_parser("restore", help="unpack the banked states where the run here is older or missing")
    common(p, False)
    p.set_defaults(func=bank.restore)
    p = sub.add_parser("adopt", help="bank runs of another series as points of this one")
    common(p, False)
    p.add_argument("--from-series", required=True, help="the series whose runs (on disk, windows banked) become points of --series")
    p.add_argument("--points", nargs="+", required=True, help="the points to adopt")
    p.add_argument("--series-dir", default="workflow/series", help="the series files")
    p.add_argument("--config", default="workflow/config.yaml", help="the workflow's configuration (its defaults and profiles)")
    p.add_argument("--profile", help="the workflow profile the runs ran under (e.g. toy)")
    p.set_defaults(func=bank.adopt)
    p = sub.add_parser("status", help="per run the span banked and Psi6 in its last fifths; per state point: levelled off?")
    common(p, False)
    p.set_defaults(func=bank.status)


def add_window_commands(sub):
    p = sub.add_parser("plot", help="Psi6, the contact peak and the contacts against time")
    common(p, False)
    p.add_argument("--mark", type=nonnegative_float, action="append", help="a dotted line at this time [s]; repeatable")
    p.add_argument("--against", nargs="+", help="series whose runs of the same state points are drawn beside")
    p.set_defaults(func=figures.plot)
    p = sub.add_parser("table", help="the markdown table of Psi6 per run and window")
    common(p, False)
    span(p, False)
    p.add_argument("--every", type=positive_int, default=4, help="every n-th window from the first (and the last)")
    p.set_defaults(func=figures.table)
    p = sub.add_parser("states", help="seeds pooled per state point over a span, against phi_s")
    common(p, True)
    span(p, True)
    p.set_defaults(func=figures.states)
    p = sub.add_parser("compare", help="state points of --series against those of --against (ratio, z)")
    common(p, True)
    span(p, True)
    p.add_argument("--against", nargs="+", required=True, help="the reference series (two or more seeds per state point)")
    p.set_defaults(func=figures.compare)
    p = sub.add_parser("meet", help="when each run of --series reaches the state of --against")
    common(p, True)
    span(p, True)
    p.add_argument("--against", nargs="+", required=True, help="the reference series")
    p.add_argument("--key", default="ll_contacts", help="the window column compared (default: large-large contacts)")
    p.add_argument("--block", type=positive_float, default=5.0, help="block width [s], a whole number of windows")
    p.add_argument("--tolerance", type=fraction_below_one, default=0.1,
                   help="the reference range widened by this fraction on each side, in [0, 1)")
    p.set_defaults(func=meet.meet)
    for name, func, what in (("rdf", dumps.rdf, "g(R) over a span, seeds pooled (runs on disk)"),
                             ("snapshots", dumps.snapshots, "last frames and S(k) maps (runs on disk)")):
        p = sub.add_parser(name, help=what)
        common(p, True)
        span(p, True)
        if name == "snapshots":
            p.add_argument("--suffix", help="appended to the figures' names (letters, digits, '.', '_', '-')")
        p.set_defaults(func=func)
    p = sub.add_parser("rdf-tail", help="mean abs(g - 1) at long range of a stored g(R) (no runs needed)")
    common(p, True)
    span(p, True)
    p.add_argument("--r-from", type=nonnegative_float, default=3.0, help="from this R/d_l (default 3)")
    p.add_argument("--r-to", type=positive_float, default=8.3, help="up to this R/d_l (default 8.3, L/2 at L = 50 mm)")
    p.set_defaults(func=dumps.rdf_tail)


def check(p, args):
    """The checks across options: a span from < to, --against other than --series, a whole block."""
    if getattr(args, "t_from", None) is not None or getattr(args, "t_to", None) is not None:
        span_checked(p, args, need_both=args.command not in ("table",))
    against = getattr(args, "against", None)
    series = args.series if isinstance(args.series, list) else [args.series]
    if against and set(against) & set(series):
        p.error(f"--against {' '.join(against)}: needs reference series other than --series ({' '.join(series)})")
    if args.command == "adopt" and args.from_series == args.series:
        p.error(f"--from-series {args.from_series}: needs another series than --series")
    if args.command == "adopt" and not os.path.isfile(args.config):
        p.error(f"--config {args.config}: no such file (the workflow's config.yaml: run from the repository root, or give it)")
    if args.command == "adopt" and not os.path.isdir(args.series_dir):
        p.error(f"--series-dir {args.series_dir}: no such folder (the series files: run from the repository root, or give it)")
    if args.command == "meet" and not bank.whole_windows(args.t_from, args.t_to, args.block):
        p.error(f"--block {args.block:g}: no whole block of {args.block:g} s lies in {args.t_from:g}-{args.t_to:g} s")


def add_parser(sub):
    p = sub.add_parser("long", help="runs longer than a sitting: bank, restore, status, plot, states, compare, meet, ...",
                       description=__doc__.split("\n\n")[0])
    inner = p.add_subparsers(dest="command", required=True, metavar="command")
    add_bank_commands(inner)
    add_window_commands(inner)
    p.set_defaults(check=check)
    return p
