add_executable(factory_test factory_test.cpp)
target_link_libraries(factory_test PRIVATE tocsim_factory tocsim_io GTest::gtest_main)
gtest_discover_tests(factory_test)
