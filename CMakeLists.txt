cmake_minimum_required(VERSION 3.22)
project(tocsim VERSION 0.1.0 LANGUAGES C CXX)

option(TOCSIM_BUILD_TESTS "Build the GoogleTest suites" ON)
option(TOCSIM_BUILD_BENCHMARKS "Build the Google Benchmark programs" ON)
option(TOCSIM_WARNINGS_AS_ERRORS "Treat compiler warnings as errors" OFF)
option(TOCSIM_SANITIZE "Build with AddressSanitizer and UBSan" OFF)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()

add_compile_options(-Wall -Wextra -Wpedantic)
if(TOCSIM_WARNINGS_AS_ERRORS)
  add_compile_options(-Werror)
endif()
if(TOCSIM_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer)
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
pkg_check_modules(URDFDOM REQUIRED IMPORTED_TARGET urdfdom)

add_subdirectory(src)

if(TOCSIM_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  include(GoogleTest)
  add_subdirectory(tests)
endif()
