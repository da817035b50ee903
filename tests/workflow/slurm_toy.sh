#!/usr/bin/env bash
# The state-point workflow on a real Slurm: starts a private single-node cluster on this machine
# (munged, slurmctld and slurmd with their own key, ports, state and logs under a temporary
# folder; nothing in /etc is touched), runs the two-point toy sweep through it with both Slurm
# profiles (workflow/profiles/slurm: Snakemake's --slurm executor; workflow/profiles/sbatch:
# --cluster sbatch), checks that every point ran as a Slurm job and that its outputs match a local
# run of the same points byte for byte, then stops the daemons.
# Prints "SKIPPED: reason" and exits 0 only when the daemons cannot be started here.
# Usage: slurm_toy.sh BUILD_DIR SOURCE_DIR
set -u
BUILD=$(cd "$1" && pwd)
SRC=$(cd "$2" && pwd)
T=$(mktemp -d)
chmod 755 "$T"
. "$(dirname "$0")/../checks.sh"
stop_daemons() {
  if [ -n "${SLURM_CONF:-}" ] && [ -s "$T/slurmctld.pid" ]; then scancel --quiet --full --partition toy 2>/dev/null; fi
  local f pid
  for f in "$T/slurmd.pid" "$T/slurmctld.pid" "$T/munge/munged.pid"; do
    [ -s "$f" ] || continue
    pid=$(cat "$f")
    kill "$pid" 2>/dev/null
    for _ in $(seq 1 50); do kill -0 "$pid" 2>/dev/null || break; sleep 0.1; done
  done
}
trap 'stop_daemons; rm -rf "$T"' EXIT
skip() {
  echo "SKIPPED: $*"
  for f in "$T"/log/*.log; do [ -s "$f" ] && { echo "--- $f"; tail -n 15 "$f"; }; done
  exit 0
}
if ! command -v snakemake >/dev/null; then
  echo "FAIL: snakemake is not installed (Debian: apt-get install snakemake)"; echo "0 passed, 1 failed"; exit 1
fi
for c in munged munge unmunge slurmctld slurmd sbatch srun sinfo scontrol scancel; do
  command -v "$c" >/dev/null || skip "$c is not installed (Debian: apt-get install slurm-wlm munge)"
done
[ "$(id -u)" -eq 0 ] || skip "slurmd must run as root to start jobs (run this test as root)"

# ---------------------------------------------------------------- a private single-node Slurm
mkdir -p "$T/munge" "$T/state" "$T/spool" "$T/log"
chmod 700 "$T/munge"
dd if=/dev/urandom of="$T/munge/munge.key" bs=1024 count=1 status=none
chmod 400 "$T/munge/munge.key"
SOCK="$T/munge/munge.sock"
munged --force --key-file="$T/munge/munge.key" --socket="$SOCK" --pid-file="$T/munge/munged.pid" \
  --log-file="$T/log/munged.log" --seed-file="$T/munge/munged.seed" 2>>"$T/log/munged.log" \
  || skip "munged does not start"
munge -n -S "$SOCK" | unmunge -S "$SOCK" >/dev/null 2>&1 || skip "munge credentials do not round-trip"

read -r CTLD_PORT SLURMD_PORT < <(/usr/bin/python3 -c "
import socket
ss = [socket.socket() for _ in range(2)]
for s in ss: s.bind(('127.0.0.1', 0))
print(*[s.getsockname()[1] for s in ss])")
HOST=$(hostname -s)
NODE=$(slurmd -C 2>/dev/null | grep '^NodeName=' | head -n 1)
[ -n "$NODE" ] || NODE="NodeName=$HOST CPUs=$(nproc) RealMemory=1000"
NODE=$(sed 's/ UpTime=.*//' <<<"$NODE")
NODENAME=$(sed 's/^NodeName=\([^ ]*\).*/\1/' <<<"$NODE")
cat > "$T/slurm.conf" <<EOF
ClusterName=granulartoy
SlurmctldHost=$HOST(127.0.0.1)
SlurmctldPort=$CTLD_PORT
SlurmdPort=$SLURMD_PORT
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
AuthInfo=socket=$SOCK
CredType=cred/munge
StateSaveLocation=$T/state
SlurmdSpoolDir=$T/spool
SlurmctldPidFile=$T/slurmctld.pid
SlurmdPidFile=$T/slurmd.pid
SlurmctldLogFile=$T/log/slurmctld.log
SlurmdLogFile=$T/log/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
JobCompType=jobcomp/none
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU
SchedulerType=sched/backfill
MpiDefault=none
ReturnToService=2
MailProg=/bin/true
MinJobAge=600
$NODE NodeAddr=127.0.0.1 State=UNKNOWN
PartitionName=toy Nodes=$NODENAME Default=YES MaxTime=INFINITE State=UP
EOF
export SLURM_CONF="$T/slurm.conf"
export USER="${USER:-$(id -un)}"   # Snakemake's Slurm executor reads $USER
slurmctld -f "$SLURM_CONF" 2>>"$T/log/slurmctld.log" || skip "slurmctld does not start"
slurmd -f "$SLURM_CONF" 2>>"$T/log/slurmd.log" || skip "slurmd does not start"
for _ in $(seq 1 60); do
  [ "$(sinfo -h -o %T 2>/dev/null | head -n 1)" = idle ] && break
  sleep 0.5
done
[ "$(sinfo -h -o %T 2>/dev/null | head -n 1)" = idle ] || skip "the node did not come up idle (sinfo: $(sinfo -h 2>&1 | head -n 1))"
out=$(srun -n1 -t 1 hostname 2>&1) || skip "srun cannot run a job step: $out"
check "[ '$out' = '$(hostname)' ]" "srun ran on '$out', not here"

# ---------------------------------------------------------------- the toy sweep: local and on Slurm
mkdir -p "$T/series"
cp "$SRC/tests/workflow/toy2.yaml" "$T/series/toy2.yaml"
POINTS=(pl0.2_ps0.8 pl0.55_ps0.6)
sm() { # WORKDIR [snakemake options...]; at most 150 s
  local work="$1"; shift
  mkdir -p "$work"
  timeout 150 snakemake -s "$SRC/workflow/Snakefile" -d "$work" all_toy2 "$@" \
    --config profile=toy build_dir="$BUILD" series_dir="$T/series" runs_dir="$work/runs" figures_dir="$work/figs"
}
sm "$T/local" -c2 > "$T/local.out" 2>&1; rc=$?
check "[ $rc -eq 0 ]" "local toy sweep failed (rc $rc): $(tail -n 10 "$T/local.out")"
# Snakemake's own --slurm executor; one status check a second (the executor's default is one in 30 s).
sm "$T/slurm" --profile "$SRC/workflow/profiles/slurm" --max-status-checks-per-second 1 > "$T/slurm.out" 2>&1; rc=$?
check "[ $rc -eq 0 ]" "sweep with --profile workflow/profiles/slurm failed (rc $rc): $(tail -n 20 "$T/slurm.out")"
# Plain sbatch through --cluster, job states from the profile's status.sh.
sm "$T/sbatch" --profile "$SRC/workflow/profiles/sbatch" > "$T/sbatch.out" 2>&1; rc=$?
check "[ $rc -eq 0 ]" "sweep with --profile workflow/profiles/sbatch failed (rc $rc): $(tail -n 20 "$T/sbatch.out")"

for w in slurm sbatch; do
  for p in "${POINTS[@]}"; do
    d="$T/$w/runs/toy2/$p"
    for f in summary.json dump.lammpstrj checkpoint.bin analysis/summary.json analysis/rdf.csv analysis/psi6.csv; do
      check "[ -s '$d/$f' ]" "$w: point $p: missing $f"
    done
    # It ran as a Slurm job, which Slurm reports as completed.
    job=$(sed -n 's/.* in Slurm job \([0-9]*\):.*/\1/p' "$d/workflow_simulate.log" 2>/dev/null | tail -n 1)
    check "[ -n '$job' ] && scontrol show job '$job' 2>/dev/null | grep -q 'JobState=COMPLETED'" \
      "$w: point $p did not run as a completed Slurm job (job '$job')"
    # The same bytes and the same temperatures as the local run.
    check "cmp -s '$T/local/runs/toy2/$p/dump.lammpstrj' '$d/dump.lammpstrj' && cmp -s '$T/local/runs/toy2/$p/series.csv' '$d/series.csv'" \
      "$w: point $p differs from the local run"
    check "/usr/bin/python3 -c \"
import json
a = json.load(open('$T/local/runs/toy2/$p/summary.json'))
b = json.load(open('$d/summary.json'))
assert a['temperature'] == b['temperature'] and a['steps'] == b['steps'], (a['temperature'], b['temperature'])
assert json.load(open('$T/local/runs/toy2/$p/analysis/summary.json'))['psi6'] == json.load(open('$d/analysis/summary.json'))['psi6']
\"" "$w: point $p: summary temperatures or Psi6 differ from the local run"
  done
  for f in rdf.png psi6.png sk_maps.png snapshots.png; do
    check "[ -s '$T/$w/figs/toy2/$f' ]" "$w: missing figure $f"
  done
done

# ---------------------------------------------------------------- a point killed by Slurm resumes
# A longer toy point (0.05 s); once it has written a checkpoint its job is cancelled (SIGTERM, as
# at the end of a wall-time limit); the profile's restart-times resubmits it, and it resumes from
# its checkpoint to the bytes of an uninterrupted run.
cat > "$T/series/toy2.yaml" <<'EOF'
points:
  - {phi_large: 0.2, phi_small: 0.8, d_small: 0.001}
EOF
d="$T/cancel/runs/toy2/pl0.2_ps0.8"
SM_LONG=("profiles={toy: {overrides: {t_end: 0.05, t_sample: 0.01, sample_every: 5000}}}")
mkdir -p "$T/cancel"
timeout 150 snakemake -s "$SRC/workflow/Snakefile" -d "$T/cancel" runs_toy2 --profile "$SRC/workflow/profiles/slurm" \
  --max-status-checks-per-second 1 --config profile=toy build_dir="$BUILD" series_dir="$T/series" \
  runs_dir="$T/cancel/runs" figures_dir="$T/cancel/figs" "${SM_LONG[@]}" > "$T/cancel.out" 2>&1 &
smpid=$!
for _ in $(seq 1 600); do [ -s "$d/checkpoint.bin" ] && break; sleep 0.05; done
job=$(squeue -h -o '%i %j' | awk '/simulate/ {print $1}' | head -n 1)
[ -n "$job" ] && scancel "$job"
wait $smpid; rc=$?
check "[ -n '$job' ] && [ $rc -eq 0 ] && grep -q 'interrupted at step' '$d/workflow_simulate.log' && grep -q 'resuming from' '$d/workflow_simulate.log'" \
  "a point cancelled on Slurm (job '$job') was not resubmitted and resumed (rc $rc): $(tail -n 5 "$T/cancel.out"; cat "$d/workflow_simulate.log")"
"$BUILD/examples/vibrated_mixture/vibrated_mixture" --out "$T/ref" $(cat "$d/workflow_args.txt") 2>/dev/null
check "cmp -s '$T/ref/dump.lammpstrj' '$d/dump.lammpstrj' && cmp -s '$T/ref/series.csv' '$d/series.csv'" \
  "the point resumed on Slurm differs from an uninterrupted run"

check "[ -z \"\$(squeue -h 2>/dev/null)\" ]" "jobs left in the queue: $(squeue -h 2>&1)"

finish
