"""Synthetic run folders and banked-window stores for the study tools' tests (written into tmp_path)."""
import csv
import json
import os
import struct

import pytest

from granular.study.runs import CHECKPOINT_MAGIC

WINDOW_COLUMNS = ["point", "t0", "t1", "psi6", "psi6_null_p95", "g_contact", "ll_contacts", "S_max",
                  "phi_large", "phi_small", "seed"]


def write_run(folder, phi_l, phi_s, seed, steps=25000, dt=4e-7, t_sample=1.0, payload=b"state"):
    """A run folder as vibrated_mixture leaves it, as far as the study tools read it: config.json,
    a checkpoint.bin whose header holds the step, workflow_args.txt."""
    os.makedirs(folder, exist_ok=True)
    cfg = {"phi_large": phi_l, "phi_small": phi_s, "seed": seed, "dt": dt, "t_sample": t_sample,
           "outputs_from_step": 0, "free_flight": "skip"}
    with open(os.path.join(folder, "config.json"), "w") as f:
        json.dump(cfg, f)
    body = struct.pack("<qq", 1000, steps) + payload
    with open(os.path.join(folder, "checkpoint.bin"), "wb") as f:
        f.write(CHECKPOINT_MAGIC + struct.pack("<q", len(body)) + body)
    with open(os.path.join(folder, "workflow_args.txt"), "w") as f:
        f.write(f"--phi-large\n{phi_l}\n--phi-small\n{phi_s}\n--seed\n{seed}\n--t-end\n10\n")
    return folder


def write_windows(store, series, runs):
    """<store>/<series>/windows.csv from {point: (phi_l, phi_s, seed, {t0: {column: value}})}, 1 s windows."""
    os.makedirs(os.path.join(store, series), exist_ok=True)
    path = os.path.join(store, series, "windows.csv")
    with open(path, "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=WINDOW_COLUMNS, restval="")
        w.writeheader()
        for point, (phi_l, phi_s, seed, rows) in runs.items():
            for t0, values in sorted(rows.items()):
                w.writerow({"point": point, "t0": f"{t0:g}", "t1": f"{t0 + 1:g}", "phi_large": phi_l,
                            "phi_small": phi_s, "seed": seed, **values})
    return path


def constant_run(phi_l, phi_s, seed, t_from, t_to, **values):
    """A run whose every window from t_from to t_to holds the same values (defaults for the rest)."""
    base = {"psi6": 0.1, "psi6_null_p95": 0.12, "g_contact": 3.0, "ll_contacts": 0.5, "S_max": 10.0}
    base.update(values)
    return phi_l, phi_s, seed, {t: dict(base) for t in range(t_from, t_to)}


def read_rows(path):
    with open(path) as f:
        return list(csv.DictReader(f))


@pytest.fixture
def study(capsys):
    """Runs `granular.study ARGS` in-process: (exit status, stdout, stderr)."""
    from granular.study.__main__ import main

    def run(*args):
        try:
            rc = main([str(a) for a in args])
        except SystemExit as e:
            rc = e.code if isinstance(e.code, int) else 1
            if not isinstance(e.code, int) and e.code is not None:
                print(e.code, file=__import__("sys").stderr)
        out = capsys.readouterr()
        return rc, out.out, out.err
    return run
