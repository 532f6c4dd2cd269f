add_executable(sim_test simulation_test.cpp determinism_test.cpp metrics_test.cpp
                        formation_test.cpp tick_loop_test.cpp heterogeneous_test.cpp)
target_link_libraries(sim_test PRIVATE tocsim_factory tocsim_io GTest::gtest_main)
gtest_discover_tests(sim_test)
target_compile_definitions(sim_test PRIVATE TOCSIM_BINARY="$<TARGET_FILE:tocsim>")
add_dependencies(sim_test tocsim)
