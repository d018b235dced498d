# Tests of the scene library (src/scene): loading, overrides, round trip, error messages.
sph_add_test(scene_test SOURCES scene_test.cpp LIBS sph_scene)
# Hostile input: names, counts, bounds, attribution, and the corpus tests/hostile-scenes/.
sph_add_test(scene_hostile_test SOURCES scene_hostile_test.cpp LIBS sph_scene)

# The key reference of docs/SCENES.md comes from the key table: sph-scene-keys prints it
# (--update docs/SCENES.md rewrites it), and this test fails when the document is stale.
add_executable(sph-scene-keys scene_keys_main.cpp)
target_link_libraries(sph-scene-keys PRIVATE sph_scene sph_warnings)
add_test(NAME scene_keys_reference_current
         COMMAND sph-scene-keys --check ${PROJECT_SOURCE_DIR}/docs/SCENES.md)
# The key words of the scene fuzzer's dictionary (scripts/fuzz.sh -dict=tests/fuzz/scene.dict)
# come from the key table too: this test fails when a key is missing from the file.
add_test(NAME scene_fuzz_dictionary_current
         COMMAND sph-scene-keys --check-dict ${PROJECT_SOURCE_DIR}/tests/fuzz/scene.dict)
