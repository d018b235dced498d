# End-to-end tests of the sph-render command.
sph_add_test(cli_test SOURCES cli_test.cpp LIBS sph_io sph_scene)
add_dependencies(cli_test sph-render)
target_compile_definitions(cli_test PRIVATE SPH_RENDER_EXE="$<TARGET_FILE:sph-render>")
# The command in-process, through the sph_app library.
sph_add_test(sph_render_test SOURCES sph_render_test.cpp LIBS sph_app)
