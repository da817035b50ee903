#!/usr/bin/env bash
# What renumbering the spheres in cell order (--spatial-order K) buys on the step path: ns per
# particle-step for 1 and 2 threads, unordered against ordered, median of REPEATS runs of STEPS
# steps from a shaken state, the cases interleaved within each repeat (so that a noisy moment
# hits all of them), with the ratios measured in the same run.
#   [SCENE="options"] benchmarks/spatial_order.sh [BUILD_DIR] [STEPS] [REPEATS] [K...]
# Scene: L = 50 mm, (phi_l, phi_s) = (0.2, 1.0) (71 + 3183 spheres), dt = 3e-7 s, lammps-2021,
# shaken for 0.02 s before timing; each K has its own warm state (the order is fixed at set-up).
# SCENE adds vibrated_mixture options, e.g. SCENE="--d-small 0.00075 --phi-small 2.0" for the
# ratio-4 scene (71 + 11318 spheres).
set -euo pipefail
B=${1:-build}; STEPS=${2:-30000}; REPEATS=${3:-3}; shift $(( $# < 3 ? $# : 3 ))
KS=("$@"); [[ ${#KS[@]} -gt 0 ]] || KS=(1 10)
V="$B/examples/vibrated_mixture/vibrated_mixture"
W=$(mktemp -d); trap 'rm -rf "$W"' EXIT
PY=/usr/bin/python3
for k in 0 "${KS[@]}"; do
  # shellcheck disable=SC2086
  "$V" --out "$W/warm$k" --L 0.05 ${SCENE:-} --t-end 1 --t-sample 0.999 --sample-every 1000000 --checkpoint-every 100000000 \
       --spatial-order "$k" --stop-after-steps 66667 >/dev/null 2>&1
done
echo "machine: $(lscpu | sed -n 's/^Model name: *//p'), $(nproc) cores; $(date -u +%F); $STEPS steps per run; scene: --L 0.05 ${SCENE:-}"
for r in $(seq "$REPEATS"); do
  for k in 0 "${KS[@]}"; do
    for t in 1 2; do
      rm -rf "$W/run"; cp -r "$W/warm$k" "$W/run"
      "$V" --resume "$W/run" --threads "$t" --thread-probe-steps 0 --stop-after-steps "$STEPS" >/dev/null 2>&1
      cp "$W/run/summary.partial.json" "$W/k${k}_t${t}_r${r}.json"
    done
  done
done
$PY - "$W" "$REPEATS" 0 "${KS[@]}" <<'PYEOF'
import json, sys, statistics as st
w, n, ks = sys.argv[1], int(sys.argv[2]), sys.argv[3:]
def runs(k, t): return [json.load(open(f"{w}/k{k}_t{t}_r{r}.json")) for r in range(1, n + 1)]
def med(k, t, f): return st.median(f(j) for j in runs(k, t))
tot = lambda j: j['ns_per_particle_step']
ph = lambda key: (lambda j: j['performance']['profile_ns_per_particle_step'][key])
print()
print(f"| spatial order | threads | total | integrate | neighbour | pairs | walls | renumberings | (ns per particle-step, median of {n}) |")
print("|---|---|---|---|---|---|---|---|---|")
for k in ks:
    for t in (1, 2):
        print(f"| {'off' if k == '0' else 'every ' + k + ' rebuilds'} | {t} | {med(k, t, tot):.2f} | {med(k, t, ph('integrate')):.2f} | "
              f"{med(k, t, ph('neighbor')):.2f} | {med(k, t, ph('pairs')):.2f} | {med(k, t, ph('walls')):.2f} | "
              f"{int(med(k, t, lambda j: j.get('renumberings', 0)))} | |")
print()
print("Ratios within each repeat, then their median (> 1: faster):")
for k in ks:
    for t in (1, 2):
        base = runs('0', 1)
        mine = runs(k, t)
        ratios = [tot(b) / tot(m) for b, m in zip(base, mine)]
        print(f"- order {'off' if k == '0' else k}, {t} thread(s) against order off, 1 thread: "
              f"{st.median(ratios):.2f}x (repeats: {', '.join(f'{x:.2f}' for x in ratios)})")
PYEOF
