#!/usr/bin/env bash
# The ceiling of the pair sweeps' arithmetic on this CPU: the throughput of the AVX2
# instructions the blocks of four neighbours spend most on (docs/performance/notes.md,
# "Where the cycles go"): vsqrtpd and vdivpd on 4 doubles (one shared divider unit), and
# vmulpd for scale. Eight independent chains of each, timed by the process's CPU time (so
# time taken by other work on the core is not counted); ns per instruction.
# Needs g++ and an AVX2 CPU; builds into a temporary folder.
# Usage: bench/divider-throughput.sh
set -euo pipefail
grep -qw avx2 /proc/cpuinfo || { echo "divider-throughput: no AVX2 on this CPU" >&2; exit 1; }
work="$(mktemp -d /tmp/sph-divider.XXXXXX)"
trap 'rm -rf "$work"' EXIT
cat > "$work/divider.cpp" <<'CPP'
#include <immintrin.h>
#include <cstdio>
#include <ctime>
template <int kOp>
double ns_per_instruction(long n) {
  __m256d a[8];
  for (int k = 0; k < 8; ++k) a[k] = _mm256_set1_pd(1.0 + k * 1e-3);
  const __m256d b = _mm256_set1_pd(1.0000001);
  const std::clock_t c0 = std::clock();
  for (long i = 0; i < n; ++i)
    for (int k = 0; k < 8; ++k) {
      if constexpr (kOp == 0) a[k] = _mm256_sqrt_pd(a[k]);
      if constexpr (kOp == 1) a[k] = _mm256_div_pd(a[k], b);
      if constexpr (kOp == 2) a[k] = _mm256_mul_pd(a[k], b);
      if constexpr (kOp == 3) a[k] = _mm256_div_pd(_mm256_sqrt_pd(a[k]), b);
    }
  const double s = double(std::clock() - c0) / CLOCKS_PER_SEC;
  double sink = 0;
  for (int k = 0; k < 8; ++k) sink += a[k][0];
  if (sink == 42) std::puts("");
  return s / (n * 8.0) * 1e9;
}
int main() {
  const long n = 20000000;
  for (int round = 0; round < 3; ++round)
    std::printf("ns per instruction on 4 doubles: vsqrtpd %.3f, vdivpd %.3f, vmulpd %.3f; "
                "a vsqrtpd then a vdivpd: %.3f\n",
                ns_per_instruction<0>(n), ns_per_instruction<1>(n), ns_per_instruction<2>(n),
                ns_per_instruction<3>(n));
}
CPP
g++ -O3 -mavx2 "$work/divider.cpp" -o "$work/divider"
echo "divider-throughput: $(sed -n 's/^model name[[:space:]]*: //p' /proc/cpuinfo | head -n 1)"
"$work/divider"
