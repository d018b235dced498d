# Benchmarks: the core's parts and the renderer (Google Benchmark); the memory estimate.
find_package(benchmark REQUIRED)
add_executable(sph_bench sph_bench.cpp)
target_link_libraries(sph_bench PRIVATE sph_core sph_scene benchmark::benchmark sph_warnings)
target_compile_definitions(sph_bench PRIVATE SPH_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# The renderer's benchmark.
if(SPH_BUILD_RENDER)
  add_executable(render_bench render_bench.cpp)
  # render_lattice.hpp: the particle lattices the renderer tests use.
  target_include_directories(render_bench PRIVATE ${PROJECT_SOURCE_DIR}/tests)
  target_link_libraries(render_bench PRIVATE sph::render benchmark::benchmark sph_warnings)
endif()

# The memory check's estimate of a scene (app/resources.hpp), for bench/memory-estimate.py.
add_executable(sph_memory_estimate memory_estimate.cpp ${PROJECT_SOURCE_DIR}/src/app/resources.cpp)
target_include_directories(sph_memory_estimate PRIVATE ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(sph_memory_estimate PRIVATE sph_scene sph_warnings)
