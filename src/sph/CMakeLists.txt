add_library(sph_core
  config.cpp
  conservation.cpp
  lattice.cpp
  neighbor_grid.cpp
  particles.cpp
  diagnostics.cpp
  forces.cpp
  pair_sweeps_baseline.cpp
  shifting.cpp
  simulation.cpp
  vorticity.cpp
  walls.cpp
)
add_library(sph::core ALIAS sph_core)
target_include_directories(sph_core PUBLIC ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(sph_core PRIVATE sph_warnings)
# No errno from sqrt: lets the pair sweeps' sqrt vectorise (the core never reads errno).
target_compile_options(sph_core PRIVATE -fno-math-errno)
if(SPH_OPENMP)
  target_link_libraries(sph_core PUBLIC OpenMP::OpenMP_CXX)
else()
  target_compile_options(sph_core PRIVATE -fopenmp-simd)
endif()

# The pair sweeps again for AVX2 and for AVX-512 (F, VL, DQ; two blocks of four a register:
# pair_sweeps.inl BlockSink), chosen at run time where the CPU has them (pair_sweeps.hpp):
# on x86-64, in optimised builds (at -O0 the header functions they call would be emitted as
# AVX2 or AVX-512 copies that the linker may use for everyone; tests/check_isa_object.sh
# checks). -ffp-contract=off in every copy: no fused multiply-add, so all give the same bits.
set_source_files_properties(pair_sweeps_baseline.cpp PROPERTIES COMPILE_OPTIONS -ffp-contract=off)
# Under the sanitizers the sweep files keep AddressSanitizer's checks of every load and
# store and of the heap, and UndefinedBehaviorSanitizer's arithmetic checks (signed
# overflow, shifts, division, bounds, bool and enum values, unreachable code). Left out
# there: ASan's use-after-scope instrumentation of the sweeps' many inlined block
# temporaries (their locals are values), and UBSan's pointer checks (alignment, null,
# pointer-overflow, object-size, vptr, nonnull-attribute, returns-nonnull-attribute), which
# ASan's checks of the same accesses subsume for the plain double arrays the sweeps read;
# together they made GCC 12 compile the baseline copy at -O2 about four times slower, and
# clang's fuzz build (scripts/fuzz.sh, whose fuzzers read scenes and checkpoints) twice.
# -O2: the sanitized suite spends its time here (the rest of that build is at -O1).
set(sph_sweep_sanitize_options "")
if(SPH_SANITIZE OR SPH_BUILD_FUZZ)
  set(sph_sweep_sanitize_options
      -O2 -fno-sanitize-address-use-after-scope
      -fno-sanitize=alignment,null,pointer-overflow,object-size,vptr,nonnull-attribute,returns-nonnull-attribute)
  set_property(SOURCE pair_sweeps_baseline.cpp APPEND PROPERTY COMPILE_OPTIONS
               ${sph_sweep_sanitize_options})
endif()
# sph_sweep_copy(isa DEFINITION flags...): pair_sweeps_<isa>.cpp as an object library
# compiled with the flags, its entry points enabled by DEFINITION in it and in sph_core.
function(sph_sweep_copy isa definition)
  set(target sph_pair_sweeps_${isa})
  add_library(${target} OBJECT pair_sweeps_${isa}.cpp)
  target_include_directories(${target} PRIVATE ${PROJECT_SOURCE_DIR}/src)
  target_link_libraries(${target} PRIVATE sph_warnings)
  target_compile_options(${target} PRIVATE ${ARGN} -ffp-contract=off -fno-math-errno
                                           ${sph_sweep_sanitize_options})
  target_compile_definitions(${target} PRIVATE $<$<NOT:$<CONFIG:Debug>>:${definition}>)
  target_compile_definitions(sph_core PRIVATE $<$<NOT:$<CONFIG:Debug>>:${definition}>)
  if(SPH_OPENMP)
    target_link_libraries(${target} PRIVATE OpenMP::OpenMP_CXX)
  else()
    target_compile_options(${target} PRIVATE -fopenmp-simd)
  endif()
  target_sources(sph_core PRIVATE $<TARGET_OBJECTS:${target}>)
endfunction()
if(CMAKE_SYSTEM_PROCESSOR MATCHES "^(x86_64|AMD64|amd64)$")
  if(SPH_AVX2)
    sph_sweep_copy(avx2 SPH_AVX2_SWEEPS -mavx2)
  endif()
  if(SPH_AVX512)
    sph_sweep_copy(avx512 SPH_AVX512_SWEEPS -mavx512f -mavx512vl -mavx512dq)
  endif()
endif()
