"""long bank, restore and status on synthetic run folders (no dump: the states and costs only)."""
import csv
import json
import os
import tarfile

from conftest import write_run


def banks_of(tmp_path):
    return tmp_path / "banks", tmp_path / "store"


def test_bank_keeps_what_a_continuation_needs_and_restore_unpacks_it(tmp_path, study):
    banks, store = banks_of(tmp_path)
    run = write_run(str(tmp_path / "runs" / "s" / "pl0.2_ps0.8_s2"), 0.2, 0.8, 2, steps=30000)
    open(os.path.join(run, "summary.partial.json"), "w").write(json.dumps(
        {"wall_seconds": 1800.0, "threads": 2, "particles": {"large": 10, "small": 20}, "time": 0.012, "steps": 30000}))
    rc, out, _ = study("long", "bank", "--series", "s", "--runs", tmp_path / "runs", "--store", store, "--banks", banks)
    assert rc == 0 and "pl0.2_ps0.8_s2: banked state at t = 0.012 s" in out
    (cost,) = csv.DictReader(open(store / "s" / "costs.csv"))
    assert cost["point"] == "pl0.2_ps0.8_s2" and cost["core_hours"] == "1" and cost["particles"] == "30"
    tar = banks / "s" / "pl0.2_ps0.8_s2.tar.xz"
    with tarfile.open(tar) as t:
        assert sorted(t.getnames()) == ["checkpoint.bin", "config.json", "workflow_args.txt"]
    rc, out, _ = study("long", "restore", "--series", "s", "--runs", tmp_path / "elsewhere", "--banks", banks)
    here = tmp_path / "elsewhere" / "s" / "pl0.2_ps0.8_s2"
    assert rc == 0 and "restored at t = 0.012 s" in out
    for name in ("checkpoint.bin", "config.json", "workflow_args.txt"):
        assert (here / name).read_bytes() == open(os.path.join(run, name), "rb").read()
    rc, out, _ = study("long", "restore", "--series", "s", "--runs", tmp_path / "elsewhere", "--banks", banks)
    assert "the run here (step 30000) is not older than the bank (step 30000); kept" in out


def test_an_older_run_does_not_replace_a_newer_bank(tmp_path, study):
    banks, store = banks_of(tmp_path)
    write_run(str(tmp_path / "new" / "s" / "p"), 0.2, 0.8, 1, steps=50000)
    write_run(str(tmp_path / "old" / "s" / "p"), 0.2, 0.8, 1, steps=20000)
    study("long", "bank", "--series", "s", "--runs", tmp_path / "new", "--store", store, "--banks", banks)
    rc, out, _ = study("long", "bank", "--series", "s", "--runs", tmp_path / "old", "--store", store, "--banks", banks)
    assert rc == 0 and "banked state" not in out
    rc, out, _ = study("long", "restore", "--series", "s", "--runs", tmp_path / "old", "--banks", banks)
    assert "moved to" in out and "restored at t = 0.02 s" in out  # the older run here gives way to the bank


def test_windows_only_banks_no_state(tmp_path, study):
    banks, store = banks_of(tmp_path)
    write_run(str(tmp_path / "runs" / "s" / "p"), 0.2, 0.8, 1)
    rc, _, _ = study("long", "bank", "--series", "s", "--runs", tmp_path / "runs", "--store", store, "--banks", banks,
                     "--windows-only")
    assert rc == 0 and not (banks / "s").exists()


def test_status_takes_a_cost_from_the_index_where_costs_csv_has_none(tmp_path, study, capsys):
    banks, store = banks_of(tmp_path)
    (store / "s").mkdir(parents=True)
    with open(store / "s" / "windows.csv", "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(["point", "t0", "t1", "psi6", "phi_large", "phi_small", "seed"])
        for t in range(10):
            w.writerow(["a", t, t + 1, 0.3, 0.2, 0.8, 1])
            w.writerow(["b", t, t + 1, 0.5, 0.2, 0.8, 2])
    banks.mkdir()
    (banks / "index.csv").write_text("series,point,core_hours\ns,a,1.5\n")
    rc, out, _ = study("long", "status", "--series", "s", "--store", store, "--banks", banks)
    assert rc == 0
    assert "core-hours of the 1 runs with a recorded cost: 1.50" in out
    assert "(0.2, 0.8)                   2 seeds, 0-10 s: Psi6 in the last fifth 0.400 +- 0.100; change from the 4th +0.000 +- 0.000: levelled off" in out


def test_bank_writes_its_row_of_the_index_and_keeps_a_worded_purpose(tmp_path, study):
    banks, store = banks_of(tmp_path)
    series_dir = tmp_path / "series"
    series_dir.mkdir()
    (series_dir / "s.yaml").write_text('description: "a toy series"\npoints:\n  - {phi_large: 0.2, phi_small: 0.8}\n')
    run = write_run(str(tmp_path / "runs" / "s" / "p"), 0.2, 0.8, 7, steps=30000)
    open(os.path.join(run, "summary.partial.json"), "w").write(json.dumps(
        {"wall_seconds": 1800.0, "threads": 2, "particles": {"large": 10, "small": 20}, "time": 0.012, "steps": 30000}))
    args = ("long", "bank", "--series", "s", "--runs", tmp_path / "runs", "--store", store, "--banks", banks,
            "--series-dir", series_dir)
    assert study(*args)[0] == 0
    (row,) = csv.DictReader(open(banks / "index.csv"))
    assert (row["series"], row["point"], row["seed"], row["phi_large"], row["phi_small"]) == ("s", "p", "7", "0.2", "0.8")
    assert (row["steps"], row["t_reached"], row["core_hours"], row["purpose"]) == ("30000", "0.012", "1", "a toy series")
    assert int(row["size_bytes"]) == os.path.getsize(banks / "s" / "p.tar.xz")
    # a person words the purpose; the next bank, of a later state, keeps it and moves the rest on
    text = (banks / "index.csv").read_text().replace("a toy series", "the worded purpose")
    (banks / "index.csv").write_text(text)
    write_run(run, 0.2, 0.8, 7, steps=60000)
    open(os.path.join(run, "summary.partial.json"), "w").write(json.dumps(
        {"wall_seconds": 3600.0, "threads": 2, "particles": {"large": 10, "small": 20}, "time": 0.024, "steps": 60000}))
    assert study(*args)[0] == 0
    (row,) = csv.DictReader(open(banks / "index.csv"))
    assert (row["steps"], row["t_reached"], row["core_hours"], row["purpose"]) == ("60000", "0.024", "2", "the worded purpose")
    # and the restore command it gives unpacks the bank
    assert row["restore"] == f"mkdir -p {tmp_path / 'runs'}/s/p && tar -xJf {banks / 's' / 'p.tar.xz'} -C {tmp_path / 'runs'}/s/p"
