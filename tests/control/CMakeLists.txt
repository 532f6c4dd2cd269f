add_executable(control_test laws_test.cpp law_table_test.cpp relay_test.cpp)
target_link_libraries(control_test PRIVATE tocsim_control GTest::gtest_main)
gtest_discover_tests(control_test)

# the laws in the whole loop (the factory, the engines, the worlds): relay on the paper's worlds
# and on rigid bodies
add_executable(control_loop_test relay_world_test.cpp relay_rigid_test.cpp)
target_link_libraries(control_loop_test PRIVATE tocsim_factory tocsim_io GTest::gtest_main)
target_include_directories(control_loop_test PRIVATE ${PROJECT_SOURCE_DIR}/tests/sim)
gtest_discover_tests(control_loop_test)

# plugins: loaded by the real `tocsim run`; a plain-C law from examples/ and a broken plugin built
# once per failure mode
foreach(mode WRONG_ABI MISSING_SYMBOL CREATE_FAILS COMPUTE_FAILS HUGE_MESSAGE INF_TORQUE NAN_ALPHA
             CRASHES ABORTS HANGS EXITS BAD_NAME)
  string(TOLOWER ${mode} lower)
  add_library(broken_plugin_${lower} MODULE ${PROJECT_SOURCE_DIR}/tests/data/control/broken_plugin.c)
  target_include_directories(broken_plugin_${lower} PRIVATE ${PROJECT_SOURCE_DIR}/src)
  target_compile_definitions(broken_plugin_${lower} PRIVATE BROKEN_${mode})
  # under scripts/sanitize.sh, UBSan would report the deliberate NULL store as "store to null
  # pointer" and exit instead of dying by SIGSEGV, which is the failure these plugins stand for
  target_compile_options(broken_plugin_${lower} PRIVATE $<$<BOOL:${TOCSIM_SANITIZE}>:-fno-sanitize=all>)
  list(APPEND plugin_defs ${mode}_PLUGIN="$<TARGET_FILE:broken_plugin_${lower}>")
  list(APPEND plugin_targets broken_plugin_${lower})
endforeach()
add_library(relay_plugin MODULE ${PROJECT_SOURCE_DIR}/tests/data/control/relay_plugin.c)
target_include_directories(relay_plugin PRIVATE ${PROJECT_SOURCE_DIR}/src)
find_library(MATH_LIBRARY m)
if(MATH_LIBRARY)
  target_link_libraries(relay_plugin PRIVATE ${MATH_LIBRARY})
endif()
list(APPEND plugin_defs RELAY_PLUGIN="$<TARGET_FILE:relay_plugin>")
list(APPEND plugin_targets relay_plugin)
add_library(gyro_plugin MODULE ${PROJECT_SOURCE_DIR}/tests/data/control/gyro_plugin.c)
target_include_directories(gyro_plugin PRIVATE ${PROJECT_SOURCE_DIR}/src)
list(APPEND plugin_defs GYRO_PLUGIN="$<TARGET_FILE:gyro_plugin>")
list(APPEND plugin_targets gyro_plugin)
# the example law built against the frozen revision-1 header (tests/data/control/rev1): a plugin
# from before revision 2, whose smaller structs this host must still serve unchanged
add_library(timeopt_local_c_rev1 MODULE ${PROJECT_SOURCE_DIR}/examples/plugins/timeopt_local_c/timeopt_local_c.c)
target_include_directories(timeopt_local_c_rev1 PRIVATE ${PROJECT_SOURCE_DIR}/tests/data/control/rev1)
if(MATH_LIBRARY)
  target_link_libraries(timeopt_local_c_rev1 PRIVATE ${MATH_LIBRARY})
endif()
set_target_properties(timeopt_local_c_rev1 PROPERTIES C_STANDARD 99 C_STANDARD_REQUIRED ON
                      C_VISIBILITY_PRESET hidden)
list(APPEND plugin_defs TIMEOPT_LOCAL_C_REV1_PLUGIN="$<TARGET_FILE:timeopt_local_c_rev1>")
list(APPEND plugin_targets timeopt_local_c_rev1)
add_executable(control_plugin_test plugin_test.cpp)
target_link_libraries(control_plugin_test PRIVATE nlohmann_json::nlohmann_json GTest::gtest_main)
target_compile_definitions(control_plugin_test PRIVATE ${plugin_defs}
  TOCSIM_EXE="$<TARGET_FILE:tocsim>" TIMEOPT_LOCAL_C_PLUGIN="$<TARGET_FILE:timeopt_local_c>"
  FORMATION_PLUGIN="$<TARGET_FILE:formation_timeopt_local>")
add_dependencies(control_plugin_test tocsim timeopt_local_c formation_timeopt_local
                 ${plugin_targets})
gtest_discover_tests(control_plugin_test)
