#!/usr/bin/env bash
# The state-point workflow (workflow/Snakefile) run locally with snakemake -c2 on a two-point toy
# sweep: the series files parse, outputs and figures appear, finished points are not rerun, a
# changed point is recomputed, and an interrupted sweep (Ctrl-C, and a hard kill of everything)
# resumes its points from their checkpoints to bytes identical to an uninterrupted run.
# Usage: local_toy.sh BUILD_DIR SOURCE_DIR
set -u
BUILD=$(cd "$1" && pwd)
SRC=$(cd "$2" && pwd)
V="$BUILD/examples/vibrated_mixture/vibrated_mixture"
T=$(mktemp -d)
trap 'rm -rf "$T"' EXIT
. "$(dirname "$0")/../checks.sh"
if ! command -v snakemake >/dev/null; then
  echo "FAIL: snakemake is not installed (Debian: apt-get install snakemake)"; echo "0 passed, 1 failed"; exit 1
fi
for prog in "$V" "$BUILD/examples/structure_analysis/structure_analysis"; do
  [ -x "$prog" ] || { echo "FAIL: $prog is not built"; echo "0 passed, 1 failed"; exit 1; }
done

mkdir -p "$T/series"
cp "$SRC/tests/workflow/toy2.yaml" "$T/series/toy2.yaml"
POINTS=(pl0.2_ps0.8 pl0.55_ps0.6)
# sm WORKDIR TARGET [snakemake options...]: the workflow on the toy series, its runs under
# WORKDIR/runs; SM_EXTRA: one more --config entry.
cat > "$T/sm.sh" <<EOF
#!/usr/bin/env bash
work="\$1" target="\$2"; shift 2
mkdir -p "\$work"
exec snakemake -s "$SRC/workflow/Snakefile" -d "\$work" -c2 "\$target" "\$@" \\
  --config profile=toy build_dir="$BUILD" series_dir="$T/series" runs_dir="\$work/runs" figures_dir="\$work/figs" \\
  \${SM_EXTRA:+"\$SM_EXTRA"}
EOF
sm() { bash "$T/sm.sh" "$@"; }
# the study tools (python/granular/study/), as the workflow runs them
STUDY=(env PYTHONPATH="$SRC/python" /usr/bin/python3 -m granular.study)

# 1. The paper's series files parse: one target per series, the expected number of points, and the
#    toy profile replaces L even where a row sets it (L100).
snakemake -s "$SRC/workflow/Snakefile" -d "$T/dry" -n -p all --config profile=toy build_dir="$BUILD" runs_dir="$T/dry/runs" \
  > "$T/dry.out" 2>&1; rc=$?
