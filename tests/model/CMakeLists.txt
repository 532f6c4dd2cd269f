add_executable(model_test diff_drive_params_test.cpp graph_test.cpp tip_onsets_test.cpp)
target_link_libraries(model_test PRIVATE tocsim_io tocsim_model GTest::gtest_main)
gtest_discover_tests(model_test)
