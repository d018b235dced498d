# Google Benchmark binaries: the core's parts, end to end, and the renderer.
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
