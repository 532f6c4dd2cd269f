// Same world and seed, same trace bytes; and every shipped model and world loads and runs.
#include <cstdint>
#include <cstdlib>
#include <filesystem>

#include <gtest/gtest.h>
#include <sys/wait.h>

#include "io/world_reader.h"
#include "sim_fixtures.h"

namespace tocsim::sim {
namespace {

std::string RunToTrace(const std::string& world_path, const std::filesystem::path& out,
                       const std::string& duration = "0.5") {
  const std::string cmd = std::string(TOCSIM_BINARY) + " run " + world_path + " --quiet --out " +
                          out.string() + " --duration " + duration + " > /dev/null";
  EXPECT_EQ(std::system(cmd.c_str()), 0) << cmd;
  return testing::ReadFile(out / "trace.csv");
}

TEST(Determinism, SameWorldAndSeedGiveTheSameTraceBytes) {
  testing::TempDir dir;
  const std::string world = dir.Write("noisy.yaml", R"(name: noisy
robot: )" + (testing::SourceDir() / "models/burger/burger.urdf").string() +
                                                        R"(
tau_max: 0.05
duration: 1.0
dt: 0.001
reference: {v: 0.2, omega: 0.5}
controller: {law: timeopt}
noise: {seed: 42, speed_std: 0.02, torque_std: 0.001}
robots:
  - {x: 0, y: 0}
  - {x: 1, y: 0, v: 0.1, omega: 1.0}
  - {x: 2, y: 0, v: -0.1, omega: -1.0}
)");
  const std::string a = RunToTrace(world, dir.path() / "a");
  const std::string b = RunToTrace(world, dir.path() / "b");
  ASSERT_GT(a.size(), 1000u);
  EXPECT_EQ(a, b);
  EXPECT_EQ(testing::ReadFile(dir.path() / "a/summary.json"),
            testing::ReadFile(dir.path() / "b/summary.json"));
}

// FNV-1a, 64 bits
std::uint64_t Fnv1a(const std::string& bytes) {
  std::uint64_t h = 0xcbf29ce484222325ull;
  for (unsigned char c : bytes) {
    h ^= c;
    h *= 0x100000001b3ull;
  }
  return h;
}

TEST(Determinism, GoldenHashOfThePaperNoiseWorld) {
  // the figure-9 world (noise on) for 0.3 s: any change to the law, the ZOH update, the noise
  // stream or its draw order, or the trace format changes these bytes. If a change is meant to,
  // re-pin the hash and say why in the commit.
  constexpr std::uint64_t kGolden = 0xdb590b1a2eb6b49aull;  // issue 10: z, roll, pitch columns
  testing::TempDir dir;
  const std::string trace = RunToTrace(
      (testing::SourceDir() / "worlds/paper/fig9_noise.yaml").string(), dir.path() / "g", "0.3");
  EXPECT_EQ(Fnv1a(trace), kGolden) << "trace of " << trace.size() << " bytes";
}

TEST(Interrupt, SigtermStopsTheRunAndLeavesNoFiles) {
  testing::TempDir dir;
  const std::string world = dir.Write("long.yaml", R"(name: long
robot: )" + (testing::SourceDir() / "models/burger/burger.urdf").string() +
                                                       R"(
tau_max: 0.02
duration: 100000
dt: 0.001
reference: {v: 0.2, omega: 0.5}
graph: {topology: ring}
robots: {count: 200, v: [0, 0.2]}
)");
  const std::filesystem::path out = dir.path() / "out";
  // a run of hours, sent SIGTERM after a second: exit 1 and an empty folder
  const std::string cmd = "timeout --preserve-status -s TERM 1 " + std::string(TOCSIM_BINARY) +
                          " run " + world + " -q --out " + out.string() + " > /dev/null 2>&1";
  const int status = std::system(cmd.c_str());
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 1);
  int files = 0;
  if (std::filesystem::exists(out)) {
    for (const auto& e : std::filesystem::directory_iterator(out)) {
      ADD_FAILURE() << "left behind: " << e.path();
      ++files;
    }
  }
  EXPECT_EQ(files, 0);
}

TEST(Smoke, EveryShippedWorldLoadsAndRunsBrieflyWithoutNaN) {
  int worlds = 0;
  for (const auto& entry :
       std::filesystem::recursive_directory_iterator(testing::SourceDir() / "worlds")) {
    if (entry.path().extension() != ".yaml" || testing::IsSweepOrManifest(entry.path())) continue;
    auto w = io::LoadWorld(entry.path().string());
    ASSERT_TRUE(w.ok()) << w.error().ToString();
    if (!w->spec.controller.plugin_path.empty()) continue;  // plugins are tested on their own
    model::World world = *w;
    world.spec.duration_s = std::min(world.spec.duration_s, 0.2);
    Recorder rec;
    const model::RunSummary s = RunIdeal(world, &rec);
    EXPECT_TRUE(std::isfinite(s.final_error)) << entry.path();
    ++worlds;
  }
  EXPECT_GE(worlds, 1);
}

}  // namespace
}  // namespace tocsim::sim
