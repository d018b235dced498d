#!/usr/bin/env bash
# CTest compare_video (tests/cli.cmake): scripts/compare-video.sh puts two runs side by side
# in one video: its width is the sum of theirs, its height theirs plus the label band, it
# lasts as long as the longer run, and a label that looks like shell or filter text is
# drawn, never run.
#
# Usage: tests/compare_video_test.sh SPH_RENDER WORK_DIR
# Exit codes: 0 as expected; 1 otherwise; 77 (skipped) without ffmpeg or ffprobe.
set -euo pipefail

[ $# -eq 2 ] || { echo "usage: $0 SPH_RENDER WORK_DIR" >&2; exit 1; }
render="$1" work="$2"
root="$(cd "$(dirname "$0")/.." && pwd)"
command -v ffmpeg >/dev/null && command -v ffprobe >/dev/null || { echo "no ffmpeg/ffprobe" >&2; exit 77; }
rm -rf "$work"
mkdir -p "$work"
cd "$work"

for run in a:0.1 b:0.2; do
  "$render" "$root/assets/scenes/taylor_green.toml" --out "${run%%:*}" --t-end "${run#*:}" \
    --set particles.spacing=0.05 --set output.width=64 --set output.height=64 --no-plot --quiet
done
frames_b=$(find b/frames -name 'frame_*.png' | wc -l)
label="it's; \$(touch PWNED) 100% :x=1"
"$root/scripts/compare-video.sh" both.mp4 a b --label "$label" --fps 10
[ ! -e PWNED ] || { echo "compare_video: a label was run" >&2; exit 1; }
probe() { ffprobe -v error -select_streams v:0 -count_frames -show_entries "stream=$1" -of csv=p=0 both.mp4; }
width=$(probe width) height=$(probe height) frames=$(probe nb_read_frames)
echo "compare_video: ${width}x${height}, $frames frames (run b: $frames_b)"
[ "$width" -eq 128 ] || { echo "compare_video: width $width, expected 64 + 64" >&2; exit 1; }
[ "$height" -gt 64 ] && [ "$height" -le 80 ] || { echo "compare_video: height $height, expected 64 + a band" >&2; exit 1; }
[ "$frames" -eq "$frames_b" ] || { echo "compare_video: $frames frames, expected $frames_b" >&2; exit 1; }
# Refusals: one run only; an existing video without --force.
if "$root/scripts/compare-video.sh" one.mp4 a 2>/dev/null; then echo "compare_video: one run accepted" >&2; exit 1; fi
if "$root/scripts/compare-video.sh" both.mp4 a b 2>/dev/null; then echo "compare_video: overwrote without --force" >&2; exit 1; fi
echo "compare_video: PASS"
