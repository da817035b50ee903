#!/usr/bin/env bash
# Command-line tests of vibrated_mixture: outputs, refusals, determinism, resume identity,
# sentinels, data-file round trip, config files. Usage: vibrated_mixture.sh BUILD_DIR SOURCE_DIR
set -u
V="$1/examples/vibrated_mixture/vibrated_mixture"
T=$(mktemp -d)
trap 'rm -rf "$T"' EXIT
. "$(dirname "$0")/../checks.sh"
PY=/usr/bin/python3
SHORT=(--t-end 0.006 --t-sample 0.002 --sample-every 1000 --checkpoint-every 3000)

# 1. A short run writes every output, and they parse.
"$V" --out "$T/a" "${SHORT[@]}" 2>"$T/a.err"; rc=$?
check "[ $rc -eq 0 ]" "short run exit code $rc: $(cat "$T/a.err")"
for f in summary.json config.json series.csv dump.lammpstrj initial.data snapshot_start.png snapshot_end.png checkpoint.bin; do
  check "[ -s '$T/a/$f' ]" "missing output $f"
done
check "$PY - '$T/a' <<'PYEOF'
import json, sys, csv
d = sys.argv[1]
s = json.load(open(d + '/summary.json'))
assert s['particles'] == {'large': 18, 'small': 796}, s['particles']
assert s['convention'] == 'lammps-2021' and s['steps'] == 20000 and s['finished']
for sp in ('large', 'small'):
    for k in ('horizontal', 'vertical'):
        assert s['temperature'][sp][k] > 0
rows = list(csv.DictReader(open(d + '/series.csv')))
assert len(rows) == 20 and float(rows[-1]['time']) > 0.0059
# dump: frames of 814 atoms with the LAMMPS header
lines = open(d + '/dump.lammpstrj').read().split('\n')
heads = [i for i, l in enumerate(lines) if l.startswith('ITEM: ATOMS')]
assert len(heads) == s['frames'], (len(heads), s['frames'])
assert lines[heads[0]] == 'ITEM: ATOMS id type radius x y z vx vy vz'
n = int(lines[heads[0] - 5])
assert n == 814 and all(len(lines[heads[0] + 1 + k].split()) == 9 for k in range(n))
assert open(d + '/snapshot_end.png', 'rb').read(8) == b'\x89PNG\r\n\x1a\n'
PYEOF" "outputs do not parse as expected"

# 2. Same inputs and seed: identical outputs. Another seed: different.
"$V" --out "$T/b" "${SHORT[@]}" 2>/dev/null
check "cmp -s '$T/a/dump.lammpstrj' '$T/b/dump.lammpstrj' && cmp -s '$T/a/series.csv' '$T/b/series.csv'" "not deterministic"
# The checkpoint too, byte for byte but its last 40 bytes: the run's wall-clock seconds, the two
# outputs' lengths and the file's checksum (the skip engine's pending events once carried
# padding bytes that differed from process to process).
ck=$(( $(stat -c%s "$T/a/checkpoint.bin") - 40 ))
check "cmp -s -n $ck '$T/a/checkpoint.bin' '$T/b/checkpoint.bin'" "checkpoint.bin differs between two identical runs"
"$V" --out "$T/c" "${SHORT[@]}" --seed 7 2>/dev/null
check "! cmp -s '$T/a/initial.data' '$T/c/initial.data'" "--seed has no effect"

# 3. An existing run is not overwritten.
"$V" --out "$T/a" "${SHORT[@]}" 2>"$T/ow.err"; rc=$?
check "[ $rc -eq 2 ] && grep -q 'already holds a run' '$T/ow.err'" "existing run silently overwritten (rc $rc)"

