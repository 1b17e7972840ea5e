#!/bin/sh
# Runs the libFuzzer harnesses of fuzz/ (docs/fuzzing.md).
#
#   fuzz/run.sh SECONDS [HARNESS...]   each harness (default: all five) for SECONDS, one after the
#                                      other; prints per harness its executions, coverage (cov:
#                                      edges, ft: features) and findings; exits 1 on any finding
#   fuzz/run.sh build                  configures and builds the whole tree only
#
# The build is $PBGI_FUZZ_BUILD (default build-fuzz/), configured here with clang when it has no
# CMakeCache.txt: -DPBGI_FUZZ=ON, so every target has ASan, UBSan and libFuzzer's coverage, at
# -O1 -g. tests/sanitizers.sh runs the test suite in the same build. Each harness keeps what it
# learns in $WORK/fuzz-corpus/HARNESS/ ($WORK is $PBGI_FUZZ_WORK, default the build folder) and
# starts from it and from the seeds, which are linked, not copied, from the test assets
# (seed_files below); findings are written to $WORK/fuzz-findings/HARNESS/ (crash-*, leak-*,
# timeout-*, oom-*), libFuzzer's output to $WORK/fuzz-findings/HARNESS.log.
set -eu
root=$(cd "$(dirname "$0")/.." && pwd)
build=${PBGI_FUZZ_BUILD:-$root/build-fuzz}
work=${PBGI_FUZZ_WORK:-$build}
all="gltf obj texture options pipeline"

configure_and_build() {
  if [ ! -f "$build/CMakeCache.txt" ]; then
    cmake -S "$root" -B "$build" -DCMAKE_C_COMPILER=clang -DCMAKE_CXX_COMPILER=clang++ -DPBGI_FUZZ=ON \
      -DCMAKE_BUILD_TYPE=RelWithDebInfo "-DCMAKE_CXX_FLAGS_RELWITHDEBINFO=-O1 -g -DNDEBUG" \
      "-DCMAKE_C_FLAGS_RELWITHDEBINFO=-O1 -g -DNDEBUG" >/dev/null
  fi
  cmake --build "$build" -j2 "$@" >"$build/fuzz-build.log" 2>&1 || { cat "$build/fuzz-build.log" >&2; exit 1; }
}

# The seed files of a harness, one per line, from the repository.
seed_files() {
  case $1 in
    gltf | pipeline)
      # Files under 300 KB (64 KB for the whole pipeline, which renders each input): the larger
      # ones would set libFuzzer's maximum input length, and every run, that high.
      limit=$([ "$1" = gltf ] && echo 300k || echo 64k)
      find "$root/tests/assets" "$root/scenes" \( -name '*.gltf' -o -name '*.glb' \) -size -"$limit" ;;
    obj) find "$root/tests/assets/opensubdiv" "$root/tests/assets/obj" "$root/tests/assets/bad" "$root/fuzz/corpus/obj" -name '*.obj' -o -name '*.mtl' ;;
    texture) find "$root/tests/assets" \( -name '*.png' -o -name '*.jpg' -o -name '*.jpeg' \) -size -300k ;;
    options) find "$root/fuzz/corpus/options" -type f ;;
  esac
}

if [ "${1:-}" = build ]; then
  configure_and_build
  exit 0
fi
[ $# -ge 1 ] || { echo "usage: fuzz/run.sh SECONDS [HARNESS...] | fuzz/run.sh build" >&2; exit 2; }
seconds=$1
shift
harnesses=${*:-$all}
targets=""
for h in $harnesses; do targets="$targets fuzz_$h"; done
# shellcheck disable=SC2086
configure_and_build --target $targets

# Any sanitizer report is a finding; libFuzzer itself stops at the first (and checks for leaks).
export ASAN_OPTIONS="${ASAN_OPTIONS:-halt_on_error=1:abort_on_error=1:detect_leaks=1}"
export UBSAN_OPTIONS="${UBSAN_OPTIONS:-halt_on_error=1:abort_on_error=1:print_stacktrace=1}"
status=0
for h in $harnesses; do
  corpus="$work/fuzz-corpus/$h" seeds="$work/fuzz-seeds/$h" findings="$work/fuzz-findings/$h"
  rm -rf "$seeds"
  mkdir -p "$corpus" "$seeds" "$findings"
  n=0
  for f in $(seed_files "$h"); do
    n=$((n + 1))
    ln -s "$f" "$seeds/$n-$(basename "$f")"
  done
  dict=""
  case $h in
    gltf | pipeline) dict="-dict=$root/fuzz/gltf.dict" ;;
    obj) dict="-dict=$root/fuzz/obj.dict" ;;
  esac
  log="$work/fuzz-findings/$h.log"
  touch "$log.start"  # findings newer than it are this run's; earlier ones stay for inspection
  # shellcheck disable=SC2086
  "$build/fuzz/fuzz_$h" -max_total_time="$seconds" -rss_limit_mb=2048 -timeout=120 -print_final_stats=1 \
    -artifact_prefix="$findings/" $dict "$corpus" "$seeds" >"$log" 2>&1 || true
  executions=$(sed -n 's/^stat::number_of_executed_units: *//p' "$log" | tail -n 1)
  coverage=$(grep -o 'cov: [0-9]* ft: [0-9]*' "$log" | tail -n 1)
  # (libFuzzer's slow-unit-* files, inputs over 10 s, are not findings.)
  found=$(find "$findings" -type f -newer "$log.start" \( -name 'crash-*' -o -name 'leak-*' -o -name 'timeout-*' -o -name 'oom-*' \) | wc -l)
  echo "fuzz_$h: ${executions:-?} executions (at most ${seconds} s: a finding stops it), ${coverage:-no coverage line}, findings: $found ($findings/, log $log)"
  [ "$found" -eq 0 ] && [ -n "$executions" ] || status=1
done
exit $status
