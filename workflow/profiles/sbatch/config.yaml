# Snakemake profile for any Slurm through plain sbatch (--cluster), for clusters where the
# --slurm executor does not fit (site wrappers, no srun in jobs). From the repository root:
#   snakemake --profile workflow/profiles/sbatch all_ratio3
# Add site options (partition, account, qos) to the sbatch line below. Job states come from
# status.sh (sacct, or scontrol where accounting is off); scancel cancels on Ctrl-C.
cluster: "mkdir -p .snakemake/sbatch_logs && sbatch --parsable --job-name=granular-{rule} --cpus-per-task={threads} --mem={resources.mem_mb} --time={resources.runtime} --output=.snakemake/sbatch_logs/%j.log"
cluster-status: status.sh
cluster-cancel: scancel
jobs: 100
latency-wait: 60
rerun-incomplete: true
restart-times: 2          # a point killed by Slurm (wall time, scancel, node loss) is resubmitted
                          # and resumes from its checkpoint (SIGTERM writes one)
printshellcmds: true
