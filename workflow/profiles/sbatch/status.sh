#!/usr/bin/env bash
# Snakemake --cluster-status script: the state of Slurm job $1 as running | success | failed.
# Reads sacct; where accounting is disabled, scontrol (which knows a job for MinJobAge after it
# ended). A job that neither knows any more has ended: 'success' lets Snakemake check its outputs.
jobid="${1%%;*}"   # sbatch --parsable prints "jobid" or "jobid;cluster"
state=$(sacct -j "$jobid" -X -n -P -o State 2>/dev/null | head -n 1 | awk '{print $1}')
if [[ -z "$state" ]]; then
  state=$(scontrol show job "$jobid" 2>/dev/null | sed -n 's/.*JobState=\([A-Z_]*\).*/\1/p' | head -n 1)
fi
case "$state" in
  COMPLETED|"") echo success ;;
  PENDING|CONFIGURING|RUNNING|COMPLETING|SUSPENDED|REQUEUED|REQUEUE_HOLD|REQUEUE_FED|RESIZING|SIGNALING|STAGE_OUT|STOPPED|RESV_DEL_HOLD) echo running ;;
  *) echo failed ;;
esac
