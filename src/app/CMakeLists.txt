add_library(tocsim_app_lib run_pipeline.cpp progress.cpp run_command.cpp compare_command.cpp plot_command.cpp
            render_command.cpp paper_command.cpp paper_report.cpp slurm_backend.cpp
            student_t.cpp sweep_command.cpp sweep_gather.cpp sweep_local.cpp sweep_slurm.cpp sweep_task.cpp
            schema_command.cpp)
target_link_libraries(tocsim_app_lib PUBLIC tocsim_plot)
target_link_libraries(tocsim_app_lib PUBLIC tocsim_render)
target_link_libraries(tocsim_app_lib PUBLIC tocsim_factory tocsim_io CLI11::CLI11 PRIVATE nlohmann_json::nlohmann_json)
add_executable(tocsim main.cpp)
target_link_libraries(tocsim PRIVATE tocsim_app_lib)
# the version is CMake's project version, written nowhere else
target_compile_definitions(tocsim PRIVATE TOCSIM_VERSION="${PROJECT_VERSION}")
# the program lands at build/tocsim
set_target_properties(tocsim PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
