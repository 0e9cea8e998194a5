# tumble: particle-resolved DNS of particulate flows (FEM fluid + DEM particles + FBM coupling).
cmake_minimum_required(VERSION 3.22)
project(tumble VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()

option(TUMBLE_BUILD_TESTS "Build the test suite" ON)
# Instruction set: the contact and assembly loops are compute-bound scalar arithmetic, and AVX2
# with FMA executes about 20 % fewer instructions for them (docs/performance.md). "native" fits
# a build that runs where it is built (the normal case for a simulation code); set it to
# "x86-64-v3" for AVX2 machines in general or to "" for the compiler's portable default.
set(TUMBLE_ARCH "native" CACHE STRING "value of -march (empty: compiler default)")
if(TUMBLE_ARCH)
  add_compile_options(-march=${TUMBLE_ARCH})
endif()
option(TUMBLE_BUILD_BENCH "Build the benchmarks" ON)
# libFuzzer targets for the case-file and particle-CSV readers (tests/fuzz/, `make fuzz`,
# docs/testing.md): clang only; everything is then compiled with the fuzzer instrumentation,
# AddressSanitizer and UndefinedBehaviorSanitizer (UB aborts), with assertions on.
option(TUMBLE_FUZZ "Build the libFuzzer targets (clang; preset fuzz)" OFF)
if(TUMBLE_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "TUMBLE_FUZZ needs clang (libFuzzer): configure with the preset fuzz")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=all
                      -fno-omit-frame-pointer -D_GLIBCXX_ASSERTIONS)
  add_link_options(-fsanitize=address,undefined)
endif()

find_package(OpenMP REQUIRED COMPONENTS CXX)
find_package(fmt REQUIRED)
find_package(CLI11 CONFIG REQUIRED)
find_package(HDF5 REQUIRED COMPONENTS C)
find_package(PkgConfig REQUIRED)
pkg_check_modules(TOMLPP REQUIRED IMPORTED_TARGET tomlplusplus)

add_library(tumble_warnings INTERFACE)
target_compile_options(tumble_warnings INTERFACE -Wall -Wextra -Wpedantic -Wshadow -Wconversion
                                                 -Wno-sign-conversion)

add_subdirectory(src/core)
add_subdirectory(src/mesh)
add_subdirectory(src/linalg)
add_subdirectory(src/fem)
add_subdirectory(src/solvers)
add_subdirectory(src/fluid)
add_subdirectory(src/dem)
add_subdirectory(src/coupling)
add_subdirectory(src/config)  # above the numerical modules: reads into their settings
add_subdirectory(src/io)
add_subdirectory(src/app)

if(TUMBLE_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  include(GoogleTest)
  add_subdirectory(tests)
endif()
if(TUMBLE_BUILD_BENCH)
  find_package(benchmark REQUIRED)
  add_subdirectory(bench)
endif()
if(TUMBLE_FUZZ)
  add_subdirectory(tests/fuzz)
endif()
