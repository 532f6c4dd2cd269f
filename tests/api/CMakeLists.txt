add_executable(api_test api_test.cpp)
target_link_libraries(api_test PRIVATE tocsim::tocsim GTest::gtest_main)
gtest_discover_tests(api_test)
