#!/usr/bin/env bash
# The scale bench: pbgi's command line, with default options, on generated cities of 1 M, 3 M and
# 10 M triangles (scenes/city/make_city.py) and on Khronos' MetalRoughSpheresNoTextures, at
# 1920 x 1080. Prints per scene: triangles, wall seconds, peak RSS (/usr/bin/time's maximum
# resident set) and bytes per triangle beside the targets, then every number of the stats JSON
# line (--stats-json): the per-stage times and whatever else the renderer reports.
#
# Usage: bench/scale_bench.sh [BUILD_DIR]            (default: build)
#   SIZES="1M 3M 10M"  city sizes (make_city.py --triangles)      SEED=1   the cities' seed
#   WIDTH=1920 HEIGHT=1080                                         TIMEOUT=1800  seconds per render
#   CITY_CACHE=${TMPDIR:-/tmp}/pbgi-city   where generated cities are kept, named by size, seed and
#                                           the generator's hash (so an edited generator regenerates)
# Images and stats go to BUILD_DIR/bench/scale/. MB and GB are 10^6 and 10^9 bytes.
set -euo pipefail

here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
root="$(dirname "$here")"
build="${1:-$root/build}"
pbgi="$build/cli/pbgi"
sizes="${SIZES:-1M 3M 10M}"
seed="${SEED:-1}"
W="${WIDTH:-1920}" H="${HEIGHT:-1080}"
limit="${TIMEOUT:-1800}"
cache="${CITY_CACHE:-${TMPDIR:-/tmp}/pbgi-city}"
out="$build/bench/scale"
generator="$root/scenes/city/make_city.py"

if [[ ! -x "$pbgi" ]]; then
  echo "scale_bench.sh: $pbgi not built (cmake --build $build --target pbgi)" >&2
  exit 1
fi
if [[ ! -x /usr/bin/time ]]; then
  echo "scale_bench.sh: needs /usr/bin/time (GNU time, apt-get install time) for the peak RSS" >&2
  exit 1
fi
mkdir -p "$cache" "$out"
rm -f "$out"/*.json "$out"/*.time

metal="$root/tests/assets/khronos/MetalRoughSpheresNoTextures/glTF-Binary/MetalRoughSpheresNoTextures.glb"

cases=("MetalRoughSpheres|$metal")
hash="$(sha256sum "$generator" | cut -c1-12)"
for size in $sizes; do
  scene="$cache/city_${size}_seed${seed}_${hash}.glb"
  if [[ ! -f "$scene" ]]; then
    echo "generating $scene" >&2
    python3 "$generator" --triangles "$size" --seed "$seed" -o "$cache/partial_$$.glb" >&2
    mv "$cache/partial_$$.glb" "$scene"
  fi
  cases+=("city $size|$scene")
done

for entry in "${cases[@]}"; do
  name="${entry%%|*}" scene="${entry#*|}"
  tag="${name// /_}"
  echo "rendering $name ($scene) at ${W}x${H}" >&2
  set +e
  timeout "$limit" /usr/bin/time -f "%e %M" -o "$out/$tag.time" \
    "$pbgi" "$scene" -o "$out/$tag.png" --width "$W" --height "$H" --stats-json "$out/$tag.json" --quiet
  status=$?
  set -e
  echo "$status" > "$out/$tag.status"
done

python3 - "$out" "$limit" "${cases[@]}" <<'EOF'
import json, os, sys
out, limit, cases = sys.argv[1], sys.argv[2], sys.argv[3:]
targets = {"MetalRoughSpheres": (1.0, 400e6), "city 10M": (8.0, 3.5e9)}
skip = {"frame", "time", "triangles"}
rows, stats_keys = [], []
for entry in cases:
    name = entry.split("|", 1)[0]
    tag = name.replace(" ", "_")
    status = int(open(os.path.join(out, tag + ".status")).read())
    stats = {}
    path = os.path.join(out, tag + ".json")
    if os.path.exists(path):
        lines = open(path).read().splitlines()
        if lines:
            stats = json.loads(lines[-1])
    for k, v in stats.items():
        if k not in skip and isinstance(v, (int, float)) and not isinstance(v, bool) and k not in stats_keys:
            stats_keys.append(k)
    wall = rss = None
    time_path = os.path.join(out, tag + ".time")
    if os.path.exists(time_path):
        fields = open(time_path).read().split()
        if len(fields) >= 2 and fields[-2].replace(".", "").isdigit():
            wall, rss = float(fields[-2]), int(fields[-1]) * 1024
    rows.append((name, status, stats, wall, rss))

def fmt_bytes(b):
    return f"{b / 1e9:.2f} GB" if b >= 1e9 else f"{b / 1e6:.0f} MB"

header = ["scene", "triangles", "wall s", "peak RSS", "B/triangle", "target", "met"]
table = []
for name, status, stats, wall, rss in rows:
    tris = stats.get("triangles")
    target = targets.get(name)
    if status == 124:
        result = f"timed out after {limit} s"
    elif status != 0:
        result = f"failed (exit {status})"
    else:
        result = None
    cells = [name, f"{tris:,}".replace(",", " ") if tris else "-",
             f"{wall:.2f}" if wall is not None and result is None else (result or "-"),
             fmt_bytes(rss) if rss and result is None else "-",
             f"{rss / tris:.0f}" if rss and tris and result is None else "-"]
    if target:
        cells.append(f"<= {target[0]:g} s, <= {fmt_bytes(target[1])}")
        if result is None and wall is not None and rss:
            cells.append("yes" if wall <= target[0] and rss <= target[1] else
                         "no: " + ", ".join(x for x, ok in (("time", wall <= target[0]), ("memory", rss <= target[1])) if not ok))
        else:
            cells.append("no")
    else:
        cells += ["-", "-"]
    table.append(cells)

def show(header, table):
    widths = [max(len(str(r[i])) for r in [header] + table) for i in range(len(header))]
    for r in [header] + table:
        print("  ".join(str(c).ljust(w) if i == 0 else str(c).rjust(w) for i, (c, w) in enumerate(zip(r, widths))).rstrip())
    print()

show(header, table)
stage = [k for k in stats_keys if k.endswith("_s") or k.endswith("_seconds")]
other = [k for k in stats_keys if k not in stage]
def number(v):
    if v is None:
        return "-"
    if isinstance(v, int):
        return str(v)
    return f"{v:.3g}" if abs(v) < 0.01 else f"{v:.2f}"
show(["scene"] + stage + other, [[name] + [number(stats.get(k)) for k in stage + other] for name, _, stats, _, _ in rows])
EOF
