add_library(tocsim_control consensus_law.cpp consensus.cpp timeopt.cpp timeopt_local.cpp
            controller_registry.cpp)
target_link_libraries(tocsim_control PUBLIC tocsim_model)
