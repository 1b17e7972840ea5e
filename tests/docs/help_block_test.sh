#!/bin/sh
# The usage block of a markdown page (docs/command-line.md) must be `pbgi --help`, verbatim: the
# lines between "<!-- pbgi --help: begin -->" and "<!-- pbgi --help: end -->", less the code fence
# that wraps them. With --update it rewrites the block from the program instead of comparing.
#
# Usage: tests/docs/help_block_test.sh PBGI DOC.md [--update]
set -eu
pbgi=$1 doc=$2 mode=${3:-check}
begin='<!-- pbgi --help: begin -->'
end='<!-- pbgi --help: end -->'
regenerate="tests/docs/help_block_test.sh build/cli/pbgi $doc --update"

[ "$(grep -c -x -F -e "$begin" "$doc")" = 1 ] && [ "$(grep -c -x -F -e "$end" "$doc")" = 1 ] || {
  echo "$doc: needs exactly one line '$begin' and one '$end' around the usage block" >&2; exit 1; }

tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
"$pbgi" --help > "$tmp/help" || { echo "$pbgi --help failed" >&2; exit 1; }
# A real usage text, so that an empty block cannot equal an empty help.
grep -q '^usage: pbgi' "$tmp/help" || { echo "$pbgi --help does not start with a usage line" >&2; exit 1; }

if [ "$mode" = --update ]; then
  awk -v b="$begin" -v e="$end" -v help="$tmp/help" '
    $0 == b { print; print "```"; while ((getline line < help) > 0) print line; print "```"; skip = 1; next }
    $0 == e { skip = 0 }
    !skip { print }' "$doc" > "$tmp/doc"
  cat "$tmp/doc" > "$doc"
  echo "$doc: usage block rewritten from $pbgi --help"
  exit 0
fi

# The block: the lines strictly between the markers, without the fence lines.
awk -v b="$begin" -v e="$end" '$0 == e { inside = 0 } inside && $0 !~ /^```/ { print } $0 == b { inside = 1 }' \
  "$doc" > "$tmp/block"
if ! diff -u "$tmp/block" "$tmp/help" > "$tmp/diff"; then
  echo "$doc: the usage block differs from '$pbgi --help' (- the page, + the program):" >&2
  cat "$tmp/diff" >&2
  echo "regenerate it with: $regenerate" >&2
  exit 1
fi
echo "$doc: usage block = $pbgi --help ($(wc -l < "$tmp/help") lines)"
