# A project of its own that uses an installed tocsim (tests/package/consumer_test.sh builds it):
# a controller plugin against tocsim::plugin_api and a program against tocsim::tocsim.
cmake_minimum_required(VERSION 3.22)
project(tocsim_consumer LANGUAGES C CXX)

find_package(tocsim 0.1 REQUIRED)

add_library(saturated_consensus MODULE saturated_consensus.c)
target_link_libraries(saturated_consensus PRIVATE tocsim::plugin_api m)
set_target_properties(saturated_consensus PROPERTIES C_STANDARD 99 C_VISIBILITY_PRESET hidden)

add_executable(run_world run_world.cpp)
target_link_libraries(run_world PRIVATE tocsim::tocsim)

# the package tells where its program is
file(WRITE ${PROJECT_BINARY_DIR}/tocsim_executable.txt "${TOCSIM_EXECUTABLE}\n")

# the README's example program, when the test hands it over
if(TOCSIM_README_EXAMPLE)
  add_executable(readme_example ${TOCSIM_README_EXAMPLE})
  target_link_libraries(readme_example PRIVATE tocsim::tocsim)
endif()
