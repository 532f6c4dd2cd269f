# `tocsim plot`: gnuplot scripts and PNGs from run folders (the only code that runs gnuplot).
add_library(tocsim_plot plot.cpp run_data.cpp gnuplot.cpp)
target_link_libraries(tocsim_plot PUBLIC tocsim_core PRIVATE tocsim_io nlohmann_json::nlohmann_json)
