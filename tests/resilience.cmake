# Nothing lost: checkpoint and restart, interruption, hostile input and resources, VTK
# output, and the replay of the inputs the fuzzer found (tests/fuzz-regressions).
sph_add_test(simulation_state_test SOURCES simulation_state_test.cpp LIBS sph_core)
sph_add_test(checkpoint_test SOURCES checkpoint_test.cpp LIBS sph_io)
sph_add_test(checkpoint_hostile_test SOURCES checkpoint_hostile_test.cpp LIBS sph_io)
sph_add_test(run_summary_test SOURCES run_summary_test.cpp LIBS sph_io)
foreach(test resume_test interrupt_test resources_test vtk_test hostile_input_test
             run_folder_test)
  sph_add_test(${test} SOURCES ${test}.cpp LIBS sph_io)
  add_dependencies(${test} sph-render)
  target_compile_definitions(${test} PRIVATE SPH_RENDER_EXE="$<TARGET_FILE:sph-render>")
endforeach()
# The scene fuzzer's harness (tests/fuzz/scene_fuzz.cpp) on every input it ever crashed on,
# and on the shipped scenes it is seeded with, without libFuzzer (scripts/fuzz.sh runs it).
sph_add_test(fuzz_regressions_test SOURCES fuzz_regressions_test.cpp fuzz/scene_fuzz.cpp
             LIBS sph_scene)
# The checkpoint fuzzer's harness (tests/fuzz/checkpoint_fuzz.cpp) on every input it ever
# crashed on (tests/fuzz-regressions/checkpoint), without libFuzzer.
sph_add_test(checkpoint_fuzz_regressions_test SOURCES checkpoint_fuzz_regressions_test.cpp
             fuzz/checkpoint_fuzz.cpp LIBS sph_io sph_scene)
