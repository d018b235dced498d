# sph_scene: toml++ scenes and muParser expressions -> sph::SimulationParams
#
# Debian's libtomlplusplus-dev ships the compiled library (libtomlplusplus.so) and asks its
# users for -DTOML_HEADER_ONLY=0 -DTOML_SHARED_LIB=1; its CMake package and its pkg-config
# file both carry those flags, so link through one of them rather than the bare header.
find_package(tomlplusplus 3 CONFIG QUIET)
find_package(muparser CONFIG QUIET)
if(NOT TARGET tomlplusplus::tomlplusplus OR NOT TARGET muparser::muparser)
  find_package(PkgConfig REQUIRED)
endif()
if(NOT TARGET tomlplusplus::tomlplusplus)
  pkg_check_modules(SPH_TOMLPLUSPLUS REQUIRED IMPORTED_TARGET tomlplusplus>=3)
  add_library(tomlplusplus::tomlplusplus ALIAS PkgConfig::SPH_TOMLPLUSPLUS)
endif()
if(NOT TARGET muparser::muparser)
  pkg_check_modules(SPH_MUPARSER REQUIRED IMPORTED_TARGET muparser>=2.3)
  add_library(muparser::muparser ALIAS PkgConfig::SPH_MUPARSER)
endif()

include(sources.cmake)
add_library(sph_scene ${SPH_SCENE_SOURCES})
add_library(sph::scene ALIAS sph_scene)
target_include_directories(sph_scene PUBLIC ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(sph_scene
  PUBLIC sph_core
  PRIVATE tomlplusplus::tomlplusplus muparser::muparser sph_warnings)
