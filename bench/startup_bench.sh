#!/usr/bin/env bash
# Start-up and per-job cost of `pbgi`, for a golden suite: --help wall (process start-up), the
# wall of one 256x256 PNG render of the default scene from process start, and N renders run as
# N processes against the same N jobs as one --batch process. Every figure is the median over
# ROUNDS rounds, and the variants alternate inside each round, so all see the same machine.
#
# Usage: bench/startup_bench.sh [PBGI] [N] [ROUNDS] [BASELINE_PBGI]
#   defaults: build/cli/pbgi 8 5; with BASELINE_PBGI (e.g. a build of main in another worktree),
#   its --help and 256x256 walls too, in the same rounds, and new / baseline ratios.
#   JOB (env): the arguments of each of the N jobs [--width 128 --height 128 --samples 512],
#   a small golden-sized render.
set -euo pipefail

here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
pbgi="${1:-$here/../build/cli/pbgi}"
n="${2:-8}"
rounds="${3:-5}"
baseline="${4:-}"
job="${JOB:---width 128 --height 128 --samples 512}"
out="$(mktemp -d)"
trap 'rm -rf "$out"' EXIT

# shellcheck source=bench/timing.sh
. "$here/timing.sh"

for i in $(seq 1 "$n"); do echo "-o $out/batch_$i.png $job"; done > "$out/jobs.txt"
separate() {
  for i in $(seq 1 "$n"); do
    # shellcheck disable=SC2086
    "$pbgi" -o "$out/alone_$i.png" $job --quiet
  done
}

: > "$out/help"; : > "$out/render"; : > "$out/separate"; : > "$out/batch"; : > "$out/base_help"; : > "$out/base_render"
for _ in $(seq 1 "$rounds"); do
  wall_ms "$pbgi" --help >> "$out/help"
  [[ -n "$baseline" ]] && wall_ms "$baseline" --help >> "$out/base_help"
  wall_ms "$pbgi" -o "$out/x.png" --width 256 --height 256 --quiet >> "$out/render"
  [[ -n "$baseline" ]] && wall_ms "$baseline" -o "$out/y.png" --width 256 --height 256 --quiet >> "$out/base_render"
  wall_ms separate >> "$out/separate"
  wall_ms "$pbgi" --batch "$out/jobs.txt" --quiet >> "$out/batch"
done
cmp -s "$out/alone_1.png" "$out/batch_1.png" || { echo "startup_bench: a --batch job's image differs from the same job run alone" >&2; exit 1; }

help=$(median < "$out/help") render=$(median < "$out/render")
separate_ms=$(median < "$out/separate") batch_ms=$(median < "$out/batch")
echo "pbgi: $pbgi ($(ldd "$pbgi" | wc -l) shared libraries), $rounds rounds, medians"
echo "start-up (--help):                 $help ms"
echo "256x256 default scene, PNG:        $render ms"
if [[ -n "$baseline" ]]; then
  base_help=$(median < "$out/base_help") base_render=$(median < "$out/base_render")
  echo "baseline: $baseline ($(ldd "$baseline" | wc -l) shared libraries)"
  echo "baseline start-up (--help):        $base_help ms   ratio baseline / new $(awk -v a="$base_help" -v b="$help" 'BEGIN {printf "%.1f", a / (b > 0 ? b : 1)}')"
  echo "baseline 256x256 default scene:    $base_render ms   ratio baseline / new $(awk -v a="$base_render" -v b="$render" 'BEGIN {printf "%.2f", a / (b > 0 ? b : 1)}')"
fi
echo "$n jobs ($job):"
echo "  as $n processes:                  $(( separate_ms / n )) ms per job"
echo "  as one --batch process:           $(( batch_ms / n )) ms per job   ratio processes / batch $(awk -v a="$separate_ms" -v b="$batch_ms" 'BEGIN {printf "%.2f", a / b}')"
