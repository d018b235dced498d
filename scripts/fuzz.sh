#!/usr/bin/env bash
# Builds the fuzzers (libFuzzer, AddressSanitizer and UndefinedBehaviorSanitizer, clang++) in
# build-fuzz and runs each for half of SECONDS seconds (default 60):
#   - scene_fuzz (tests/fuzz/scene_fuzz.cpp) on a corpus seeded from assets/scenes/*.toml
#     (each also at a coarse spacing, so that the fuzzer starts inside the scenes it accepts)
#     and tests/fuzz-regressions/;
#   - checkpoint_fuzz (tests/fuzz/checkpoint_fuzz.cpp) on a corpus seeded from
#     tests/fuzz-regressions/checkpoint/ (a real checkpoint, and earlier crashes).
# The corpora grow in build-fuzz/corpus and build-fuzz/checkpoint-corpus from run to run. A
# crash, leak or sanitizer report fails the script and its input is copied to
# tests/fuzz-regressions/ (tests/fuzz-regressions/checkpoint/ for checkpoint_fuzz), which
# fuzz_regressions_test and checkpoint_fuzz_regressions_test replay in the normal build.
# Usage: scripts/fuzz.sh [SECONDS]        (FUZZ_BUILD_DIR=... to build elsewhere)
set -euo pipefail
cd "$(dirname "$0")/.."
DURATION=${1:-60}
BUILD_DIR=${FUZZ_BUILD_DIR:-build-fuzz}
JOBS=${JOBS:-$(nproc)}
mkdir -p "$BUILD_DIR"
# Warnings are not errors here: a clang-only warning elsewhere must not stop the fuzzing.
# No AVX-512 or AVX2 copy of the pair sweeps: the fuzzers read scenes and checkpoints (the
# few steps they run take the baseline copy, the same code), the AVX-512 file alone took
# about 3 of this build's 6 minutes under the sanitizers, and with the AVX2 file the whole
# test command took 30.2 minutes on 2026-12-24 (its budget is 30).
CXX=clang++ cmake -S . -B "$BUILD_DIR" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DSPH_BUILD_FUZZ=ON \
  -DSPH_BUILD_TESTS=OFF -DSPH_BUILD_RENDER=OFF -DSPH_BUILD_BENCH=OFF -DSPH_OPENMP=OFF \
  -DSPH_WERROR=OFF -DSPH_AVX512=OFF -DSPH_AVX2=OFF > "$BUILD_DIR/configure.log" 2>&1 || { cat "$BUILD_DIR/configure.log"; exit 1; }
cmake --build "$BUILD_DIR" -j "$JOBS" --target scene_fuzz checkpoint_fuzz > "$BUILD_DIR/build.log" 2>&1 || {
  cat "$BUILD_DIR/build.log"; exit 1; }

corpus="$BUILD_DIR/corpus"
mkdir -p "$corpus"
for scene in assets/scenes/*.toml; do
  name=$(basename "$scene")
  cp "$scene" "$corpus/$name"
  { echo "#set particles.spacing=0.08"; cat "$scene"; } > "$corpus/coarse_$name"
done
for input in tests/fuzz-regressions/*; do
  if [ -f "$input" ] && [ "$(basename "$input")" != README.md ]; then
    cp "$input" "$corpus/regression_$(basename "$input")"
  fi
done
checkpoint_corpus="$BUILD_DIR/checkpoint-corpus"
mkdir -p "$checkpoint_corpus"
for input in tests/fuzz-regressions/checkpoint/*; do
  if [ -f "$input" ] && [ "$(basename "$input")" != README.md ]; then
    cp "$input" "$checkpoint_corpus/regression_$(basename "$input")"
  fi
done

# fuzz NAME CORPUS REGRESSIONS SECONDS [libFuzzer options]: runs one fuzzer; on a failure
# keeps what it found in REGRESSIONS and fails.
fuzz() {
  local name=$1 corpus=$2 regressions=$3 seconds=$4
  shift 4
  local artifacts="$BUILD_DIR/artifacts-$name" status=0
  mkdir -p "$artifacts"
  "$BUILD_DIR/tests/fuzz/$name" "$corpus" "$@" -max_total_time="$seconds" -timeout=10 \
    -rss_limit_mb=2048 -artifact_prefix="$artifacts/" -print_final_stats=1 \
    > "$BUILD_DIR/$name.log" 2>&1 || status=$?
  grep -E "^#[0-9]+ *DONE|stat::number_of_executed_units|stat::new_units_added" \
    "$BUILD_DIR/$name.log" || true
  if [ "$status" -ne 0 ]; then
    tail -n 60 "$BUILD_DIR/$name.log"
    for found in "$artifacts"/*; do
      if [ -f "$found" ]; then
        cp "$found" "$regressions/" && echo "fuzz: kept $regressions/$(basename "$found")"
      fi
    done
    echo "fuzz: $name failed (exit $status); see $BUILD_DIR/$name.log" >&2
    return 1
  fi
  echo "fuzz: ${seconds} s of $name, no crash"
}

half=$(( (DURATION + 1) / 2 ))
status=0
fuzz scene_fuzz "$corpus" tests/fuzz-regressions "$half" -dict=tests/fuzz/scene.dict \
  -max_len=8192 || status=1
fuzz checkpoint_fuzz "$checkpoint_corpus" tests/fuzz-regressions/checkpoint "$half" \
  -max_len=65536 || status=1
exit "$status"
