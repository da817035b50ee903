"""`python3 -m granular.study`: one command, a subcommand per group (argparse subparsers)."""
import argparse
import importlib
import sys

from .interpreter import require_modules

# group: (module, help); the module provides add_arguments(parser) and run(args), or add_parser(sub)
GROUPS = {
    "plot": ("plot", "figures of a folder of runs: snapshots, g(R), S(k) maps, Psi6"),
    "reproduction": ("reproduction", "the tables and figures of docs/reproduction.md from the runs of the sweep"),
    "regime": ("regime", "regime limits: absorbing state or collective drift, per run and seeds pooled"),
    "skip-compare": ("skip_compare", "the skip path against the step path over seeds"),
    "paired": ("paired", "paired step and skip continuations of a series' banked states"),
    "paired-summary": ("paired_summary", "summary of free_flight_paired's per-pair lines"),
    "ratio3": ("against_ratio3", "series against the ratio-3 rows of results.csv"),
    "convention": ("convention", "the convention series against the ratio-3 rows of results.csv"),
    "ring": ("ring", "angular harmonics of S(k) on its first ring per species (m-fold symmetry) against a random null"),
    "dense": ("dense", "a dense state in LAMMPS and both engines: Psi6, contacts, temperatures, block errors, gaps"),
    "dense-micro": ("dense_micro", "a dense state in LAMMPS and granular: heights, wall contacts, overlaps, vz flatness"),
    "formation": ("formation", "the formation of order from one start in LAMMPS and both engines: Psi6(t), S(k), gaps"),
}


def parser():
    ap = argparse.ArgumentParser(prog="granular.study", description=sys.modules["granular.study"].__doc__,
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
    sub = ap.add_subparsers(dest="group", required=True, metavar="group")
    from . import long
    long_parser = long.add_parser(sub)
    long_parser.set_defaults(error=long_parser.error)
    for name, (module, what) in GROUPS.items():
        mod = importlib.import_module(f"granular.study.{module}")
        p = sub.add_parser(name, help=what, description=mod.__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
        mod.add_arguments(p)
        p.set_defaults(func=mod.run, error=p.error)
    return ap


def main(argv=None):
    require_modules()
    ap = parser()
    args = ap.parse_args(argv)
    if getattr(args, "check", None) is not None:
        args.check(ap, args)
    return args.func(args)


if __name__ == "__main__":
    sys.exit(main())
