#!/usr/bin/env bash
# Continue a finished state point for longer (convergence checks, docs/reproduction.md):
#   extend_point.sh PROGRAM SRC_RUN_DIR DST_RUN_DIR T_END
# copies SRC (its final checkpoint, dump, series) to DST, sets t_end = T_END [s] in DST's
# config.json and resumes there: DST holds the same run as SRC up to SRC's end (bit-identical
# restart), continued to T_END. SRC is left untouched.
set -euo pipefail
prog="$1" src="$2" dst="$3" t_end="$4"
[[ -s "$src/checkpoint.bin" && -f "$src/summary.json" ]] || { echo "extend_point: $src is not a finished run" >&2; exit 2; }
[[ -e "$dst" ]] && { echo "extend_point: $dst exists; remove it first" >&2; exit 2; }
mkdir -p "$(dirname "$dst")"
cp -r "$src" "$dst"
rm -rf "$dst/analysis" "$dst/windows"
/usr/bin/python3 - "$dst/config.json" "$t_end" <<'PY'
import json, sys
p, t = sys.argv[1], float(sys.argv[2])
c = json.load(open(p))
if t <= c["t_end"]:
    sys.exit(f"extend_point: T_END = {t} s must exceed the run's t_end = {c['t_end']} s")
c["t_end"] = t
json.dump(c, open(p, "w"), indent=2)
PY
exec "$prog" --resume "$dst"
