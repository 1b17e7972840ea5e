#!/usr/bin/env bash
# Frames per second of a sequence render, where encoding and writing frame n overlap rendering
# frame n + 1 (cli/frame_writer.h), against a baseline build (e.g. main in another worktree) on
# the same command: the two alternate ROUNDS times, and each figure is the median.
#
# Usage: bench/sequence_bench.sh [PBGI] [BASELINE_PBGI] [ROUNDS]
#   defaults: build/cli/pbgi, none, 3. SCENE, SIZE and FRAMES (env) set the sequence
#   [CesiumMan, 1280 720, 0:47]; it runs with --coherence 1 (one solver iteration per frame).
# Checks that both builds' frames decode to the same pixels (first, middle and last frame,
# OpenImageIO's oiiotool --diff).
set -euo pipefail

here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
pbgi="${1:-$here/../build/cli/pbgi}"
baseline="${2:-}"
rounds="${3:-3}"
scene="${SCENE:-$here/../tests/assets/khronos/CesiumMan/glTF-Binary/CesiumMan.glb}"
read -r width height <<< "${SIZE:-1280 720}"
frames="${FRAMES:-0:47}"
first=${frames%:*} last=${frames#*:}
count=$(( last - first + 1 ))
out="$(mktemp -d)"
trap 'rm -rf "$out"' EXIT

# shellcheck source=bench/timing.sh
. "$here/timing.sh"

# Milliseconds one sequence render takes into folder $2 with program $1.
sequence_ms() {
  mkdir -p "$2"
  wall_ms "$1" "$scene" --width "$width" --height "$height" --frames "$frames" --coherence 1 -o "$2/f.png" --quiet
}
fps() { awk -v n="$count" -v ms="$1" 'BEGIN {printf "%.2f", n * 1000 / ms}'; }

: > "$out/new"; : > "$out/base"
for _ in $(seq 1 "$rounds"); do
  sequence_ms "$pbgi" "$out/new_frames" >> "$out/new"
  [[ -n "$baseline" ]] && sequence_ms "$baseline" "$out/base_frames" >> "$out/base"
done

new_ms=$(median < "$out/new")
echo "$count frames of $(basename "$scene") at ${width}x$height, --coherence 1, $rounds rounds, medians"
echo "pbgi:     $new_ms ms, $(fps "$new_ms") frames/s ($pbgi)"
if [[ -n "$baseline" ]]; then
  base_ms=$(median < "$out/base")
  echo "baseline: $base_ms ms, $(fps "$base_ms") frames/s ($baseline)"
  echo "ratio fps new / baseline: $(awk -v a="$base_ms" -v b="$new_ms" 'BEGIN {printf "%.2f", a / b}')"
  for f in "$first" $(( (first + last) / 2 )) "$last"; do
    name=$(printf "f_%04d.png" "$f")
    if ! oiiotool "$out/new_frames/$name" "$out/base_frames/$name" --diff > /dev/null 2>&1; then
      echo "sequence_bench: $name decodes to other pixels than the baseline's" >&2
      exit 1
    fi
  done
  echo "frames $first, $(( (first + last) / 2 )), $last: the same decoded pixels as the baseline's"
fi
