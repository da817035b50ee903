# Snakemake profile: every state point (and its analysis) a Slurm job, through Snakemake 7.21's
# own Slurm executor (--slurm). From the repository root:
#   snakemake --profile workflow/profiles/slurm all_ratio3
# Each job asks for the rule's threads (--cpus-per-task), resources.runtime (minutes) and
# resources.mem_mb, set in workflow/config.yaml (runtime, mem_mb, analysis_*). Partition: the
# cluster's default one; choose another, or an account, with e.g.
#   snakemake --profile workflow/profiles/slurm --default-resources slurm_partition=long slurm_account=myproj -- all_ratio3
# Slurm's job logs: .snakemake/slurm_logs/rule_<rule>/<jobid>.log; the runs' own logs:
# RUNS_DIR/<series>/<point>/workflow_*.log. Needs a file system shared by the nodes.
slurm: true
jobs: 100                 # at most this many Slurm jobs queued or running at once
latency-wait: 60          # seconds to wait for outputs to appear on a shared file system
rerun-incomplete: true
restart-times: 2          # a point killed by Slurm (wall time, scancel, node loss) is resubmitted
                          # and resumes from its checkpoint (SIGTERM writes one)
printshellcmds: true
