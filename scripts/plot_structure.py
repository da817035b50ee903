#!/usr/bin/env python3
"""Figures of a folder of runs (the README's first command): `granular.study plot` from this
repository's python/ folder, with the arguments given here.

    /usr/bin/python3 scripts/plot_structure.py runs RUNS --out FIGURES

The interpreter needs numpy, pandas and matplotlib: granular.study says which one to use
(/usr/bin/python3, Debian's) where this one lacks them.
"""
import os
import sys

python_dir = os.path.join(os.path.dirname(os.path.dirname(os.path.abspath(__file__))), "python")
paths = [python_dir] + [p for p in os.environ.get("PYTHONPATH", "").split(os.pathsep) if p]
os.execve(sys.executable, [sys.executable, "-m", "granular.study", "plot"] + sys.argv[1:],
          dict(os.environ, PYTHONPATH=os.pathsep.join(paths)))
