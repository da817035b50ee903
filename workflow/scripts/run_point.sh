#!/usr/bin/env bash
# Run one state point, or resume it from its checkpoint (called by workflow/Snakefile).
# Usage: run_point.sh PROGRAM RUN_DIR THREADS [vibrated_mixture options...]
#
# RUN_DIR is not a Snakemake output (only RUN_DIR/summary.json is), so Snakemake never deletes it:
# a point that was interrupted (Ctrl-C, SIGTERM, scancel, a wall-time limit, a crash) keeps its
# checkpoint.bin and its outputs so far, and the next attempt continues it bit-identically with
# `vibrated_mixture --resume`. The rule is:
#   - RUN_DIR/checkpoint.bin exists and RUN_DIR/workflow_args.txt holds the options asked for now,
#     apart from --t-end and --free-flight: resume, to the t_end asked for now (a longer t_end
#     extends the run; one before the checkpoint is refused), on the free-flight path asked for
#     now (a series may move a long run to the faster path; config.json records the step). A run without its outputs (restored from the bank of
#     granular.study long) resumes with --fresh-outputs. For an interrupted run this continues it; for a run that had finished
#     (Snakemake reruns it, e.g. after an edit of the Snakefile) it only rewrites summary.json
#     from the final checkpoint, in a second: runs are deterministic, so recomputing a finished
#     point with the same options would give the same bytes. Delete RUN_DIR to recompute it
#     (e.g. after a change of the program).
#   - otherwise (no checkpoint yet, or other options: a changed state point or profile): start
#     afresh in RUN_DIR with --overwrite.
# The thread count is not part of the comparison: results are bit-identical for any count.
set -euo pipefail
prog="$1" dir="$2" threads="$3"
shift 3
stamp="$dir/workflow_args.txt"
want="$(printf '%s\n' "$@")"
# the options without --t-end and --free-flight: a run that matches them but stopped short of (or
# at) another t_end is extended, not restarted (vibrated_mixture --resume DIR --t-end T
# [--free-flight MODE])
without_resumable() { awk 'skip { skip = 0; next } $0 == "--t-end" || $0 == "--free-flight" { skip = 1; next } { print }'; }
resumable=()
for ((i = 1; i < $#; i++)); do
  j=$((i + 1))
  [[ "${!i}" == "--t-end" || "${!i}" == "--free-flight" ]] && resumable+=("${!i}" "${!j}")
done
echo "run_point: $(date -u +%FT%TZ) on $(hostname)${SLURM_JOB_ID:+ in Slurm job $SLURM_JOB_ID}: $dir"
if [[ -s "$dir/checkpoint.bin" && -f "$stamp" && "$(without_resumable < "$stamp")" == "$(printf '%s\n' "$want" | without_resumable)" ]]; then
  # a run restored from its bank (granular.study long restore) has no outputs: they start afresh
  fresh=(); [[ -e "$dir/series.csv" ]] || fresh=(--fresh-outputs)
  echo "run_point: resuming from $dir/checkpoint.bin ${resumable[*]} ${fresh[*]}"
  "$prog" --resume "$dir" --threads "$threads" "${resumable[@]}" "${fresh[@]}"
  printf '%s\n' "$@" > "$stamp"
else
  if [[ -e "$dir/checkpoint.bin" ]]; then
    echo "run_point: $dir holds a run with other options; starting afresh"
  fi
  mkdir -p "$dir"
  printf '%s\n' "$@" > "$stamp"
  "$prog" --out "$dir" --overwrite --threads "$threads" "$@"
fi
echo "run_point: $(date -u +%FT%TZ) finished: $dir"
