add_library(tocsim_control control_setup.cpp nominal_torques.cpp formation.cpp consensus.cpp timeopt.cpp timeopt_local.cpp relay.cpp
            law_table.cpp)
target_link_libraries(tocsim_control PUBLIC tocsim_model)
# the plugin loader (dlopen, and the isolated child process), apart from the laws: the tick loop
# builds without it
add_library(tocsim_control_plugin plugin_controller.cpp plugin_checks.cpp isolated_plugin.cpp)
target_link_libraries(tocsim_control_plugin PUBLIC tocsim_control PRIVATE ${CMAKE_DL_LIBS})
# bare plugin names (`controller: {plugin: timeopt_local_c}`) are also looked for where the build
# puts examples/plugins
# and, installed, in LIBDIR/tocsim/plugins under the prefix the program or libtocsim sits in
set_source_files_properties(plugin_controller.cpp PROPERTIES COMPILE_DEFINITIONS
                            "TOCSIM_PLUGIN_DIR=\"${PROJECT_BINARY_DIR}/plugins\";TOCSIM_INSTALL_BINDIR=\"${CMAKE_INSTALL_BINDIR}\";TOCSIM_INSTALL_LIBDIR=\"${CMAKE_INSTALL_LIBDIR}\"")

# tocsim::plugin_api: the plugin ABI header alone (a plugin links nothing of tocsim). In the build
# tree and once installed it is included as <tocsim/tocsim_plugin.h>.
configure_file(tocsim_plugin.h ${PROJECT_BINARY_DIR}/include/tocsim/tocsim_plugin.h COPYONLY)
add_library(tocsim_plugin_api INTERFACE)
add_library(tocsim::plugin_api ALIAS tocsim_plugin_api)
set_target_properties(tocsim_plugin_api PROPERTIES EXPORT_NAME plugin_api)
target_include_directories(tocsim_plugin_api INTERFACE
                           $<BUILD_INTERFACE:${PROJECT_BINARY_DIR}/include>
                           $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