# 4. Pause and resume: bit-identical to the uninterrupted run.
"$V" --out "$T/r" "${SHORT[@]}" --stop-after-steps 11111 2>/dev/null
check "[ ! -e '$T/r/summary.json' ] && [ -s '$T/r/summary.partial.json' ]" "a paused run looks finished"
"$V" --resume "$T/r" 2>/dev/null
check "cmp -s '$T/a/dump.lammpstrj' '$T/r/dump.lammpstrj' && cmp -s '$T/a/series.csv' '$T/r/series.csv'" "resumed run differs"
same_physics() { # two summary.json files agree except for timings and the output folder
  $PY - "$1" "$2" <<'PYEOF'
import json, sys
def strip(p):
    s = json.load(open(p))
    for k in ('wall_seconds', 'ns_per_particle_step', 'performance'):
        s.pop(k, None)
    s['parameters'].pop('out', None)
    return s
sys.exit(0 if strip(sys.argv[1]) == strip(sys.argv[2]) else 1)
PYEOF
}
check "same_physics '$T/a/summary.json' '$T/r/summary.json'" "resumed summary differs"

# 5. SIGINT writes a checkpoint; resuming completes the identical run.
#    The signal comes once the run has written a few samples (not after a fixed sleep: the
#    default skip path runs this scene several times faster than the step path).
"$V" --out "$T/s" --t-end 0.3 --t-sample 0.002 --sample-every 1000 --checkpoint-every 100000000 2>/dev/null &
pid=$!
for _ in $(seq 400); do [ -f "$T/s/series.csv" ] && [ "$(wc -l < "$T/s/series.csv")" -gt 5 ] && break; sleep 0.02; done
kill -INT $pid; wait $pid; rc=$?
check "[ $rc -eq 130 ] && [ -s '$T/s/checkpoint.bin' ]" "SIGINT did not checkpoint (rc $rc)"
"$V" --out "$T/s2" --t-end 0.3 --t-sample 0.002 --sample-every 1000 --checkpoint-every 100000000 2>/dev/null
"$V" --resume "$T/s" 2>/dev/null
check "cmp -s '$T/s/dump.lammpstrj' '$T/s2/dump.lammpstrj'" "resume after SIGINT differs"

# 6. Refusals: exit 2, a message naming the value, and no output left looking valid.
refuse() { # name, expected message regex, args...
  local name="$1" re="$2"; shift 2
  "$V" --out "$T/x_$name" "${SHORT[@]}" "$@" 2>"$T/x.err"; local rc=$?
  check "[ $rc -eq 2 ] && grep -qE '$re' '$T/x.err' && [ ! -e '$T/x_$name/summary.json' ] && [ ! -e '$T/x_$name/config.json' ]" \
    "refusal $name: rc $rc, message: $(cat "$T/x.err")"
}
refuse low_H 'H = 0.0029.*larger than the largest diameter' --H 0.0029
refuse neg_size 'd-large = -0.003 must be > 0' --d-large -0.003
refuse neg_time 'dt = -1e-07 must be > 0' --dt -1e-7
refuse rcp 'above random close packing' --phi-small 6
refuse big_dt 'dt = 5e-06 s is above the stability bound' --dt 5e-6
refuse convention "convention .lammps. is not" --convention lammps
refuse missing_file "cannot open LAMMPS data file" --init-from "$T/none.data"
refuse neg_kick 'init-speed = -0.1 outside \[0, 10\) m/s' --init-speed -0.1
refuse kick_with_data 'init-speed = 0.1 with --init-from' --init-speed 0.1 --init-from "$T/a/initial.data"
head -n 100 "$T/a/initial.data" > "$T/trunc.data"
refuse truncated_file "header says 814 atoms" --init-from "$T/trunc.data"
"$V" --out "$T/w" "${SHORT[@]}" --phi-small 0.5 2>"$T/w.err"
check "grep -q 'warning: phi_l + phi_s = 0.7 < 1' '$T/w.err'" "no warning outside the paper's regime"

# 7. Sentinel: a deliberately broken time step stops the run with step and particle.
"$V" --out "$T/f" --t-end 0.01 --t-sample 0 --dt 4e-6 --unsafe-dt 2>"$T/f.err"; rc=$?
check "[ $rc -eq 3 ] && grep -qE 'stopped: .* at step [0-9]+, particle [0-9]+' '$T/f.err' && [ -s '$T/f/fault.json' ] && [ -s '$T/f/checkpoint.bin' ] && grep -q last_good_step '$T/f/fault.json' && [ ! -e '$T/f/summary.json' ]" \
  "sentinel did not stop the broken run (rc $rc): $(tail -2 "$T/f.err")"

