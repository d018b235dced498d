#!/usr/bin/env bash
# Checks an instruction set's copy of the pair sweeps (src/sph/pair_sweeps_<isa>.cpp): its
# object file may define no symbol with external linkage but its entry points in
# sph::sweeps::<isa>. A weak (inline or template) function compiled there for that
# instruction set could otherwise be the copy the linker keeps for every caller, and crash
# a CPU without it.
# Usage: tests/check_isa_object.sh ISA sweeps|empty OBJECT_FILE...   (ISA: avx2, avx512)
set -euo pipefail
isa=$1
expect=$2
shift 2
# Symbols with external linkage: upper-case types, and u, v, w (unique and weak ones).
defined=$(nm -C --defined-only "$@" | awk 'NF >= 3 && ($2 ~ /^[A-Z]$/ || $2 ~ /^[uvw]$/)')
# DW.ref.__gxx_personality_v0: the exception personality's address, the same in every file.
foreign=$(grep -v -e " sph::sweeps::${isa}::" -e ' DW\.ref\.__gxx_personality_v0$' <<<"$defined" || true)
if [[ -n $foreign ]]; then
  echo "check_isa_object: $* defines symbols outside sph::sweeps::${isa}:" >&2
  echo "$foreign" >&2
  exit 1
fi
entries=$(grep -c -e "sph::sweeps::${isa}::density_pairs(" -e "sph::sweeps::${isa}::force_pairs(" \
  -e "sph::sweeps::${isa}::shift_pairs(" -e "sph::sweeps::${isa}::gradient_pairs(" <<<"$defined" || true)
if [[ $expect == sweeps && $entries != 4 ]]; then
  echo "check_isa_object: expected the four entry points in $*, found $entries" >&2
  exit 1
fi
if [[ $expect == empty && -n $defined ]]; then
  echo "check_isa_object: expected no symbols in $* (no ${isa} copy in this configuration)" >&2
  exit 1
fi
echo "check_isa_object: ${isa} $expect: ok (${entries} entry points)"
