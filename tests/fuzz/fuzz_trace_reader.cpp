// libFuzzer harness: arbitrary bytes as a trace.csv, read as render and plot read it.
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <string>

#include <unistd.h>

#include "io/trace_reader.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  // the reader takes a path: one scratch file per fuzzing process
  static const std::string path = (std::filesystem::temp_directory_path() /
                                   ("tocsim_fuzz_trace_" + std::to_string(::getpid()) + ".csv"))
                                      .string();
  std::FILE* f = std::fopen(path.c_str(), "wb");
  if (f == nullptr) return 0;
  std::fwrite(data, 1, size, f);
  std::fclose(f);
  auto table = tocsim::io::ReadTrace(path);
  if (table) {
    for (const std::string& name : table->names()) (void)table->column(name).size();
    if (table->rows() > 0) (void)table->line_of_row(table->rows() - 1);
  }
  (void)tocsim::io::ReadNumericCsv(path, {"t"});
  return 0;
}
