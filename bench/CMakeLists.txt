# Google Benchmark programs.
find_package(benchmark REQUIRED)

# ms per 1280x720 frame for 6 and 100 robots; render-while-simulating vs simulating alone
add_executable(tocsim_render_bench render_bench.cpp)
target_link_libraries(tocsim_render_bench PRIVATE tocsim_app_lib tocsim_render tocsim_io
                      benchmark::benchmark)
target_compile_definitions(tocsim_render_bench PRIVATE TOCSIM_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                                                  TOCSIM_EXE="$<TARGET_FILE:tocsim>")
add_dependencies(tocsim_render_bench tocsim)

# Bullet: 100 and 1000 robots against a raw-Bullet loop, threads, solver early exit, trace cost
add_executable(tocsim_bullet_bench bullet_bench.cpp raw_bullet_loop.cpp)
target_include_directories(tocsim_bullet_bench SYSTEM PRIVATE ${TOCSIM_BULLET_INCLUDE_DIR})
target_compile_definitions(tocsim_bullet_bench PRIVATE BT_USE_DOUBLE_PRECISION)
target_link_libraries(tocsim_bullet_bench PRIVATE tocsim_factory tocsim_io benchmark::benchmark
                      ${TOCSIM_BULLET_BulletDynamics} ${TOCSIM_BULLET_BulletCollision}
                      ${TOCSIM_BULLET_LinearMath})
target_compile_definitions(tocsim_bullet_bench PRIVATE TOCSIM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# ideal engine at a million robots against a memory-bandwidth triad and the pre-issue-8 engine
add_executable(tocsim_ideal_bench ideal_bench.cpp)
target_link_libraries(tocsim_ideal_bench PRIVATE tocsim_factory tocsim_io benchmark::benchmark)
target_compile_definitions(tocsim_ideal_bench PRIVATE TOCSIM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# a controller plugin's per-tick cost: built in, loaded into the process, isolated in a child
add_executable(tocsim_plugin_bench plugin_bench.cpp)
target_link_libraries(tocsim_plugin_bench PRIVATE tocsim_factory tocsim_io benchmark::benchmark)
target_compile_definitions(tocsim_plugin_bench PRIVATE TOCSIM_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                           TIMEOPT_LOCAL_C_PLUGIN="$<TARGET_FILE:timeopt_local_c>")
add_dependencies(tocsim_plugin_bench timeopt_local_c)

# trace.h5 against trace.csv: write (a 100-robot run with each writer, and with none) and read
add_executable(tocsim_trace_bench trace_bench.cpp)
target_link_libraries(tocsim_trace_bench PRIVATE tocsim_factory tocsim_io benchmark::benchmark)
target_compile_definitions(tocsim_trace_bench PRIVATE TOCSIM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
