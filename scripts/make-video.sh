#!/usr/bin/env bash
# Assembles a run's frames into an H.264 video with FFmpeg.
#
# Usage: scripts/make-video.sh [--fps N | --playback S] [--force] [--] DIR [OUT.mp4]
#   DIR        a run folder holding frames/frame_%06d.png (as sph-render writes them)
#   OUT.mp4    the video to write (default DIR/video.mp4); an existing file is refused
#              unless --force is given
#   --playback S  seconds of video per unit of simulated time: the video plays at
#              fps / S frames a second, fps being the frames' own rate (the key "fps" of
#              DIR/run.json, frames per unit of simulated time, else 30). Default: the
#              run's output.playback (in run.json's scene), else max(1, 3 / t_end), so a
#              video lasts max(t_end, 3) s.
#   --fps N    video frames per second, instead of fps / S.
#   --print-fps  print the video frame rate these options give for DIR, and make nothing
#              (scripts/compare-video.sh asks this way).
#   --         the arguments after it are DIR and OUT.mp4 even where they begin with "-".
# Any folder name works: FFmpeg is given only names relative to DIR (frames/frame_%06d.png)
# and an absolute temporary, so no '%', ':' or leading '-' in a name is read as a pattern,
# a protocol or an option. DIR/frames must be a real folder (not a link), and the video is
# written to a new temporary (mktemp) renamed over OUT.mp4, never through a link there.
# Exit codes: 0 made the video; 1 bad usage or input, or FFmpeg failed; 127 no ffmpeg.
set -euo pipefail

die() { echo "make-video: $*" >&2; exit 1; }
usage() { sed -n '2,/^[^#]/{/^#/s/^# \{0,1\}//p;}' "$0"; }

dir="" out="" fps="" playback="" force=0 print_fps=0
while [ $# -gt 0 ]; do
  case "$1" in
    --playback) [ $# -ge 2 ] || die "--playback needs a value"; playback="$2"; shift 2 ;;
    --playback=*) playback="${1#--playback=}"; shift ;;
    --fps) [ $# -ge 2 ] || die "--fps needs a value"; fps="$2"; shift 2 ;;
    --fps=*) fps="${1#--fps=}"; shift ;;
    --force) force=1; shift ;;
    --print-fps) print_fps=1; shift ;;
    -h|--help) usage; exit 0 ;;
    --) shift
        for a in "$@"; do
          if [ -z "$dir" ]; then dir="$a"; elif [ -z "$out" ]; then out="$a"; else die "too many arguments"; fi
        done
        break ;;
    -*) usage >&2; die "unknown option $1" ;;
    *) if [ -z "$dir" ]; then dir="$1"; elif [ -z "$out" ]; then out="$1"; else die "too many arguments"; fi
       shift ;;
  esac
done
[ -n "$dir" ] || { usage >&2; exit 1; }
# A relative name as ./NAME: never read by cd as "-" (the last folder) or through $CDPATH.
case "$dir" in /*) ;; *) dir="./$dir" ;; esac
[ ! -L "$dir/frames" ] || die "$dir/frames is a symbolic link; the frames must be a folder of the run's"
[ -d "$dir/frames" ] || die "no folder $dir/frames"

if ! command -v ffmpeg >/dev/null 2>&1; then
  echo "make-video: ffmpeg not found; install it (Debian: apt-get install ffmpeg, or scripts/install-deps.sh)" >&2
  exit 127
fi

# The frames: frame_NNNNNN.png, numbered from the lowest present, without gaps.
shopt -s nullglob
frames=("$dir"/frames/frame_[0-9][0-9][0-9][0-9][0-9][0-9].png)
[ ${#frames[@]} -gt 0 ] || die "no frames in $dir/frames (expected frame_000000.png ...)"
first=$(basename "${frames[0]}" .png); first=$((10#${first#frame_}))
last=$(basename "${frames[-1]}" .png); last=$((10#${last#frame_}))
count=${#frames[@]}
if [ $((last - first + 1)) -ne "$count" ]; then
  die "frames $first..$last have gaps ($count files); FFmpeg would stop at the first gap"
fi

# The frames' rate in simulated time and the run's playback, from run.json: "FPS PLAYBACK"
# (either may be empty).
run_fps="" run_playback=""
if [ -f "$dir/run.json" ] && [ ! -L "$dir/run.json" ] && command -v python3 >/dev/null 2>&1; then
  rates=$(python3 - "$dir/run.json" <<'PY' 2>/dev/null || true
import json, sys
try:
    import tomllib
except ImportError:
    tomllib = None
run = json.load(open(sys.argv[1]))
fps = run.get("fps") if isinstance(run.get("fps"), (int, float)) and run["fps"] > 0 else None
playback = None
if tomllib is not None and isinstance(run.get("scene_toml"), str):
    try:
        playback = tomllib.loads(run["scene_toml"]).get("output", {}).get("playback")
    except Exception:
        playback = None
t_end = run.get("t_end")
if not isinstance(playback, (int, float)) and isinstance(t_end, (int, float)) and t_end > 0:
    playback = max(1.0, 3.0 / t_end)
print(fps if fps is not None else "-", playback if playback is not None else "-")
PY
)
  read -r run_fps run_playback <<< "$rates" || true
elif [ -f "$dir/run.json" ] && [ ! -L "$dir/run.json" ]; then
  run_fps=$(sed -n 's/^  "fps"[[:space:]]*:[[:space:]]*\([0-9.eE+-]*\).*/\1/p' "$dir/run.json" | head -n 1)
