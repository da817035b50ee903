"""Imported first by the scripts of this folder: they need numpy (Debian's python3-numpy, for
/usr/bin/python3; scripts/install_deps.sh). The first python3 on the PATH may be an interpreter
without it: say which one to use instead of stopping at ModuleNotFoundError."""
import importlib.util
import sys

if importlib.util.find_spec("numpy") is None:
    print(f"{sys.argv[0]}: {sys.executable} has no numpy; run it with /usr/bin/python3 "
          f"(Debian's python3-numpy: scripts/install_deps.sh)", file=sys.stderr)
    sys.exit(2)
