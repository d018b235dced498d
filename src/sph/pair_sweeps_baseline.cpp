// The pair sweeps for baseline x86-64 (or any other target): pair_sweeps.hpp.
#define SPH_SWEEP_ISA baseline
#include "pair_sweeps.inl"