# 8. Start from a LAMMPS data file: the same state and the same trajectory.
"$V" --out "$T/d" "${SHORT[@]}" --init-from "$T/a/initial.data" 2>/dev/null
check "cmp -s '$T/a/initial.data' '$T/d/initial.data' && cmp -s '$T/a/dump.lammpstrj' '$T/d/dump.lammpstrj'" "data-file start differs"

# 8b. --init-speed: the same positions as the start at rest, velocities of the asked spread, no net momentum.
"$V" --out "$T/k" "${SHORT[@]}" --init-speed 0.05 2>/dev/null
check "$PY - '$T/a/initial.data' '$T/k/initial.data' <<'PYEOF'
import sys, statistics
def sections(p):
    lines = open(p).read().split('\n')
    def block(name):
        i = lines.index(name) + 2
        rows = []
        while i < len(lines) and lines[i].strip():
            rows.append([float(w) for w in lines[i].split()]); i += 1
        return rows
    return block('Atoms # sphere'), block('Velocities')
(a_atoms, a_vel), (k_atoms, k_vel) = sections(sys.argv[1]), sections(sys.argv[2])
assert a_atoms == k_atoms, 'positions changed'
assert all(v[1:4] == [0, 0, 0] for v in a_vel)
raw = open(sys.argv[1]).read().split('Velocities')[1]
assert '-0 ' not in raw and '-0\n' not in raw, 'a start at rest holds -0'
mass = {a[0]: a[3] * a[2] ** 3 for a in k_atoms}  # density d^3, proportional to the mass
for c in (1, 2, 3):
    comp = [v[c] for v in k_vel]
    p = sum(mass[v[0]] * v[c] for v in k_vel) / sum(mass[v[0]] * abs(v[c]) for v in k_vel)
    assert abs(p) < 1e-9, 'net momentum'
    assert 0.045 < statistics.pstdev(comp) < 0.055, statistics.pstdev(comp)
PYEOF" "--init-speed start wrong"

# 9. A config file sets options (CLI11, INI/TOML).
printf 'phi-small = 0.9\nseed = 3\nt-end = 0.003\nt-sample = 0.001\nsample-every = 1000\n' > "$T/run.ini"
"$V" --config "$T/run.ini" --out "$T/cfg" 2>/dev/null
check "$PY -c \"import json; s=json.load(open('$T/cfg/summary.json')); assert s['parameters']['phi_small']==0.9 and s['parameters']['seed']==3 and s['particles']['small']==716\"" "config file ignored"

# 10. --dt auto chooses and records a step; a malformed --dt is refused.
"$V" --out "$T/auto" --dt auto --t-end 0.003 --t-sample 0.001 --sample-every 1000 2>"$T/auto.err"
check "grep -q -- '--dt auto: dt = ' '$T/auto.err' && $PY -c \"import json; p=json.load(open('$T/auto/summary.json'))['parameters']; assert p['dt_auto'] and 1e-7 < p['dt'] < 1e-6 and 'steps' in p['dt_reason']\"" "--dt auto"
refuse bad_dt "dt .1e-7x. is neither a number nor .auto." --dt 1e-7x

