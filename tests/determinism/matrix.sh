#!/usr/bin/env bash
# The determinism matrix: builds the renderer in several configurations, renders every golden
# scene (golden/manifest.txt) with several thread counts, prints one table of pixel hashes, and
# fails if any two differ.
#
#   tests/determinism/matrix.sh           the full matrix: GCC 12 and Clang 14 at -O0, -O2, -O3,
#                                         baseline x86-64 and -march=native, threads 1 2 3 8 16,
#                                         and aarch64 (cross-built, run under qemu-user, about
#                                         150x slower: threads 1 and 3 there)
#   tests/determinism/matrix.sh --quick   the part CI runs on every change: GCC -O2 with threads
#                                         1 and 3 against Clang -O0 with 3 threads (two compilers
#                                         and two optimisation levels in two builds; the ctest
#                                         suite checks thread counts within one build)
#   tests/determinism/matrix.sh --configs "gcc-O2 aarch64-gcc-O2"
#                                         the full matrix's thread counts for the named
#                                         configurations only (any of the full list below)
#
# Installs what it needs (clang; for aarch64 the cross compiler, qemu-user and Debian's arm64
# tinygltf) and builds only the renderer (PBGI_RENDERER_ONLY) into build-matrix/<config>.
# Hashes: "png" is FNV-1a of the 8-bit sRGB pixels (what the PNG decodes to), "exr" of the
# linear float bits (what the EXR holds); see render_hash.cpp.
set -euo pipefail
root=$(cd "$(dirname "$0")/../.." && pwd)
mode=full
only=""
case "${1:-}" in
  --quick) mode=quick ;;
  --configs) only="${2:?--configs needs a list of configurations}" ;;
  "") ;;
  *) echo "matrix: unknown option '$1' (--quick, --configs \"LIST\")" >&2; exit 2 ;;
esac
start=$(date +%s)

if [ "$mode" = quick ]; then
  threads="1 3"
  configs="gcc-O2 clang-O0"
else
  threads="1 2 3 8 16"
  configs="gcc-O0 gcc-O2 gcc-O3 gcc-O2-native gcc-O3-native clang-O0 clang-O2 clang-O3 clang-O2-native clang-O3-native aarch64-gcc-O0 aarch64-gcc-O2"
  if [ -n "$only" ]; then
    for c in $only; do
      case " $configs " in *" $c "*) ;; *) echo "matrix: unknown configuration '$c' (one of: $configs)" >&2; exit 2 ;; esac
    done
    configs="$only"
  fi
fi

# Install what the configurations need.
need=""
dpkg-query -W -f='${Status}' clang 2>/dev/null | grep -q "install ok installed" || need="$need clang"
if [ "$mode" = full ]; then
  if ! dpkg --print-foreign-architectures | grep -qx arm64; then
    dpkg --add-architecture arm64
  fi
  for p in g++-aarch64-linux-gnu qemu-user libtinygltf-dev:arm64 libosd-dev:arm64; do
    dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || need="$need $p"
  done
fi
if [ -n "$need" ]; then
  echo "matrix: installing$need" >&2
  export DEBIAN_FRONTEND=noninteractive
  apt-get update -q >&2
  # shellcheck disable=SC2086
  apt-get install -y -q --no-install-recommends $need >&2
fi

# Thread counts per configuration: emulated aarch64 runs two of them, the quick Clang -O0 one.
threads_for() {
  case "$1" in
    aarch64-*) echo "1 3" ;;
    clang-O0) [ "$mode" = quick ] && echo "3" || echo "$threads" ;;
    *) echo "$threads" ;;
  esac
}

results=$(mktemp)
trap 'rm -f "$results"' EXIT
for config in $configs; do
  build="$root/build-matrix/$config"
  opt=${config##*-O}; opt="-O${opt%%-*}"
  cmake_args=(-DPBGI_RENDERER_ONLY=ON -DCMAKE_BUILD_TYPE=Release "-DCMAKE_CXX_FLAGS_RELEASE=$opt -DNDEBUG")
  emulator=()
  case "$config" in
    gcc-*) cmake_args+=(-DCMAKE_CXX_COMPILER=g++ -DCMAKE_C_COMPILER=gcc) ;;
    clang-*) cmake_args+=(-DCMAKE_CXX_COMPILER=clang++ -DCMAKE_C_COMPILER=clang) ;;
    aarch64-*)
      cmake_args+=("-DCMAKE_TOOLCHAIN_FILE=$root/tests/determinism/aarch64-linux-gnu.cmake")
      # Not -L /usr/aarch64-linux-gnu: its cross loader with the multiarch libc hangs in pthread_create.
      emulator=(qemu-aarch64) ;;
  esac
  case "$config" in *-native) cmake_args+=("-DCMAKE_CXX_FLAGS=-march=native") ;; esac
  echo "matrix: building $config" >&2
  mkdir -p "$build"
  cmake -S "$root" -B "$build" "${cmake_args[@]}" > "$build.configure.log" 2>&1 ||
    { cat "$build.configure.log" >&2; exit 1; }
  cmake --build "$build" --target render_hash -j2 > "$build.build.log" 2>&1 || { cat "$build.build.log" >&2; exit 1; }
  # shellcheck disable=SC2086
  "${emulator[@]}" "$build/tests/determinism/render_hash" "$root" $(threads_for "$config") | sed "s/^/$config /" >> "$results"
done

# One row per configuration and thread count; one column per scene and output.
scenes=$(awk '{print $2}' "$results" | awk '!seen[$0]++')
printf "%-18s %-8s" "config" "threads"
for s in $scenes; do printf " %-20s %-20s" "$s.png" "$s.exr"; done
printf "\n"
for config in $configs; do
  for t in $(threads_for "$config"); do
    printf "%-18s %-8s" "$config" "$t"
    for s in $scenes; do
      line=$(grep "^$config $s threads=$t " "$results")
      printf " %-20s %-20s" "$(echo "$line" | sed 's/.*png=\([0-9a-f]*\).*/\1/')" "$(echo "$line" | sed 's/.*exr=\([0-9a-f]*\).*/\1/')"
    done
    printf "\n"
  done
done

distinct=0
for s in $scenes; do
  for kind in png exr; do
    n=$(grep " $s threads=" "$results" | sed "s/.*$kind=\([0-9a-f]*\).*/\1/" | sort -u | wc -l)
    if [ "$n" -ne 1 ]; then
      echo "matrix: $s.$kind differs between configurations ($n distinct hashes)" >&2
      distinct=1
    fi
  done
done
echo "matrix: $(wc -l < "$results") renders, $(echo $configs | wc -w) configurations, $(( $(date +%s) - start )) s" >&2
if [ "$distinct" -ne 0 ]; then exit 1; fi
echo "matrix: all identical" >&2
