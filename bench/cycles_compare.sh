#!/usr/bin/env bash
# The default Cornell box in Blender's Cycles and in pbgi's path-traced reference, compared with
# `pbgi compare`: they must agree within the noise of their sample counts (docs/validation.md).
#
# Usage: bench/cycles_compare.sh [PBGI] [OUT_DIR]
#   PBGI: the program [build/cli/pbgi]; OUT_DIR keeps the images [a temporary folder, removed]
#   SIZE (env): image side in pixels [256]
#   SPP (env): Cycles samples per pixel [512]; PT_SPP (env): pbgi's [SPP]
#   THREADS (env): threads for both renderers [2]
#
# Steps:
#  1. Blender (Debian's `blender`, 3.4.1 on Debian 12, and python3-numpy, which its glTF importer
#     needs) is installed when missing; this needs root. Only this bench uses it: the test suite
#     does not (.ci/install-deps does not install it).
#  2. Cycles renders scenes/cornell/cornell_box.gltf (the file the default scene is compiled
#     from) twice, seeds 1 and 2, with every material pure Lambertian (bench/cycles_render.py).
#     The two renders' relative L2 is the noise: one image's is that over sqrt 2.
#  3. pbgi renders the same scene with `--reference pathtrace` at PT_SPP and 4 x PT_SPP, and,
#     for the record, with PBGI.
#  4. `pbgi compare` prints each against Cycles seed 1, outside the light (--mask-emitters). The
#     path tracer's two sample counts split its distance from Cycles into its own noise and what
#     is left over: a bias between the two renderers, 0 when they agree.
set -euo pipefail

here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
root="$here/.."
pbgi="${1:-$root/build/cli/pbgi}"
size="${SIZE:-256}"
spp="${SPP:-512}"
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
  # At PT_SPP and at 4 x PT_SPP: noise falls by half, a bias would stay (step 4).
  for n in "$pt_spp" "$((4 * pt_spp))"; do
    start="$(now)"
    "$pbgi" --reference pathtrace --spp "$n" --width "$size" --height "$size" --threads "$threads" --quiet \
      -o "$out/pathtrace_$n.exr"
    took[pathtrace$n]="$(seconds "$start")"
  done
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
printf '%-40s %10s %12s %14s %9s\n' "image" "mean ratio" "relative L2" "matched rel L2" "time (s)"
row() { printf '%-40s %10.4f %12.4f %14.4f %9s\n' "$1" "$2" "$3" "$4" "$5"; }
row "Cycles seed 2 ($spp spp)" "$seeds_mean" "$seeds_l2" "$seeds_matched" "${took[cycles2]}"
if [[ "$reference" == yes ]]; then
  read -r m l ml _ < <(figures "$out/pathtrace_$pt_spp.exr" "$out/cycles_seed1.exr")
  row "pbgi --reference pathtrace ($pt_spp spp)" "$m" "$l" "$ml" "${took[pathtrace$pt_spp]}"
  l_n="$l"
  read -r m l ml _ < <(figures "$out/pathtrace_$((4 * pt_spp)).exr" "$out/cycles_seed1.exr")
  row "pbgi --reference pathtrace ($((4 * pt_spp)) spp)" "$m" "$l" "$ml" "${took[pathtrace$((4 * pt_spp))]}"
  l_4n="$l"
fi
read -r m l ml _ < <(figures "$out/pbgi.exr" "$out/cycles_seed1.exr")
row "pbgi (PBGI, default options)" "$m" "$l" "$ml" "${took[pbgi]}"
echo
echo "Cycles seed 1 took ${took[cycles1]} s. Noise: one $spp-spp Cycles image $one relative L2 (the seeds' over sqrt 2)."
if [[ "$reference" == yes ]]; then
  # Squared relative L2 against Cycles: c^2 + p^2 / k + b^2 at k x PT_SPP, with c the Cycles noise
  # (from the seeds), p the path tracer's noise at PT_SPP and b a bias. Two sample counts give p and b.
  python3 - "$one" "$l_n" "$l_4n" "$pt_spp" <<'PY'
import math, sys
c, l1, l4, n = float(sys.argv[1]), float(sys.argv[2]), float(sys.argv[3]), int(sys.argv[4])
p2 = 4.0 / 3.0 * (l1 * l1 - l4 * l4)
b2 = l4 * l4 - c * c - p2 / 4.0
p = math.sqrt(max(p2, 0.0))
print(f"Path tracer: its own noise at {n} spp {p:.4f} relative L2; noise alone predicts "
      f"{math.sqrt(c * c + p2 / 4):.4f} from Cycles at {4 * n} spp, measured {l4:.4f};")
print(f"what the noise leaves over, a bias between the renderers: {math.sqrt(max(b2, 0.0)):.4f} relative L2"
      + (" (within the noise: 0)" if b2 <= 0 else "") + ".")
PY
else
  echo "Noise alone would put an unbiased renderer with Cycles' noise at $expected relative L2 from Cycles."
fi
if [[ -n "${2:-}" ]]; then echo "images in $out"; fi
