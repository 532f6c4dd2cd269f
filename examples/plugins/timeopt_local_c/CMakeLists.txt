# A plain-C plugin: only the ABI header, no tocsim library. It lands in <build>/plugins/, where a
# world's bare `plugin: timeopt_local_c` finds it.
add_library(timeopt_local_c MODULE timeopt_local_c.c)
target_include_directories(timeopt_local_c PRIVATE ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(timeopt_local_c PRIVATE m)
set_target_properties(timeopt_local_c PROPERTIES
  C_STANDARD 99 C_STANDARD_REQUIRED ON C_VISIBILITY_PRESET hidden
  LIBRARY_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/plugins)
