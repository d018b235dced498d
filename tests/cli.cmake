# End-to-end tests of the sph-render command.
sph_add_test(cli_test SOURCES cli_test.cpp LIBS sph_io sph_scene)
add_dependencies(cli_test sph-render)
target_compile_definitions(cli_test PRIVATE SPH_RENDER_EXE="$<TARGET_FILE:sph-render>")
# The command in-process, through the sph_app library.
sph_add_test(sph_render_test SOURCES sph_render_test.cpp LIBS sph_app)
# The render thread, the video's playback rate and the progress lines.
sph_add_test(frame_output_test SOURCES frame_output_test.cpp LIBS sph_app)
if(SPH_BUILD_RENDER)
  target_compile_definitions(frame_output_test PRIVATE SPH_EXPECTED_GL="${SPH_GL_BACKEND}")
endif()
# The video's length follows output.playback (needs ffmpeg and ffprobe; skipped without).
if(SPH_BUILD_RENDER)
  find_program(SPH_BASH bash REQUIRED)
  add_test(NAME video_length
           COMMAND ${SPH_BASH} ${PROJECT_SOURCE_DIR}/tests/video_length_test.sh
                   $<TARGET_FILE:sph-render> ${CMAKE_CURRENT_BINARY_DIR}/video_length_out)
  set_tests_properties(video_length PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 300
                                               ENVIRONMENT "${SPH_TEST_ENVIRONMENT}")
  # scripts/compare-video.sh: runs side by side with their labels.
  add_test(NAME compare_video
           COMMAND ${SPH_BASH} ${PROJECT_SOURCE_DIR}/tests/compare_video_test.sh
                   $<TARGET_FILE:sph-render> ${CMAKE_CURRENT_BINARY_DIR}/compare_video_out)
  set_tests_properties(compare_video PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 300
                                                ENVIRONMENT "${SPH_TEST_ENVIRONMENT}")
endif()
# The thread count that follows the load (src/app/thread_governor.hpp), on made-up times.
sph_add_test(thread_governor_test SOURCES thread_governor_test.cpp LIBS sph_app)
