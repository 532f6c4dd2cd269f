add_executable(app_test cli_test.cpp)
target_link_libraries(app_test PRIVATE GTest::gtest_main)
target_compile_definitions(app_test PRIVATE TOCSIM_BINARY="$<TARGET_FILE:tocsim>")
add_dependencies(app_test tocsim)
gtest_discover_tests(app_test)

add_executable(slurm_backend_test slurm_backend_test.cpp)
target_link_libraries(slurm_backend_test PRIVATE tocsim_app_lib GTest::gtest_main)
gtest_discover_tests(slurm_backend_test)
