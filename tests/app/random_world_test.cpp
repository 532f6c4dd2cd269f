// A world with values drawn at random: its run folder's world.yaml holds the drawn values, and
// running that world.yaml repeats the run byte for byte; bad distributions are exit 2.
#include <string>
#include <utility>

#include <gtest/gtest.h>

#include "test_util.h"

namespace tocsim::app {
namespace {

namespace fs = std::filesystem;
using testing::ReadFile;
using testing::RunTocsim;
using testing::TempDir;

std::string World(const TempDir& dir, const std::string& robots, const std::string& seed,
                  const std::string& extra = "") {
  return dir.Write(
      "w.yaml", "name: w\nrobot: " + (testing::SourceDir() / "models/burger/burger.urdf").string() +
                    "\ntau_max: {uniform: [0.015, 0.03]}\nduration: 0.3\ndt: 0.001\n"
                    "reference: {v: 0.2, omega: 0.5}\ngraph: {topology: ring}\n"
                    "robots: " +
                    robots + "\nnoise: {seed: " + seed + ", speed_std: 0.01}\n" + extra);
}

// a heterogeneous team drawn per robot (README, "Heterogeneous teams")
const std::string kTeam =
    "{count: 4, spacing: 0.7, mass_scale: {uniform: [0.8, 1.2]}, "
    "wheel_radius_scale: {normal: {mean: 1, std: 0.05, lo: 0.9, hi: 1.1}}, "
    "tau_max: {uniform: [0.01, 0.03]}, friction: {uniform: [0.5, 1.0]}}";

TEST(RandomWorld, TheRunFoldersWorldRepeatsTheRunByteForByte) {
  TempDir dir;
  for (const std::string& robots :
       {std::string("{count: 9, spacing: 0.7, v: {uniform: [0, 0.2]}, "
                    "yaw: {normal: {mean: 0, std: 0.3, lo: -1, hi: 1}}}"),
        std::string("[{x: {uniform: [-0.1, 0.1]}, y: 0}, {x: 1, y: {normal: {mean: 0, std: 0.2}}, "
                    "omega: {uniform: [-1, 1]}}]"),
        kTeam}) {
    const fs::path a = dir.path() / "a", b = dir.path() / "b";
    std::string out;
    ASSERT_EQ(RunTocsim("run -q " + World(dir, robots, "11") + " --out " + a.string(), &out), 0)
        << out;
    const std::string world = ReadFile(a / "world.yaml");
    EXPECT_EQ(world.find("uniform"), std::string::npos) << world;
    EXPECT_EQ(world.find("normal"), std::string::npos) << world;
    ASSERT_EQ(RunTocsim("run -q " + (a / "world.yaml").string() + " --out " + b.string(), &out), 0)
        << out;
    for (const char* file : {"trace.csv", "summary.json", "world.yaml"}) {
      EXPECT_EQ(ReadFile(a / file), ReadFile(b / file)) << file << " of " << robots;
    }
    // another seed draws another team
    ASSERT_EQ(RunTocsim("run -q " + World(dir, robots, "12") + " --out " + b.string(), &out), 0)
        << out;
    EXPECT_NE(ReadFile(a / "world.yaml"), ReadFile(b / "world.yaml"));
    fs::remove_all(a);
    fs::remove_all(b);
  }
}

TEST(RandomWorld, ADrawnTeamOnBulletRepeatsByteForByteAndHoldsEachRobotsValues) {
  TempDir dir;
  const fs::path a = dir.path() / "a", b = dir.path() / "b";
  std::string out;
  ASSERT_EQ(
      RunTocsim("run -q " + World(dir, kTeam, "3", "engine: bullet\n") + " --out " + a.string(),
                &out),
      0)
      << out;
  const std::string world = ReadFile(a / "world.yaml");
  for (const char* key : {"mass_scale:", "wheel_radius_scale:", "friction:"}) {
    EXPECT_NE(world.find(key), std::string::npos) << key << " in " << world;
  }
  EXPECT_EQ(world.find("uniform"), std::string::npos) << world;
  ASSERT_EQ(RunTocsim("run -q " + (a / "world.yaml").string() + " --out " + b.string(), &out), 0)
      << out;
  for (const char* file : {"trace.csv", "summary.json", "world.yaml"}) {
    EXPECT_EQ(ReadFile(a / file), ReadFile(b / file)) << file;
  }
}

TEST(RandomWorld, BadDistributionsAreExit2WithFileAndLine) {
  TempDir dir;
  const fs::path out_dir = dir.path() / "r";
  for (const auto& [robots, says] :
       {std::pair<std::string, std::string>{"{count: 3, v: {uniform: [1, 0]}}",
                                            ":8: error: robots.v.uniform: lo 1 is above hi 0"},
        {"{count: 3, v: {triangular: [0, 1]}}",
         ":8: error: robots.v: unknown distribution 'triangular'"}}) {
    const std::string world = World(dir, robots, "1");
    std::string out;
    EXPECT_EQ(RunTocsim("run -q " + world + " --out " + out_dir.string(), &out), 2) << out;
    EXPECT_NE(out.find(world + says), std::string::npos) << out;
    EXPECT_FALSE(fs::exists(out_dir));
  }
}

}  // namespace
}  // namespace tocsim::app
