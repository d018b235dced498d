#!/usr/bin/env bash
# Reruns every validation experiment through the real sph-render binary, writes CSVs and
# PNG charts into docs/validation/ and regenerates docs/VALIDATION.md from them (with any
# hand-maintained docs/validation/*.md sections included). Nothing in the document is typed
# by hand. See scripts/validation/ (validate.py runs, plots.py charts, report.py writes).
#
# Usage: scripts/validate.sh [--quick] [--out DIR] [--jobs N] [--no-pysph] [--no-install]
#                            [--no-mutations]
#   --quick       small resolutions, a few minutes; writes to $BUILD_DIR/validation-quick
#                 (not docs/) and skips PySPH, so scripts/test.sh can run it
#   --out DIR     write DIR/VALIDATION.md and DIR/validation/ (default: docs)
#   --jobs N      runs at a time, one thread each (default: nproc)
#   --no-pysph    do not run PySPH side by side (the charts then say so)
#   --no-install  do not call scripts/install-deps.sh --validation
#   --no-mutations  do not run the full mutation check after the experiments (the full
#                 run does: scripts/mutation-check.sh, one rebuild per entry of
#                 scripts/mutations.txt, about 40 minutes; --quick never does)
# Environment: BUILD_DIR (default build/) holds src/app/sph-render; it is built (Release)
# if missing. Full run: ~30 min on 2 cores.
# Exit 1 (after the report is written) when a run that must complete did not: any run of
# Taylor-Green, its variants and shifting, and the standing wave (validate.py,
# MUST_COMPLETE); the stability map, the failure modes and the conservation, time-step and
# work-precision charts show runs that diverge by design.
set -euo pipefail
cd "$(dirname "$0")/.."
BUILD_DIR="${BUILD_DIR:-build}"
QUICK=0; OUT=""; JOBS="$(nproc)"; PYSPH=yes; INSTALL=1; MUTATIONS=1
while [ $# -gt 0 ]; do
  case "$1" in
    --quick) QUICK=1 ;;
    --out) OUT="$2"; shift ;;
    --jobs) JOBS="$2"; shift ;;
    --no-pysph) PYSPH=no ;;
    --no-install) INSTALL=0 ;;
    --no-mutations) MUTATIONS=0 ;;
    -h | --help) sed -n '2,25p' "$0"; exit 0 ;;
    *) echo "validate.sh: unknown option '$1'" >&2; exit 2 ;;
  esac
  shift
done
if [ "$QUICK" -eq 1 ]; then
  OUT="${OUT:-$BUILD_DIR/validation-quick}"; PYSPH=no; MODE=(--quick); INSTALL=0; MUTATIONS=0
  WORK="$BUILD_DIR/validation-runs-quick"
else
  OUT="${OUT:-docs}"; MODE=()
  WORK="$BUILD_DIR/validation-runs"
fi
if [ "$INSTALL" -eq 1 ] && [ "$PYSPH" = yes ]; then
  scripts/install-deps.sh --validation || echo "validate.sh: warning: install-deps.sh --validation failed; PySPH may be missing"
fi
BIN="$BUILD_DIR/src/app/sph-render"
if [ ! -f "$BUILD_DIR/CMakeCache.txt" ]; then
  cmake -S . -B "$BUILD_DIR" -DCMAKE_BUILD_TYPE=Release -DSPH_BUILD_TESTS=OFF -DSPH_BUILD_BENCH=OFF
fi
cmake --build "$BUILD_DIR" --target sph-render -j "$(nproc)"
rm -rf "$WORK"
ARGS=("${MODE[@]}" --binary "$BIN" --out "$OUT" --workdir "$WORK" --jobs "$JOBS" --pysph "$PYSPH"
      --command "scripts/validate.sh${MODE:+ --quick}")
status=0
/usr/bin/python3 scripts/validation/validate.py "${ARGS[@]}" || status=$?
# The full mutation check: every entry of scripts/mutations.txt must be caught by its tests
# (scripts/test.sh runs the names check and the quick subset only).
if [ "$MUTATIONS" -eq 1 ]; then
  scripts/mutation-check.sh || status=1
fi
exit "$status"
