add_library(tocsim_control consensus_law.cpp consensus.cpp timeopt.cpp timeopt_local.cpp relay.cpp
            controller_registry.cpp plugin_controller.cpp)
target_link_libraries(tocsim_control PUBLIC tocsim_model PRIVATE ${CMAKE_DL_LIBS})
# bare plugin names (`controller: {plugin: timeopt_local_c}`) are also looked for where the build
# puts examples/plugins
set_source_files_properties(plugin_controller.cpp PROPERTIES COMPILE_DEFINITIONS
                            TOCSIM_PLUGIN_DIR="${PROJECT_BINARY_DIR}/plugins")
