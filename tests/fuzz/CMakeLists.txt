# libFuzzer harnesses (configure with clang and -DTOCSIM_FUZZ=ON; scripts/fuzz.sh does it). The
# libraries are instrumented by the top-level TOCSIM_FUZZ flags; the harnesses add libFuzzer's main.
foreach(harness world_reader urdf_reader trace_reader sweep_reader)
  add_executable(fuzz_${harness} fuzz_${harness}.cpp)
  target_link_libraries(fuzz_${harness} PRIVATE tocsim_io tocsim_model)
  target_link_options(fuzz_${harness} PRIVATE -fsanitize=fuzzer)
  target_compile_definitions(fuzz_${harness} PRIVATE TOCSIM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endforeach()
