find_package(GTest REQUIRED)
include(GoogleTest)

# Every test runs on one OpenMP thread unless it asks for more (the determinism tests do):
# ctest runs tests side by side on all the cores, and OpenMP threads that wait at their
# barriers while another test holds the cores make small runs many times slower
# (docs/PERFORMANCE.md, "Under load" and "Limits and what was left alone").
set(SPH_TEST_ENVIRONMENT "OMP_NUM_THREADS=1")

# sph_add_test(NAME SOURCES... LIBS ...): one GoogleTest binary registered with CTest.
function(sph_add_test name)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_LIBS} GTest::gtest GTest::gtest_main sph_warnings)
  target_compile_definitions(${name} PRIVATE
    SPH_SOURCE_DIR="${PROJECT_SOURCE_DIR}" SPH_BINARY_DIR="${PROJECT_BINARY_DIR}")
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60
                       PROPERTIES TIMEOUT 600 ENVIRONMENT ${SPH_TEST_ENVIRONMENT})
endfunction()

# One file per area, so each area's tests are listed in one place.
include(core.cmake)
include(scene.cmake)
include(cli.cmake)
include(walls.cmake)
include(resilience.cmake)
# resources_test also checks sph-render's memory estimate (src/app/resources.cpp).
target_sources(resources_test PRIVATE ${PROJECT_SOURCE_DIR}/src/app/resources.cpp)
target_link_libraries(resources_test PRIVATE sph_scene)
# The Python module the validation and benchmark scripts share (scripts/sphpy.py).
add_test(NAME sphpy_test COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/sphpy_test.py)
include(validation.cmake)
if(SPH_BUILD_RENDER)
  include(render.cmake)
  include(reference.cmake)
endif()
