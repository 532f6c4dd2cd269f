add_executable(core_test atomic_file_test.cpp diagnostic_test.cpp worker_pool_test.cpp staged_folder_test.cpp)
target_link_libraries(core_test PRIVATE tocsim_core GTest::gtest_main)
gtest_discover_tests(core_test)