# 10b. --sample-phases spread moves the sample and dump intervals to m + 0.618 drive periods (or
# 1 / (m + 0.618) below a period), records the intervals used, samples at them, and keeps them on
# resume; a value other than given|spread is refused by name.
"$V" --out "$T/ph" --t-end 0.012 --t-sample 0.002 --sample-every 5000 --dump-every 30000 --checkpoint-every 3000 --sample-phases spread 2>"$T/ph.err"; rc=$?
check "[ $rc -eq 0 ] && grep -q -- '--sample-phases spread: sample-every 5000 -> ' '$T/ph.err' && $PY - '$T/ph' <<'PYEOF'
import csv, json, math, sys
c = json.load(open(sys.argv[1] + '/config.json'))
period = 2 * math.pi / c['omega']
g = (math.sqrt(5) - 1) / 2
p = 5000 * c['dt'] / period                            # 0.21 periods: 1 / (4 + g)
assert p < 1 and c['sample_every'] == round(period / (math.floor(1 / p) + g) / c['dt']), c['sample_every']
q = 30000 * c['dt'] / period                           # 1.27 periods: 1 + g
assert c['dump_every'] == round((math.floor(q) + g) * period / c['dt']), c['dump_every']
assert c['sample_phases'] == 'spread'
t = [float(r['time']) for r in csv.DictReader(open(sys.argv[1] + '/series.csv'))]
assert len(t) >= 3 and all(abs(b - a - c['sample_every'] * c['dt']) < 1e-9 for a, b in zip(t, t[1:])), t
steps = [int(l) for l, prev in zip(open(sys.argv[1] + '/dump.lammpstrj'), [''] + list(open(sys.argv[1] + '/dump.lammpstrj'))) if prev.startswith('ITEM: TIMESTEP')]
assert steps and all(s % c['dump_every'] == 0 for s in steps), steps
PYEOF" "--sample-phases spread (rc $rc): $(cat "$T/ph.err")"
"$V" --out "$T/ph2" --t-end 0.006 --t-sample 0.002 --sample-every 5000 --dump-every 30000 --checkpoint-every 3000 --sample-phases spread 2>/dev/null
"$V" --resume "$T/ph2" --t-end 0.012 2>/dev/null
check "cmp -s '$T/ph/series.csv' '$T/ph2/series.csv' && cmp -s '$T/ph/dump.lammpstrj' '$T/ph2/dump.lammpstrj'" "a resumed --sample-phases spread run differs"
refuse bad_phases "sample-phases .even. is not given.spread" --sample-phases even
"$V" --out "$T/x_spread0" --t-end 0.006 --t-sample 0.002 --sample-every 0 --sample-phases spread 2>"$T/x.err"; rc=$?
check "[ $rc -eq 2 ] && grep -q 'sample-every and checkpoint-every must be >= 1' '$T/x.err' && [ ! -e '$T/x_spread0/config.json' ]" \
  "--sample-every 0 with spread: rc $rc, message: $(cat "$T/x.err")"
"$V" --resume "$T/ph2" --t-end 0.018 --sample-phases given 2>"$T/phr.err"; rc=$?
check "[ $rc -eq 2 ] && grep -q -- '--sample-phases cannot change on resume' '$T/phr.err' && cmp -s '$T/ph/series.csv' '$T/ph2/series.csv'" \
  "--sample-phases changed on resume not refused (rc $rc): $(cat "$T/phr.err")"

# 11. --resume DIR --t-end T extends a finished run: bit-identical to the run made that long in one go.
"$V" --out "$T/long" --t-end 0.012 --t-sample 0.002 --sample-every 1000 --checkpoint-every 3000 2>/dev/null
cp -r "$T/a" "$T/ext"
"$V" --resume "$T/ext" --t-end 0.012 2>"$T/ext.err"; rc=$?
check "[ $rc -eq 0 ] && cmp -s '$T/long/dump.lammpstrj' '$T/ext/dump.lammpstrj' && cmp -s '$T/long/series.csv' '$T/ext/series.csv'" \
  "extended run differs from the long run (rc $rc): $(tail -1 "$T/ext.err")"
check "same_physics '$T/long/summary.json' '$T/ext/summary.json'" "extended summary differs from the long run's"
check "$PY -c \"import json; assert json.load(open('$T/ext/config.json'))['t_end'] == 0.012\"" "config.json does not record the new t_end"

