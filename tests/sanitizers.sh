#!/bin/sh
# The sanitizer stage, run after the README's test command (docs/fuzzing.md has what it runs and how
# long it takes):
#  1. build-asan/: the whole tree with clang, AddressSanitizer and UndefinedBehaviorSanitizer
#     (-fno-sanitize-recover=undefined), -O1 -g, and the fuzz harnesses (fuzz/run.sh build with
#     -DPBGI_FUZZ=ON); the whole ctest suite runs there, any report failing its test;
#  2. build-tsan/: the threaded tests' executables with ThreadSanitizer, and the tests that run
#     pools of up to 8 threads (thread pool, rasterizer, solver, hierarchy, subsurface,
#     tessellation, determinism, frame coherence, sequences) run there, any report failing;
#  3. each libFuzzer harness for $PBGI_FUZZ_SECONDS (default 30) seconds on its corpus.
# Run from anywhere; exits non-zero at the first failing stage.
set -eu
root=$(cd "$(dirname "$0")/.." && pwd)
cd "$root"
seconds=${PBGI_FUZZ_SECONDS:-30}
start=$(date +%s)
stamp() { echo "sanitizers.sh: $1 after $(($(date +%s) - start)) s"; }

# 1. ASan + UBSan. LeakSanitizer runs at exit of every test program (detect_leaks=1).
export PBGI_FUZZ_BUILD="$root/build-asan"
fuzz/run.sh build
stamp "build-asan built"
ASAN_OPTIONS=halt_on_error=1:abort_on_error=1:detect_leaks=1:detect_stack_use_after_return=1 \
UBSAN_OPTIONS=halt_on_error=1:abort_on_error=1:print_stacktrace=1 \
  ctest --test-dir build-asan -j2 --output-on-failure --timeout 1500
stamp "ctest under ASan and UBSan passed"

# 2. TSan. OpenImageIO (a system library, not instrumented) is only linked by the executables
# that read or write image files; of the tests chosen here only the program's sequences write
# images, from one thread.
cmake -S . -B build-tsan -DCMAKE_C_COMPILER=clang -DCMAKE_CXX_COMPILER=clang++ -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  "-DCMAKE_CXX_FLAGS=-fsanitize=thread" "-DCMAKE_C_FLAGS=-fsanitize=thread" \
  "-DCMAKE_EXE_LINKER_FLAGS=-fsanitize=thread" "-DCMAKE_SHARED_LINKER_FLAGS=-fsanitize=thread" \
  "-DCMAKE_CXX_FLAGS_RELWITHDEBINFO=-O1 -g -DNDEBUG" "-DCMAKE_C_FLAGS_RELWITHDEBINFO=-O1 -g -DNDEBUG" >/dev/null
cmake --build build-tsan -j2 --target core_tests raster_tests gi_tests subdivision_tests shading_tests cli_tests
stamp "build-tsan built"
threaded='^(Thread pool|Rasterizer: identical fragments|Determinism|Limit tessellation: 1, 2, 3 and 4 threads|Subsurface: bit-identical|Hierarchy: the same bits for any thread count|Hierarchy: the clusters. radiance|glTF subdivision: a deforming cage|Frame coherence|Program: a sequence|Program: --coherence sequences)'
TSAN_OPTIONS="halt_on_error=1:abort_on_error=1:second_deadlock_stack=1" \
  ctest --test-dir build-tsan -j1 --output-on-failure --timeout 1500 -R "$threaded"
stamp "threaded tests under TSan passed"

# 3. A short run of every fuzz harness in build-asan.
fuzz/run.sh "$seconds"
stamp "fuzz harnesses passed"
