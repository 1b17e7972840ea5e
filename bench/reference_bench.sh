#!/usr/bin/env bash
# The cost of knowing the error: the default Cornell box rendered by PBGI (the baseline), by the
# same solve with ray-cast visibility (--transfer visibility), and path-traced
# (--reference pathtrace), alternating inside each round so all three see the same machine.
# Prints, per variant, the median wall time and CPU time (user + system) of the whole process,
# their ratios to PBGI's, and the path tracer's rays per second from its summary line.
#
# Usage: bench/reference_bench.sh [PBGI] [SPP] [ROUNDS] [SIDE]
#   defaults: build/cli/pbgi 256 3 256 (a SIDE x SIDE image, SPP paths per pixel). THREADS (env)
#   is passed to --threads [2].
set -euo pipefail

here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
pbgi="${1:-$here/../build/cli/pbgi}"
spp="${2:-256}"
rounds="${3:-3}"
side="${4:-256}"
threads="${THREADS:-2}"
out="$(mktemp -d)"
trap 'rm -rf "$out"' EXIT

# shellcheck source=bench/timing.sh
. "$here/timing.sh"

# Appends "wall_ms cpu_ms" of one run to $out/$1; the run's stderr goes to $out/$1.err.
measure() {
  local name=$1
  shift
  local TIMEFORMAT='%R %U %S'
  local t
  t=$( { time "$pbgi" "$@" --width "$side" --height "$side" --threads "$threads" -o "$out/$name.exr" 2> "$out/$name.err" > /dev/null; } 2>&1 )
  read -r real user sys <<< "$t"
  awk -v r="$real" -v u="$user" -v s="$sys" 'BEGIN { printf "%d %d\n", r * 1000, (u + s) * 1000 }' >> "$out/$name"
}

for _ in $(seq 1 "$rounds"); do
  measure pbgi
  measure visibility --transfer visibility
  measure pathtrace --reference pathtrace --spp "$spp"
done

column_median() { awk -v c="$2" '{print $c}' "$out/$1" | median; }
base_wall=$(column_median pbgi 1) base_cpu=$(column_median pbgi 2)
echo "default Cornell box ${side}x${side}, --threads $threads, $rounds rounds, medians (wall and CPU of the whole process)"
for name in pbgi visibility pathtrace; do
  wall=$(column_median "$name" 1) cpu=$(column_median "$name" 2)
  awk -v n="$name" -v w="$wall" -v c="$cpu" -v bw="$base_wall" -v bc="$base_cpu" \
    'BEGIN { printf "%-11s wall %7d ms (%6.1fx PBGI)   CPU %7d ms (%6.1fx PBGI)\n", n, w, w / bw, c, c / bc }'
done
grep -o 'visibility_rays=[0-9]*' "$out/visibility.err" | tail -1
grep -o 'spp=[0-9]* .*trace=[0-9.]*s' "$out/pathtrace.err" | tail -1