# 12. On resume, options that would disagree with the run are refused by name; so is a t_end before the checkpoint.
"$V" --resume "$T/ext" --seed 3 --L 0.03 --t-end 0.02 2>"$T/fixed.err"; rc=$?
check "[ $rc -eq 2 ] && grep -q -- '--L, --seed cannot change on resume' '$T/fixed.err'" "changed options on resume not refused (rc $rc): $(cat "$T/fixed.err")"
"$V" --resume "$T/ext" --t-end 0.003 2>"$T/early.err"; rc=$?
check "[ $rc -eq 2 ] && grep -q 'is before the checkpoint' '$T/early.err'" "a t_end before the checkpoint not refused (rc $rc)"
check "cmp -s '$T/long/dump.lammpstrj' '$T/ext/dump.lammpstrj'" "a refused resume touched the outputs"

# 13. --threads 2 first probes one and two threads on copies of the run and keeps the faster
#     (a team only if clearly faster); the run itself is the same whichever it keeps.
"$V" --out "$T/th" "${SHORT[@]}" --free-flight step --threads 2 --thread-probe-steps 300 2>"$T/th.err"; rc=$?
check "[ $rc -eq 0 ] && grep -qE '2 threads: [0-9.e+]+ ns per particle-step against [0-9.e+]+ on one thread .* running on [12] thread' '$T/th.err'" \
  "no thread probe report (rc $rc): $(head -3 "$T/th.err")"
"$V" --out "$T/a1" "${SHORT[@]}" --free-flight step 2>/dev/null
check "cmp -s '$T/a1/dump.lammpstrj' '$T/th/dump.lammpstrj' && cmp -s '$T/a1/series.csv' '$T/th/series.csv'" "the probe changed the run"
check "$PY -c \"import json; s=json.load(open('$T/th/summary.json')); assert s['threads_requested'] == 2 and s['threads'] in (1, 2)\"" "summary does not record the thread choice"

# 14. --free-flight skip with --audit: no sleeper ever touched anything; most sphere-steps slept;
#     a paused and resumed skip run is bit-identical to an uninterrupted one; bad modes refused.
"$V" --out "$T/ff" "${SHORT[@]}" --free-flight skip --audit 2>"$T/ff.err"; rc=$?
check "[ $rc -eq 0 ] && $PY -c \"import json; f=json.load(open('$T/ff/summary.json'))['free_flight']; assert f['mode'] == 'skip' and f['audit']['checked_steps'] == 20000 and f['audit']['missed'] == 0 and f['audit']['late'] == 0 and f['awake_fraction'] < 0.5, f\"" \
  "skip run with audit (rc $rc): $(tail -2 "$T/ff.err")"
"$V" --out "$T/ffp" "${SHORT[@]}" --free-flight skip --stop-after-steps 7777 2>/dev/null
"$V" --resume "$T/ffp" 2>/dev/null
"$V" --out "$T/ffu" "${SHORT[@]}" --free-flight skip 2>/dev/null
check "cmp -s '$T/ffu/dump.lammpstrj' '$T/ffp/dump.lammpstrj' && cmp -s '$T/ffu/series.csv' '$T/ffp/series.csv'" "resumed skip run differs"
refuse bad_free_flight "free-flight .jump. is not step.skip" --free-flight jump

# 15. A run moved elsewhere with checkpoint.bin and config.json alone: --resume refuses it by
#     naming the missing output and the flag; --resume --fresh-outputs with a t_end before the
#     checkpoint is refused before anything is written; --resume --fresh-outputs continues it, and
#     its series.csv and dump are exactly the uninterrupted run's rows and frames after the
#     checkpoint, its summary the same physics; outputs that exist are never replaced; a plain
#     resume of the continued run goes on as the run made that long in one go; an output shorter
#     than its checkpoint records is refused, not padded.
"$V" --out "$T/mvsrc" "${SHORT[@]}" --stop-after-steps 9000 2>/dev/null
mkdir "$T/mv" && cp "$T/mvsrc/config.json" "$T/mvsrc/checkpoint.bin" "$T/mv/"
"$V" --resume "$T/mv" 2>"$T/mv.err"; rc=$?
check "[ $rc -eq 2 ] && grep -q 'series.csv is missing.*--fresh-outputs' '$T/mv.err'" "resume without outputs not refused by name (rc $rc): $(cat "$T/mv.err")"
"$V" --resume "$T/mv" --fresh-outputs --t-end 0.0025 2>"$T/mv.err"; rc=$?
check "[ $rc -eq 2 ] && grep -q 'is before the checkpoint' '$T/mv.err' && [ ! -e '$T/mv/series.csv' ] && [ ! -e '$T/mv/dump.lammpstrj' ]" \
  "a refused --fresh-outputs resume wrote outputs (rc $rc): $(cat "$T/mv.err"; ls "$T/mv")"
