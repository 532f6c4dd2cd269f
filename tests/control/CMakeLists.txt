add_executable(control_test laws_test.cpp)
target_link_libraries(control_test PRIVATE tocsim_control GTest::gtest_main)
gtest_discover_tests(control_test)
