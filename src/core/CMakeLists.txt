add_library(tocsim_core diagnostic.cpp atomic_file.cpp text.cpp worker_pool.cpp staged_folder.cpp pid_lock.cpp)
find_package(Threads REQUIRED)
target_include_directories(tocsim_core PUBLIC ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(tocsim_core PUBLIC Eigen3::Eigen Threads::Threads)
