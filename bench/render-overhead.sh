#!/usr/bin/env bash
# The renderer's cost in a real run: with the default cadence, frames (drawn on their own
# render thread, encoded on the writer's) should add at most 20 % to the run time of the
# default scene compared with --no-render. Runs the default scene (assets/scenes/taylor_green.toml, 512 x 512 field
# frames at output.fps = 30 per unit of simulated time) with and without frames and prints
# both wall times -- the whole process (start-up, renderer set-up and the last PNG writes
# included) and run.json's wall_seconds (the time-step loop) -- and their ratios. Each run
# is repeated and the fastest kept, so a stray load spike does not decide the figure.
#
# Usage: bench/render-overhead.sh [BUILD_DIR] [--t-end T] [--repeat N] [--threads N]
#   BUILD_DIR  a build with the renderer; default build/
#   --t-end T  simulated time (default: the scene's t_end = 2, ~2700 steps, 61 frames;
#              0.5 gives a quicker, less favourable figure: the early steps are cheaper)
#   --repeat N runs of each kind (default 3)
#   --threads N  sph-render --threads (default: sph-render's, all cores)
#   --limit R  the ratio to pass (default 1.2)
# Prints a table and "ratio ... limit R: PASS|FAIL"; exit 0 on PASS, 1 on FAIL or error.
# On a machine shared with other work the figure is noisy: the fastest of N runs is kept.
set -euo pipefail

root="$(cd "$(dirname "$0")/.." && pwd)"
build="$root/build" t_end=() repeat=3 threads=() limit=1.2
while [ $# -gt 0 ]; do
  case "$1" in
    --t-end) t_end=(--t-end "$2"); shift 2 ;;
    --repeat) repeat="$2"; shift 2 ;;
    --threads) threads=(--threads "$2"); shift 2 ;;
    --limit) limit="$2"; shift 2 ;;
    -h|--help) sed -n '2,/^[^#]/{/^#/s/^# \{0,1\}//p;}' "$0"; exit 0 ;;
    -*) echo "render-overhead: unknown option $1" >&2; exit 1 ;;
    *) build="$1"; shift ;;
  esac
done
render="$build/src/app/sph-render"
[ -x "$render" ] || { echo "render-overhead: no $render; build first" >&2; exit 1; }
scene="$root/assets/scenes/taylor_green.toml"
work="$(mktemp -d "${TMPDIR:-/tmp}/render-overhead.XXXXXX")"
trap 'rm -rf "$work"' EXIT

now() { date +%s.%N; }
# json_number FILE KEY: a top-level number of run.json.
json_number() { sed -n "s/^  \"$2\": \([-0-9.eE+]*\),\{0,1\}$/\1/p" "$1"; }
min() { awk -v a="$1" -v b="$2" 'BEGIN { print (b == "" || a + 0 < b + 0) ? a : b }'; }

best_process_none="" best_loop_none="" best_process_frames="" best_loop_frames="" frames=0 steps=0 time=0
for run in $(seq 1 "$repeat"); do
  for kind in none frames; do
    out="$work/$kind-$run"
    extra=(--no-render)
    [ "$kind" = frames ] && extra=()
    start=$(now)
    "$render" "$scene" --out "$out" "${t_end[@]}" --no-plot --quiet "${threads[@]}" "${extra[@]}"
    end=$(now)
    process=$(awk -v a="$start" -v b="$end" 'BEGIN { printf "%.3f", b - a }')
    loop=$(json_number "$out/run.json" wall_seconds)
    steps=$(json_number "$out/run.json" steps)
    time=$(json_number "$out/run.json" time)
    [ "$kind" = frames ] && frames=$(json_number "$out/run.json" frames)
    printf 'render-overhead: run %d %-6s process %7.3f s  loop %7.3f s\n' "$run" "$kind" "$process" "$loop"
    if [ "$kind" = none ]; then
      best_process_none=$(min "$process" "$best_process_none"); best_loop_none=$(min "$loop" "$best_loop_none")
    else
      best_process_frames=$(min "$process" "$best_process_frames"); best_loop_frames=$(min "$loop" "$best_loop_frames")
    fi
    rm -rf "$out"
  done
done

echo "render-overhead: $scene, t = $(printf %g "$time"), $steps steps, $frames frames (512 x 512), fastest of $repeat"
awk -v limit="$limit" -v pn="$best_process_none" -v pf="$best_process_frames" -v ln="$best_loop_none" -v lf="$best_loop_frames" 'BEGIN {
  printf "%-22s %12s %12s %8s\n", "wall time [s]", "--no-render", "frames", "ratio"
  printf "%-22s %12.3f %12.3f %8.3f\n", "process (date)", pn, pf, pf / pn
  printf "%-22s %12.3f %12.3f %8.3f\n", "loop (run.json)", ln, lf, lf / ln
  ratio = pf / pn
  printf "ratio %.3f (whole process), limit %g: %s\n", ratio, limit, ratio <= limit ? "PASS" : "FAIL"
  exit ratio <= limit ? 0 : 1
}'
