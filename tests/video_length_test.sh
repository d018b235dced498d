#!/usr/bin/env bash
# CTest video_length (tests/cli.cmake): the video of a short run plays for
# frames x playback / fps seconds (ffprobe), at least 3 s with the default playback
# max(1, 3 / t_end), and --playback changes it.
#
# Usage: tests/video_length_test.sh SPH_RENDER WORK_DIR
# Exit codes: 0 as expected; 1 otherwise; 77 (skipped) without ffmpeg or ffprobe.
set -euo pipefail

[ $# -eq 2 ] || { echo "usage: $0 SPH_RENDER WORK_DIR" >&2; exit 1; }
render="$1" work="$2"
root="$(cd "$(dirname "$0")/.." && pwd)"
command -v ffmpeg >/dev/null && command -v ffprobe >/dev/null || { echo "no ffmpeg/ffprobe" >&2; exit 77; }
rm -rf "$work"
mkdir -p "$work"

# check NAME EXPECTED_PLAYBACK [sph-render options...]: run, then compare the duration.
check() {
  local name="$1" playback="$2"
  shift 2
  local out="$work/$name"
  "$render" "$root/assets/scenes/taylor_green.toml" --out "$out" --t-end 0.2 \
    --set particles.spacing=0.05 --set output.width=64 --set output.height=64 \
    --video --no-plot --quiet "$@"
  local frames duration
  frames=$(find "$out/frames" -name 'frame_*.png' | wc -l)
  duration=$(ffprobe -v error -show_entries format=duration -of csv=p=0 "$out/taylor_green.mp4")
  # 30 frames per unit of simulated time, shown for `playback` s per unit.
  awk -v n="$frames" -v p="$playback" -v d="$duration" -v name="$name" 'BEGIN {
    want = n * p / 30
    printf "video_length: %s: %d frames, %.3f s (expected %.3f s)\n", name, n, d, want
    exit !(d > want - 0.05 && d < want + 0.05)
  }'
}
check default 15                  # t_end = 0.2: max(1, 3 / 0.2) = 15 s per unit
check flag 0.5 --playback 0.5     # 60 video frames a second
check scene 2 --set output.playback=2
d=$(ffprobe -v error -show_entries format=duration -of csv=p=0 "$work/default/taylor_green.mp4")
awk -v d="$d" 'BEGIN { exit !(d >= 3) }' || { echo "video_length: default video $d s < 3 s" >&2; exit 1; }
echo "video_length: PASS"
