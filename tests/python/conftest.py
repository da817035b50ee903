"""Shared fixtures of the granular Python tests.

ctest runs them with PYTHONPATH=<build>/python and the programs' paths in
GRANULAR_VIBRATED_MIXTURE and GRANULAR_STRUCTURE_ANALYSIS; run by hand, the programs are looked
for in ./build.
"""
import os
import pathlib
import subprocess

import pytest

SOURCE = pathlib.Path(__file__).resolve().parents[2]
DATA = SOURCE / "tests" / "data"

# A short run of the program, shared by the analysis and the scene tests: 20,000 steps of a
# 20 mm box, a dump frame every 5,000 steps (4 frames, 28 large spheres).
SHORT_RUN = {"L": 0.02, "phi_large": 0.5, "phi_small": 0.8, "t_end": 0.006, "t_sample": 0, "sample_every": 1000,
             "dump_every": 5000, "seed": 3}


def program(name):
    env = {"vibrated_mixture": "GRANULAR_VIBRATED_MIXTURE", "structure_analysis": "GRANULAR_STRUCTURE_ANALYSIS"}[name]
    path = pathlib.Path(os.environ.get(env, SOURCE / "build" / "examples" / name / name))
    if not path.is_file():
        pytest.skip(f"{name} not built ({path}); set {env}")
    return path


def cli_options(options):
    """--name value for each option, as the program spells it."""
    args = []
    for key, value in options.items():
        args += [f"--{key.replace('_', '-')}", str(value)]
    return args


def run_program(name, *args, check=True):
    r = subprocess.run([str(program(name)), *map(str, args)], capture_output=True, text=True)
    if check and r.returncode != 0:
        raise AssertionError(f"{name} exit {r.returncode}: {r.stderr[-2000:]}")
    return r


@pytest.fixture(scope="session")
def short_run(tmp_path_factory):
    """The run folder of vibrated_mixture with SHORT_RUN's options."""
    out = tmp_path_factory.mktemp("program") / "run"
    run_program("vibrated_mixture", "--out", out, *cli_options(SHORT_RUN))
    return out
