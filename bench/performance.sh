#!/usr/bin/env bash
# docs/PERFORMANCE.md's figures, rerun by one command: builds the release tree (scripts/build.sh), runs
# the Google Benchmark of the core's parts (build/bench/sph_bench), the end-to-end
# benchmark (bench/end_to_end.py: sph-render over N = 10k..1M with 1 and 2 threads), and,
# in full mode where the LAMMPS binary is there, sph2d and LAMMPS side by side
# (bench/peer_lammps.py: alternating rounds, 1 and 2 threads/ranks, the default and the
# matched configuration; LMP=path picks the binary, default /tmp/peer-lammps/build/lmp_sph,
# built once by the peer's build.sh, never here), and writes docs/PERFORMANCE.md with its
# charts and CSVs (bench/performance_report.py). Without LAMMPS the document says so and
# prints no ratio. About 6 minutes on 2 cores (5.7 on the AMD EPYC of 2026-12-24, LAMMPS included). Run it on a quiet machine: the figures are
# the fastest of --repeat runs, but a machine busy with other work still slows every run.
#
# Usage: bench/performance.sh [--quick] [--repeat N] [--out-dir DIR]
#   --quick      10k and 40k particles only, one run each, parts at 10k, no LAMMPS; into
#                build/performance unless --out-dir is given (the test suite's short form)
#   --repeat N   runs per end-to-end case, and rounds side by side with LAMMPS (default 3)
#   --out-dir D  where PERFORMANCE.md and performance/ go (default docs)
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
cd "$root"
quick=0 repeat=3 out_dir=""
while [ $# -gt 0 ]; do
  case "$1" in
    --quick) quick=1; shift ;;
    --repeat) repeat="$2"; shift 2 ;;
    --out-dir) out_dir="$2"; shift 2 ;;
    -h|--help) sed -n '2,/^[^#]/{/^#/s/^# \{0,1\}//p;}' "$0"; exit 0 ;;
    *) echo "performance: unknown option $1" >&2; exit 2 ;;
  esac
done
BUILD_DIR=${BUILD_DIR:-build}
if [ "$quick" -eq 1 ]; then
  out_dir=${out_dir:-$BUILD_DIR/performance}
else
  out_dir=${out_dir:-docs}
fi
# Configure where the tree is missing or has the benchmarks off (its other settings stay),
# then bring both binaries up to date: never a stale one.
if ! grep -qs '^SPH_BUILD_BENCH:BOOL=ON' "$BUILD_DIR/CMakeCache.txt"; then
  cmake -S . -B "$BUILD_DIR" -DCMAKE_BUILD_TYPE=Release -DSPH_BUILD_BENCH=ON > /dev/null
fi
cmake --build "$BUILD_DIR" --target sph-render sph_bench -j "$(nproc)"
work="$BUILD_DIR/performance-work"
mkdir -p "$work" "$out_dir"

if [ "$quick" -eq 1 ]; then
  filter='particles:10000/'
  min_time=0.05
  repetitions=1
  e2e=(--quick)
  command="bench/performance.sh --quick"
else
  filter='.'
  min_time=0.3
  repetitions=3
  e2e=(--repeat "$repeat")
  command="bench/performance.sh --repeat $repeat"
fi
"$BUILD_DIR/bench/sph_bench" --benchmark_filter="$filter" --benchmark_min_time="$min_time" \
  --benchmark_repetitions="$repetitions" \
  --benchmark_out="$work/sph_bench.csv" --benchmark_out_format=csv
/usr/bin/python3 bench/end_to_end.py --build "$BUILD_DIR" --out "$work/end_to_end.csv" "${e2e[@]}"
peer=()
if [ "$quick" -eq 0 ]; then
  /usr/bin/python3 bench/peer_lammps.py --build "$BUILD_DIR" --out "$work/peer_lammps.csv" \
    --rounds "$repeat" --lmp "${LMP:-/tmp/peer-lammps/build/lmp_sph}"
  peer=(--peer "$work/peer_lammps.csv")
fi
/usr/bin/python3 bench/performance_report.py --end-to-end "$work/end_to_end.csv" \
  --parts "$work/sph_bench.csv" "${peer[@]}" --out-dir "$out_dir" --command "$command"
