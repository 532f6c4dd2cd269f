// libFuzzer harness: arbitrary bytes as a world file, through the whole world reader (the text
// checks, YAML, every key, the graph) and, when it parses, the burger URDF and the parameters.
#include <cstddef>
#include <cstdint>
#include <string>

#include "io/world_reader.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  // the world claims to live in worlds/, so `robot: ../models/burger/burger.urdf` resolves
  const std::string path = std::string(TOCSIM_SOURCE_DIR) + "/worlds/fuzz.yaml";
  auto spec = tocsim::io::ParseWorldSpec(text, path);
  // large teams are valid but slow to build; the reader's limits are what the fuzzer tests
  if (spec && spec->robots.size() <= 10000 && spec->edges.size() <= 100000) {
    (void)tocsim::io::LoadWorldFromText(text, path);
  }
  return 0;
}
