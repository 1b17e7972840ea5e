#!/bin/sh
# The library as a user gets it (docs/library.md): installs this build into a fresh prefix,
# builds examples/render_scene against that prefix alone in a fresh build folder, runs it, and
# checks its images: written, lit, and the same pixels as the pbgi program's for the same scene
# and size (PNG and EXR, so the installed float image module is loaded from the prefix too).
#   tests/install/install_test.sh CMAKE CXX_COMPILER "EXTRA_FLAGS" BUILD_DIR SOURCE_DIR PBGI_PROGRAM WORK_DIR
set -eu
cmake=$1 cxx=$2 flags=$3 build=$4 source=$5 pbgi=$6 work=$7

fail() {
  echo "install_test: FAIL: $*" >&2
  exit 1
}
rm -rf "$work"
mkdir -p "$work"
prefix=$work/prefix

# Install
"$cmake" --install "$build" --prefix "$prefix" > "$work/install.log" || { cat "$work/install.log" >&2; fail "cmake --install"; }
for file in lib/cmake/pbgi/pbgiConfig.cmake lib/cmake/pbgi/pbgiConfigVersion.cmake include/pbgi/shading/renderer.h \
            lib/libpbgi_shading.a lib/pbgi/libpbgi_float_image_module.so; do
  [ -f "$prefix/$file" ] || fail "cmake --install did not install $file"
done

# Build the example against the prefix: nothing of the source or build tree on its command lines
"$cmake" -S "$source/examples/render_scene" -B "$work/example-build" -DCMAKE_BUILD_TYPE=Release \
  -DCMAKE_PREFIX_PATH="$prefix" -DCMAKE_CXX_COMPILER="$cxx" -DCMAKE_CXX_FLAGS="$flags" \
  -DCMAKE_EXE_LINKER_FLAGS="$flags" -DCMAKE_EXPORT_COMPILE_COMMANDS=ON > "$work/configure.log" 2>&1 ||
  { cat "$work/configure.log" >&2; fail "configuring examples/render_scene against $prefix"; }
"$cmake" --build "$work/example-build" -j2 > "$work/build.log" 2>&1 || { cat "$work/build.log" >&2; fail "building examples/render_scene"; }
commands=$work/example-build/compile_commands.json
includes=$(awk '{ for (i = 1; i <= NF; i++) if ($i == "-I" || $i == "-isystem") print $(i + 1); else if ($i ~ /^-I/) print substr($i, 3) }' "$commands" | sort -u)
echo "$includes" | grep -q -x "$prefix/include/pbgi" || fail "the example is not compiled with -I $prefix/include/pbgi: $commands"
for dir in $includes; do
  case $dir in
    "$prefix"/*) ;;
    "$source" | "$source"/* | "$build" | "$build"/*) fail "the example is compiled with $dir, of the source or build tree" ;;
  esac
done
example=$work/example-build/render_scene
grep -q "$prefix/lib/pbgi/libpbgi_float_image_module.so" "$example" || fail "$example does not name the installed float image module"
if grep -q "$build/core/" "$example"; then fail "$example names a file of the build tree's core/"; fi

# Render the built-in Cornell box with the example and with the program, as PNG and as EXR
cd "$work"
"$example" example.png - 96 72 || fail "render_scene example.png - 96 72"
"$example" example.exr - 96 72 || fail "render_scene example.exr - 96 72"
"$pbgi" --quiet --width 96 --height 72 -o program.png || fail "pbgi --width 96 --height 72 -o program.png"
"$pbgi" --quiet --width 96 --height 72 -o program.exr || fail "pbgi --width 96 --height 72 -o program.exr"

# Lit: the walls, not only the light, are well above black (the mean over the image of its
# channels' averages is the Cornell box's 40 of 255 at this size)
avg=$(oiiotool example.png --printstats | sed -n 's/.*Stats Avg: *//p' | head -n 1)
[ -n "$avg" ] || fail "oiiotool --printstats gave no average for example.png"
echo "$avg" | awk '{ exit !(($1 + $2 + $3) / 3 >= 10) }' ||
  fail "example.png is not lit: its channels' averages are $avg (of 255)"

# The same pixels (decoded, exactly: a difference of 0 passes, any other fails)
for ext in png exr; do
  idiff -q -fail 0 -failpercent 0 -warn 0 "program.$ext" "example.$ext" > "idiff-$ext.log" 2>&1 ||
    { cat "idiff-$ext.log" >&2; fail "example.$ext differs from the program's program.$ext (in $work)"; }
done
echo "install_test: the installed package builds examples/render_scene; its images equal the program's (channel averages $avg)"
