# A plain-C formation law (ABI revision 2): only the ABI header, no tocsim library. It lands in
# <build>/plugins/, where a world's bare `plugin: formation_timeopt_local` finds it.
add_library(formation_timeopt_local MODULE formation_timeopt_local.c)
target_include_directories(formation_timeopt_local PRIVATE ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(formation_timeopt_local PRIVATE m)
set_target_properties(formation_timeopt_local PROPERTIES
  C_STANDARD 99 C_STANDARD_REQUIRED ON C_VISIBILITY_PRESET hidden
  LIBRARY_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/plugins)
