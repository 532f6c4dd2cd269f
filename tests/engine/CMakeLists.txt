add_executable(engine_test ideal_engine_test.cpp bullet_engine_test.cpp bullet_vs_ideal_test.cpp bullet_report_test.cpp
               bullet_islands_test.cpp reach_groups_test.cpp)
target_link_libraries(engine_test PRIVATE tocsim_factory tocsim_io nlohmann_json::nlohmann_json GTest::gtest_main)
target_compile_definitions(engine_test PRIVATE TOCSIM_BINARY="$<TARGET_FILE:tocsim>")
add_dependencies(engine_test tocsim)
# ideal_engine_test.cpp shares the sim tests' fixtures (sim_fixtures.h)
target_include_directories(engine_test PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/../sim)
gtest_discover_tests(engine_test)
