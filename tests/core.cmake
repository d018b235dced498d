# Tests of the SPH core (src/sph): one file per concept, named after its header.
set(SPH_CORE_TESTS kernel_test neighbor_grid_test lattice_test eos_test forces_test
                   integrator_test conservation_test wave_test determinism_test
                   shifting_test)
foreach(test ${SPH_CORE_TESTS})
  sph_add_test(${test} SOURCES ${test}.cpp LIBS sph_core)
endforeach()
