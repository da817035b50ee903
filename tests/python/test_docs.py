"""The example of docs/python.md runs as it stands (the first ```python block of the page)."""
import os
import re
import subprocess
import sys

import pathlib

import granular
from conftest import SOURCE


def doc_example():
    text = (SOURCE / "docs" / "python.md").read_text()
    return re.search(r"```python\n(.*?)```", text, re.S).group(1)


def test_the_python_doc_example_runs(tmp_path):
    code = doc_example()
    assert 15 <= len(code.strip().splitlines()) <= 30
    r = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, cwd=tmp_path, timeout=600,
                       env=dict(os.environ, MPLBACKEND="Agg", PYTHONPATH=str(pathlib.Path(granular.__file__).parents[1])))
    assert r.returncode == 0, r.stderr[-3000:]
    match = re.search(r"Psi6 = (\d\.\d+) \+- (\S+) over (\d+) frames \(patch null p95 (\d\.\d+)\)", r.stdout)
    assert match and int(match.group(3)) == 3, r.stdout
    assert 0.0 <= float(match.group(1)) <= 1.0
    png = tmp_path / "runs" / "python_demo" / "structure.png"
    assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n" and png.stat().st_size > 20000
