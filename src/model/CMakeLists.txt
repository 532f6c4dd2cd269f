add_library(tocsim_model diff_drive_params.cpp formation_spec.cpp graph.cpp tip_onsets.cpp world_spec.cpp
            world_override.cpp)
target_link_libraries(tocsim_model PUBLIC tocsim_core)
