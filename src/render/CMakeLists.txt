# sph_render: OSMesa renderer (headless OpenGL 3.3 core on llvmpipe), PNG I/O, image diff.
# It links sph_core for the particle types (sph::Particles) and the equation of state that
# bounds the colour range (color_range.cpp), and never depends on sph_scene.
find_package(PkgConfig REQUIRED)
pkg_check_modules(OSMESA REQUIRED IMPORTED_TARGET osmesa)
find_package(PNG REQUIRED)
find_package(Freetype REQUIRED)
find_package(glm REQUIRED)
find_package(Threads REQUIRED)

add_library(sph_render
  arrows.cpp
  color_range.cpp
  colorbar_layout.cpp
  colormap.cpp
  colormap_data.cpp
  frame_schedule.cpp
  frame_writer.cpp
  gl_program.cpp
  image_diff.cpp
  png_io.cpp
  renderer.cpp
  text.cpp
)
add_library(sph::render ALIAS sph_render)
target_include_directories(sph_render PUBLIC ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(sph_render
  PUBLIC sph::core Threads::Threads
  PRIVATE PkgConfig::OSMESA PNG::PNG Freetype::Freetype glm::glm sph_warnings)
# Last resort of the shader search (after $SPH_SHADER_DIR and <exe>/../share/sph2d/shaders).
target_compile_definitions(sph_render PRIVATE
  SPH_RENDER_SOURCE_SHADER_DIR="${PROJECT_SOURCE_DIR}/shaders")

include(GNUInstallDirs)
install(DIRECTORY ${PROJECT_SOURCE_DIR}/shaders/
        DESTINATION ${CMAKE_INSTALL_DATADIR}/sph2d/shaders
        FILES_MATCHING PATTERN "*.vert" PATTERN "*.frag" PATTERN "*.glsl")
