#!/usr/bin/env bash
# Checks the AVX2 copy of the pair sweeps (src/sph/pair_sweeps_avx2.cpp): its object file
# may define no symbol with external linkage but its three entry points in sph::sweeps::avx2.
# A weak (inline or template) function compiled there for AVX2 could otherwise be the copy
# the linker keeps for every caller, and crash a CPU without AVX2.
# Usage: tests/check_isa_object.sh sweeps|empty OBJECT_FILE...
set -euo pipefail
expect=$1
shift
# Symbols with external linkage: upper-case types, and u, v, w (unique and weak ones).
defined=$(nm -C --defined-only "$@" | awk 'NF >= 3 && ($2 ~ /^[A-Z]$/ || $2 ~ /^[uvw]$/)')
# DW.ref.__gxx_personality_v0: the exception personality's address, the same in every file.
foreign=$(grep -v -e ' sph::sweeps::avx2::' -e ' DW\.ref\.__gxx_personality_v0$' <<<"$defined" || true)
if [[ -n $foreign ]]; then
  echo "check_isa_object: $* defines symbols outside sph::sweeps::avx2:" >&2
  echo "$foreign" >&2
  exit 1
fi
entries=$(grep -c -e 'sph::sweeps::avx2::density_pairs(' -e 'sph::sweeps::avx2::force_pairs(' \
  -e 'sph::sweeps::avx2::shift_pairs(' <<<"$defined" || true)
if [[ $expect == sweeps && $entries != 3 ]]; then
  echo "check_isa_object: expected the three entry points in $*, found $entries" >&2
  exit 1
fi
if [[ $expect == empty && -n $defined ]]; then
  echo "check_isa_object: expected no symbols in $* (no AVX2 copy in this configuration)" >&2
  exit 1
fi
echo "check_isa_object: $expect: ok (${entries} entry points)"
