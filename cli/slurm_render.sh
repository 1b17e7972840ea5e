#!/bin/sh
# Renders a sequence as a Slurm job array: one task per range of --chunk frames, each task one
# `pbgi --frames A:B` run writing its frames under the names a single run would give them.
#
#   cli/slurm_render.sh --frames 0:239 --chunk 24 [--pbgi PATH] [--wait] [--sbatch "ARGS"] -- SCENE [pbgi options]
#
# Every frame is solved from scratch by default, so any split gives exactly the images of one
# run. With --coherence the script adds --keyframe-interval CHUNK (unless the options name one;
# CHUNK must then be a multiple of it): every task starts at a key frame, so its frames are
# bit-identical to the same frames of one long run with the same key frames. Prints the job id;
# with --wait, waits for the array to finish and exits non-zero if any task failed (sbatch
# --wait). Each task's stderr goes to slurm-<job>_<task>.out in the current folder (sbatch's
# default), or where --sbatch "-o ..." says.
set -eu

usage() {
  echo "usage: cli/slurm_render.sh --frames A:B --chunk N [--pbgi PATH] [--wait] [--sbatch ARGS] -- SCENE [pbgi options]" >&2
  exit 2
}
die() {
  echo "slurm_render: error: $*" >&2
  exit 1
}

frames="" chunk="" wait="" sbatch_args=""
pbgi="$(cd "$(dirname "$0")/.." && pwd)/build/cli/pbgi"
while [ $# -gt 0 ]; do
  case "$1" in
    --frames) [ $# -ge 2 ] || usage; frames=$2; shift 2 ;;
    --chunk) [ $# -ge 2 ] || usage; chunk=$2; shift 2 ;;
    --pbgi) [ $# -ge 2 ] || usage; pbgi=$2; shift 2 ;;
    --sbatch) [ $# -ge 2 ] || usage; sbatch_args=$2; shift 2 ;;
    --wait) wait=--wait; shift ;;
    --) shift; break ;;
    *) usage ;;
  esac
done
[ $# -ge 1 ] && [ -n "$frames" ] && [ -n "$chunk" ] || usage
first=${frames%%:*} last=${frames##*:}
case "$first:$last:$chunk" in
  *[!0-9:]* | :* | *::* | *:) die "--frames $frames --chunk $chunk: need whole numbers A:B and N" ;;
esac
[ "$first" -le "$last" ] || die "--frames $frames: A is after B"
[ "$chunk" -ge 1 ] || die "--chunk $chunk: must be at least 1"
[ -x "$pbgi" ] || die "$pbgi: not an executable (build it, or name it with --pbgi)"
command -v sbatch > /dev/null || die "sbatch: not found (Debian: apt-get install slurm-client)"

# With --coherence, tasks start at key frames: chunks aligned to multiples of CHUNK.
coherence="" keyframes=""
previous=""
for arg in "$@"; do
  [ "$arg" = "--coherence" ] && coherence=yes
  [ "$previous" = "--keyframe-interval" ] && keyframes=$arg
  previous=$arg
done
extra=""
if [ -n "$coherence" ]; then
  if [ -z "$keyframes" ]; then
    extra="--keyframe-interval $chunk"
  elif [ $((chunk % keyframes)) -ne 0 ]; then
    die "--chunk $chunk: must be a multiple of --keyframe-interval $keyframes, so that every task starts at a key frame"
  fi
fi

# Task t covers [max(first, base + t * chunk), min(last, base + (t + 1) * chunk - 1)], base the
# multiple of chunk at or below first.
base=$((first / chunk * chunk))
tasks=$(((last - base) / chunk + 1))

# The task's command: pbgi with its frame range, the user's arguments quoted as given.
quoted=""
for arg in "$@"; do
  quoted="$quoted '$(printf '%s' "$arg" | sed "s/'/'\\\\''/g")'"
done
script=$(cat <<EOF
#!/bin/sh
set -eu
t=\${SLURM_ARRAY_TASK_ID:?not a Slurm array task}
a=\$(($base + t * $chunk)); [ \$a -ge $first ] || a=$first
b=\$(($base + (t + 1) * $chunk - 1)); [ \$b -le $last ] || b=$last
exec '$pbgi'$quoted --frames \$a:\$b $extra
EOF
)
# shellcheck disable=SC2086
printf '%s\n' "$script" | sbatch --parsable --job-name=pbgi --array=0-$((tasks - 1)) $wait $sbatch_args
