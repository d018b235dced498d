# Reference frames (tests/reference/, README "Reference frames").
#
# reference.NAME: one test per line of tests/reference/frames.txt. It renders the frame
# afresh with the real sph-render, through scripts/render-reference.sh (the script
# scripts/update-references.sh made the reference with), and compares it with
# tests/reference/NAME.png by
#     sph-imgdiff --metric max --tolerance 2
# i.e. no 8-bit channel of any pixel may differ by more than 2: llvmpipe's rasterisation
# and libm may differ by about 1 between CPUs, while any change of the physics or of the
# renderer moves many pixels by far more. The fresh frame is kept in
# <build>/tests/reference_out/NAME.png and, on failure, the diff image beside it as
# NAME.diff.png.
#
# reference_diff_test: the comparison is not vacuous; a copy of a reference with pixels
# altered fails it (exit 1, diff image written), the unaltered copy passes.
set(SPH_REFERENCE_METRIC max)
set(SPH_REFERENCE_TOLERANCE 2)
set(SPH_REFERENCE_WORK_DIR ${CMAKE_CURRENT_BINARY_DIR}/reference_out)
set(SPH_REFERENCE_LIST ${PROJECT_SOURCE_DIR}/tests/reference/frames.txt)

find_program(SPH_BASH bash REQUIRED)
# The names come from the same parser the scripts use; re-configure when the list changes.
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${SPH_REFERENCE_LIST})
execute_process(
  COMMAND ${SPH_BASH} ${PROJECT_SOURCE_DIR}/scripts/render-reference.sh --names
  OUTPUT_VARIABLE sph_reference_names
  ERROR_VARIABLE sph_reference_error
  RESULT_VARIABLE sph_reference_status
  OUTPUT_STRIP_TRAILING_WHITESPACE)
if(NOT sph_reference_status EQUAL 0 OR sph_reference_names STREQUAL "")
  message(FATAL_ERROR "tests/reference/frames.txt: ${sph_reference_error}")
endif()
string(REPLACE "\n" ";" sph_reference_names "${sph_reference_names}")

foreach(name IN LISTS sph_reference_names)
  add_test(NAME reference.${name}
           COMMAND ${SPH_BASH} ${PROJECT_SOURCE_DIR}/tests/reference_frame_test.sh
                   $<TARGET_FILE:sph-render> $<TARGET_FILE:sph-imgdiff>
                   ${SPH_REFERENCE_METRIC} ${SPH_REFERENCE_TOLERANCE} ${name}
                   ${SPH_REFERENCE_WORK_DIR})
  set_tests_properties(reference.${name} PROPERTIES LABELS reference TIMEOUT 300
                                                   ENVIRONMENT ${SPH_TEST_ENVIRONMENT})
endforeach()

# reference_egl.NAME: the same frames drawn by sph-render-egl (the EGL context), where the
# build has that twin of the OSMesa default, compared with the same references and tolerance.
if(TARGET sph-render-egl)
  foreach(name IN LISTS sph_reference_names)
    add_test(NAME reference_egl.${name}
             COMMAND ${SPH_BASH} ${PROJECT_SOURCE_DIR}/tests/reference_frame_test.sh
                     $<TARGET_FILE:sph-render-egl> $<TARGET_FILE:sph-imgdiff>
                     ${SPH_REFERENCE_METRIC} ${SPH_REFERENCE_TOLERANCE} ${name}
                     ${SPH_REFERENCE_WORK_DIR}_egl)
    set_tests_properties(reference_egl.${name} PROPERTIES LABELS "reference;egl" TIMEOUT 300
                                                         ENVIRONMENT ${SPH_TEST_ENVIRONMENT})
  endforeach()
endif()

# As sph_add_test, with the label "reference" so that ctest -L reference runs every test here.
add_executable(reference_diff_test reference_diff_test.cpp)
target_link_libraries(reference_diff_test PRIVATE sph::render GTest::gtest GTest::gtest_main
                                                  sph_warnings)
add_dependencies(reference_diff_test sph-imgdiff)
gtest_discover_tests(reference_diff_test DISCOVERY_TIMEOUT 60
                     PROPERTIES TIMEOUT 600 LABELS reference
                                ENVIRONMENT ${SPH_TEST_ENVIRONMENT})
list(JOIN sph_reference_names "," sph_reference_names_csv)
target_compile_definitions(reference_diff_test PRIVATE
  SPH_SOURCE_DIR="${PROJECT_SOURCE_DIR}" SPH_BINARY_DIR="${PROJECT_BINARY_DIR}"
  SPH_IMGDIFF_EXE="$<TARGET_FILE:sph-imgdiff>"
  SPH_REFERENCE_METRIC="${SPH_REFERENCE_METRIC}"
  SPH_REFERENCE_TOLERANCE=${SPH_REFERENCE_TOLERANCE}
  SPH_REFERENCE_WORK_DIR="${SPH_REFERENCE_WORK_DIR}"
  SPH_REFERENCE_NAMES="${sph_reference_names_csv}")
