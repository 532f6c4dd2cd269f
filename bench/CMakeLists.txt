# Google Benchmark programs.
find_package(benchmark REQUIRED)

# ms per 1280x720 frame for 6 and 100 robots; render-while-simulating vs simulating alone
add_executable(tocsim_render_bench render_bench.cpp)
target_link_libraries(tocsim_render_bench PRIVATE tocsim_app_lib tocsim_render tocsim_io
                      benchmark::benchmark)
target_compile_definitions(tocsim_render_bench PRIVATE TOCSIM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# robot-ticks per second on Bullet for 1 to 1000 robots; share of a tick outside stepSimulation
add_executable(tocsim_bullet_bench bullet_bench.cpp)
target_link_libraries(tocsim_bullet_bench PRIVATE tocsim_sim tocsim_io benchmark::benchmark)
target_compile_definitions(tocsim_bullet_bench PRIVATE TOCSIM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# ideal engine at a million robots against a memory-bandwidth triad and the pre-issue-8 engine
add_executable(tocsim_ideal_bench ideal_bench.cpp)
target_link_libraries(tocsim_ideal_bench PRIVATE tocsim_sim tocsim_io benchmark::benchmark)
target_compile_definitions(tocsim_ideal_bench PRIVATE TOCSIM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
