"""Which interpreter runs the study tools: one with numpy, pandas, matplotlib and yaml. On Debian
these are /usr/bin/python3's (python3-numpy, python3-pandas, python3-matplotlib, python3-yaml;
scripts/install_deps.sh); the first python3 on the PATH may be another one without them."""
import importlib.util
import sys

NEEDED = ("numpy", "pandas", "matplotlib", "yaml")
DEBIAN = "/usr/bin/python3"


def missing_modules():
    return [m for m in NEEDED if importlib.util.find_spec(m) is None]


def require_modules():
    """Exits with status 2 and the interpreter to use where a module the tools need is missing
    (instead of a ModuleNotFoundError traceback)."""
    missing = missing_modules()
    if missing:
        print(f"granular.study: {sys.executable} has no {', '.join(missing)}; run it with {DEBIAN} "
              f"(Debian's python3-numpy, python3-pandas, python3-matplotlib and python3-yaml: "
              f"scripts/install_deps.sh), e.g. PYTHONPATH=python {DEBIAN} -m granular.study ...", file=sys.stderr)
        sys.exit(2)
