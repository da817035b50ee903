#!/usr/bin/env bash
# A/B timing of the whole step between two builds of vibrated_mixture, interleaved so that
# machine noise hits both alike: ns per particle-step and the per-phase profile, median of
# REPEATS runs of STEPS steps each, from the same shaken state (each build makes its own: the
# builds are bit-identical, so the states are the same), and the ratio B/A of the medians.
#   benchmarks/ab_step.sh BUILD_A BUILD_B [STEPS] [REPEATS] [THREADS]
# Scene: L = 50 mm, (phi_l, phi_s) = (0.2, 1.0) (71 + 3183 spheres), dt = 3e-7 s, lammps-2021,
# shaken for 0.02 s before timing; the program's default path (skip). AB_SCENE adds options to
# the scene, e.g. AB_SCENE="--phi-large 0.55 --phi-small 0.8" or "--free-flight step".
# Run it on an idle machine.
set -euo pipefail
A=$1 B=$2 STEPS=${3:-30000} REPEATS=${4:-5} THREADS=${5:-1}
read -r -a SCENE <<< "${AB_SCENE:-}"
W=$(mktemp -d); trap 'rm -rf "$W"' EXIT
PY=/usr/bin/python3
for b in A B; do
  bin="${!b}/examples/vibrated_mixture/vibrated_mixture"
  "$bin" --out "$W/warm$b" --L 0.05 --t-end 1 --t-sample 0.999 --sample-every 1000000 --checkpoint-every 100000000 \
    --threads "$THREADS" --stop-after-steps 66667 "${SCENE[@]}" 2>/dev/null
done
echo "machine: $(lscpu | sed -n 's/^Model name: *//p'), $(nproc) cores; $(date -u +%F); threads $THREADS; $STEPS steps x $REPEATS; scene: ${AB_SCENE:-(0.2, 1.0)}"
for r in $(seq "$REPEATS"); do
  for b in A B; do
    bin="${!b}/examples/vibrated_mixture/vibrated_mixture"
    rm -rf "$W/run"; cp -r "$W/warm$b" "$W/run"
    "$bin" --resume "$W/run" --stop-after-steps "$STEPS" 2>/dev/null
    cp "$W/run/summary.partial.json" "$W/$b$r.json"
  done
done
$PY - "$W" "$REPEATS" <<'PYEOF'
import json, sys, statistics as st
w, n = sys.argv[1], int(sys.argv[2])
runs = {b: [json.load(open(f"{w}/{b}{r}.json")) for r in range(1, n + 1)] for b in "AB"}
keys = ["integrate", "neighbor", "pairs", "walls"]
med = {b: {"total": st.median(j["ns_per_particle_step"] for j in runs[b]),
           **{k: st.median(j["performance"]["profile_ns_per_particle_step"][k] for j in runs[b]) for k in keys}} for b in "AB"}
print("| build | total | " + " | ".join(keys) + " | (ns per particle-step, medians) |")
print("|---|---|" + "---|" * len(keys) + "---|")
for b in "AB":
    print(f"| {b} | {med[b]['total']:.2f} | " + " | ".join(f"{med[b][k]:.2f}" for k in keys) + " | |")
print(f"| B/A | {med['B']['total'] / med['A']['total']:.3f} | " + " | ".join(f"{med['B'][k] / med['A'][k]:.3f}" for k in keys) + " | |")
print("totals A:", " ".join(f"{j['ns_per_particle_step']:.2f}" for j in runs["A"]))
print("totals B:", " ".join(f"{j['ns_per_particle_step']:.2f}" for j in runs["B"]))
PYEOF
