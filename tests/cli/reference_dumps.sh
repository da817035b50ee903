#!/usr/bin/env bash
# Behaviour preservation: the dumps and series of three reference runs are byte-identical to
# the ones recorded in tests/reference/checksums.txt (recorded at commit d2e3035, before the
# step was split into phases), for 1 and 2 threads. Chaotic dynamics amplify any difference in
# the last bit of any sphere within a few thousand steps, so the 9-digit text outputs of
# 30,000-step runs catch a change of rounding anywhere in the step. The runs keep the spheres
# in their set-up order (--spatial-order 0): a renumbered run sums forces in another order. They
# are runs of the step path (--free-flight step), the path the checksums were recorded with.
# The dumps' frames open with ITEM: TIME (added after the checksums were recorded): a dump's
# checksum is that of the file with its TIME blocks dropped, so every other byte is proven
# unchanged, and each TIME is checked on its own (one per frame, before ITEM: TIMESTEP, and
# equal to timestep * dt within the %.16g it is written with).
# Usage: reference_dumps.sh BUILD_DIR SOURCE_DIR [--record]
set -u
V="$1/examples/vibrated_mixture/vibrated_mixture"
REF="$2/tests/reference/checksums.txt"
T=$(mktemp -d)
trap 'rm -rf "$T"' EXIT
. "$(dirname "$0")/../checks.sh"

# name: options (each run is 30,000 steps at dt = 3e-7 s, a frame every 5,000 steps)
declare -A scenes=(
  [demo]="--phi-large 0.2 --phi-small 1.0"
  [dense_physical]="--phi-large 0.55 --phi-small 0.8 --convention physical --wall-motion lammps-wiggle --seed 4"
  [spread_separated]="--phi-large 0.4 --phi-small 0.8 --size-spread 0.1 --init separated --seed 2"
)
COMMON=(--L 0.02 --t-end 0.009 --t-sample 0 --sample-every 1000 --dump-every 5000 --checkpoint-every 100000000 --spatial-order 0 --free-flight step)
: > "$T/now.txt"
for name in demo dense_physical spread_separated; do
  for th in 1 2; do
    # shellcheck disable=SC2086
    "$V" --out "$T/$name-$th" "${COMMON[@]}" ${scenes[$name]} --threads $th --thread-probe-steps 0 2>"$T/err"; rc=$?
    check "[ $rc -eq 0 ]" "$name with $th threads: exit $rc: $(tail -2 "$T/err")"
    d="$T/$name-$th/dump.lammpstrj"
    times=$(awk '/^ITEM: TIME$/ { t = 1; getline v; next } /^ITEM: TIMESTEP$/ { getline s; n++; if (!t || (v - s * 3e-7)^2 > (1e-15 * v)^2) bad++; t = 0 } END { print n + 0, bad + 0 }' "$d")
    check "[ '$times' = '6 0' ]" "$name with $th threads: frames, and frames whose ITEM: TIME is missing or not timestep * dt: $times (want 6 0)"
    awk '/^ITEM: TIME$/ { getline; next } { print }' "$d" > "$d.untimed"
    for f in dump.lammpstrj series.csv; do
      src="$T/$name-$th/$f"; [ "$f" = dump.lammpstrj ] && src="$d.untimed"
      sum=$(sha256sum "$src" | cut -d' ' -f1)
      echo "$name $f $sum" >> "$T/now.txt"
      [ "${3:-}" = "--record" ] && continue
      want=$(awk -v n="$name" -v f="$f" '$1 == n && $2 == f { print $3 }' "$REF")
      check "[ '$sum' = '$want' ]" "$name $f with $th threads: sha256 $sum, recorded $want"
    done
  done
done
if [ "${3:-}" = "--record" ]; then
  sort -u "$T/now.txt" > "$REF"
  echo "recorded $(wc -l < "$REF") checksums in $REF"
  [ "$(wc -l < "$REF")" -eq 6 ] # 1 and 2 threads must agree, or there would be more lines
  exit
fi
finish
