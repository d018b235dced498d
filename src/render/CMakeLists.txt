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
  # Where EGL is there too, a twin renderer with the EGL context (only gl_program.cpp
  # differs), for sph-render-egl and the tests that compare its frames with OSMesa's.
  find_package(OpenGL COMPONENTS OpenGL EGL)
  if(OpenGL_OpenGL_FOUND AND OpenGL_EGL_FOUND)
    set(sph_gl_twin ON)
  endif()
else()
  find_package(OpenGL REQUIRED COMPONENTS OpenGL EGL)
  set(sph_gl_libraries OpenGL::OpenGL OpenGL::EGL)
endif()
message(STATUS "sph_render: GL context from ${sph_gl_backend} (SPH_GL=${SPH_GL})")
find_package(PNG REQUIRED)
find_package(Freetype REQUIRED)
find_package(glm REQUIRED)
find_package(Threads REQUIRED)

# Everything but the GL context, shared by the renderer and its EGL twin.
add_library(sph_render_common OBJECT
  arrows.cpp
  color_range.cpp
  colorbar_layout.cpp
  colormap.cpp
  colormap_data.cpp
  field_sums.cpp
  frame_schedule.cpp
  frame_writer.cpp
  image_diff.cpp
  png_io.cpp
  renderer.cpp
  text.cpp
)
# The field's sums loop over every sample point in each particle's support: without errno
# and FP-trap semantics (neither is used) GCC if-converts the spline's two branches and
# vectorises it; the values are the same as the scalar loop's (no reassociation).
set_source_files_properties(field_sums.cpp PROPERTIES
  COMPILE_OPTIONS "-fno-math-errno;-fno-trapping-math")
target_include_directories(sph_render_common PUBLIC ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(sph_render_common
  PUBLIC sph::core Threads::Threads
  PRIVATE PNG::PNG Freetype::Freetype glm::glm sph_warnings)
# Last resort of the shader search (after $SPH_SHADER_DIR and <exe>/../share/sph2d/shaders).
target_compile_definitions(sph_render_common PRIVATE
  SPH_RENDER_SOURCE_SHADER_DIR="${PROJECT_SOURCE_DIR}/shaders")

# sph_render_library(NAME BACKEND GL_LIBRARIES...): the renderer with BACKEND's context.
function(sph_render_library name backend)
  add_library(${name} gl_program.cpp $<TARGET_OBJECTS:sph_render_common>)
  target_include_directories(${name} PUBLIC ${PROJECT_SOURCE_DIR}/src)
  target_link_libraries(${name}
    PUBLIC sph::core Threads::Threads
    PRIVATE ${ARGN} PNG::PNG Freetype::Freetype glm::glm sph_warnings)
  if(backend STREQUAL "egl")
    target_compile_definitions(${name} PRIVATE SPH_GL_EGL=1)
  endif()
endfunction()

sph_render_library(sph_render ${sph_gl_backend} ${sph_gl_libraries})
add_library(sph::render ALIAS sph_render)
if(sph_gl_twin)
  sph_render_library(sph_render_egl egl OpenGL::OpenGL OpenGL::EGL)
endif()
# For tests and scripts that need to know which context the renderer makes.
set(SPH_GL_BACKEND ${sph_gl_backend} CACHE INTERNAL "the renderer's GL context: osmesa or egl")
set(SPH_GL_TWIN ${sph_gl_twin} CACHE INTERNAL "an EGL twin (sph-render-egl) is built too")

include(GNUInstallDirs)
install(DIRECTORY ${PROJECT_SOURCE_DIR}/shaders/
        DESTINATION ${CMAKE_INSTALL_DATADIR}/sph2d/shaders
        FILES_MATCHING PATTERN "*.vert" PATTERN "*.frag" PATTERN "*.glsl")
