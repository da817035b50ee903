#!/usr/bin/env bash
# Command-line test of structure_analysis, in the form tests/cli/*.sh expects:
#   bash cli_test.sh BUILD_DIR SOURCE_DIR
# (the main engineer may copy or link it to tests/cli/structure_analysis.sh).
# Checks the outputs on the LAMMPS fixture and exit status 2 with a clear message for bad input.
set -u
build=${1:?build dir}
src=${2:?source dir}
exe=${STRUCTURE_ANALYSIS:-$(find "$build" -type f -name structure_analysis -perm -u+x | head -n 1)}
[[ -x "$exe" ]] || { echo "structure_analysis not found under $build"; exit 1; }
fixture="$src/tests/data/lammps_dump_fixture.dump"
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
fail=0
check() { if ! eval "$2"; then echo "FAIL: $1"; fail=1; else echo "ok: $1"; fi; }

# success: all outputs with the documented columns
"$exe" --type 1 --out "$tmp/out" "$fixture" > "$tmp/log" 2>&1
check "runs on the LAMMPS fixture" "[[ $? -eq 0 ]]"
for f in rdf.csv sk.csv sk_radial.csv psi6.csv summary.json; do check "writes $f" "[[ -s $tmp/out/$f ]]"; done
check "rdf.csv header" "[[ \$(head -n 1 $tmp/out/rdf.csv) == r_over_d,g,g_err ]]"
check "sk.csv header" "[[ \$(head -n 1 $tmp/out/sk.csv) == kx,ky,S ]]"
check "psi6.csv header" "[[ \$(head -n 1 $tmp/out/psi6.csv) == time,psi6 ]]"
check "psi6.csv has 3 frames" "[[ \$(wc -l < $tmp/out/psi6.csv) -eq 4 ]]"
check "summary.json keys" "/usr/bin/python3 -c 'import json,sys; j=json.load(open(\"$tmp/out/summary.json\")); sys.exit(0 if j[\"frames\"]==3 and j[\"particles\"]==8 and set(j[\"psi6\"])>={\"mean\",\"stderr\",\"floor\"} else 1)'"
"$exe" --min-radius 0.001 --from 10 --to 20 --out "$tmp/out2" "$fixture" > /dev/null 2>&1
check "--min-radius and --from/--to" "[[ $? -eq 0 && \$(wc -l < $tmp/out2/psi6.csv) -eq 3 ]]"

"$exe" --type 1 --timing --quiet --out "$tmp/out3" "$fixture" > "$tmp/log3" 2>&1
check "--timing prints the seconds on stderr" "grep -Eq 'timing: read and analysed 3 frames in [0-9.]+ s, wrote the outputs in [0-9.]+ s' $tmp/log3"
check "--timing leaves the outputs as they were" "cmp -s $tmp/out/summary.json $tmp/out3/summary.json && cmp -s $tmp/out/sk.csv $tmp/out3/sk.csv"

# bad input: exit 2 and a message naming the problem
expect2() {  # name, expected message (regex), args...
  local name=$1 msg=$2
  shift 2
  "$exe" "$@" > "$tmp/err" 2>&1
  local rc=$?
  check "$name: exit 2" "[[ $rc -eq 2 ]]"
  check "$name: message" "grep -Eq -e '$msg' $tmp/err"
}
expect2 "missing file" "no_such.dump.*no such" --type 1 --out "$tmp/x" "$tmp/no_such.dump"
head -n 34 "$fixture" > "$tmp/truncated.dump"
expect2 "truncated file" "truncated.dump:34:.*truncated" --type 1 --out "$tmp/x" "$tmp/truncated.dump"
# a frame with one large sphere less
{ head -n 20 "$fixture"; sed -n '21,40p' "$fixture" | sed '4s/^11$/10/' | grep -v '^3 1 '; } > "$tmp/count.dump"
expect2 "changed particle count" "7 selected particles.*has 8" --type 1 --out "$tmp/x" "$tmp/count.dump"
expect2 "no particle of the type" "no particle of the selected type 5" --type 5 --out "$tmp/x" "$fixture"
expect2 "no selection" "--type T or --min-radius" --out "$tmp/x" "$fixture"
expect2 "empty range" "no frame in the selected timestep range" --type 1 --from 50 --out "$tmp/x" "$fixture"
expect2 "bad option value" "pair" --type 1 --pair xy --out "$tmp/x" "$fixture"
expect2 "no input" "dumps is required" --type 1 --out "$tmp/x"
exit $fail
