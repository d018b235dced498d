// The pair sweeps for AVX-512 (pair_sweeps.hpp). CMake compiles this file with -mavx512f
// -mavx512vl -mavx512dq (and never with FMA contraction) where the target is x86-64 and the
// build is optimised (SPH_AVX512_SWEEPS); elsewhere it defines nothing and
// pair_sweeps::available(avx512) is false. Its blocks of four go through the loops' bodies
// two at a time (pair_sweeps.inl, BlockQueue), with the other copies' bits.
#ifdef SPH_AVX512_SWEEPS
#define SPH_SWEEP_ISA avx512
#include "pair_sweeps.inl"
#endif
