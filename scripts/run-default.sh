#!/usr/bin/env bash
# README command 1: on a fresh Debian 12 machine, installs what sph2d needs, builds it, and
# renders the default scene (the assignment's inviscid Taylor-Green vortex) to frames,
# diagnostics.csv, diagnostics.png, run.json and a video in OUT (default out/taylor_green).
# Usage: scripts/run-default.sh [OUT] [extra sph-render options, e.g. --force]
set -euo pipefail
cd "$(dirname "$0")/.."
OUT=${1:-out/taylor_green}
shift || true
scripts/install-deps.sh
# A fresh tree is configured without the tests and benchmarks; an existing one keeps its
# settings (so running this after scripts/test.sh does not switch the tests off).
if [ ! -f build/CMakeCache.txt ]; then
  scripts/build.sh -DSPH_BUILD_TESTS=OFF -DSPH_BUILD_BENCH=OFF
else
  cmake --build build --target sph-render -j "$(nproc)"
fi
./build/src/app/sph-render assets/scenes/taylor_green.toml --out "$OUT" --video "$@"
echo "run-default: outputs in $OUT (frames/, diagnostics.csv, diagnostics.png, run.json, video)"
