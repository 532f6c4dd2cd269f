add_executable(io_test world_reader_test.cpp world_override_test.cpp sweep_reader_test.cpp
                       paper_manifest_test.cpp urdf_reader_test.cpp text_file_test.cpp
                       trace_reader_test.cpp trace_writer_test.cpp world_schema_test.cpp world_random_test.cpp
                       run_folder_test.cpp mesh_reader_test.cpp)
target_link_libraries(io_test PRIVATE tocsim_io nlohmann_json::nlohmann_json GTest::gtest_main)
gtest_discover_tests(io_test)
