# Rendering (sph_render): colour maps, PNG I/O, image comparison, frame writer, renderer.
# The renderer tests build their particle states in render_lattice.hpp, not with the core.
sph_add_test(colormap_test SOURCES colormap_test.cpp LIBS sph::render)
sph_add_test(png_io_test SOURCES png_io_test.cpp LIBS sph::render)
sph_add_test(image_diff_test SOURCES image_diff_test.cpp LIBS sph::render)
sph_add_test(frame_writer_test SOURCES frame_writer_test.cpp LIBS sph::render)
sph_add_test(frame_schedule_test SOURCES frame_schedule_test.cpp LIBS sph::render)
sph_add_test(renderer_test SOURCES renderer_test.cpp LIBS sph::render)
sph_add_test(field_sums_test SOURCES field_sums_test.cpp LIBS sph::render)
sph_add_test(colorbar_layout_test SOURCES colorbar_layout_test.cpp LIBS sph::render)
sph_add_test(color_range_test SOURCES color_range_test.cpp LIBS sph::render)
# A rendered frame of a simulated Taylor-Green vortex against its exact speed field.
sph_add_test(frame_oracle_test SOURCES frame_oracle_test.cpp LIBS sph::render sph_core)