fi
[ "$run_fps" = "-" ] && run_fps=""
[ "$run_playback" = "-" ] && run_playback=""
if [ -n "$fps" ] && [ -n "$playback" ]; then die "give --fps or --playback, not both"; fi
if [ -n "$playback" ]; then
  awk -v p="$playback" 'BEGIN { exit !(p + 0 > 0) }' || die "bad playback '$playback'"
fi
if [ -z "$fps" ]; then
  [ -n "$playback" ] || playback="${run_playback:-1}"
  fps=$(awk -v r="${run_fps:-30}" -v p="$playback" 'BEGIN { printf "%.9g", r / p }')
fi
awk -v f="$fps" 'BEGIN { exit !(f + 0 > 0) }' || die "bad frame rate '$fps'"
if [ "$print_fps" -eq 1 ]; then echo "$fps"; exit 0; fi

[ -n "$out" ] || out="$dir/video.mp4"
case "$out" in /*) ;; *) out="./$out" ;; esac
if [ -e "$out" ] && [ "$force" -ne 1 ]; then
  die "$out exists; pass --force to overwrite it"
fi
if [ -L "$out" ] || { [ -e "$out" ] && [ ! -f "$out" ]; }; then
  die "$out is a link, a folder or a special file; a video is written only over a plain file"
fi
# The absolute folders of the frames and of the video ("x" keeps a name's trailing newline
# through the command substitution).
abs_dir() { local d; d=$(cd -- "$1" && pwd -P && echo x) || return 1; printf '%s' "${d%$'\n'x}"; }
frames_dir=$(abs_dir "$dir") || die "cannot enter $dir"
out_dir=$(abs_dir "$(dirname -- "$out")") || die "cannot enter the folder of $out"
out_name=$(basename -- "$out"; echo x); out_name=${out_name%$'\n'x}
out="$out_dir/$out_name"
# FFmpeg writes to a new temporary in the same folder (mktemp: a new file, O_EXCL), renamed
# on success, so that no truncated video ever lies under the final name and nothing is
# written through a link; it is removed on failure or a signal. FFmpeg runs in the
# background so that a SIGINT or SIGTERM sent to this script (sph-render passes its own on)
# is handled at once: FFmpeg is stopped and waited for.
# The traps come first, and the cleanup removes this script's temporaries by its pid, so a
# signal that comes while mktemp runs leaves none either.
ffmpeg_pid=""
cleanup() { rm -f -- "$out_dir"/.partial-$$-*.mp4; }
on_signal() {
  if [ -n "$ffmpeg_pid" ]; then kill -TERM "$ffmpeg_pid" 2>/dev/null || true; wait "$ffmpeg_pid" 2>/dev/null || true; fi
  cleanup
  exit "$1"
}
trap cleanup EXIT
trap 'on_signal 130' INT
trap 'on_signal 143' TERM
tmp=$(mktemp -p "$out_dir" ".partial-$$-XXXXXXXX.mp4") || die "cannot create a temporary in $out_dir"

# libx264 with yuv420p needs even sizes: the scale filter rounds down to even. The input
# pattern is relative to the frames' folder, which FFmpeg runs in.
(cd -- "$frames_dir" && exec ffmpeg -nostdin -hide_banner -loglevel error -y \
  -framerate "$fps" -start_number "$first" -i "frames/frame_%06d.png" \
  -vf "scale=trunc(iw/2)*2:trunc(ih/2)*2" \
  -c:v libx264 -pix_fmt yuv420p -crf 18 -preset medium -movflags +faststart \
  "$tmp") &
ffmpeg_pid=$!
status=0
wait "$ffmpeg_pid" || status=$?
ffmpeg_pid=""
[ "$status" -eq 0 ] || die "ffmpeg failed (exit $status)"
chmod 644 -- "$tmp" || true
# -T: OUT is the file to replace, never a folder to move the video into.
mv -fT -- "$tmp" "$out" || die "cannot rename $tmp to $out"
trap - EXIT

seconds=$(awk -v n="$count" -v f="$fps" 'BEGIN { printf "%.3f", n / f }')
if [ -n "$run_fps" ]; then
  span=$(awk -v r="$run_fps" -v f="$fps" 'BEGIN { v = f / r; printf "one second of video = %g unit%s of simulated time", v, (v == 1 ? "" : "s") }')
else
  span="frame rate $fps (no fps in $dir/run.json: simulated time per second unknown)"
fi
echo "make-video: wrote $out: $count frames ($first..$last) at $fps fps, $seconds s; $span"
