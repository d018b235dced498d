# Thin mains over the libraries.
# The sph-render command as a library (sph::app::sph_render), so tests run it in-process;
# the executable is a thin main over it.
add_library(sph_app STATIC options.cpp run.cpp report.cpp helpers.cpp interrupt.cpp
                           resources.cpp sph_render.cpp)
target_link_libraries(sph_app PUBLIC sph_core sph_scene sph_io PRIVATE sph_warnings)
target_include_directories(sph_app PUBLIC ${PROJECT_SOURCE_DIR}/src)
target_compile_definitions(sph_app PRIVATE SPH_VERSION="${PROJECT_VERSION}"
                                           SPH_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
if(SPH_BUILD_RENDER)
  target_sources(sph_app PRIVATE frame_output.cpp)
  target_link_libraries(sph_app PUBLIC sph::render)
  target_compile_definitions(sph_app PUBLIC SPH_HAVE_RENDER=1)
endif()
add_executable(sph-render sph_render_main.cpp)
target_link_libraries(sph-render PRIVATE sph_app sph_warnings)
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
