"""Every refusal of a bad option: exit status 2 and a message that names the value and the range."""
import sys

import pytest

from conftest import constant_run, write_windows

LONG = ["long"]
SPAN = ["--from", "1", "--to", "5"]


@pytest.mark.parametrize("args, message", [
    (["long", "bank", "--series", "s", "--window", "0"], "argument --window: 0 must be > 0"),
    (["long", "bank", "--series", "s", "--window", "-1"], "argument --window: -1 must be > 0"),
    (["long", "bank", "--series", "s", "--window", "abc"], "argument --window: 'abc' is not a number"),
    (["long", "bank", "--series", "s", "--window", "nan"], "argument --window: nan must be a finite number"),
    (["long", "table", "--series", "s", "--every", "0"], "argument --every: 0 must be >= 1"),
    (["long", "table", "--series", "s", "--every", "2.5"], "argument --every: '2.5' is not a whole number"),
    (["long", "table", "--series", "s", "--from", "5", "--to", "2"], "--from 5 --to 2: needs 0 <= from < to"),
    (["long", "states", "--series", "s", "--from", "-1", "--to", "2"], "argument --from: -1 must be >= 0"),
    (["long", "states", "--series", "s", "--from", "3", "--to", "3"], "--from 3 --to 3: needs 0 <= from < to"),
    (["long", "states", "--series", "s", "--from", "1"], "the following arguments are required: --to"),
    (["long", "compare", "--series", "s", "--against", "s"] + SPAN, "--against s: needs reference series other than --series (s)"),
    (["long", "compare", "--series", "s"] + SPAN, "the following arguments are required: --against"),
    (["long", "meet", "--series", "s", "--against", "r", "--tolerance", "1.5"] + SPAN, "argument --tolerance: 1.5 must be in [0, 1)"),
    (["long", "meet", "--series", "s", "--against", "r", "--tolerance", "-0.1"] + SPAN, "argument --tolerance: -0.1 must be in [0, 1)"),
    (["long", "meet", "--series", "s", "--against", "r", "--block", "0"] + SPAN, "argument --block: 0 must be > 0"),
    (["long", "meet", "--series", "s", "--against", "r", "--from", "10", "--to", "12"], "--block 5: no whole block of 5 s lies in 10-12 s"),
    (["long", "plot", "--series", "s", "--against", "s"], "--against s: needs reference series other than --series (s)"),
    (["long", "plot", "--series", "s", "--mark", "-2"], "argument --mark: -2 must be >= 0"),
    (["long", "adopt", "--series", "s", "--from-series", "s", "--points", "p"], "--from-series s: needs another series than --series"),
    (["long", "restore"], "the following arguments are required: --series"),
    (["long", "adopt", "--series", "s", "--from-series", "t", "--points", "p", "--config", "/nonexistent.yaml"],
     "--config /nonexistent.yaml: no such file"),
    (["long", "adopt", "--series", "s", "--from-series", "t", "--points", "p", "--config", sys.executable,
      "--series-dir", "/nonexistent"], "--series-dir /nonexistent: no such folder"),
    (["long", "nosuch"], "invalid choice: 'nosuch'"),
    (["nosuch"], "invalid choice: 'nosuch'"),
    (["paired", "--series", "s", "--build", "b", "--span", "0"], "argument --span: 0 must be > 0"),
    (["paired", "--series", "s", "--build", "/nonexistent"], "--build /nonexistent: /nonexistent/examples/vibrated_mixture/vibrated_mixture is not built"),
    (["regime"], "needs run directories or --add-results"),
    (["plot", "runs", "r", "--k-lim", "0"], "argument --k-lim: 0 must be > 0"),
    (["plot", "sk", "f", "--out", "o", "--k-lim", "-3"], "argument --k-lim: -3 must be > 0"),
    (["reproduction", "--window", "0"], "argument --window: 0 must be > 0"),
])
def test_bad_option_exits_2_naming_the_value(args, message, study):
    rc, out, err = study(*args)
    assert rc == 2, (rc, out, err)
    assert message in err, err


def test_a_suffix_that_is_no_file_name_is_refused_before_any_analysis(tmp_path, study):
    rc, out, err = study("long", "snapshots", "--series", "s", "--runs", tmp_path, "--store", tmp_path,
                         "--from", 1, "--to", 2, "--suffix", "../x")
    assert rc == 2 and "--suffix '../x': letters, digits" in err and "wrote" not in out


def test_regime_refuses_a_folder_without_a_run(tmp_path, study):
    rc, _, err = study("regime", tmp_path)
    assert rc == 2 and "no summary.json" in err


def test_regime_refuses_a_file_not_of_its_json(tmp_path, study):
    bad = tmp_path / "bad.json"
    bad.write_text('[{"run": "x"}]')
    rc, _, err = study("regime", "--add-results", bad)
    assert rc == 2 and "not the output of --json" in err


def test_bank_refuses_a_point_without_a_run(tmp_path, study):
    (tmp_path / "runs" / "s").mkdir(parents=True)
    rc, _, err = study("long", "bank", "--series", "s", "--runs", tmp_path / "runs", "--store", tmp_path / "store",
                       "--banks", tmp_path / "banks", "--windows-only", "--points", "pl0.2_ps0.9")
    assert rc == 1 and "no run pl0.2_ps0.9" in err


def test_bank_refuses_to_mix_window_widths(tmp_path, study):
    write_windows(str(tmp_path / "store"), "s", {"p": constant_run(0.2, 0.8, 1, 0, 3)})
    (tmp_path / "runs" / "s").mkdir(parents=True)
    rc, _, err = study("long", "bank", "--series", "s", "--runs", tmp_path / "runs", "--store", tmp_path / "store",
                       "--banks", tmp_path / "banks", "--window", "2")
    assert rc == 1 and "holds windows of 1 s; --window 2 would mix widths" in err


@pytest.mark.parametrize("args, message", [
    (["reproduction", "--analyse", "/nonexistent"], "/nonexistent is not an executable structure_analysis"),
    (["skip-compare", "--runs", "/nonexistent"], "no finished step and skip runs of one state point in /nonexistent/skip_check"),
    (["convention", "--runs", "/nonexistent", "--out", "/nonexistent"], "/nonexistent/results.csv: no results.csv"),
    (["ratio3", "--runs", "/nonexistent", "--reference", "/nonexistent.csv"], "/nonexistent.csv: no results.csv"),
    (["plot", "runs", "/nonexistent"], "no usable run folder in /nonexistent"),
    (["plot", "snapshot", "/nonexistent.lammpstrj"], "the following arguments are required: --out"),
])
def test_the_other_groups_refuse_what_they_cannot_read(args, message, study):
    rc, out, err = study(*args)
    assert rc == 2 and message in err, (rc, out, err)
