#!/usr/bin/env bash
# How far PBGI is from the truth, per scene: each case is rendered by PBGI (default options), by
# the same samples with ray-cast visibility (--transfer visibility) and path-traced
# (--reference pathtrace), as linear EXR, each timed (wall seconds of the whole process). PBGI and
# the visibility transfer are compared with the path-traced image by `pbgi compare
# --mask-emitters --json`; one table is printed. Per case, a side-by-side PNG
# (PBGI | visibility | path traced | PBGI's error image) is written with oiiotool.
#
# The path tracer ignores group dependencies (the truth has none), so a case that differs from
# another only by --no-groups shares its reference image; its row is printed once.
# With the door closed (two_rooms at 2 s) the truth in room B is black, so relative errors are
# undefined: such a row's mean ratio (marked *) is the image's mean luminance over the
# door-open (0 s) path-traced image's, the light that leaked, and its fourth panel is the PBGI
# image itself, 8 times brighter (against a black truth, all of its light is error).
#
# Usage: bench/error_bench.sh [PBGI] [SPP] [SIDE] [--images DIR] [--tile W]
#   defaults: build/cli/pbgi 256 256 (SIDE x SIDE images, SPP paths per pixel);
#   --images DIR: where the side-by-side PNGs go [a new temporary folder, printed at the end];
#   --tile W: each of the four panels resized to W pixels wide [SIDE: no resize];
#   THREADS (env) is passed to --threads [2]; ERROR_SCALE (env) to --error-scale [1].
# docs/error.md's figures and images: bench/error_bench.sh build/cli/pbgi 256 256 --images docs/error --tile 128
set -euo pipefail

here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
root="$here/.."
positional=()
images=""
tile=""
while [ $# -gt 0 ]; do
  case "$1" in
    --images) images="$2"; shift 2 ;;
    --tile) tile="$2"; shift 2 ;;
    -*) echo "error_bench.sh: unknown option $1" >&2; exit 2 ;;
    *) positional+=("$1"); shift ;;
  esac
done
pbgi="${positional[0]:-$root/build/cli/pbgi}"
spp="${positional[1]:-256}"
side="${positional[2]:-256}"
threads="${THREADS:-2}"
error_scale="${ERROR_SCALE:-1}"
out="$(mktemp -d)"
trap 'rm -rf "$out"' EXIT
if [ -z "$images" ]; then
  images="$(mktemp -d /tmp/error_bench.XXXXXX)"
fi
mkdir -p "$images"
command -v oiiotool > /dev/null || { echo "error_bench.sh: oiiotool is needed for the side-by-side images" >&2; exit 2; }

# The cases: name | scene arguments (what the path tracer also renders) | PBGI-only options |
# the case whose reference measures the leak when this case's truth is black.
# Scenes and times as golden/manifest.txt declares two_rooms_0s, two_rooms_2s(_leak) and
# colour_shift_2s_leak; the curved scene is OpenSubdiv's pawn under the default light.
cases=(
  "cornell|||"
  "two_rooms_0s|scenes/two_rooms/two_rooms.gltf --time 0||"
  "two_rooms_2s|scenes/two_rooms/two_rooms.gltf --time 2||two_rooms_0s"
  "two_rooms_2s_leak|scenes/two_rooms/two_rooms.gltf --time 2|--no-groups|two_rooms_0s"
  "colour_shift_0s|scenes/two_rooms/two_rooms_colour.gltf --time 0||"
  "colour_shift_2s|scenes/two_rooms/two_rooms_colour.gltf --time 2||colour_shift_0s"
  "colour_shift_2s_leak|scenes/two_rooms/two_rooms_colour.gltf --time 2|--no-groups|colour_shift_0s"
  "subdiv_pawn|tests/assets/opensubdiv/shapes/catmark_pawn.obj||"
)

# Renders "$@" to $out/$name.exr; prints the wall seconds. A failed render stops the script.
render() {
  local name=$1
  shift
  local t0 t1
  t0=$(date +%s.%N)
  if ! (cd "$root" && "$pbgi" "$@" --width "$side" --height "$side" --threads "$threads" \
          -o "$out/$name.exr" > /dev/null 2> "$out/$name.err"); then
    echo "error_bench.sh: pbgi $* failed:" >&2
    cat "$out/$name.err" >&2
    exit 1
  fi
  t1=$(date +%s.%N)
  awk -v a="$t0" -v b="$t1" 'BEGIN { printf "%.1f", b - a }'
}

