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

# The pair sweeps again for AVX2 (pair_sweeps.hpp), chosen at run time where the CPU has it:
# on x86-64, in optimised builds (at -O0 the header functions it calls would be emitted as
# AVX2 copies that the linker may use for everyone; tests/check_isa_object.sh checks).
# -ffp-contract=off in both copies: no fused multiply-add, so both give the same bits.
set_source_files_properties(pair_sweeps_baseline.cpp PROPERTIES COMPILE_OPTIONS -ffp-contract=off)
# Under AddressSanitizer, its use-after-scope instrumentation of the sweeps' many inlined
# block temporaries made GCC 12 take about 6 minutes per sweep file (13 s without the
# sanitizers); without it, 24 s. The sweeps keep every other AddressSanitizer check (their
# loads and stores, the heap) and UndefinedBehaviorSanitizer's; their locals are values.
# -O2: the sanitized suite spends its time here (the rest of that build is at -O1).
set(sph_sweep_sanitize_options "")
if(SPH_SANITIZE)
  set(sph_sweep_sanitize_options -O2 -fno-sanitize-address-use-after-scope)
  set_property(SOURCE pair_sweeps_baseline.cpp APPEND PROPERTY COMPILE_OPTIONS
               ${sph_sweep_sanitize_options})
endif()
if(SPH_AVX2 AND CMAKE_SYSTEM_PROCESSOR MATCHES "^(x86_64|AMD64|amd64)$")
  add_library(sph_pair_sweeps_avx2 OBJECT pair_sweeps_avx2.cpp)
  target_include_directories(sph_pair_sweeps_avx2 PRIVATE ${PROJECT_SOURCE_DIR}/src)
  target_link_libraries(sph_pair_sweeps_avx2 PRIVATE sph_warnings)
  target_compile_options(sph_pair_sweeps_avx2 PRIVATE -mavx2 -ffp-contract=off -fno-math-errno
                                                      ${sph_sweep_sanitize_options})
  target_compile_definitions(sph_pair_sweeps_avx2 PRIVATE $<$<NOT:$<CONFIG:Debug>>:SPH_AVX2_SWEEPS>)
  target_compile_definitions(sph_core PRIVATE $<$<NOT:$<CONFIG:Debug>>:SPH_AVX2_SWEEPS>)
  if(SPH_OPENMP)
    target_link_libraries(sph_pair_sweeps_avx2 PRIVATE OpenMP::OpenMP_CXX)
  else()
    target_compile_options(sph_pair_sweeps_avx2 PRIVATE -fopenmp-simd)
  endif()
  target_sources(sph_core PRIVATE $<TARGET_OBJECTS:sph_pair_sweeps_avx2>)
endif()
