# sph_render: headless OpenGL 3.3 core renderer (llvmpipe), PNG I/O, image diff.
# It links sph_core for the particle types (sph::Particles) and the equation of state that
# bounds the colour range (color_range.cpp), and never depends on sph_scene.
#
# SPH_GL picks the GL context: osmesa (libosmesa6-dev), egl (EGL without a surface:
# libegl-dev with Mesa's libegl-mesa0, GL from glvnd's libopengl0), or auto: OSMesa where
# it is found, else EGL (Mesa 25.1 removed OSMesa).
set(SPH_GL auto CACHE STRING "GL context of the renderer: auto, osmesa or egl")
set_property(CACHE SPH_GL PROPERTY STRINGS auto osmesa egl)
find_package(PkgConfig REQUIRED)
if(SPH_GL STREQUAL "auto")
  pkg_check_modules(OSMESA IMPORTED_TARGET osmesa)
  if(OSMESA_FOUND)
    set(sph_gl_backend osmesa)
  else()
    set(sph_gl_backend egl)
  endif()
elseif(SPH_GL STREQUAL "osmesa" OR SPH_GL STREQUAL "egl")
  set(sph_gl_backend ${SPH_GL})
else()
  message(FATAL_ERROR "SPH_GL must be auto, osmesa or egl, not '${SPH_GL}'")
endif()
if(sph_gl_backend STREQUAL "osmesa")
  pkg_check_modules(OSMESA REQUIRED IMPORTED_TARGET osmesa)
  set(sph_gl_libraries PkgConfig::OSMESA)
else()
  find_package(OpenGL REQUIRED COMPONENTS OpenGL EGL)
  set(sph_gl_libraries OpenGL::OpenGL OpenGL::EGL)
endif()
message(STATUS "sph_render: GL context from ${sph_gl_backend} (SPH_GL=${SPH_GL})")
find_package(PNG REQUIRED)
find_package(Freetype REQUIRED)
find_package(glm REQUIRED)
find_package(Threads REQUIRED)

add_library(sph_render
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
  PRIVATE ${sph_gl_libraries} PNG::PNG Freetype::Freetype glm::glm sph_warnings)
if(sph_gl_backend STREQUAL "egl")
  target_compile_definitions(sph_render PRIVATE SPH_GL_EGL=1)
endif()
# For tests and scripts that need to know which context the renderer makes.
set(SPH_GL_BACKEND ${sph_gl_backend} CACHE INTERNAL "the renderer's GL context: osmesa or egl")
# Last resort of the shader search (after $SPH_SHADER_DIR and <exe>/../share/sph2d/shaders).
target_compile_definitions(sph_render PRIVATE
  SPH_RENDER_SOURCE_SHADER_DIR="${PROJECT_SOURCE_DIR}/shaders")

include(GNUInstallDirs)
install(DIRECTORY ${PROJECT_SOURCE_DIR}/shaders/
        DESTINATION ${CMAKE_INSTALL_DATADIR}/sph2d/shaders
        FILES_MATCHING PATTERN "*.vert" PATTERN "*.frag" PATTERN "*.glsl")