check "[ $rc -eq 0 ]" "dry run of all series failed: $(tail -5 "$T/dry.out")"
for s_n in ratio3:16 ratio4:16 bidisperse:18 bidisperse_separated:19 gamma250:10 L100:12 convention:2 regime_limits:5 regime_limits_long:6; do
  s=${s_n%%:*} n=${s_n##*:}
  got=$(grep -c "run_point.sh .*/runs/$s/" "$T/dry.out")
  check "[ '$got' -eq $n ]" "series $s: $got points, expected $n"
done
check "grep -q 'runs/L100/pl0.2_ps1.4 1 --L 0.02 ' '$T/dry.out' && grep -q 'runs/ratio4/pl0.2_ps2 .*--d-small 0.00075 ' '$T/dry.out' && grep -q 'runs/gamma250/.*--omega 2810 ' '$T/dry.out' && grep -q 'runs/bidisperse_separated/.*--init separated .*--size-spread 0.1 ' '$T/dry.out'" \
  "series parameters not passed on as expected"
snakemake -s "$SRC/workflow/Snakefile" -d "$T/dry" -n all --config build_dir="$BUILD" runs_dir="$T/dry/runs" > "$T/dry2.out" 2>&1
check "grep -q 'runs/ratio3/pl0.55_ps0.8/summary.json' '$T/dry2.out'" "default (non-toy) dry run"
mkdir -p "$T/badseries"
printf 'points:\n  - {phi_large: 0.2, phi_small: 0.8, d_small: 0.001, tend: 3}\n' > "$T/badseries/bad.yaml"
snakemake -s "$SRC/workflow/Snakefile" -d "$T/dry" -n all --config series_dir="$T/badseries" > "$T/bad.out" 2>&1; rc=$?
check "[ $rc -ne 0 ] && grep -q 'unknown key(s) tend' '$T/bad.out'" "a misspelt key in a series file is not refused: $(tail -3 "$T/bad.out")"
# a series that spreads its sampling over the drive's phases passes the option on (docs/workflow.md)
mkdir -p "$T/spreadseries"
printf 'defaults:\n  sample_phases: spread\npoints:\n  - {phi_large: 0.2, phi_small: 0.8, d_small: 0.001}\n' > "$T/spreadseries/spread.yaml"
snakemake -s "$SRC/workflow/Snakefile" -d "$T/dry" -n -p all --config series_dir="$T/spreadseries" build_dir="$BUILD" runs_dir="$T/dry/runs" > "$T/spread.out" 2>&1; rc=$?
check "[ $rc -eq 0 ] && grep -q 'runs/spread/pl0.2_ps0.8 1 .*--sample-phases spread ' '$T/spread.out'" "sample_phases not passed on (rc $rc): $(tail -3 "$T/spread.out")"

# 2. The two-point toy sweep runs to its figures.
sm "$T/a" all_toy2 > "$T/a.out" 2>&1; rc=$?
check "[ $rc -eq 0 ]" "toy sweep failed (rc $rc): $(tail -20 "$T/a.out")"
for p in "${POINTS[@]}"; do
  for f in summary.json dump.lammpstrj checkpoint.bin series.csv analysis/summary.json analysis/rdf.csv analysis/psi6.csv analysis/sk.csv; do
    check "[ -s '$T/a/runs/toy2/$p/$f' ]" "point $p: missing $f"
  done
done
for f in rdf.png psi6.png sk_maps.png snapshots.png; do
  check "[ -s '$T/a/figs/toy2/$f' ]" "missing figure $f"
done
check "/usr/bin/python3 -c \"
import json
s = json.load(open('$T/a/runs/toy2/pl0.55_ps0.6/summary.json'))
p = s['parameters']
assert s['finished'] and p['L'] == 0.02 and p['phi_large'] == 0.55 and p['phi_small'] == 0.6 and p['t_end'] == 0.003, p
a = json.load(open('$T/a/runs/toy2/pl0.55_ps0.6/analysis/summary.json'))
assert a['particles'] == s['particles']['large'], (a['particles'], s['particles'])
\"" "summaries do not hold the toy point"
# The same point run by hand with the options the workflow recorded: the same bytes.
"$V" --out "$T/hand" $(cat "$T/a/runs/toy2/pl0.2_ps0.8/workflow_args.txt") 2>/dev/null
check "cmp -s '$T/hand/dump.lammpstrj' '$T/a/runs/toy2/pl0.2_ps0.8/dump.lammpstrj'" "workflow run differs from the same run by hand"

# granular.study regime (the regime limits, the one-size control) reads the toy runs: one result
# per run with four windows and a verdict; the plot is drawn; the JSON leaves the curves out; a
# folder without a finished run is refused.
"${STUDY[@]}" regime "$T/a/runs/toy2/pl0.2_ps0.8" "$T/a/runs/toy2/pl0.55_ps0.6" \
  --json "$T/regime.json" --markdown "$T/regime.md" --plot "$T/regime.png" --snapshots "$T/regime_snap.png" > "$T/regime.out" 2>&1; rc=$?
check "[ $rc -eq 0 ] && [ -s '$T/regime.png' ] && [ -s '$T/regime_snap.png' ] && [ \$(grep -c '^| pl0' '$T/regime.md') -eq 2 ] && /usr/bin/python3 - '$T/regime.json' <<'PYEOF'
import json, sys
r = json.load(open(sys.argv[1]))
assert [x['run'] for x in r] == ['pl0.2_ps0.8', 'pl0.55_ps0.6'], r
for x in r:
    assert len(x['windows']) == 4 and len(x['displacement']) == 5 and x['verdict'], x
    assert 'curves' not in x and 't0' not in x, sorted(x)
    assert x['start_displacement_large'] >= 0, x['start_displacement_large']
    pb = x['T_h_phase_balanced']
    assert pb['bins'] == 10 and 1 <= pb['bins_covered'] <= 10 and pb['large'] > 0, pb
PYEOF" "regime_check on the toy runs (rc $rc): $(tail -3 "$T/regime.out")"
# Seeds pooled: a copy of one toy run given seed 2 (in its summary and config) pools with it into one
# state point of two seeds (identical copies: seed error 0, mean the run's own value); the other
# point stays alone.
mkdir -p "$T/pool" && cp -r "$T/a/runs/toy2/pl0.2_ps0.8" "$T/pool/pl0.2_ps0.8" && cp -r "$T/a/runs/toy2/pl0.2_ps0.8" "$T/pool/pl0.2_ps0.8_s2"
sed -i 's/"seed": 1,/"seed": 2,/' "$T/pool/pl0.2_ps0.8_s2/summary.json" "$T/pool/pl0.2_ps0.8_s2/config.json"
"${STUDY[@]}" regime "$T/pool/pl0.2_ps0.8" "$T/pool/pl0.2_ps0.8_s2" "$T/a/runs/toy2/pl0.55_ps0.6" \
  --markdown "$T/pool.md" --pooled-json "$T/pool.json" > "$T/pool.out" 2>&1; rc=$?
check "[ $rc -eq 0 ] && grep -q 'Seeds pooled' '$T/pool.md' && /usr/bin/python3 - '$T/pool.json' '$T/regime.json' <<'PYEOF'
import json, sys
g, one = json.load(open(sys.argv[1])), json.load(open(sys.argv[2]))[0]
assert [(x['point'], x['seeds']) for x in g] == [('pl0.2_ps0.8', 2), ('pl0.55_ps0.6', 1)], g
q = g[0]['rms_rel_large_end']
assert q['n'] == 2 and q['seed_error'] == 0 and abs(q['mean'] - one['displacement'][-1]['rms_rel_1']) < 1e-15, q
same = lambda a, b: a == b or (a is None and b != b)  # noqa: E731 (D: NaN for a run of too few frames, None pooled)
assert same(g[0]['D_large']['mean'], one['D_large']) and g[1]['T_h_large']['seed_error'] is None, g
PYEOF" "regime_check pooling seeds (rc $rc): $(tail -3 "$T/pool.out")"
# ... and with seed 1 kept only as its results (--add-results: the JSON of the first check)
"${STUDY[@]}" regime "$T/pool/pl0.2_ps0.8_s2" --add-results "$T/regime.json" --pooled-json "$T/pool2.json" > "$T/pool2.out" 2>&1; rc=$?
check "[ $rc -eq 0 ] && /usr/bin/python3 - '$T/pool2.json' <<'PYEOF'
import json, sys
g = json.load(open(sys.argv[1]))
assert [(x['point'], x['seeds'], x['runs']) for x in g] == [('pl0.2_ps0.8', 2, ['pl0.2_ps0.8_s2', 'pl0.2_ps0.8']), ('pl0.55_ps0.6', 1, ['pl0.55_ps0.6'])], g
assert g[0]['drift_end']['n'] == 2 and g[0]['drift_end']['seed_error'] == 0, g[0]['drift_end']
PYEOF" "regime_check --add-results (rc $rc): $(tail -3 "$T/pool2.out")"
# ... refused: two runs of one seed (a copy keeps its seed, whatever its folder's name), and a file not of --json
cp -r "$T/a/runs/toy2/pl0.2_ps0.8" "$T/pool/pl0.2_ps0.8_s1"
"${STUDY[@]}" regime "$T/pool/pl0.2_ps0.8" "$T/pool/pl0.2_ps0.8_s1" > "$T/pool3.out" 2>&1; rc=$?
check "[ $rc -eq 2 ] && grep -q 'two runs of the same seed' '$T/pool3.out'" "regime_check pooled two runs of seed 1 (rc $rc): $(tail -2 "$T/pool3.out")"
"${STUDY[@]}" regime "$T/pool/pl0.2_ps0.8_s2" --add-results "$T/pool2.json" > "$T/pool4.out" 2>&1; rc=$?
check "[ $rc -eq 2 ] && grep -q 'not the output of --json' '$T/pool4.out'" "regime_check took a pooled file as runs (rc $rc): $(tail -2 "$T/pool4.out")"
"${STUDY[@]}" regime "$T/a/runs/toy2" > "$T/regime_bad.out" 2>&1; rc=$?
check "[ $rc -eq 2 ] && grep -q 'no summary.json' '$T/regime_bad.out'" "regime_check accepted a folder without a run (rc $rc)"
# 3. Finished points are not rerun.
stamp0=$(stat -c %y "$T/a/runs/toy2/pl0.2_ps0.8/summary.json" 2>/dev/null)
sm "$T/a" all_toy2 -n > "$T/a2.out" 2>&1
check "grep -q 'Nothing to be done' '$T/a2.out'" "a finished sweep would run again: $(tail -5 "$T/a2.out")"
sm "$T/a" all_toy2 > /dev/null 2>&1
check "[ '$stamp0' = \"\$(stat -c %y '$T/a/runs/toy2/pl0.2_ps0.8/summary.json')\" ]" "a finished point was touched"

# 4. A forced rerun of a finished point with the same options only rewrites its summary (runs are
#    deterministic); a changed point (another seed) is computed afresh.
cp "$T/a/runs/toy2/pl0.2_ps0.8/dump.lammpstrj" "$T/dump0"
sm "$T/a" runs_toy2 -R simulate > "$T/a3.out" 2>&1; rc=$?
check "[ $rc -eq 0 ] && grep -q 'resuming from' '$T/a/runs/toy2/pl0.2_ps0.8/workflow_simulate.log' && cmp -s '$T/dump0' '$T/a/runs/toy2/pl0.2_ps0.8/dump.lammpstrj'" \
  "forced rerun of a finished point (rc $rc)"
SM_EXTRA="profiles={toy: {overrides: {seed: 2}}}" sm "$T/a" runs_toy2 > "$T/a4.out" 2>&1; rc=$?
check "[ $rc -eq 0 ] && grep -q 'other options; starting afresh' '$T/a/runs/toy2/pl0.2_ps0.8/workflow_simulate.log' && grep -qx 2 <(sed -n '/^--seed$/{n;p}' '$T/a/runs/toy2/pl0.2_ps0.8/workflow_args.txt') && ! cmp -s '$T/dump0' '$T/a/runs/toy2/pl0.2_ps0.8/dump.lammpstrj'" \
  "a changed state point was not recomputed (rc $rc): $(tail -5 "$T/a4.out")"

# 5. Interruptions. Longer toy points (0.05 s, a checkpoint every 2000 steps), interrupted while
#    both run, then the same command again: each point resumes and ends identical to a run by hand.
#    (The step path: the default skip path can finish a toy point before the signal arrives.)
export SM_EXTRA="profiles={toy: {overrides: {t_end: 0.05, t_sample: 0.01, sample_every: 5000, free_flight: step}}}"
# interrupt WORKDIR SIGNAL: start the sweep in its own process group, send SIGNAL to the whole
# group (what Ctrl-C in a terminal, or the loss of the machine, does) once both points have
# written a checkpoint, and wait for it to end.
interrupt() {
  local work="$1" sig="$2" i
  setsid bash "$T/sm.sh" "$work" runs_toy2 > "$work.out1" 2>&1 &
  local pid=$!
  for i in $(seq 1 300); do
    [ -s "$work/runs/toy2/pl0.2_ps0.8/checkpoint.bin" ] && [ -s "$work/runs/toy2/pl0.55_ps0.6/checkpoint.bin" ] && break
    sleep 0.05
  done
  sleep 0.3
  kill -s "$sig" -- "-$pid" 2>/dev/null
  wait "$pid" 2>/dev/null
  for i in $(seq 1 100); do pgrep -g "$pid" >/dev/null || break; sleep 0.1; done
}
# 5a. Ctrl-C (SIGINT to the process group): the programs write a checkpoint and exit, Snakemake stops.
mkdir -p "$T/i"
interrupt "$T/i" INT
check "[ ! -e '$T/i/runs/toy2/pl0.2_ps0.8/summary.json' ] && [ ! -e '$T/i/runs/toy2/pl0.55_ps0.6/summary.json' ] && [ -s '$T/i/runs/toy2/pl0.2_ps0.8/checkpoint.bin' ]" \
  "the sweep was not interrupted mid-point (the test needs a point to run longer): $(tail -5 "$T/i.out1")"
sm "$T/i" runs_toy2 > "$T/i.out2" 2>&1; rc=$?
check "[ $rc -eq 0 ]" "rerun after Ctrl-C failed (rc $rc): $(tail -10 "$T/i.out2")"
# 5b. SIGKILL of everything (no checkpoint at the signal; Snakemake's lock is left behind):
#     snakemake --unlock, then the same command; the points resume from their last periodic checkpoint.
mkdir -p "$T/k"
interrupt "$T/k" KILL
check "[ ! -e '$T/k/runs/toy2/pl0.2_ps0.8/summary.json' ] && [ -s '$T/k/runs/toy2/pl0.2_ps0.8/checkpoint.bin' ]" "the sweep was not killed mid-point"
sm "$T/k" runs_toy2 --unlock > /dev/null 2>&1
sm "$T/k" runs_toy2 --rerun-incomplete > "$T/k.out2" 2>&1; rc=$?
check "[ $rc -eq 0 ]" "rerun after a hard kill failed (rc $rc): $(tail -10 "$T/k.out2")"
for p in "${POINTS[@]}"; do
  "$V" --out "$T/ref_$p" $(cat "$T/i/runs/toy2/$p/workflow_args.txt") 2>/dev/null
  check "grep -q 'resuming from' '$T/i/runs/toy2/$p/workflow_simulate.log' && grep -q 'resuming from' '$T/k/runs/toy2/$p/workflow_simulate.log'" \
    "point $p was not resumed from its checkpoint: $(cat "$T/i/runs/toy2/$p/workflow_simulate.log")"
  for w in i k; do
    check "cmp -s '$T/ref_$p/dump.lammpstrj' '$T/$w/runs/toy2/$p/dump.lammpstrj' && cmp -s '$T/ref_$p/series.csv' '$T/$w/runs/toy2/$p/series.csv'" \
      "point $p: the resumed run ($w) differs from the uninterrupted one"
    check "[ -s '$T/$w/runs/toy2/$p/analysis/psi6.csv' ]" "point $p ($w): no analysis after the resume"
  done
done
unset SM_EXTRA

# 5b. Started inside workflow/ with the relative runs_dir of config.yaml, the runs would go to
#     workflow/runs/ beside none of the existing ones: refused, naming the directory to start from.
(cd "$SRC/workflow" && snakemake -n -c1 all_ratio3 --config build_dir="$BUILD") > "$T/inside.out" 2>&1; rc=$?
check "[ $rc -ne 0 ] && grep -q 'Start it from the repository root' '$T/inside.out' && [ ! -e '$SRC/workflow/runs' ]" \
  "a start inside workflow/ was not refused (rc $rc): $(tail -3 "$T/inside.out")"

# 6. Runs longer than a sitting (granular.study long, docs/workflow.md): a longer t_end extends
#    a finished point (resumed, not restarted); the bank takes its windows and its state; restored
#    into another work directory without its outputs, a still longer t_end continues it with
#    fresh outputs, and the frames it writes are exactly those of one uninterrupted run.
LR=("${STUDY[@]}" long)
toy_t_end() { echo "profiles={toy: {overrides: {L: 0.02, t_end: $1, t_sample: 0.001, sample_every: 1000, checkpoint_every: 2000}}}"; }
p=pl0.2_ps0.8
SM_EXTRA=$(toy_t_end 0.004) sm "$T/e" runs_toy2 > "$T/e1.out" 2>&1
SM_EXTRA=$(toy_t_end 0.006) sm "$T/e" runs_toy2 > "$T/e2.out" 2>&1; rc=$?
check "[ $rc -eq 0 ] && grep -q 'resuming from .* --t-end 0.006' '$T/e/runs/toy2/$p/workflow_simulate.log' && ! grep -q 'starting afresh' '$T/e/runs/toy2/$p/workflow_simulate.log'" \
  "a longer t_end did not extend the finished point (rc $rc): $(tail -3 "$T/e/runs/toy2/$p/workflow_simulate.log")"
"${LR[@]}" bank --series toy2 --runs "$T/e/runs" --store "$T/store" --banks "$T/banks" --window 0.001 --analyse "$BUILD/examples/structure_analysis/structure_analysis" > "$T/bank.out" 2>&1; rc=$?
check "[ $rc -eq 0 ] && [ -s '$T/banks/toy2/$p.tar.xz' ] && /usr/bin/python3 - '$T/store/toy2/windows.csv' <<'PYEOF'
import csv, sys
rows = list(csv.DictReader(open(sys.argv[1])))
for point in ('pl0.2_ps0.8', 'pl0.55_ps0.6'):
    t0 = sorted(float(r['t0']) for r in rows if r['point'] == point)
    assert t0 == [0.001, 0.002, 0.003, 0.004, 0.005], (point, t0)
    assert all(float(r['psi6']) >= 0 and float(r['T_h_small']) > 0 for r in rows)
PYEOF" "bank of the extended toy points (rc $rc): $(tail -5 "$T/bank.out")"
# costs.csv: each run's cost to the step banked, from its summary (wall time x threads)
check "/usr/bin/python3 - '$T/store/toy2/costs.csv' '$T/e/runs/toy2' <<'PYEOF'
import csv, json, sys
rows = {r['point']: r for r in csv.DictReader(open(sys.argv[1]))}
assert sorted(rows) == ['pl0.2_ps0.8', 'pl0.55_ps0.6'], sorted(rows)
for point, r in rows.items():
    s = json.load(open(sys.argv[2] + '/' + point + '/summary.json'))
    assert int(r['steps']) == s['steps'] == 15000 and abs(float(r['t_reached']) - 0.006) < 1e-9, r
    assert float(r['wall_seconds']) > 0 and abs(float(r['core_hours']) - float(r['wall_seconds']) * int(r['threads']) / 3600) < 1e-4, r
    assert int(r['particles']) == s['particles']['large'] + s['particles']['small'], r
PYEOF" "costs.csv after the bank: $(cat "$T/store/toy2/costs.csv" 2>&1)"
cp "$T/store/toy2/costs.csv" "$T/costs_first.csv"
"${LR[@]}" bank --series toy2 --runs "$T/e/runs" --store "$T/store" --banks "$T/banks" --window 0.001 --analyse "$BUILD/examples/structure_analysis/structure_analysis" > /dev/null 2>&1
check "[ \$(grep -c '^pl0.2_ps0.8,' '$T/store/toy2/windows.csv') -eq 5 ]" "a second bank added windows twice"
# table: every --every-th window and the last; with --from/--to only the windows wholly inside the span
"${LR[@]}" table --series toy2 --store "$T/store" --banks "$T/banks" --every 1 --from 0.003 --to 0.005 > "$T/table.out" 2>&1; rc=$?
check "[ $rc -eq 0 ] && /usr/bin/python3 - '$T/table.out' <<'PYEOF'
import re, sys
lines = open(sys.argv[1]).read().splitlines()
spans = [tuple(map(float, m)) for m in re.findall(r'\| ([0-9.]+)-([0-9.]+) s', lines[0])]
assert spans and all(a >= 0.003 - 1e-9 and b <= 0.005 + 1e-9 for a, b in spans), spans
rows = [l for l in lines[2:] if l.startswith('| pl')]
assert rows and all(l.count('|') == len(spans) + 3 for l in rows), rows
PYEOF" "table --from/--to (rc $rc): $(head -3 "$T/table.out")"
"${LR[@]}" table --series toy2 --store "$T/store" --banks "$T/banks" --from 1 --to 2 > "$T/table_none.out" 2>&1; rc=$?
check "[ $rc -eq 1 ] && grep -q 'no banked windows of toy2 inside' '$T/table_none.out'" "table over a span without windows (rc $rc)"
"${LR[@]}" bank --series toy2 --runs "$T/e/runs" --store "$T/store_w" --banks "$T/banks_w" --window 0.001 --windows-only --analyse "$BUILD/examples/structure_analysis/structure_analysis" > "$T/bank_w.out" 2>&1; rc=$?
check "[ $rc -eq 0 ] && [ \$(grep -c '^pl0.2_ps0.8,' '$T/store_w/toy2/windows.csv') -eq 5 ] && [ ! -e '$T/banks_w/toy2' ]" \
  "bank --windows-only (rc $rc): $(tail -3 "$T/bank_w.out")"
# bank --points: only the points named (the other toy2 point, pl0.55_ps0.6, is left alone); an unknown one is refused
"${LR[@]}" bank --series toy2 --runs "$T/e/runs" --store "$T/store_p" --banks "$T/banks_p" --window 0.001 --windows-only --points pl0.2_ps0.8 --analyse "$BUILD/examples/structure_analysis/structure_analysis" > "$T/bank_p.out" 2>&1; rc=$?
check "[ $rc -eq 0 ] && [ \$(grep -c '^pl0.2_ps0.8,' '$T/store_p/toy2/windows.csv') -eq 5 ] && ! grep -q '^pl0.55_ps0.6,' '$T/store_p/toy2/windows.csv'" \
  "bank --points banked other points (rc $rc): $(tail -3 "$T/bank_p.out")"
"${LR[@]}" bank --series toy2 --runs "$T/e/runs" --store "$T/store_p" --banks "$T/banks_p" --window 0.001 --windows-only --points pl0.2_ps0.9 > "$T/bank_p2.out" 2>&1; rc=$?
check "[ $rc -eq 1 ] && grep -q 'no run pl0.2_ps0.9' '$T/bank_p2.out'" "bank --points accepted a point that has no run (rc $rc)"
# states pools seeds across series over a span: two "seeds" of pl0.2_ps0.8 made from the banked
# windows (the second one's Psi6 raised by 0.1) give the mean of both and a seed error of 0.05
mkdir -p "$T/st/seedA" "$T/st/seedB"
/usr/bin/python3 - "$T/store/toy2/windows.csv" "$T/st" <<'PYEOF'
import csv, sys
rows = [r for r in csv.DictReader(open(sys.argv[1])) if r['point'] == 'pl0.2_ps0.8']
for sub, name, shift in (('seedA', 'pl0.2_ps0.8_s1', 0.0), ('seedB', 'pl0.2_ps0.8_s2', 0.1)):
    with open(f'{sys.argv[2]}/{sub}/windows.csv', 'w', newline='') as f:
        w = csv.DictWriter(f, fieldnames=list(rows[0]))
        w.writeheader()
        for r in rows:  # seed A's first window of the span without large-large contacts (nan, as bank writes it)
            w.writerow(dict(r, point=name, psi6=float(r['psi6']) + shift, **({'ll_contacts': 'nan'} if abs(float(r['t0']) - 0.002) < 1e-12 and not shift else {})))
PYEOF
"${LR[@]}" states --series seedA seedB --store "$T/st" --from 0.002 --to 0.005 > "$T/states.out" 2>&1; rc=$?
check "[ $rc -eq 0 ] && /usr/bin/python3 - '$T/store/toy2/windows.csv' '$T/st/states_seedA_seedB_0.002-0.005.csv' <<'PYEOF'
import csv, math, statistics, sys
w = [float(r['psi6']) for r in csv.DictReader(open(sys.argv[1])) if r['point'] == 'pl0.2_ps0.8' and float(r['t0']) >= 0.002 - 1e-12 and float(r['t1']) <= 0.005 + 1e-12]
assert len(w) == 3, w
(s,) = list(csv.DictReader(open(sys.argv[2])))
assert int(s['seeds']) == 2 and float(s['phi_l']) == 0.2 and float(s['phi_s']) == 0.8, s
assert abs(float(s['psi6']) - (statistics.fmean(w) + 0.05)) < 1e-9, (s['psi6'], w)
assert abs(float(s['psi6_err']) - 0.05) < 1e-9, s['psi6_err']
assert math.isfinite(float(s['ll_contacts'])) and int(s['ll_contacts_n']) == 2, (s['ll_contacts'], s['ll_contacts_n'])
PYEOF" "states over two seeds (rc $rc): $(tail -5 "$T/states.out")"
# compare: one run ("single", Psi6 raised by 0.25) against the two seeds above (mean m + 0.05, s.d.
# of one run 0.1/sqrt(2)): ratio (m + 0.25)/(m + 0.05), z = 0.2 / (0.0707 sqrt(1/2 + 1)) = 2.31
mkdir -p "$T/st/single"
/usr/bin/python3 - "$T/store/toy2/windows.csv" "$T/st/single/windows.csv" <<'PYEOF'
import csv, sys
rows = [r for r in csv.DictReader(open(sys.argv[1])) if r['point'] == 'pl0.2_ps0.8']
with open(sys.argv[2], 'w', newline='') as f:
    w = csv.DictWriter(f, fieldnames=list(rows[0]))
    w.writeheader()
    for r in rows:
        w.writerow(dict(r, psi6=float(r['psi6']) + 0.25))
PYEOF
"${LR[@]}" compare --series single --against seedA seedB --runs "$T/e/runs" --store "$T/st" --from 0.002 --to 0.005 > "$T/compare.out" 2>&1; rc=$?
check "[ $rc -eq 0 ] && /usr/bin/python3 - '$T/store/toy2/windows.csv' '$T/st/compare_single_vs_seedA_seedB_0.002-0.005.csv' <<'PYEOF'
import csv, math, statistics, sys
w = [float(r['psi6']) for r in csv.DictReader(open(sys.argv[1])) if r['point'] == 'pl0.2_ps0.8' and float(r['t0']) >= 0.002 - 1e-12 and float(r['t1']) <= 0.005 + 1e-12]
m = statistics.fmean(w)
(c,) = list(csv.DictReader(open(sys.argv[2])))
assert int(c['seeds']) == 1 and int(c['ref_seeds']) == 2, c
assert abs(float(c['psi6']) - (m + 0.25)) < 1e-9 and abs(float(c['psi6_ref']) - (m + 0.05)) < 1e-9, c
assert abs(float(c['psi6_ref_sd']) - 0.1 / math.sqrt(2)) < 1e-9, c['psi6_ref_sd']
assert abs(float(c['psi6_ratio']) - (m + 0.25) / (m + 0.05)) < 1e-9, c['psi6_ratio']
assert abs(float(c['psi6_z']) - 0.2 / (0.1 / math.sqrt(2) * math.sqrt(1.5))) < 1e-6, c['psi6_z']
assert abs(float(c['g_contact_ratio']) - 1) < 1e-9 and float(c['g_contact_ref_sd']) == 0, c  # g(R) the same in all three
assert math.isnan(float(c['psi6_seed_err'])), c['psi6_seed_err']  # one run: no seed error of its own
PYEOF" "compare one run against two seeds (rc $rc): $(tail -5 "$T/compare.out")"
# ... and the two seeds against a reference of two (copies of "single" as its seeds 1 and 2): the
# test's own seed error, 0.05, is written beside its mean and printed as mean +- error
mkdir -p "$T/st/singleB"
sed 's/^pl0.2_ps0.8,/pl0.2_ps0.8_s2,/' "$T/st/single/windows.csv" > "$T/st/singleB/windows.csv"
"${LR[@]}" compare --series seedA seedB --against single singleB --store "$T/st" --from 0.002 --to 0.005 > "$T/compare2.out" 2>&1; rc=$?
check "[ $rc -eq 0 ] && grep -q ' +- 0.050 / ' '$T/compare2.out' && /usr/bin/python3 - '$T/st/compare_seedA_seedB_vs_single_singleB_0.002-0.005.csv' <<'PYEOF'
import csv, sys
(c,) = list(csv.DictReader(open(sys.argv[1])))
assert int(c['seeds']) == 2 and int(c['ref_seeds']) == 2, c
assert abs(float(c['psi6_seed_err']) - 0.05) < 1e-9, c['psi6_seed_err']
PYEOF" "compare two seeds against two (rc $rc): $(tail -5 "$T/compare2.out")"
"${LR[@]}" compare --series single --against single --store "$T/st" --from 0.002 --to 0.005 > "$T/compare_bad.out" 2>&1; rc=$?
check "[ $rc -eq 2 ] && grep -q 'reference series other than --series' '$T/compare_bad.out'" "compare accepted a series against itself (rc $rc)"
# plot --against: the runs of the same state point in other series drawn beside (separated start
# against random start); a series against itself, or one with no banked windows, is refused
"${LR[@]}" plot --series single --against seedA seedB --store "$T/st" > "$T/plot.out" 2>&1; rc=$?
check "[ $rc -eq 0 ] && [ -s '$T/st/single/windows_vs_seedA_seedB.png' ]" "plot --against two series (rc $rc): $(tail -3 "$T/plot.out")"
"${LR[@]}" plot --series single --against single --store "$T/st" > "$T/plot_bad.out" 2>&1; rc=$?
check "[ $rc -eq 2 ] && grep -q 'other than --series' '$T/plot_bad.out'" "plot accepted a series against itself (rc $rc)"
"${LR[@]}" plot --series single --against nosuch --store "$T/st" > "$T/plot_none.out" 2>&1; rc=$?
check "[ $rc -ne 0 ] && grep -q 'no banked windows of nosuch' '$T/plot_none.out'" "plot --against a series without windows (rc $rc)"
# rdf: g(R) over a span of the runs' dumps, per state point (one seed each here): the pooled curve
# is the run's own g(R) over that span; a span beyond the dumps is refused
"${LR[@]}" rdf --series toy2 --runs "$T/e/runs" --store "$T/st" --from 0.002 --to 0.004 --analyse "$BUILD/examples/structure_analysis/structure_analysis" > "$T/rdf.out" 2>&1; rc=$?
check "[ $rc -eq 0 ] && /usr/bin/python3 - '$T/st/rdf_toy2_0.002-0.004.csv' '$T/e/runs/toy2/pl0.2_ps0.8/windows/t0.002-0.004/rdf.csv' <<'PYEOF'
import csv, sys
rows = list(csv.DictReader(open(sys.argv[1])))
assert {(r['phi_l'], r['phi_s']) for r in rows} == {('0.2', '0.8'), ('0.55', '0.6')}, rows[:2]
own = [float(r['g']) for r in csv.DictReader(open(sys.argv[2]))]
mine = [float(r['g']) for r in rows if r['phi_l'] == '0.2']
assert len(own) == len(mine) and max(abs(a - b) for a, b in zip(own, mine)) < 1e-5 * max(own), (own[:5], mine[:5])
assert max(own) > 0
PYEOF" "rdf over 0.002-0.004 s (rc $rc): $(tail -3 "$T/rdf.out")"
"${LR[@]}" rdf --series toy2 --runs "$T/e/runs" --store "$T/st" --from 0.002 --to 5 --analyse "$BUILD/examples/structure_analysis/structure_analysis" > "$T/rdf_bad.out" 2>&1; rc=$?
check "[ $rc -eq 1 ] && grep -q 'left out' '$T/rdf_bad.out'" "rdf accepted a span beyond the dumps (rc $rc): $(tail -2 "$T/rdf_bad.out")"
# the analysis program is needed only for windows not analysed yet: 0.002-0.004 s is cached above,
# 0.003-0.005 s is not
"${LR[@]}" rdf --series toy2 --runs "$T/e/runs" --store "$T/st" --from 0.002 --to 0.004 --analyse "$T/no_such_program" > "$T/rdf_cached.out" 2>&1; rc=$?
check "[ $rc -eq 0 ]" "rdf over analysed windows wanted the analysis program (rc $rc): $(tail -2 "$T/rdf_cached.out")"
"${LR[@]}" rdf --series toy2 --runs "$T/e/runs" --store "$T/st" --from 0.003 --to 0.005 --analyse "$T/no_such_program" > "$T/rdf_noprog.out" 2>&1; rc=$?
check "[ $rc -eq 1 ] && grep -q 'no_such_program: no such program' '$T/rdf_noprog.out' && ! grep -q Traceback '$T/rdf_noprog.out'" "rdf without its analysis program (rc $rc): $(tail -2 "$T/rdf_noprog.out")"
# snapshots: the last frame and the S(k) map over the span of every run whose dump ends there
"${LR[@]}" snapshots --series toy2 --runs "$T/e/runs" --store "$T/st" --from 0.004 --to 0.006 --analyse "$BUILD/examples/structure_analysis/structure_analysis" > "$T/snap.out" 2>&1; rc=$?
check "[ $rc -eq 0 ] && grep -q '(2 runs, 2 state points)' '$T/snap.out' && [ -s '$T/st/snapshots_toy2_0.006s.png' ] && [ -s '$T/st/sk_maps_toy2_0.004-0.006s.png' ]" \
  "snapshots (rc $rc): $(tail -3 "$T/snap.out")"
"${LR[@]}" snapshots --series toy2 --runs "$T/e/runs" --store "$T/st" --from 0.003 --to 0.005 --analyse "$BUILD/examples/structure_analysis/structure_analysis" > "$T/snap_bad.out" 2>&1; rc=$?
check "[ $rc -eq 1 ] && grep -q 'ends at 0.006 s, not at 0.005 s; left out' '$T/snap_bad.out'" "snapshots before the end of the dumps (rc $rc): $(tail -2 "$T/snap_bad.out")"
# --suffix names figures of runs drawn later beside the committed ones, and a suffix that is no file
# name is refused before anything is analysed
"${LR[@]}" snapshots --series toy2 --runs "$T/e/runs" --store "$T/st" --from 0.004 --to 0.006 --suffix seed2 --analyse "$BUILD/examples/structure_analysis/structure_analysis" > "$T/snap_sfx.out" 2>&1; rc=$?
check "[ $rc -eq 0 ] && [ -s '$T/st/snapshots_toy2_seed2_0.006s.png' ] && [ -s '$T/st/sk_maps_toy2_seed2_0.004-0.006s.png' ]" "snapshots --suffix (rc $rc): $(tail -2 "$T/snap_sfx.out")"
"${LR[@]}" snapshots --series toy2 --runs "$T/e/runs" --store "$T/st" --from 0.004 --to 0.006 --suffix ../x --analyse "$BUILD/examples/structure_analysis/structure_analysis" > "$T/snap_sfx2.out" 2>&1; rc=$?
check "[ $rc -eq 2 ] && grep -q \"suffix '../x': letters\" '$T/snap_sfx2.out' && ! grep -q '^wrote' '$T/snap_sfx2.out'" "snapshots --suffix ../x not refused (rc $rc): $(tail -2 "$T/snap_sfx2.out")"
"${LR[@]}" states --series seedA --store "$T/st" --from 0.005 --to 0.002 > "$T/states_bad.out" 2>&1; rc=$?
check "[ $rc -eq 2 ] && grep -q 'from < to' '$T/states_bad.out'" "states accepted --from after --to (rc $rc)"
"${LR[@]}" restore --series toy2 --runs "$T/f/runs" --store "$T/store" --banks "$T/banks" > "$T/restore.out" 2>&1; rc=$?
check "[ $rc -eq 0 ] && [ -s '$T/f/runs/toy2/$p/checkpoint.bin' ] && [ ! -e '$T/f/runs/toy2/$p/series.csv' ]" "restore (rc $rc): $(cat "$T/restore.out")"
SM_EXTRA=$(toy_t_end 0.008) sm "$T/f" runs_toy2 > "$T/f.out" 2>&1; rc=$?
check "[ $rc -eq 0 ] && grep -q 'resuming from .*--fresh-outputs' '$T/f/runs/toy2/$p/workflow_simulate.log'" \
  "the restored point did not continue with fresh outputs (rc $rc): $(tail -5 "$T/f.out")"
"$V" --out "$T/ref8" $(cat "$T/f/runs/toy2/$p/workflow_args.txt") 2>/dev/null
check "/usr/bin/python3 - '$T/ref8/dump.lammpstrj' '$T/f/runs/toy2/$p/dump.lammpstrj' <<'PYEOF'
import sys
def frames(path):
    return {int(f.split(chr(10))[1]): f for f in open(path).read().split('ITEM: TIMESTEP')[1:]}
ref, cont = frames(sys.argv[1]), frames(sys.argv[2])
# the bank was at 0.006 s = step 15000; frames every 1000 steps
assert cont and min(cont) == 16000 and cont == {k: v for k, v in ref.items() if k > 15000}, (sorted(ref), sorted(cont))
PYEOF" "the continued point's frames differ from one uninterrupted run"
"${LR[@]}" bank --series toy2 --runs "$T/f/runs" --store "$T/store" --banks "$T/banks" --window 0.001 --analyse "$BUILD/examples/structure_analysis/structure_analysis" > "$T/bank2.out" 2>&1; rc=$?
check "[ $rc -eq 0 ] && /usr/bin/python3 - '$T/store/toy2/windows.csv' <<'PYEOF'
import csv, sys
rows = list(csv.DictReader(open(sys.argv[1])))
t0 = sorted(float(r['t0']) for r in rows if r['point'] == 'pl0.2_ps0.8')
assert t0 == [0.001, 0.002, 0.003, 0.004, 0.005, 0.006, 0.007], t0
PYEOF" "bank of the continued point (its outputs from 0.006 s on) (rc $rc): $(tail -3 "$T/bank2.out")"
"${LR[@]}" bank --series toy2 --runs "$T/f/runs" --store "$T/store" --banks "$T/banks" --window 0.002 --analyse "$BUILD/examples/structure_analysis/structure_analysis" > "$T/bank3.out" 2>&1; rc=$?
check "[ $rc -ne 0 ] && grep -q 'would mix widths' '$T/bank3.out'" "a bank with another window width was not refused (rc $rc)"
# the continued points' costs count their first parts too: the bank carried wall_seconds across the restore
check "/usr/bin/python3 - '$T/costs_first.csv' '$T/store/toy2/costs.csv' <<'PYEOF'
import csv, sys
first, now = ({r['point']: r for r in csv.DictReader(open(p))} for p in sys.argv[1:3])
for point in ('pl0.2_ps0.8', 'pl0.55_ps0.6'):
    a, b = first[point], now[point]
    assert int(b['steps']) == 20000 and float(b['wall_seconds']) > float(a['wall_seconds']), (a, b)
PYEOF" "costs.csv after the continuation: $(cat "$T/store/toy2/costs.csv" 2>&1)"
"${LR[@]}" restore --series toy2 --runs "$T/f/runs" --store "$T/store" --banks "$T/banks" > "$T/restore2.out" 2>&1
check "grep -q 'pl0.2_ps0.8: the run here (step 20000) is not older than the bank (step 20000); kept' '$T/restore2.out'" "restore over a run as new as the bank: $(cat "$T/restore2.out")"
"${LR[@]}" status --series toy2 --store "$T/store" --banks "$T/banks" > "$T/status.out" 2>&1; rc=$?
check "[ $rc -eq 0 ] && grep -qE '^pl0.55_ps0.6 +0.001-0.008 +7 ' '$T/status.out' && grep -qE '\\(0.2, 0.8\\) +(not enough windows|1 seed: no seed error)' '$T/status.out' && grep -q 'core-hours of the 2 runs with a recorded cost' '$T/status.out'" "status (rc $rc): $(cat "$T/status.out")"

# 6b. adopt: a run of one series continued as a point of another (a 30 s seed going on to 100 s
#     in finding2). Its state and windows are banked under the other series; restored there, the
#     workflow resumes it rather than starting afresh; a point whose parameters differ is refused;
#     states and rdf count a run that two series hold once, and refuse two runs under one name.
printf 'points:\n  - {phi_large: 0.2, phi_small: 0.8, d_small: 0.001, t_end: 0.5, free_flight: step}\n' > "$T/series/toy2b.yaml"
printf 'points:\n  - {phi_large: 0.2, phi_small: 0.8, d_small: 0.001, seed: 7}\n' > "$T/series/toy2c.yaml"
LRA=("${LR[@]}" adopt --runs "$T/f/runs" --store "$T/store" --banks "$T/banks" --series-dir "$T/series" --config "$SRC/workflow/config.yaml" --profile toy --from-series toy2 --points pl0.2_ps0.8)
"${LRA[@]}" --series toy2c > "$T/adopt_bad.out" 2>&1; rc=$?
check "[ $rc -ne 0 ] && grep -q 'differ in --seed (1 against 7)' '$T/adopt_bad.out' && [ ! -e '$T/store/toy2c' ]" \
  "adopt of a point with another seed was not refused (rc $rc): $(cat "$T/adopt_bad.out")"
"${LRA[@]}" --series toy2b > "$T/adopt.out" 2>&1; rc=$?
check "[ $rc -eq 0 ] && [ -s '$T/banks/toy2b/pl0.2_ps0.8.tar.xz' ] && [ \$(grep -c '^pl0.2_ps0.8,' '$T/store/toy2b/windows.csv') -eq 7 ] && ! grep -q '^pl0.55' '$T/store/toy2b/windows.csv'" \
  "adopt into toy2b (rc $rc): $(cat "$T/adopt.out")"
"${LR[@]}" restore --series toy2b --runs "$T/h/runs" --store "$T/store" --banks "$T/banks" > /dev/null 2>&1
SM_EXTRA=$(toy_t_end 0.009) sm "$T/h" runs_toy2b > "$T/h.out" 2>&1; rc=$?
check "[ $rc -eq 0 ] && grep -q 'resuming from .*--fresh-outputs' '$T/h/runs/toy2b/pl0.2_ps0.8/workflow_simulate.log' && ! grep -q 'starting afresh' '$T/h/runs/toy2b/pl0.2_ps0.8/workflow_simulate.log'" \
  "the adopted point did not resume in its new series (rc $rc): $(tail -5 "$T/h/runs/toy2b/pl0.2_ps0.8/workflow_simulate.log" 2>/dev/null || tail -5 "$T/h.out")"
"${LR[@]}" states --series toy2 toy2b --store "$T/store" --banks "$T/banks" --from 0.001 --to 0.007 > "$T/states_ab.out" 2>&1; rc=$?
check "[ $rc -eq 0 ] && /usr/bin/python3 - '$T/store/states_toy2_toy2b_0.001-0.007.csv' '$T/store/toy2/windows.csv' <<'PYEOF'
import csv, statistics, sys
rows = {(r['phi_l'], r['phi_s']): r for r in csv.DictReader(open(sys.argv[1]))}
r = rows[('0.2', '0.8')]
own = statistics.fmean(float(w['psi6']) for w in csv.DictReader(open(sys.argv[2])) if w['point'] == 'pl0.2_ps0.8' and float(w['t1']) <= 0.007 + 1e-12)
assert int(r['seeds']) == 1 and r['series'] == 'toy2 toy2b' and abs(float(r['psi6']) - own) < 1e-12, r
PYEOF" "states counted the adopted run twice (rc $rc): $(tail -3 "$T/states_ab.out")"
mkdir -p "$T/store/toy2d"
awk -F, -v OFS=, 'NR > 1 && $1 == "pl0.2_ps0.8" { $5 = $5 + 0.1 } { print }' "$T/store/toy2b/windows.csv" > "$T/store/toy2d/windows.csv"
"${LR[@]}" states --series toy2 toy2d --store "$T/store" --banks "$T/banks" --from 0.001 --to 0.007 > "$T/states_ad.out" 2>&1; rc=$?
check "[ $rc -eq 1 ] && grep -q 'two runs under one name (their windows differ)' '$T/states_ad.out'" "states pooled two runs under one name (rc $rc): $(tail -2 "$T/states_ad.out")"
# the same name in two series without a window in common: two runs, refused too; a series named
# twice counts once (the point keeps its 6 windows of the span, not 12)
mkdir -p "$T/store/toy2e"
awk -F, -v OFS=, 'NR == 1 || ($1 == "pl0.2_ps0.8" && $2 + 0 >= 0.004) { print }' "$T/store/toy2/windows.csv" > "$T/store/toy2e/windows.csv"
awk -F, -v OFS=, 'NR == 1 || ($1 == "pl0.2_ps0.8" && $2 + 0 < 0.004) { print }' "$T/store/toy2/windows.csv" > "$T/store/toy2e/early.csv"
mkdir -p "$T/store/toy2f" && mv "$T/store/toy2e/early.csv" "$T/store/toy2f/windows.csv"
"${LR[@]}" states --series toy2f toy2e --store "$T/store" --banks "$T/banks" --from 0.001 --to 0.007 > "$T/states_ef.out" 2>&1; rc=$?
check "[ $rc -eq 1 ] && grep -q 'two runs under one name (no window in common)' '$T/states_ef.out'" "states joined two runs under one name without a common window (rc $rc): $(tail -2 "$T/states_ef.out")"
"${LR[@]}" states --series toy2f toy2f --store "$T/store" --banks "$T/banks" --from 0.001 --to 0.006 > "$T/states_ff.out" 2>&1; rc=$?
check "[ $rc -eq 1 ] && grep -q '3 of 5 windows' '$T/states_ff.out'" "a series named twice counted its windows twice (rc $rc): $(tail -2 "$T/states_ff.out")"
cp -r "$T/e/runs/toy2" "$T/e/runs/toy2x"
"${LR[@]}" rdf --series toy2 toy2x --runs "$T/e/runs" --store "$T/st" --from 0.002 --to 0.004 --analyse "$BUILD/examples/structure_analysis/structure_analysis" > "$T/rdf_x.out" 2>&1; rc=$?
check "[ $rc -eq 0 ] && grep -q 'counted once' '$T/rdf_x.out' && [ \$(awk -F, 'NR > 1 { print \$3 }' '$T/st/rdf_toy2_toy2x_0.002-0.004.csv' | sort -u) = 1 ]" \
  "rdf counted one run held by two series twice (rc $rc): $(tail -3 "$T/rdf_x.out")"
sed -i 's/^1$/7/' "$T/e/runs/toy2x/pl0.2_ps0.8/workflow_args.txt"  # the seed: another run under the same name
"${LR[@]}" rdf --series toy2 toy2x --runs "$T/e/runs" --store "$T/st" --from 0.002 --to 0.004 --analyse "$BUILD/examples/structure_analysis/structure_analysis" > "$T/rdf_y.out" 2>&1; rc=$?
check "[ $rc -eq 1 ] && grep -q 'two runs under one name (their options differ)' '$T/rdf_y.out'" "rdf pooled two runs under one name (rc $rc): $(tail -2 "$T/rdf_y.out")"
rm -rf "$T/e/runs/toy2x"

# 7. A series may move a point to the other free-flight path between sessions: a changed
#    free_flight resumes the point from its checkpoint on that path (not restarted), and its
#    config.json records the step of the switch.
other=$(/usr/bin/python3 -c "import json; print('step' if json.load(open('$T/e/runs/toy2/$p/config.json'))['free_flight'] == 'skip' else 'skip')")
SM_EXTRA="profiles={toy: {overrides: {L: 0.02, t_end: 0.007, t_sample: 0.001, sample_every: 1000, checkpoint_every: 2000, free_flight: $other}}}" \
  sm "$T/e" runs_toy2 > "$T/g.out" 2>&1; rc=$?
check "[ $rc -eq 0 ] && grep -q 'resuming from .*--free-flight $other' '$T/e/runs/toy2/$p/workflow_simulate.log' && ! grep -q 'starting afresh' '$T/e/runs/toy2/$p/workflow_simulate.log' && /usr/bin/python3 - '$T/e/runs/toy2/$p' $other <<'PYEOF'
import json, sys
c, s = json.load(open(sys.argv[1] + '/config.json')), json.load(open(sys.argv[1] + '/summary.json'))
assert c['free_flight'] == sys.argv[2] and c['free_flight_switches'] == [[15000, sys.argv[2]]], c
assert s['finished'] and s['free_flight']['mode'] == sys.argv[2], s['free_flight']
PYEOF" "a changed free_flight did not continue the point on the other path (rc $rc): $(tail -3 "$T/e/runs/toy2/$p/workflow_simulate.log")"

finish
