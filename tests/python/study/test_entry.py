"""How the tools are started: `python3 -m granular.study`, the README's scripts/plot_structure.py,
and an interpreter without numpy (the first python3 on the PATH may be one)."""
import os
import subprocess
import sys

import pytest

from granular.study import interpreter

REPO = os.path.dirname(os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__)))))
PYTHON_DIR = os.path.join(REPO, "python")


def run(cmd, **kw):
    env = dict(os.environ, PYTHONPATH=PYTHON_DIR)
    return subprocess.run(cmd, capture_output=True, text=True, env=env, cwd=REPO, **kw)


def test_module_help_lists_the_groups():
    r = run([sys.executable, "-m", "granular.study", "--help"])
    assert r.returncode == 0
    for group in ("long", "plot", "reproduction", "regime", "skip-compare", "paired", "paired-summary", "ratio3", "convention", "ring"):
        assert group in r.stdout


def test_readme_script_runs_the_plot_command(tmp_path):
    r = subprocess.run([sys.executable, os.path.join(REPO, "scripts", "plot_structure.py"), "runs", str(tmp_path),
                        "--out", str(tmp_path / "figs")], capture_output=True, text=True)
    assert r.returncode != 0 and "no usable run folder" in r.stderr and "Traceback" not in r.stderr


def test_a_missing_module_names_the_interpreter_to_use(monkeypatch, capsys):
    monkeypatch.setattr(interpreter.importlib.util, "find_spec", lambda name: None if name == "pandas" else object())
    with pytest.raises(SystemExit) as e:
        interpreter.require_modules()
    err = capsys.readouterr().err
    assert e.value.code == 2 and "has no pandas; run it with /usr/bin/python3" in err


def other_pythons():
    """python3 interpreters on the PATH that lack numpy (e.g. a pyenv one)."""
    found = []
    for d in os.environ.get("PATH", "").split(os.pathsep):
        p = os.path.join(d, "python3")
        if os.access(p, os.X_OK) and subprocess.run([p, "-c", "import numpy"], capture_output=True).returncode != 0:
            found.append(p)
    return found[:1]


@pytest.mark.skipif(not other_pythons(), reason="every python3 on the PATH has numpy")
def test_first_python3_without_numpy_says_which_interpreter_it_needs():
    (python,) = other_pythons()
    for cmd in ([python, "-m", "granular.study", "long", "status", "--series", "x"],
                [python, os.path.join(REPO, "scripts", "plot_structure.py"), "runs", "runs"]):
        r = run(cmd)
        assert r.returncode == 2 and "run it with /usr/bin/python3" in r.stderr
        assert "ModuleNotFoundError" not in r.stderr and "Traceback" not in r.stderr


def test_no_path_edits_and_no_long_functions():
    import ast
    for root in (os.path.join(PYTHON_DIR, "granular", "study"), os.path.join(REPO, "scripts")):
        for name in os.listdir(root):
            if not name.endswith(".py"):
                continue
            text = open(os.path.join(root, name)).read()
            assert "sys.path" not in text, name
            for node in ast.walk(ast.parse(text)):
                if isinstance(node, ast.FunctionDef):
                    assert node.end_lineno - node.lineno + 1 <= 60, (name, node.name)
