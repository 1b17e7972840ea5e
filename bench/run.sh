#!/usr/bin/env bash
# The benchmarks in one command: raster_bench against Mesa llvmpipe (through OSMesa) on the same
# workload (bench/llvmpipe/bench.c), alternating runs so both see the same machine state,
# then solve_bench (PBGI solve time per iteration and per sample count).
#
# Usage: bench/run.sh [BUILD_DIR] [WIDTH HEIGHT GRID FRAMES] [ROUNDS]
#   defaults: build 1920 1080 317 20 3; THREADS (env) defaults to 2.
# Writes BUILD_DIR/bench/{pbgi.png,llvmpipe.ppm,llvmpipe.png} from the first round and prints
# both medians (median over rounds of each run's median frame time) and llvmpipe_ms / pbgi_ms.
set -euo pipefail

here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
root="$(dirname "$here")"
build="${1:-$root/build}"
W="${2:-1920}" H="${3:-1080}" G="${4:-317}" F="${5:-20}" rounds="${6:-3}"
threads="${THREADS:-2}"
peer_src="$here/llvmpipe/bench.c"
out="$build/bench"
ours="$out/raster_bench"

if [[ ! -x "$ours" ]]; then
  echo "run.sh: $ours not built (cmake --build $build --target raster_bench)" >&2
  exit 1
fi

# Build the peer if OSMesa is there.
peer=""
if pkg-config --exists osmesa 2>/dev/null || [[ -f /usr/include/GL/osmesa.h ]]; then
  peer="$out/llvmpipe-bench"
  if [[ ! -x "$peer" || "$peer_src" -nt "$peer" ]]; then
    gcc -O2 -o "$peer" "$peer_src" -lOSMesa -lm
  fi
else
  echo "OSMesa not found (pkg-config osmesa, /usr/include/GL/osmesa.h): measuring pbgi only." \
       "Install libosmesa6-dev to compare against llvmpipe." >&2
fi

median() { sort -g | awk '{ v[NR] = $1 } END { print v[int((NR + 1) / 2)] }'; }
field() { sed -n "s/.*$1=\([0-9.]*\).*/\1/p" | head -1; }

ours_ms=() peer_ms=()
for ((r = 0; r < rounds; ++r)); do
  png_arg=()
  ppm_arg=()
  if ((r == 0)); then png_arg=("$out/pbgi.png"); ppm_arg=("$out/llvmpipe.ppm"); fi
  line="$("$ours" "$W" "$H" "$G" "$F" --threads "$threads" "${png_arg[@]}")"
  echo "$line"
  ours_ms+=("$(echo "$line" | head -1 | field median_ms)")
  if [[ -n "$peer" ]]; then
    line="$(LP_NUM_THREADS="$threads" "$peer" "$W" "$H" "$G" "$F" "${ppm_arg[@]}" 2>/dev/null)"
    echo "$line"
    peer_ms+=("$(echo "$line" | field median_ms)")
  fi
done

pbgi="$(printf '%s\n' "${ours_ms[@]}" | median)"
echo "pbgi median_ms=$pbgi (threads=$threads, $rounds rounds)"
if [[ -n "$peer" ]]; then
  llvm="$(printf '%s\n' "${peer_ms[@]}" | median)"
  echo "llvmpipe median_ms=$llvm (LP_NUM_THREADS=$threads)"
  awk -v a="$llvm" -v b="$pbgi" 'BEGIN { printf "ratio llvmpipe_ms / pbgi_ms = %.2f\n", a / b }'
  # Image comparison: GL's row 0 is the bottom row, ours the top, so flip llvmpipe's.
  if command -v oiiotool > /dev/null; then
    oiiotool "$out/llvmpipe.ppm" --flip -o "$out/llvmpipe.png"
    oiiotool "$out/pbgi.png" "$out/llvmpipe.png" --diff 2>&1 | grep -E "Mean error|RMS error|Max error|Peak SNR" || true
    echo "images: $out/pbgi.png $out/llvmpipe.png"
  fi
fi

echo
echo "PBGI solve (bench/solve_bench.cpp):"
"$out/solve_bench"
