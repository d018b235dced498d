cmake_minimum_required(VERSION 3.25)
project(sph2d VERSION 0.1.0 LANGUAGES CXX)

option(SPH_OPENMP "Parallel pair loops with OpenMP" ON)
option(SPH_BUILD_TESTS "Build the GoogleTest suite" ON)
option(SPH_BUILD_RENDER "Build the headless renderer (OSMesa or EGL: see SPH_GL in src/render)" ON)
option(SPH_BUILD_BENCH "Build the Google Benchmark binaries" ON)
option(SPH_AVX2 "Also compile the pair sweeps for AVX2 (x86-64), used where the CPU has it" ON)
option(SPH_AVX512 "Also compile the pair sweeps for AVX-512 (x86-64), used where the CPU has it" ON)
option(SPH_NATIVE "Compile for this CPU (-march=native); never the only build" OFF)
option(SPH_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(SPH_WERROR "Treat warnings as errors" ON)
option(SPH_BUILD_FUZZ "Build the libFuzzer scene fuzzer (clang++ only; see scripts/fuzz.sh)" OFF)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

# Warnings for the project's own targets only (third-party headers are system includes).
add_library(sph_warnings INTERFACE)
target_compile_options(sph_warnings INTERFACE -Wall -Wextra -Wpedantic -Wshadow
                                              -Wnon-virtual-dtor -Wold-style-cast)
if(SPH_WERROR)
  target_compile_options(sph_warnings INTERFACE -Werror)
endif()
if(SPH_NATIVE)
  target_compile_options(sph_warnings INTERFACE -march=native)
endif()
if(SPH_SANITIZE)
  # The sanitized build (RelWithDebInfo) at -O1 with line tables only: half the compile time
  # of -O2 -g under the sanitizers, and reports still name file and line. The pair sweeps,
  # where the sanitized suite spends its time, stay at -O2 (src/sph/CMakeLists.txt).
  set(CMAKE_CXX_FLAGS_RELWITHDEBINFO "-O1 -g1 -DNDEBUG")
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=all)
  add_link_options(-fsanitize=address,undefined)
endif()

if(SPH_BUILD_FUZZ)
  # As the sanitized build: -O1 with line tables (the pair sweeps at -O2, src/sph).
  set(CMAKE_CXX_FLAGS_RELWITHDEBINFO "-O1 -g1 -DNDEBUG")
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "SPH_BUILD_FUZZ needs clang++ (libFuzzer): configure with CXX=clang++, "
                        "as scripts/fuzz.sh does")
  endif()
  # Coverage feedback and sanitizers in everything the fuzzer reaches.
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer
                      -fno-sanitize-recover=all)
  add_link_options(-fsanitize=address,undefined)
endif()

if(SPH_OPENMP)
  find_package(OpenMP REQUIRED)
endif()

add_subdirectory(src)

if(SPH_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(SPH_BUILD_BENCH)
  add_subdirectory(bench)
endif()
if(SPH_BUILD_FUZZ)
  add_subdirectory(tests/fuzz)
endif()
