# the factories: the built-in laws and plugins, the ideal and Bullet engines, behind the sim's
# interfaces (tocsim_sim itself links neither Bullet nor the plugin loader)
add_library(tocsim_factory factory.cpp)
target_link_libraries(tocsim_factory PUBLIC tocsim_sim tocsim_engine_ideal tocsim_engine_bullet
                      tocsim_control_plugin)
