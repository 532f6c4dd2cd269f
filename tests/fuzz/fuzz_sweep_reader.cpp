// libFuzzer harness: arbitrary bytes as a sweep file, through the sweep reader (the text checks,
// YAML, every key, axes, seeds, the run count) and, when it parses, the overrides of its first
// runs applied to the base world, as `tocsim sweep` checks every point before it writes anything.
#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <fstream>
#include <sstream>
#include <string>

#include "io/sweep_reader.h"
#include "io/world_reader.h"

namespace {

// the sweep claims to live in examples/sweeps/, so `world: ../../worlds/six_robots.yaml` resolves
const std::string kSweepPath = std::string(TOCSIM_SOURCE_DIR) + "/examples/sweeps/fuzz.yaml";
// each run loads the world once; a handful of them reach every axis's first values
constexpr std::uint64_t kRunsTried = 4;

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  auto spec = tocsim::io::ParseSweep(text, kSweepPath);
  if (!spec) return 0;
  std::ifstream in(spec->world, std::ios::binary);
  std::ostringstream world;
  world << in.rdbuf();
  const std::uint64_t runs = std::min(spec->run_count(), kRunsTried);
  for (std::uint64_t run = 0; run < runs; ++run) {
    auto spec_of_run = tocsim::io::ParseWorldSpec(world.str(), spec->world,
                                                  tocsim::io::PointOverrides(*spec, run));
    // large teams are valid but slow to build; the reader's limits are what the fuzzer tests
    if (spec_of_run && spec_of_run->robots.size() <= 10000 && spec_of_run->edges.size() <= 100000) {
      (void)tocsim::io::LoadWorldFromText(world.str(), spec->world,
                                          tocsim::io::PointOverrides(*spec, run));
    }
  }
  return 0;
}
