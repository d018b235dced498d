add_library(sph_core
  config.cpp
  lattice.cpp
  neighbor_grid.cpp
  particles.cpp
  diagnostics.cpp
  forces.cpp
  shifting.cpp
  simulation.cpp
  walls.cpp
)
add_library(sph::core ALIAS sph_core)
target_include_directories(sph_core PUBLIC ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(sph_core PRIVATE sph_warnings)
# No errno from sqrt: lets the pair sweeps' sqrt vectorise (the core never reads errno).
target_compile_options(sph_core PRIVATE -fno-math-errno)
if(SPH_OPENMP)
  target_link_libraries(sph_core PUBLIC OpenMP::OpenMP_CXX)
else()
  target_compile_options(sph_core PRIVATE -fopenmp-simd)
endif()
