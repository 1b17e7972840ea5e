#!/bin/sh
# Integration test of cli/slurm_render.sh on a real scheduler: starts a private single-node
# Slurm cluster on this machine (munged, slurmctld and slurmd from Debian, on their own socket,
# ports and folders under the build tree, as root), renders a short --coherence sequence as a
# job array of two tasks, and compares every frame, byte for byte, with one local run of the
# same frames. Stops every daemon it started, whatever happens.
#   tests/cli/slurm_test.sh PBGI_PROGRAM SOURCE_DIR WORK_DIR
set -eu
pbgi=$1 source_dir=$2 work=$3

fail() {
  echo "slurm_test: FAIL: $*" >&2
  for log in "$work"/log/*.log "$work"/array/task_*.log; do
    [ -f "$log" ] && { echo "--- $log" >&2; tail -n 20 "$log" >&2; }
  done
  exit 1
}
for tool in munged slurmctld slurmd sbatch sinfo; do
  command -v "$tool" > /dev/null || fail "$tool not found (.ci/install-deps installs munge, slurmctld, slurmd, slurm-client)"
done

rm -rf "$work"
mkdir -p "$work/munge" "$work/state" "$work/spool" "$work/log" "$work/array" "$work/local"
chmod 700 "$work/munge"
stop() {
  pids=""
  for pidfile in "$work/slurmd.pid" "$work/slurmctld.pid" "$work/munge/munged.pid"; do
    [ -f "$pidfile" ] && pids="$pids $(cat "$pidfile")"
  done
  for pid in $pids; do kill "$pid" 2> /dev/null || true; done
  # (Gone before the test ends, so that nothing of it outlives the test)
  for _ in $(seq 50); do
    alive=""
    for pid in $pids; do kill -0 "$pid" 2> /dev/null && alive=yes; done
    [ -z "$alive" ] && break
    sleep 0.1
  done
}
trap stop EXIT INT TERM

# munge: its own key and socket
dd if=/dev/urandom of="$work/munge/munge.key" bs=1024 count=1 2> /dev/null
chmod 600 "$work/munge/munge.key"
munged --force -S "$work/munge/sock" --key-file="$work/munge/munge.key" --log-file="$work/log/munged.log" \
  --pid-file="$work/munge/munged.pid" --seed-file="$work/munge/seed" || fail "munged did not start"

# Slurm: one node (this machine), one partition, ports from this process's id
port=$((20000 + ($$ % 20000) * 2))
cat > "$work/slurm.conf" <<EOF
ClusterName=pbgi-test
SlurmctldHost=localhost
SlurmctldPort=$port
SlurmdPort=$((port + 1))
AuthType=auth/munge
AuthInfo=socket=$work/munge/sock
CredType=cred/munge
SlurmUser=root
SlurmdUser=root
StateSaveLocation=$work/state
SlurmdSpoolDir=$work/spool
SlurmctldPidFile=$work/slurmctld.pid
SlurmdPidFile=$work/slurmd.pid
SlurmctldLogFile=$work/log/slurmctld.log
SlurmdLogFile=$work/log/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU
MpiDefault=none
ReturnToService=2
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
SwitchType=switch/none
NodeName=localhost CPUs=2 State=UNKNOWN
PartitionName=pbgi Nodes=localhost Default=YES MaxTime=INFINITE State=UP
EOF
export SLURM_CONF="$work/slurm.conf"
slurmctld -f "$SLURM_CONF" || fail "slurmctld did not start"
slurmd -f "$SLURM_CONF" || fail "slurmd did not start"
tries=0
until sinfo -h -o %T 2> /dev/null | grep -q idle; do
  tries=$((tries + 1))
  [ $tries -le 60 ] || fail "the node did not come up in 30 s"
  sleep 0.5
done

# The same sequence locally and as an array job of two tasks (frames 0-3 and 4-7), key frames
# every 2 frames: inside each task too, so that the tasks' frames match only if pbgi restarts
# the solve at every key frame as the local run does
scene="$source_dir/scenes/two_rooms/two_rooms.gltf"
options="--fps 4 --width 32 --height 32 --samples 400 --coherence 1 --keyframe-interval 2 --quiet"
# shellcheck disable=SC2086
"$pbgi" "$scene" $options --frames 0:7 -o "$work/local/f.png" || fail "the local run failed"
# shellcheck disable=SC2086
timeout 300 "$source_dir/cli/slurm_render.sh" --frames 0:7 --chunk 4 --wait --pbgi "$pbgi" \
  --sbatch "-o $work/array/task_%a.log" -- "$scene" $options -o "$work/array/f.png" > "$work/job.txt" ||
  fail "the array job failed"

frames=0
for local in "$work"/local/f_*.png; do
  name=$(basename "$local")
  [ -f "$work/array/$name" ] || fail "the array job wrote no $name"
  cmp -s "$local" "$work/array/$name" || fail "$name differs between the array job and the local run"
  frames=$((frames + 1))
done
[ $frames -eq 8 ] || fail "expected 8 frames, found $frames"
tasks=$(ls "$work"/array/task_*.log | wc -l)
[ "$tasks" -eq 2 ] || fail "expected 2 array tasks, found $tasks logs"
echo "slurm_test: job $(cat "$work/job.txt"): 8 frames from 2 array tasks, each identical to the local run"
