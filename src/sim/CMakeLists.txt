add_library(tocsim_sim simulation.cpp metrics.cpp)
target_link_libraries(tocsim_sim PUBLIC tocsim_control tocsim_engine_ideal)
