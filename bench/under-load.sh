#!/usr/bin/env bash
# sph-render on a machine that is not quiet: the two cases of docs/PERFORMANCE.md's "Under
# load", measured by one command.
#   1. one core kept busy by another process (a shell busy loop pinned to the last CPU with
#      taskset): 1 thread against 2 threads;
#   2. two 2-thread runs at once against the same two runs one after the other (wall time
#      from the first start to the last end).
# First the same runs without load of ours, for scale. The case: assets/scenes/taylor_green_plain.toml
# at --spacing (default 0.0025: 184,800 particles), --steps steps (default 200), --no-render.
# Prints particle-steps/s (run.json's time-step loop) and wall seconds (the whole process)
# with the CPU model. Exits non-zero only when a run fails, never on a timing.
#
# Usage: bench/under-load.sh [--spacing S] [--steps N] [--build DIR]
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
spacing=0.0025 steps=200 build="$root/build"
while [ $# -gt 0 ]; do
  case "$1" in
    --spacing) spacing="$2"; shift 2 ;;
    --steps) steps="$2"; shift 2 ;;
    --build) build="$2"; shift 2 ;;
    -h|--help) sed -n '2,/^[^#]/{/^#/s/^# \{0,1\}//p;}' "$0"; exit 0 ;;
    *) echo "under-load: unknown option $1" >&2; exit 2 ;;
  esac
done
render="$build/src/app/sph-render"
[ -x "$render" ] || { echo "under-load: no $render; build first (scripts/build.sh)" >&2; exit 1; }
scene="$root/assets/scenes/taylor_green_plain.toml"
work="$(mktemp -d /tmp/sph-under-load.XXXXXX)"
busy_pid=""
cleanup() {
  [ -n "$busy_pid" ] && kill "$busy_pid" 2> /dev/null || true
  rm -rf "$work"
}
trap cleanup EXIT

now() { date +%s.%N; }
# run NAME THREADS: one sph-render run into $work/NAME (its stderr kept on failure).
run() {
  "$render" "$scene" --out "$work/$1" --force --no-render --no-plot --quiet --threads "$2" \
    --set particles.spacing="$spacing" --steps "$steps" 2> "$work/$1.err" || {
    echo "under-load: run $1 failed:" >&2; cat "$work/$1.err" >&2; return 1; }
}
# rate NAME: run.json's particle-steps/s, in millions, the most threads a step ran on,
# the count of the last steps and how often it changed (src/app/thread_governor.hpp).
rate() {
  /usr/bin/python3 -c 'import json,sys; r=json.load(open(sys.argv[1]))
print("%.2f M particle-steps/s (%d particles, %d threads; %d at the end, %d changes)" %
      (r["particle_steps_per_second"] / 1e6, r["particles"], r["threads"],
       r["threads_at_end"], r["thread_changes"]))' "$work/$1/run.json"
}
# The load average before a section: other work on the machine shows in every figure.
load() { echo "(load average before: $(cut -d' ' -f1-3 /proc/loadavg))"; }
seconds() { /usr/bin/python3 -c 'import sys; print("%.2f" % (float(sys.argv[2]) - float(sys.argv[1])))' "$@"; }

cpus=$(nproc)
model=$(sed -n 's/^model name[[:space:]]*: //p' /proc/cpuinfo | head -n 1)
echo "under-load: ${model:-unknown CPU}, $cpus CPUs; $render"
echo "under-load: taylor_green_plain.toml, spacing $spacing, $steps steps, --no-render"
env | grep -E '^(OMP_|GOMP_)' | sed 's/^/under-load: environment: /' || true

run warmup 1

echo "-- no load of ours $(load)"
for t in 1 2; do
  run "quiet$t" "$t"
  echo "no load of ours, $t thread(s): $(rate "quiet$t")"
done

echo "-- one core busy: a busy loop on CPU $((cpus - 1)) $(load)"
if command -v taskset > /dev/null; then
  taskset -c "$((cpus - 1))" sh -c 'while :; do :; done' &
else
  sh -c 'while :; do :; done' &
fi
busy_pid=$!
sleep 0.5
for t in 1 2; do
  run "busy$t" "$t"
  echo "one core busy, $t thread(s): $(rate "busy$t")"
done
kill "$busy_pid"
wait "$busy_pid" 2> /dev/null || true
busy_pid=""

echo "-- two 2-thread runs $(load)"
t0=$(now)
run seq_a 2
run seq_b 2
t1=$(now)
echo "one after the other: $(seconds "$t0" "$t1") s in all; $(rate seq_a); $(rate seq_b)"
t0=$(now)
run par_a 2 &
pid_a=$!
run par_b 2 &
pid_b=$!
status=0
wait "$pid_a" || status=1
wait "$pid_b" || status=1
t1=$(now)
[ "$status" -eq 0 ] || exit 1
echo "at once: $(seconds "$t0" "$t1") s in all; $(rate par_a); $(rate par_b)"
