add_library(tocsim_engine_ideal ideal/ideal_engine.cpp)
target_link_libraries(tocsim_engine_ideal PUBLIC tocsim_model)

# the rigid-body engine: Bullet in double precision. Link ONLY the -float64 libraries and define
# BT_USE_DOUBLE_PRECISION: mixing float and double Bullet corrupts memory silently.
find_path(TOCSIM_BULLET_INCLUDE_DIR btBulletDynamicsCommon.h PATH_SUFFIXES bullet REQUIRED)
foreach(lib BulletDynamics BulletCollision LinearMath)
  find_library(TOCSIM_BULLET_${lib} ${lib}-float64 REQUIRED)
  list(APPEND TOCSIM_BULLET_LIBRARIES ${TOCSIM_BULLET_${lib}})
endforeach()
add_library(tocsim_engine_bullet bullet/bullet_engine.cpp bullet/energy_audit.cpp bullet/island.cpp
                                 bullet/reach_groups.cpp bullet/robot_builder.cpp bullet/robot_contacts.cpp bullet/support.cpp
                                 bullet/round_plane_collision.cpp bullet/tip_torques.cpp
                                 bullet/traction_bound.cpp)
target_include_directories(tocsim_engine_bullet SYSTEM PRIVATE ${TOCSIM_BULLET_INCLUDE_DIR})
target_compile_definitions(tocsim_engine_bullet PRIVATE BT_USE_DOUBLE_PRECISION)
target_link_libraries(tocsim_engine_bullet PUBLIC tocsim_model PRIVATE ${TOCSIM_BULLET_LIBRARIES})
