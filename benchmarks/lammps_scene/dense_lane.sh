#!/usr/bin/env bash
# One lane of the dense-state study (docs/lammps-crosscheck.md, "The crystal's order in both
# codes"): runs the jobs given, one after another on one core, each with banked_state.py from
# the bank data/banks/finding2/STATE.tar.xz, into RUNS/STATE/rK/CODE/ (the layout that
# `granular.study dense RUNS` reads).
#
# Usage (from the repository root, after the README's build):
#   benchmarks/lammps_scene/dense_lane.sh STATE:rK:CODE [STATE:rK:CODE ...]
#   e.g. benchmarks/lammps_scene/dense_lane.sh pl0.55_ps0.7_s2:r0:lammps pl0.55_ps0.7_s2:r0:skip
# Environment: RUNS (default runs/dense), T_RUN (simulated seconds, default 10), DUMP_EVERY
# (steps between frames, default 250000: 0.1 s at dt = 4e-7 s), NICE (default 10), FROM_RUN
# (a run folder holding initial.data and config.json: every job starts from that data file
# instead of a bank, and STATE is only the jobs' folder name; the formation of order from the
# disordered start, docs/lammps-crosscheck.md).
# A job whose folder holds timing.json is finished and skipped; a job that another lane is
# running (it holds RUNS/STATE/rK/CODE.lock) is skipped; a folder without timing.json is the
# remnant of a run that was stopped, and is removed before the job starts again (a run is one
# LAMMPS `run` and cannot be continued). A job that fails stops the lane; its log is kept as
# RUNS/STATE/rK/CODE.failed.log. Two lanes side by side fill two cores.
set -euo pipefail
runs=${RUNS:-runs/dense}
t_run=${T_RUN:-10}
dump_every=${DUMP_EVERY:-250000}
nice_level=${NICE:-10}
[[ $# -gt 0 ]] || { sed -n '2,19p' "$0" >&2; exit 2; }
for job in "$@"; do
  IFS=: read -r state real code <<< "$job"
  if [[ -z "$state" || ! "$real" =~ ^r[0-9]+$ || ! "$code" =~ ^(lammps|step|skip)$ ]]; then
    echo "dense_lane: job '$job' is not STATE:rK:CODE with CODE one of lammps, step, skip" >&2
    exit 2
  fi
  if [[ -n "${FROM_RUN:-}" ]]; then
    for f in initial.data config.json; do
      [[ -f "$FROM_RUN/$f" ]] || { echo "dense_lane: FROM_RUN=$FROM_RUN holds no $f" >&2; exit 2; }
    done
    source=(--from-data "$FROM_RUN/initial.data" --config "$FROM_RUN/config.json")
  else
    bank=data/banks/finding2/$state.tar.xz
    [[ -f "$bank" ]] || { echo "dense_lane: no bank $bank (see data/banks/index.csv)" >&2; exit 2; }
    source=("$bank")
  fi
  dir=$runs/$state/$real/$code
  if [[ -f "$dir/timing.json" ]]; then
    echo "dense_lane: $dir finished; skipped"
    continue
  fi
  mkdir -p "$(dirname "$dir")"
  exec 9> "$dir.lock"  # held by this lane and the run it starts, released when both are gone
  if ! flock -n 9; then
    echo "dense_lane: $dir is running in another lane; skipped"
    exec 9>&-
    continue
  fi
  rm -rf "$dir"
  mkdir -p "$dir"
  echo "dense_lane: $(date -u +%FT%TZ) start $dir"
  if ! nice -n "$nice_level" /usr/bin/python3 benchmarks/lammps_scene/banked_state.py "${source[@]}" --out "$dir" \
      --t-run "$t_run" --realisation "${real#r}" --codes "$code" --dump-every "$dump_every" > "$dir/lane.log" 2>&1; then
    cp "$dir/lane.log" "$dir.failed.log"
    echo "dense_lane: $dir failed; the lane stops; its log: $dir.failed.log" >&2
    tail -5 "$dir.failed.log" >&2
    exit 1
  fi
  exec 9>&-
  echo "dense_lane: $(date -u +%FT%TZ) done $dir: $(tail -1 "$dir/lane.log")"
done
