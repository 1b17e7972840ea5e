# Shell helpers the bench scripts source: wall-clock milliseconds of a command, and medians.

# Prints the milliseconds "$@" takes (its stdout discarded), from bash's clock.
wall_ms() {
  local t0=$EPOCHREALTIME
  "$@" > /dev/null
  local t1=$EPOCHREALTIME
  echo "$(( (${t1/./} - ${t0/./}) / 1000 ))"
}

# The median of the numbers on stdin, one a line.
median() { sort -n | awk '{a[NR] = $1} END {print a[int((NR + 1) / 2)]}'; }
