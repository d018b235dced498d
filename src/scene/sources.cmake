# The scene library's sources, listed once: sph_scene (src/scene/CMakeLists.txt) and the
# scene fuzzer (tests/fuzz/CMakeLists.txt, which compiles them with toml++ header-only) both
# include this file.
set(SPH_SCENE_SOURCES
    ${CMAKE_CURRENT_LIST_DIR}/scene.cpp ${CMAKE_CURRENT_LIST_DIR}/key_table.cpp
    ${CMAKE_CURRENT_LIST_DIR}/names.cpp ${CMAKE_CURRENT_LIST_DIR}/reference.cpp
    ${CMAKE_CURRENT_LIST_DIR}/structure.cpp ${CMAKE_CURRENT_LIST_DIR}/text.cpp)