"$V" --resume "$T/mv" --fresh-outputs 2>"$T/mv.err"; rc=$?
check "[ $rc -eq 0 ] && $PY - '$T/a' '$T/mv' <<'PYEOF'
import json, re, sys
a, m = sys.argv[1], sys.argv[2]
def frames(path):
    return {int(step): time + rest for time, step, rest in re.findall(r'ITEM: TIME\n([^\n]*\n)ITEM: TIMESTEP\n(\d+)\n(.*?)(?=ITEM: TIME\n|\Z)', open(path).read(), re.S)}
fa, fm = frames(a + '/dump.lammpstrj'), frames(m + '/dump.lammpstrj')
assert fm and min(fm) == 10000 and fm == {k: v for k, v in fa.items() if k > 9000}, (sorted(fa), sorted(fm))
ra, rm = open(a + '/series.csv').read().splitlines(), open(m + '/series.csv').read().splitlines()
assert len(rm) > 1 and rm[0] == ra[0] and rm[1:] == [r for r in ra[1:] if float(r.split(',')[0]) > 9000 * 3e-7 + 1e-12], (len(ra), len(rm))
sa, sm = json.load(open(a + '/summary.json')), json.load(open(m + '/summary.json'))
assert sm['files']['outputs_from']['step'] == 9000 and sm['parameters']['outputs_from_step'] == 9000
assert sm['files']['initial_data'] is None and sm['files']['snapshot_start'] is None and sm['files']['snapshot_end'] == 'snapshot_end.png', sm['files']
assert sa['files']['initial_data'] == 'initial.data' and sa['files']['snapshot_start'] == 'snapshot_start.png', sa['files']
for s in (sa, sm):
    for k in ('wall_seconds', 'ns_per_particle_step', 'performance', 'files'):
        s.pop(k)
    for k in ('out', 'outputs_from_step'):
        s['parameters'].pop(k)
assert sa == sm
PYEOF" "continued run differs from the tail of the uninterrupted run (rc $rc): $(tail -1 "$T/mv.err")"
cp "$T/mv/series.csv" "$T/mv.series"
"$V" --resume "$T/mv" --fresh-outputs --t-end 0.009 2>"$T/mv2.err"; rc=$?
check "[ $rc -eq 2 ] && grep -q 'series.csv exists and is not empty' '$T/mv2.err' && cmp -s '$T/mv/series.csv' '$T/mv.series'" \
  "--fresh-outputs replaced existing outputs (rc $rc): $(cat "$T/mv2.err")"
"$V" --resume "$T/mv" --t-end 0.009 2>"$T/mv3.err"; rc=$?
check "[ $rc -eq 0 ] && $PY - '$T/long' '$T/mv' <<'PYEOF'
import re, sys
def frames(path):
    return {int(step): time + rest for time, step, rest in re.findall(r'ITEM: TIME\n([^\n]*\n)ITEM: TIMESTEP\n(\d+)\n(.*?)(?=ITEM: TIME\n|\Z)', open(path).read(), re.S)}
