# The C++ API of include/tocsim/tocsim.h as the shared library libtocsim.so (tocsim::tocsim):
# what an embedding program and the Python module link. The modules it is built from stay static
# libraries whose symbols it does not export, so only the API's standard-library types cross it.
find_package(Threads REQUIRED)
add_library(tocsim_api SHARED api.cpp simulation.cpp trace_recorder.cpp
            function_controller.cpp)
add_library(tocsim::tocsim ALIAS tocsim_api)
target_include_directories(tocsim_api PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
                                             $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_compile_features(tocsim_api PUBLIC cxx_std_20)
target_compile_definitions(tocsim_api PRIVATE TOCSIM_VERSION="${PROJECT_VERSION}")
# the run library, not the command line: no CLI11, renderer or gnuplot in libtocsim
target_link_libraries(tocsim_api PRIVATE tocsim_run Threads::Threads)
target_link_options(tocsim_api PRIVATE -Wl,--exclude-libs,ALL)
set_target_properties(tocsim_api PROPERTIES OUTPUT_NAME tocsim EXPORT_NAME tocsim
                      VERSION ${PROJECT_VERSION} SOVERSION ${PROJECT_VERSION_MAJOR}
                      LIBRARY_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/lib)
