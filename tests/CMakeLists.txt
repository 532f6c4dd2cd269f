# One gtest executable per module; tests/ mirrors src/.
add_compile_definitions(TOCSIM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
include_directories(${CMAKE_CURRENT_SOURCE_DIR})
add_subdirectory(core)
add_subdirectory(model)
add_subdirectory(io)
add_subdirectory(control)
add_subdirectory(sim)
