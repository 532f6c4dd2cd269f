# A plain-C plugin: only the ABI header <tocsim/tocsim_plugin.h>, no tocsim library. Inside
# tocsim's build it lands in <build>/plugins/, where a world's bare `plugin: formation_timeopt_local` finds it.
# Copied on its own (the installed share/tocsim/examples/plugins/formation_timeopt_local/), it builds against the
# installed tocsim: cmake -S . -B build && cmake --build build.
if(CMAKE_SOURCE_DIR STREQUAL CMAKE_CURRENT_SOURCE_DIR)
  cmake_minimum_required(VERSION 3.22)
  project(formation_timeopt_local LANGUAGES C)
  find_package(tocsim 0.1 REQUIRED)
endif()
add_library(formation_timeopt_local MODULE formation_timeopt_local.c)
target_link_libraries(formation_timeopt_local PRIVATE tocsim::plugin_api m)
set_target_properties(formation_timeopt_local PROPERTIES
  C_STANDARD 99 C_STANDARD_REQUIRED ON C_VISIBILITY_PRESET hidden)
if(TARGET tocsim_api)
  set_target_properties(formation_timeopt_local PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/plugins)
  install(TARGETS formation_timeopt_local LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}/tocsim/plugins)
endif()
