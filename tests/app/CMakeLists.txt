add_executable(app_test cli_test.cpp run_pipeline_test.cpp run_folder_test.cpp trace_h5_test.cpp
                        random_world_test.cpp compare_test.cpp)
target_link_libraries(app_test PRIVATE tocsim_io nlohmann_json::nlohmann_json GTest::gtest_main)
target_compile_definitions(app_test PRIVATE TOCSIM_BINARY="$<TARGET_FILE:tocsim>")
add_dependencies(app_test tocsim)
gtest_discover_tests(app_test)

add_executable(sweep_test sweep_test.cpp)
target_link_libraries(sweep_test PRIVATE tocsim_app_lib GTest::gtest_main)
target_compile_definitions(sweep_test PRIVATE TOCSIM_BINARY="$<TARGET_FILE:tocsim>"
  COMPUTE_FAILS_PLUGIN="$<TARGET_FILE:broken_plugin_compute_fails>"
  EXITS_PLUGIN="$<TARGET_FILE:broken_plugin_exits>")
add_dependencies(sweep_test tocsim broken_plugin_compute_fails broken_plugin_exits)
gtest_discover_tests(sweep_test)

add_executable(slurm_backend_test slurm_backend_test.cpp)
target_link_libraries(slurm_backend_test PRIVATE tocsim_app_lib GTest::gtest_main)
gtest_discover_tests(slurm_backend_test)

# label `slurm`: a real one-node cluster (scripts/slurm-local.sh) that the fixture starts and always
# stops; excluded from scripts/test.sh, run by scripts/test-slurm.sh
set(TOCSIM_SLURM_STATE ${PROJECT_BINARY_DIR}/slurm-cluster)
add_test(NAME slurm_cluster_start
         COMMAND ${PROJECT_SOURCE_DIR}/scripts/slurm-local.sh start ${TOCSIM_SLURM_STATE})
add_test(NAME slurm_cluster_stop
         COMMAND ${PROJECT_SOURCE_DIR}/scripts/slurm-local.sh stop ${TOCSIM_SLURM_STATE})
set_tests_properties(slurm_cluster_start PROPERTIES FIXTURES_SETUP slurm_cluster LABELS slurm)
set_tests_properties(slurm_cluster_stop PROPERTIES FIXTURES_CLEANUP slurm_cluster LABELS slurm)
add_executable(slurm_cluster_test slurm_cluster_test.cpp)
target_link_libraries(slurm_cluster_test PRIVATE tocsim_app_lib GTest::gtest_main)
target_compile_definitions(slurm_cluster_test PRIVATE TOCSIM_BINARY="$<TARGET_FILE:tocsim>")
add_dependencies(slurm_cluster_test tocsim)
gtest_discover_tests(slurm_cluster_test PROPERTIES LABELS slurm FIXTURES_REQUIRED slurm_cluster
                     ENVIRONMENT SLURM_CONF=${TOCSIM_SLURM_STATE}/slurm.conf)

add_executable(paper_test paper_test.cpp)
target_link_libraries(paper_test PRIVATE tocsim_io nlohmann_json::nlohmann_json GTest::gtest_main)
target_compile_definitions(paper_test PRIVATE TOCSIM_BINARY="$<TARGET_FILE:tocsim>")
add_dependencies(paper_test tocsim)
gtest_discover_tests(paper_test)
