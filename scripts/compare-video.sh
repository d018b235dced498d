#!/usr/bin/env bash
# Two or more runs' frames side by side in one H.264 video, each under its label: one
# method against another, frame by frame.
#
# Usage: scripts/compare-video.sh OUT.mp4 DIR1 DIR2 [DIR...] [--label TEXT]... [--fps N |
#                                 --playback S] [--force]
#   OUT.mp4      the video to write; an existing file is refused unless --force is given
#   DIRk         run folders holding frames/frame_%06d.png (as sph-render writes them)
#   --label TEXT the label of the next run folder without one, in order (default: the
#                folder's name); drawn above its frames in DejaVu Sans
#   --fps N, --playback S  the video's rate, as scripts/make-video.sh takes them; default:
#                the first run's (its fps and output.playback, from its run.json)
# The runs are scaled to the first one's frame height and stacked left to right; a run with
# fewer frames holds its last one. Labels and names are passed to FFmpeg as files and
# arguments, never through a shell.
# Exit codes: 0 made the video; 1 bad usage or input, or FFmpeg failed; 127 no ffmpeg.
set -euo pipefail

die() { echo "compare-video: $*" >&2; exit 1; }
usage() { sed -n '2,/^[^#]/{/^#/s/^# \{0,1\}//p;}' "$0"; }

here="$(cd "$(dirname "$0")" && pwd)"
font="${SPH_FONT:-/usr/share/fonts/truetype/dejavu/DejaVuSans.ttf}"
out="" dirs=() labels=() rate=() force=0
while [ $# -gt 0 ]; do
  case "$1" in
    --label) [ $# -ge 2 ] || die "--label needs a value"; labels+=("$2"); shift 2 ;;
    --fps|--playback) [ $# -ge 2 ] || die "$1 needs a value"; rate=("$1" "$2"); shift 2 ;;
    --force) force=1; shift ;;
    -h|--help) usage; exit 0 ;;
    -*) usage >&2; die "unknown option $1" ;;
    *) if [ -z "$out" ]; then out="$1"; else dirs+=("$1"); fi; shift ;;
  esac
done
[ -n "$out" ] && [ ${#dirs[@]} -ge 2 ] || { usage >&2; die "needs OUT.mp4 and two or more run folders"; }
[ ${#labels[@]} -le ${#dirs[@]} ] || die "more labels (${#labels[@]}) than run folders (${#dirs[@]})"
if [ -e "$out" ] && [ "$force" -ne 1 ]; then die "$out exists; pass --force to overwrite it"; fi
if ! command -v ffmpeg >/dev/null 2>&1; then
  echo "compare-video: ffmpeg not found; install it (Debian: apt-get install ffmpeg, or scripts/install-deps.sh)" >&2
  exit 127
fi
[ -r "$font" ] || die "no font $font (fonts-dejavu-core; or set SPH_FONT)"

# The video's frame rate: the first run's, as make-video.sh would make its video.
fps=$("$here/make-video.sh" "${dirs[0]}" --print-fps "${rate[@]}") || die "no frame rate for ${dirs[0]}"

work=$(mktemp -d "${TMPDIR:-/tmp}/compare-video.XXXXXX")
tmp=""
ffmpeg_pid=""
cleanup() { rm -rf -- "$work"; [ -z "$tmp" ] || rm -f -- "$tmp"; }
on_signal() {
  if [ -n "$ffmpeg_pid" ]; then kill -TERM "$ffmpeg_pid" 2>/dev/null || true; wait "$ffmpeg_pid" 2>/dev/null || true; fi
  cleanup
  exit "$1"
}
trap cleanup EXIT
trap 'on_signal 130' INT
trap 'on_signal 143' TERM

# Inputs: each run's frames, numbered from its first; its label in a file of our own
# (drawtext reads the text from it, so no character of a label is filter syntax).
inputs=() graph="" stack=""
height=""
for k in "${!dirs[@]}"; do
  dir="${dirs[$k]}"
  shopt -s nullglob
  frames=("$dir"/frames/frame_[0-9][0-9][0-9][0-9][0-9][0-9].png)
  shopt -u nullglob
  [ ${#frames[@]} -gt 0 ] || die "no frames in $dir/frames"
  first=$(basename "${frames[0]}" .png); first=$((10#${first#frame_}))
  if [ -z "$height" ]; then
    height=$(ffprobe -v error -select_streams v:0 -show_entries stream=height -of csv=p=0 "${frames[0]}" 2>/dev/null || true)
    [[ "$height" =~ ^[0-9]+$ ]] || height=512
  fi
  label="${labels[$k]:-$(basename -- "$(cd -- "$dir" && pwd)")}"
  printf '%s' "$label" > "$work/label$k.txt"
  # "./" keeps a folder named like an option from being read as one.
  case "$dir" in /*) pattern="$dir" ;; *) pattern="./$dir" ;; esac
  inputs+=(-framerate "$fps" -start_number "$first" -i "$pattern/frames/frame_%06d.png")
  band=$(( (height / 12 + 1) / 2 * 2 ))  # the label's band, even [pixels]
  graph+="[$k:v]scale=-2:$height,pad=iw:ih+$band:0:$band:color=0x141414,"
  graph+="drawtext=fontfile=$font:textfile=$work/label$k.txt:expansion=none:fontcolor=white:"
  graph+="fontsize=$((band * 6 / 10)):x=(w-text_w)/2:y=($band-text_h)/2[v$k];"
  stack+="[v$k]"
done
graph+="${stack}hstack=inputs=${#dirs[@]},scale=trunc(iw/2)*2:trunc(ih/2)*2[out]"

out_dir=$(dirname -- "$out")
tmp="$out_dir/.partial-$$-$(basename -- "$out")"
case "$tmp" in -*) tmp="./$tmp" ;; esac
ffmpeg -nostdin -hide_banner -loglevel error -y "${inputs[@]}" \
  -filter_complex "$graph" -map "[out]" \
  -c:v libx264 -pix_fmt yuv420p -crf 18 -preset medium -movflags +faststart "$tmp" &
ffmpeg_pid=$!
status=0
wait "$ffmpeg_pid" || status=$?
ffmpeg_pid=""
[ "$status" -eq 0 ] || die "ffmpeg failed (exit $status)"
mv -f -- "$tmp" "$out" || die "cannot rename $tmp to $out"
tmp=""
echo "compare-video: wrote $out: ${#dirs[@]} runs side by side at $fps fps"
