#!/bin/sh
# Every relative link of every markdown file in the repository resolves: [text](path) and
# ![alt](path) name a file or folder of the repository, and a #anchor (alone, or after a .md
# path) names a heading of that page, slugged as GitHub does for ASCII headings (lower case,
# punctuation dropped, spaces to hyphens, -1, -2 ... for repeats). Links inside code spans and
# fenced code blocks are not links; http(s) and mailto links are not checked.
#
# Usage: tests/docs/links_test.sh SOURCE_DIR
set -eu
root=$1
cd "$root"
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT

# The repository's files: git's list when this is a clone, else every file outside build folders.
if git rev-parse --is-inside-work-tree > /dev/null 2>&1; then
  git ls-files --cached --others --exclude-standard > "$tmp/files"
else
  find . -type f ! -path './.git/*' ! -path './build*' | sed 's|^\./||' > "$tmp/files"
fi
# Third-party files (third_party/, the test assets' licences) are kept as their authors wrote them.
grep -v -e '^third_party/' -e '^tests/assets/' "$tmp/files" | grep '\.md$' > "$tmp/pages" || true
[ -s "$tmp/pages" ] || { echo "links_test: no markdown files found under $root" >&2; exit 1; }

LC_ALL=C awk -v files="$tmp/files" '
function normalize(path,   n, parts, out, i, k) {
  n = split(path, parts, "/"); k = 0
  for (i = 1; i <= n; i++) {
    if (parts[i] == "" || parts[i] == ".") continue
    if (parts[i] == "..") { if (k == 0) return "../" ; k--; continue }
    out[++k] = parts[i]
  }
  path = ""
  for (i = 1; i <= k; i++) path = path (i > 1 ? "/" : "") out[i]
  return path
}
function slug(text,   s) {
  s = tolower(text)
  gsub(/[^a-z0-9 _-]/, "", s)
  gsub(/ /, "-", s)
  return s
}
BEGIN {
  while ((getline f < files) > 0) {
    exists[f] = 1
    # every folder above a file exists too
    d = f
    while (sub(/\/[^\/]*$/, "", d)) exists[d] = 1
  }
}
FNR == 1 { fence = 0; delete seen; page = FILENAME; dir = page; if (!sub(/\/[^\/]*$/, "", dir)) dir = "" }
/^[ ]*(```|~~~)/ { fence = !fence; next }
fence { next }
/^#+ / {
  h = $0; sub(/^#+ +/, "", h); sub(/ +#+ *$/, "", h); gsub(/`/, "", h)
  # a link in a heading shows its text
  while (match(h, /\[[^]]*\]\([^)]*\)/)) {
    t = substr(h, RSTART + 1); t = substr(t, 1, index(t, "]") - 1)
    h = substr(h, 1, RSTART - 1) t substr(h, RSTART + RLENGTH)
  }
  a = slug(h)
  if (a in seen) { seen[a]++; a = a "-" seen[a] } else seen[a] = 0
  anchors[page "#" a] = 1
}
{
  line = $0
  gsub(/``[^`]*``/, "", line); gsub(/`[^`]*`/, "", line)
  while (match(line, /\]\([^) ]+( +"[^"]*")?\)/)) {
    target = substr(line, RSTART + 2, RLENGTH - 3)
    sub(/ +"[^"]*"$/, "", target)
    line = substr(line, RSTART + RLENGTH)
    if (target ~ /^[a-z]+:/ || target ~ /^\/\//) continue
    links[++nlinks] = page ":" FNR ": " target
    anchor = ""; path = target
    if (i = index(target, "#")) { anchor = substr(target, i + 1); path = substr(target, 1, i - 1) }
    resolved = (path == "") ? page : normalize((dir == "" ? "" : dir "/") path)
    check_path[nlinks] = resolved; check_anchor[nlinks] = anchor
  }
}
END {
  bad = 0
  for (i = 1; i <= nlinks; i++) {
    p = check_path[i]; a = check_anchor[i]
    if (!(p in exists)) { print links[i] ": no such file or folder in the repository (" p ")" > "/dev/stderr"; bad++; continue }
    if (a != "" && p ~ /\.md$/ && !((p "#" a) in anchors)) {
      print links[i] ": " p " has no heading whose anchor is #" a > "/dev/stderr"; bad++
    }
  }
  if (nlinks == 0) { print "links_test: no links found at all" > "/dev/stderr"; exit 1 }
  if (bad) { printf "links_test: %d of %d relative links do not resolve\n", bad, nlinks > "/dev/stderr"; exit 1 }
  printf "links_test: %d relative links resolve\n", nlinks
}' $(cat "$tmp/pages")
