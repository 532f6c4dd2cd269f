# One run from a loaded world into its run folder, whole or not at all: what the command line,
# the C++ API (libtocsim) and the Python module share. No CLI11, no renderer, no gnuplot.
add_library(tocsim_run run_world.cpp progress.cpp)
target_link_libraries(tocsim_run PUBLIC tocsim_factory tocsim_io)