# Prints "mean relative_l2 matched_l2" of $out/$1.exr against $out/$2.exr; the error image goes
# to $out/$1.error.png. Prints "black" when $2 is black in every compared pixel.
compare() {
  local json
  if ! json=$("$pbgi" compare "$out/$1.exr" "$out/$2.exr" --mask-emitters --json \
                --error-image "$out/$1.error.png" --error-scale "$error_scale" 2> "$out/compare.err"); then
    grep -q "black in every compared pixel" "$out/compare.err" && { echo black; return; }
    cat "$out/compare.err" >&2
    exit 1
  fi
  local figures=()
  for key in mean_ratio relative_l2 matched_relative_l2; do
    figures+=("$(grep -o "\"$key\": *[-0-9.eE+]*" <<< "$json" | head -1 | sed 's/.*: *//')")
  done
  echo "${figures[@]}"
}

# PBGI | visibility | path traced | PBGI's error image, each panel $tile wide, 8-bit sRGB PNG.
mosaic() {
  local name=$1 reference=$2
  local resize=()
  [ -n "$tile" ] && resize=(--resize "${tile}x0")
  local error=("$out/$name.pbgi.error.png")
  [ -f "$out/$name.pbgi.error.png" ] || error=("$out/$name.pbgi.exr" --mulc 8 --colorconvert linear sRGB)
  oiiotool "$out/$name.pbgi.exr" --colorconvert linear sRGB "${resize[@]}" \
           "$out/$name.visibility.exr" --colorconvert linear sRGB "${resize[@]}" \
           "$out/$reference.exr" --colorconvert linear sRGB "${resize[@]}" \
           "${error[@]}" "${resize[@]}" \
           --mosaic 4x1 -d uint8 -o "$images/$name.png"
}

rows="$out/rows"
printf '%-22s %-12s %10s %12s %14s %9s\n' scene method "mean ratio" "relative L2" "matched L2" seconds > "$rows"
declare -A reference_of reference_of_case
for entry in "${cases[@]}"; do
  IFS='|' read -r name scene options open <<< "$entry"
  read -r -a scene_args <<< "$scene"
  read -r -a pbgi_options <<< "$options"
  key="${scene:-default}"
  if [ -z "${reference_of[$key]:-}" ]; then
    reference_of[$key]="$name.pathtrace"
    seconds=$(render "$name.pathtrace" "${scene_args[@]}" --reference pathtrace --spp "$spp")
    printf '%-22s %-12s %10s %12s %14s %9s\n' "$name" "pathtrace" "(ref)" "(${spp} spp)" "" "$seconds" >> "$rows"
  fi
  reference="${reference_of[$key]}"
  reference_of_case[$name]="$reference"
  for method in pbgi visibility; do
    transfer=()
    [ "$method" = visibility ] && transfer=(--transfer visibility)
    seconds=$(render "$name.$method" "${scene_args[@]}" "${pbgi_options[@]}" "${transfer[@]}")
    read -r mean l2 matched <<< "$(compare "$name.$method" "$reference")"
    if [ "$mean" = black ]; then
      # The truth is black: how much light leaked, against the door-open truth.
      read -r mean _ <<< "$(compare "$name.$method" "${reference_of_case[$open]}")"
      rm -f "$out/$name.$method.error.png"
      printf '%-22s %-12s %9.4f* %12s %14s %9s\n' "$name" "$method" "$mean" "-" "-" "$seconds" >> "$rows"
    else
      printf '%-22s %-12s %10.4f %12.4f %14.4f %9s\n' "$name" "$method" "$mean" "$l2" "$matched" "$seconds" >> "$rows"
    fi
  done
  mosaic "$name" "$reference"
done

echo "${side}x${side}, --threads $threads, reference --spp $spp, figures outside the emitters (--mask-emitters) against the path-traced image"
cat "$rows"
echo "* the truth is black (door closed): the image's mean luminance over the door-open (0 s) path-traced image's"
echo "side-by-side images (PBGI | visibility | path traced | PBGI's error, --error-scale $error_scale): $images"
