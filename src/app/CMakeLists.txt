# Thin mains over the libraries.
# The sph-render command as a library (sph::app::sph_render), so tests run it in-process;
# the executable is a thin main over it.
# The objects are compiled once for sph_app and the EGL twin sph-render-egl.
add_library(sph_app_objects OBJECT options.cpp run.cpp report.cpp helpers.cpp interrupt.cpp
                                   resources.cpp sph_render.cpp)
target_link_libraries(sph_app_objects PUBLIC sph_core sph_scene sph_io PRIVATE sph_warnings)
target_include_directories(sph_app_objects PUBLIC ${PROJECT_SOURCE_DIR}/src)
target_compile_definitions(sph_app_objects PRIVATE SPH_VERSION="${PROJECT_VERSION}"
                                                   SPH_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
if(SPH_BUILD_RENDER)
  target_sources(sph_app_objects PRIVATE frame_output.cpp)
  target_compile_definitions(sph_app_objects PUBLIC SPH_HAVE_RENDER=1)
endif()
add_library(sph_app STATIC $<TARGET_OBJECTS:sph_app_objects>)
target_link_libraries(sph_app PUBLIC sph_core sph_scene sph_io)
target_include_directories(sph_app PUBLIC ${PROJECT_SOURCE_DIR}/src)
if(SPH_BUILD_RENDER)
  target_link_libraries(sph_app PUBLIC sph::render)
  target_compile_definitions(sph_app PUBLIC SPH_HAVE_RENDER=1)
endif()
add_executable(sph-render sph_render_main.cpp)
target_link_libraries(sph-render PRIVATE sph_app sph_warnings)
# The same command with the EGL context, where OSMesa is the default and EGL exists too:
# the tests render the reference frames with it (tests/reference.cmake).
if(SPH_BUILD_RENDER AND SPH_GL_TWIN)
  add_executable(sph-render-egl sph_render_main.cpp $<TARGET_OBJECTS:sph_app_objects>)
  target_link_libraries(sph-render-egl PRIVATE sph_core sph_scene sph_io sph_render_egl
                                               sph_warnings)
  target_compile_definitions(sph-render-egl PRIVATE SPH_HAVE_RENDER=1)
endif()
include(GNUInstallDirs)
install(TARGETS sph-render RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(PROGRAMS ${PROJECT_SOURCE_DIR}/scripts/make-video.sh ${PROJECT_SOURCE_DIR}/scripts/plot-diagnostics
        DESTINATION ${CMAKE_INSTALL_DATADIR}/sph2d/scripts)
install(DIRECTORY ${PROJECT_SOURCE_DIR}/assets/scenes DESTINATION ${CMAKE_INSTALL_DATADIR}/sph2d)

# The image comparison tool of the reference-frame tests.
if(SPH_BUILD_RENDER)
  include(GNUInstallDirs)
  add_executable(sph-imgdiff imgdiff_main.cpp)
  target_link_libraries(sph-imgdiff PRIVATE sph::render sph_warnings)
  install(TARGETS sph-imgdiff RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
endif()
