// The pair sweeps for AVX2 (pair_sweeps.hpp). CMake compiles this file with -mavx2 (and
// never with FMA contraction) where the target is x86-64 and the build is optimised
// (SPH_AVX2_SWEEPS); elsewhere it defines nothing and pair_sweeps::available(avx2) is false.
#ifdef SPH_AVX2_SWEEPS
#define SPH_SWEEP_ISA avx2
#include "pair_sweeps.inl"
#endif
