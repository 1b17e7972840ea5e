#!/usr/bin/env bash
# The default Cornell box in Blender's Cycles and in pbgi's path-traced reference, compared with
# `pbgi compare`: they must agree within the noise of their sample counts (docs/validation.md).
#
# Usage: bench/cycles_compare.sh [PBGI] [OUT_DIR]
#   PBGI: the program [build/cli/pbgi]; OUT_DIR keeps the images [a temporary folder, removed]
#   SIZE (env): image side in pixels [256]
#   SPP (env): Cycles samples per pixel [1024]; PT_SPP (env): pbgi's [SPP]
#   THREADS (env): threads for both renderers [2]
#
# Steps:
#  1. Blender (Debian's `blender`, 3.4.1 on Debian 12, and python3-numpy, which its glTF importer
#     needs) is installed when missing; this needs root. Only this bench uses it: the test suite
#     does not (.ci/install-deps does not install it).
#  2. Cycles renders scenes/cornell/cornell_box.gltf (the file the default scene is compiled
#     from) twice, seeds 1 and 2, with every material pure Lambertian (bench/cycles_render.py).
#     The two renders' relative L2 is the noise: one image's is that over sqrt 2.
#  3. pbgi renders the same scene with `--reference pathtrace`, and, for the record, with PBGI.
#  4. `pbgi compare` prints each against Cycles seed 1, outside the light (--mask-emitters), with
#     the relative L2 that noise alone would give.
set -euo pipefail

here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
root="$here/.."
pbgi="${1:-$root/build/cli/pbgi}"
size="${SIZE:-256}"
spp="${SPP:-1024}"
pt_spp="${PT_SPP:-$spp}"
threads="${THREADS:-2}"
scene="$root/scenes/cornell/cornell_box.gltf"
if [[ -n "${2:-}" ]]; then
  out="$2"
  mkdir -p "$out"
else
  out="$(mktemp -d)"
  trap 'rm -rf "$out"' EXIT
fi

[[ -x "$pbgi" ]] || { echo "cycles_compare.sh: $pbgi: no such program (build it: cmake --build build --target pbgi)" >&2; exit 1; }

# 1. Blender, when missing.
missing=""
for p in blender python3-numpy; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing="$missing $p"
done
if [[ -n "$missing" ]]; then
  [[ "$(id -u)" == 0 ]] || { echo "cycles_compare.sh: needs$missing; run as root or: apt-get install$missing" >&2; exit 1; }
  echo "installing:$missing" >&2
  export DEBIAN_FRONTEND=noninteractive
  apt-get update -q
  # shellcheck disable=SC2086
  apt-get install -y -q --no-install-recommends $missing
fi
blender --version | head -n 1

seconds() { python3 -c 'import sys, time; print(f"{time.monotonic() - float(sys.argv[1]):.1f}")' "$1"; }
now() { python3 -c 'import time; print(time.monotonic())'; }

# 2. Cycles, two seeds.
declare -A took
for seed in 1 2; do
  start="$(now)"
  blender --background --factory-startup --python "$here/cycles_render.py" -- "$scene" "$out/cycles_seed$seed.exr" \
    --size "$size" --spp "$spp" --seed "$seed" --threads "$threads" > "$out/cycles_seed$seed.log" 2>&1 ||
    { tail -n 20 "$out/cycles_seed$seed.log" >&2; echo "cycles_compare.sh: Cycles failed (log above)" >&2; exit 1; }
  took[cycles$seed]="$(seconds "$start")"
done

# 3. pbgi: the path-traced reference, and PBGI.
reference=yes
if ! "$pbgi" --help | grep -q -- "--reference"; then
  reference=no
  echo "cycles_compare.sh: $pbgi has no --reference option: only Cycles against Cycles and PBGI below" >&2
fi
if [[ "$reference" == yes ]]; then
  start="$(now)"
  "$pbgi" --reference pathtrace --spp "$pt_spp" --width "$size" --height "$size" --threads "$threads" --quiet \
    -o "$out/pathtrace.exr"
  took[pathtrace]="$(seconds "$start")"
fi
start="$(now)"
"$pbgi" --width "$size" --height "$size" --threads "$threads" --quiet -o "$out/pbgi.exr"
took[pbgi]="$(seconds "$start")"

# 4. The comparisons, outside the light. `pbgi compare` exits 0 without thresholds.
figures() {
  "$pbgi" compare "$1" "$2" --mask-emitters --json |
    python3 -c 'import json, sys; j = json.load(sys.stdin); print(j["mean_ratio"], j["relative_l2"], j["matched_relative_l2"], j["pixels"])'
}
read -r seeds_mean seeds_l2 seeds_matched pixels < <(figures "$out/cycles_seed2.exr" "$out/cycles_seed1.exr")
# One image's noise; an image of n samples per pixel against one of m: sqrt(noise_n^2 + noise_m^2),
# noise scaling as 1 / sqrt(spp) (the path tracer's per-sample variance assumed like Cycles').
expected="$(python3 -c "import math; s = $seeds_l2 / math.sqrt(2); print(f'{s * math.sqrt(1 + $spp / $pt_spp):.4f}')")"
one="$(python3 -c "import math; print(f'{$seeds_l2 / math.sqrt(2):.4f}')")"

echo
echo "Cornell box ${size}x${size}, outside the light ($pixels pixels), against Cycles seed 1 ($spp spp, 64 bounces)"
printf '%-34s %10s %12s %14s %9s\n' "image" "mean ratio" "relative L2" "matched rel L2" "time (s)"
row() { printf '%-34s %10.4f %12.4f %14.4f %9s\n' "$1" "$2" "$3" "$4" "$5"; }
row "Cycles seed 2 ($spp spp)" "$seeds_mean" "$seeds_l2" "$seeds_matched" "${took[cycles2]}"
if [[ "$reference" == yes ]]; then
  read -r m l ml _ < <(figures "$out/pathtrace.exr" "$out/cycles_seed1.exr")
  row "pbgi --reference pathtrace ($pt_spp spp)" "$m" "$l" "$ml" "${took[pathtrace]}"
fi
read -r m l ml _ < <(figures "$out/pbgi.exr" "$out/cycles_seed1.exr")
row "pbgi (PBGI, default options)" "$m" "$l" "$ml" "${took[pbgi]}"
echo
echo "Cycles seed 1 took ${took[cycles1]} s. Noise: one $spp-spp Cycles image $one relative L2;"
echo "noise alone would put the path-traced reference at about $expected relative L2 from Cycles, and its mean ratio"
echo "within a few times |1 - $seeds_mean| of 1."
if [[ -n "${2:-}" ]]; then echo "images in $out"; fi
