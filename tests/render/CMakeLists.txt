# Renderer tests: headless (OSMesa), run in CI.
add_executable(render_test render_test.cpp frame_sink_test.cpp)
target_link_libraries(render_test PRIVATE tocsim_render tocsim_io GTest::gtest_main)
gtest_discover_tests(render_test)

# the commands end to end: `tocsim render` and `tocsim run --video`, checked with ffprobe
add_executable(render_command_test render_command_test.cpp)
target_link_libraries(render_command_test PRIVATE tocsim_render tocsim_io GTest::gtest_main)
target_compile_definitions(render_command_test PRIVATE TOCSIM_EXE="$<TARGET_FILE:tocsim>")
add_dependencies(render_command_test tocsim)
gtest_discover_tests(render_command_test PROPERTIES TIMEOUT 300)
