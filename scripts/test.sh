#!/usr/bin/env bash
# README command 2: on a fresh Debian 12 machine, installs what sph2d needs, builds it with
# the tests (warnings as errors), checks formatting, and runs the whole test suite three
# ways: the release build; the same suite under AddressSanitizer + UndefinedBehaviorSanitizer
# (+ LeakSanitizer; the `sanitize` preset's build, in build-sanitize); and a minute of the
# scene fuzzer (scripts/fuzz.sh, clang++, build-fuzz). About 20 minutes on 2 cores (19 min
# 40 s on a fresh clone on an Intel Xeon; 28.7 min on a fresh clone on an AMD EPYC, Zen 5,
# 2026-12-24: release build 281 s, its tests 106 s, validation 43 s, benchmarks 5 s, sanitized
# build 744 s, its tests 262 s, fuzzing 282 s; the sanitized build's pair_sweeps_baseline.cpp
# took 327 CPU seconds of it, 86 since its UBSan pointer checks are left out: see
# src/sph/CMakeLists.txt).
# 2026-12-25, same machine, fresh clone: 21.7 min in all (release build 300 s, its tests 103 s,
# mutation quick subset 135 s, validation 42 s, benchmarks 5 s, sanitized build 306 s, its
# tests 216 s, fuzzing 194 s), before the quick subset and the fuzz build went to -O1 (55 s
# and about 45 s less); then 19.0 min (release build 279 s, its tests 93 s, mutation quick
# subset 53 s, validation 40 s, benchmarks 5 s, sanitized build 297 s, its tests 224 s,
# fuzzing 145 s).
# Usage: scripts/test.sh
set -euo pipefail
cd "$(dirname "$0")/.."
JOBS=${JOBS:-$(nproc)}
# Each phase's start, in seconds since this script started (for the 30-minute budget).
phase() { echo "test.sh: ${SECONDS} s: $*"; }
phase install
scripts/install-deps.sh
scripts/check-format.sh
# The mutation list still names text that is in the code (a second; no build: the full
# check, scripts/mutation-check.sh, rebuilds per mutation and stays out of this command).
scripts/mutation-check.sh --names-only
phase release build
scripts/build.sh -DSPH_BUILD_TESTS=ON -DSPH_BUILD_BENCH=ON
phase release tests
(cd build && ctest --output-on-failure -j "$JOBS" --timeout 900)

# The quick subset of the mutation check (scripts/mutations.txt's "quick" entries, each put
# into a scratch copy that builds only its tests; about a minute): each must be caught.
# scripts/validate.sh runs the whole list.
phase mutation check, quick subset
MUTATION_DIR=build/mutation-quick scripts/mutation-check.sh --quick

# The validation experiments in their short form (small resolutions, no PySPH; a few
# minutes): every chart and table of docs/VALIDATION.md is regenerated, into build/.
phase validation, short form
BUILD_DIR=build scripts/validate.sh --quick

# The benchmarks in their short form (10k and 40k particles, a few seconds): the parts'
# Google Benchmark, the end-to-end runs and docs/PERFORMANCE.md's report, into build/.
phase benchmarks, short form
BUILD_DIR=build bench/performance.sh --quick

# The same suite under the sanitizers (3-10x slower), less the EGL twins of the shear-layer
# reference frames: the EGL context code is the same for every scene (the Taylor-Green and
# dam-break twins run it here), and each shear-layer frame costs about 8 s under the
# sanitizers. The release run above runs them all. Without the AVX-512 and AVX2 copies of
# the pair sweeps (as scripts/fuzz.sh): under the sanitizers GCC 12 takes about 5 and 3
# minutes over those two files, and the baseline copy, which these tests run instead, makes
# the same blocks of four over the same addresses (as two SSE2 halves), so the sanitizers
# see the same loads and stores but the AVX-512 copy's two-block calls; the release run
# checks both copies' bits against the baseline's on a CPU that has them. Less, too, the
# two tests that plant every kind of link under every name of a run folder (81 runs of
# sph-render each, refused before a step): the checks they drive are those of the
# RunFolder tests and of the other RunFolderProcess tests, which run here.
phase sanitized build
BUILD_DIR=build-sanitize scripts/build.sh -DCMAKE_BUILD_TYPE=RelWithDebInfo -DSPH_SANITIZE=ON \
  -DSPH_BUILD_TESTS=ON -DSPH_BUILD_BENCH=OFF -DSPH_AVX512=OFF -DSPH_AVX2=OFF
phase sanitized tests
(cd build-sanitize && ctest --output-on-failure -j "$JOBS" --timeout 900 \
  -E '^reference_egl[.]shear_layer-|^RunFolderProcess[.]PlantedEntries')

phase fuzzing
scripts/fuzz.sh "${FUZZ_SECONDS:-60}"
phase done
