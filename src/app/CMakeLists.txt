# Thin mains over the libraries.
add_executable(sph-render sph_render_main.cpp resources.cpp)
target_link_libraries(sph-render PRIVATE sph_core sph_scene sph_io sph_warnings)
target_include_directories(sph-render PRIVATE ${PROJECT_SOURCE_DIR}/src)
target_compile_definitions(sph-render PRIVATE SPH_VERSION="${PROJECT_VERSION}"
                                              SPH_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
if(SPH_BUILD_RENDER)
  target_link_libraries(sph-render PRIVATE sph::render)
  target_compile_definitions(sph-render PRIVATE SPH_HAVE_RENDER=1)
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
