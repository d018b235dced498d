# Tests of the SPH core (src/sph): one file per concept, named after its header.
set(SPH_CORE_TESTS kernel_test neighbor_grid_test lattice_test eos_test forces_test
                   integrator_test conservation_test wave_test determinism_test
                   shifting_test pair_sweeps_test diffusion_test oracle_test vorticity_test
                   viscosity_test parallel_test)
foreach(test ${SPH_CORE_TESTS})
  sph_add_test(${test} SOURCES ${test}.cpp LIBS sph_core)
endforeach()

# The AVX2 and AVX-512 copies of the pair sweeps export nothing but their entry points
# (pair_sweeps.hpp).
if(TARGET sph_pair_sweeps_avx2)
  add_test(NAME PairSweeps.AvxTwoObjectExportsOnlyItsEntryPoints
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/check_isa_object.sh avx2
                   $<IF:$<CONFIG:Debug>,empty,sweeps> $<TARGET_OBJECTS:sph_pair_sweeps_avx2>)
endif()
if(TARGET sph_pair_sweeps_avx512)
  add_test(NAME PairSweeps.AvxFiveTwelveObjectExportsOnlyItsEntryPoints
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/check_isa_object.sh avx512
                   $<IF:$<CONFIG:Debug>,empty,sweeps> $<TARGET_OBJECTS:sph_pair_sweeps_avx512>)
endif()