fl, fm = frames(sys.argv[1] + '/dump.lammpstrj'), frames(sys.argv[2] + '/dump.lammpstrj')
assert fm == {k: v for k, v in fl.items() if 9000 < k <= 30000}, (sorted(fl), sorted(fm))
PYEOF" "a plain resume of a continued run differs from the long run (rc $rc): $(tail -1 "$T/mv3.err")"
cp -r "$T/a" "$T/trunc" && truncate -s 100 "$T/trunc/series.csv"
"$V" --resume "$T/trunc" --t-end 0.008 2>"$T/trunc.err"; rc=$?
check "[ $rc -eq 2 ] && grep -q 'fewer than the' '$T/trunc.err' && [ \$(stat -c %s '$T/trunc/series.csv') -eq 100 ]" \
  "an output shorter than its checkpoint records was not refused (rc $rc): $(cat "$T/trunc.err")"
refuse fresh_without_resume "fresh-outputs continues a run: it needs --resume" --fresh-outputs

# 16. --spatial-order K renumbers the spheres in cell order: the outputs still list the spheres
#     by id (the initial data file is the unrenumbered run's, the dump rows are ids 1..N in order,
#     each sphere within 1e-9 m of the same sphere in the unrenumbered run at steps 1000 and
#     2000, before rounding differences grow), a paused and resumed renumbered run is bit-identical, and bad values are refused.
EARLY=(--t-end 0.003 --t-sample 0.0003 --sample-every 1000 --checkpoint-every 3000)
"$V" --out "$T/so0" "${EARLY[@]}" --free-flight step --spatial-order 0 2>/dev/null
"$V" --out "$T/so" "${EARLY[@]}" --free-flight step --spatial-order 1 2>"$T/so.err"; rc=$?
check "[ $rc -eq 0 ] && cmp -s '$T/so0/initial.data' '$T/so/initial.data'" "renumbered run: rc $rc or initial.data differs: $(tail -1 "$T/so.err")"
check "$PY - '$T/so0' '$T/so' <<'PYEOF'
import json, re, sys
def frames(path):
    out = []
    for f in re.split(r'(?:ITEM: TIME\n[^\n]*\n)?ITEM: TIMESTEP', open(path).read())[1:]:
        rows = f.split('ITEM: ATOMS id type radius x y z vx vy vz')[1].split(chr(10))[1:-1]
        out.append([list(map(float, r.split())) for r in rows])
    return out
fa, fs = frames(sys.argv[1] + '/dump.lammpstrj'), frames(sys.argv[2] + '/dump.lammpstrj')
assert len(fa) == len(fs) and len(fa) > 0
for a, s in zip(fa[:2], fs[:2]):
    assert [r[0] for r in s] == list(range(1, len(s) + 1))
    assert [r[1:3] for r in s] == [r[1:3] for r in a]
    assert max(abs(p - q) for ra, rs in zip(a, s) for p, q in zip(ra[3:6], rs[3:6])) < 1e-9
assert json.load(open(sys.argv[2] + '/summary.json'))['renumberings'] > 1
PYEOF" "renumbered dump does not list the same spheres by id"
"$V" --out "$T/sop" "${EARLY[@]}" --free-flight step --spatial-order 1 --stop-after-steps 4444 2>/dev/null
"$V" --resume "$T/sop" 2>/dev/null
check "cmp -s '$T/so/dump.lammpstrj' '$T/sop/dump.lammpstrj' && cmp -s '$T/so/series.csv' '$T/sop/series.csv'" "resumed renumbered run differs"
refuse neg_order 'spatial-order = -2 must be >= 0' --spatial-order -2
check "$PY -c \"import json; assert json.load(open('$T/th/config.json'))['spatial_order'] == 10 and json.load(open('$T/th/summary.json'))['renumberings'] > 1 and json.load(open('$T/a/config.json'))['spatial_order'] == 0 and json.load(open('$T/a/config.json'))['free_flight'] == 'skip'\"" \
  "the default is not skip (spatial order 0), or the step path's default spatial order is not 10"
