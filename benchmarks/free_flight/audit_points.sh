#!/usr/bin/env bash
# 10^6 audited steps of --free-flight skip at each ratio-3 point of the paper, a Gamma = 250
# scene, a separated start and the ratio-4 scene (L = 50 mm, dt = 4e-7 s, random start, one core;
# about 70 minutes on a 2-vCPU VM), then a table of the audits from each summary.json.
#   benchmarks/free_flight/audit_points.sh [VIBRATED_MIXTURE] [OUT_DIR]
set -uo pipefail
V="${1:-build/examples/vibrated_mixture/vibrated_mixture}"
OUT="${2:-/tmp/free_flight_audit}"
mkdir -p "$OUT"
common=(--L 0.05 --dt 4e-7 --t-end 0.4 --t-sample 0.39 --sample-every 100000 --free-flight skip --audit --overwrite)
run() {
  local name=$1; shift
  echo "$(date -u +%T) start $name"
  "$V" "${common[@]}" --out "$OUT/$name" "$@" > "$OUT/$name.log" 2>&1
  echo "$(date -u +%T) rc $? $name"
}
for pt in "0.2 0.8" "0.2 0.9" "0.2 1.0" "0.2 1.2" "0.2 1.4" "0.55 0.45" "0.55 0.5" "0.55 0.6" "0.55 0.7" "0.55 0.8"; do
  set -- $pt
  run "pl$1_ps$2" --phi-large "$1" --phi-small "$2"
done
run gamma250 --phi-large 0.2 --phi-small 1.0 --omega 2814
run separated --phi-large 0.55 --phi-small 0.8 --init separated
run ratio4 --phi-large 0.2 --phi-small 2.0 --d-small 0.00075
/usr/bin/python3 - "$OUT" <<'PY'
import json, os, sys
out = sys.argv[1]
print("| scene | spheres | audited steps | missed | late | awake fraction | events per sphere-step | row refreshes per sphere-step | ns/particle-step (with audit) |")
print("|---|---|---|---|---|---|---|---|---|")
for name in ["pl0.2_ps0.8", "pl0.2_ps0.9", "pl0.2_ps1", "pl0.2_ps1.0", "pl0.2_ps1.2", "pl0.2_ps1.4", "pl0.55_ps0.45", "pl0.55_ps0.5",
             "pl0.55_ps0.6", "pl0.55_ps0.7", "pl0.55_ps0.8", "gamma250", "separated", "ratio4"]:
    f = os.path.join(out, name, "summary.json")
    if not os.path.exists(f):
        continue
    s = json.load(open(f))
    ff, n = s["free_flight"], s["particles"]["large"] + s["particles"]["small"]
    a = ff["audit"]
    print(f"| {name} | {n} | {a['checked_steps']} | {a['missed']} | {a['late']} | {ff['awake_fraction']:.4f} | "
          f"{ff['events_per_sphere_step']:.5f} | {ff['row_refreshes_per_sphere_step']:.5f} | {s['ns_per_particle_step']:.1f} |")
PY
