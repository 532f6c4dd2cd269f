add_library(tocsim_sim simulation.cpp metrics.cpp warnings.cpp)
# the tick loop sees only the Controller and Engine interfaces; the factories are src/factory
target_link_libraries(tocsim_sim PUBLIC tocsim_control)