# a run recorded before --spatial-order existed (no key in config.json) resumes unrenumbered
"$V" --out "$T/old" "${EARLY[@]}" --free-flight step --spatial-order 0 --stop-after-steps 4444 2>/dev/null
$PY -c "import json; p='$T/old/config.json'; c=json.load(open(p)); del c['spatial_order']; json.dump(c, open(p, 'w'))"
"$V" --resume "$T/old" 2>"$T/old.err"; rc=$?
check "[ $rc -eq 0 ] && cmp -s '$T/so0/dump.lammpstrj' '$T/old/dump.lammpstrj'" "a config.json without spatial_order did not resume as unrenumbered (rc $rc): $(tail -1 "$T/old.err")"
refuse order_skip 'spatial-order = 2 needs --free-flight step' --spatial-order 2 --free-flight skip
refuse order_default 'spatial-order = 2 needs --free-flight step' --spatial-order 2

# 17. --free-flight may change on resume (the same physics on both paths): a renumbered step run
#     paused at step 4444 and resumed with skip, and a skip run resumed with step, keep their
#     frames before the switch byte for byte and stay within 1e-9 m of the path they left at
#     the next two frames (556 and 1556 steps on); config.json and summary.json record the step
#     of the switch, and the skip part keeps the ids of the renumbered run.
"$V" --out "$T/ste" "${EARLY[@]}" --free-flight step 2>/dev/null
"$V" --out "$T/sw1" "${EARLY[@]}" --free-flight step --stop-after-steps 4444 2>/dev/null
"$V" --resume "$T/sw1" --free-flight skip 2>"$T/sw1.err"; rc=$?
"$V" --out "$T/ffe" "${EARLY[@]}" --free-flight skip 2>/dev/null
"$V" --out "$T/sw2" "${EARLY[@]}" --free-flight skip --stop-after-steps 4444 2>/dev/null
"$V" --resume "$T/sw2" --free-flight step 2>"$T/sw2.err"; rc2=$?
check "[ $rc -eq 0 ] && [ $rc2 -eq 0 ] && grep -q 'free-flight skip from step 4444 on' '$T/sw1.err'" "switched runs: rc $rc/$rc2: $(tail -1 "$T/sw1.err") $(tail -1 "$T/sw2.err")"
check "$PY - '$T/ste' '$T/sw1' '$T/ffe' '$T/sw2' <<'PYEOF'
import json, re, sys
def frames(path):
    out = []
    for f in re.split(r'(?:ITEM: TIME\n[^\n]*\n)?ITEM: TIMESTEP', open(path).read())[1:]:
        rows = f.split('ITEM: ATOMS id type radius x y z vx vy vz')[1].split(chr(10))[1:-1]
        out.append((int(f.split()[0]), [list(map(float, r.split())) for r in rows]))
    return out
def compare(left, switched, mode, renumbered):
    fa, fb = frames(left + '/dump.lammpstrj'), frames(switched + '/dump.lammpstrj')
    assert [s for s, _ in fa] == [s for s, _ in fb] and len(fa) == 10, (len(fa), len(fb))
    for (s, a), (_, b) in zip(fa, fb):
        assert [r[0] for r in b] == list(range(1, len(b) + 1))
        if s < 4444:
            assert a == b, s
        elif s < 6500:
            L = json.load(open(left + '/config.json'))['L'] # x and y by minimum image (a sleeper may sit outside the box)
            d = max(min(abs(p - q), abs(abs(p - q) - (L if k < 2 else 0))) for ra, rb in zip(a, b) for k, (p, q) in enumerate(zip(ra[3:6], rb[3:6])))
            assert 0 <= d < 1e-9, (s, d)
    c, f = json.load(open(switched + '/config.json')), json.load(open(switched + '/summary.json'))['free_flight']
    assert c['free_flight'] == mode and c['free_flight_switches'] == [[4444, mode]], c
    assert f['mode'] == mode and f['switches'] == [{'step': 4444, 'mode': mode}], f
    assert (f['awake_fraction'] < 0.9) == (mode == 'skip'), f
    assert (json.load(open(switched + '/summary.json'))['renumberings'] > 0) == renumbered
    if mode == 'skip':
        assert c['spatial_order'] == 0
compare(sys.argv[1], sys.argv[2], 'skip', True)
compare(sys.argv[3], sys.argv[4], 'step', False)
PYEOF" "a run that changed path on resume does not follow the path it left"

finish
