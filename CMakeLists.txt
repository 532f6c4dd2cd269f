cmake_minimum_required(VERSION 3.22)
project(tocsim VERSION 0.1.0 LANGUAGES C CXX)

# a developer build (the default) builds the tests, benchmarks and Python module; a package build
# turns off what it does not ship: -DTOCSIM_DEVELOPER=OFF (or each option on its own)
option(TOCSIM_DEVELOPER "Default the test and benchmark options on (a developer build)" ON)
option(TOCSIM_BUILD_TESTS "Build the GoogleTest suites" ${TOCSIM_DEVELOPER})
# TOCSIM_BUILD_BENCHMARKS: the option's older name, still honoured
if(DEFINED TOCSIM_BUILD_BENCHMARKS)
  set(TOCSIM_BENCH_DEFAULT ${TOCSIM_BUILD_BENCHMARKS})
else()
  set(TOCSIM_BENCH_DEFAULT ${TOCSIM_DEVELOPER})
endif()
option(TOCSIM_BUILD_BENCH "Build the Google Benchmark programs" ${TOCSIM_BENCH_DEFAULT})
option(TOCSIM_WARNINGS_AS_ERRORS "Treat compiler warnings as errors" OFF)
option(TOCSIM_SANITIZE "Build with AddressSanitizer and UBSan" OFF)
option(TOCSIM_BUILD_PYTHON "Build the Python module tocsim (pybind11, numpy)" ON)
option(TOCSIM_FUZZ "Build the libFuzzer harnesses of tests/fuzz (clang only)" OFF)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()

# ccache, when the machine has it: rebuilds in other checkouts of the tree reuse the objects
find_program(TOCSIM_CCACHE ccache)
if(TOCSIM_CCACHE)
  set(CMAKE_C_COMPILER_LAUNCHER ${TOCSIM_CCACHE})
  set(CMAKE_CXX_COMPILER_LAUNCHER ${TOCSIM_CCACHE})
endif()

if(TOCSIM_SANITIZE)
  # halt on the first finding: UBSan reports are errors, not warnings
  add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=undefined
                      -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()
if(TOCSIM_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "TOCSIM_FUZZ needs clang (CC=clang CXX=clang++)")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=undefined
                      -fno-omit-frame-pointer -g)
  add_link_options(-fsanitize=address,undefined)
endif()
# no fused multiply-add contraction: the same build gives the same bits on every run and the
# ideal model's arithmetic reads as written
add_compile_options(-ffp-contract=off)

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(yaml-cpp REQUIRED)
find_package(CLI11 REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(PkgConfig REQUIRED)
# trace.h5 (io/trace_h5.h): Debian's serial libhdf5, C API
find_package(HDF5 REQUIRED COMPONENTS C)
pkg_check_modules(URDFDOM REQUIRED IMPORTED_TARGET urdfdom)
pkg_check_modules(ASSIMP REQUIRED IMPORTED_TARGET assimp)
pkg_check_modules(OSMESA REQUIRED IMPORTED_TARGET osmesa)
include(GNUInstallDirs)

add_subdirectory(src)
add_subdirectory(examples)
if(TOCSIM_BUILD_PYTHON)
  add_subdirectory(python)
endif()
if(TOCSIM_BUILD_BENCH)
  add_subdirectory(bench)
endif()

if(TOCSIM_FUZZ)
  add_subdirectory(tests/fuzz)
endif()

if(TOCSIM_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  include(GoogleTest)
  add_subdirectory(tests)
endif()

include(cmake/warnings.cmake)
tocsim_target_warnings_below(${PROJECT_SOURCE_DIR})
include(cmake/install.cmake)
