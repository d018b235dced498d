# scene_fuzz: libFuzzer target of the scene parser and expression evaluator (SPH_BUILD_FUZZ,
# clang++; scripts/fuzz.sh builds and runs it). The scene sources are compiled into it with toml++
# header-only, so that the TOML parser is instrumented (coverage and sanitizers) as well,
# not only the Debian library's exported calls.
find_package(PkgConfig REQUIRED)
pkg_check_modules(SPH_FUZZ_MUPARSER REQUIRED IMPORTED_TARGET muparser>=2.3)
include(${PROJECT_SOURCE_DIR}/src/scene/sources.cmake)
add_executable(scene_fuzz scene_fuzz.cpp ${SPH_SCENE_SOURCES})
target_compile_definitions(scene_fuzz PRIVATE TOML_HEADER_ONLY=1)
target_include_directories(scene_fuzz PRIVATE ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(scene_fuzz PRIVATE sph_core PkgConfig::SPH_FUZZ_MUPARSER sph_warnings)
target_link_options(scene_fuzz PRIVATE -fsanitize=fuzzer)

# checkpoint_fuzz: libFuzzer target of checkpoint loading (decode_checkpoint, and a Simulation
# restored from what it accepts, as --resume does).
add_executable(checkpoint_fuzz checkpoint_fuzz.cpp)
target_include_directories(checkpoint_fuzz PRIVATE ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(checkpoint_fuzz PRIVATE sph_io sph_scene sph_warnings)
target_link_options(checkpoint_fuzz PRIVATE -fsanitize=fuzzer)
