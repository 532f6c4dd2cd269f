// The run folder's world.yaml is the world as it ran: `tocsim run DIR/world.yaml` repeats a run
// made with any override flag byte for byte (trace.csv, summary.json and world.yaml itself).
#include <cstdio>
#include <string>

#include <gtest/gtest.h>
#include <sys/wait.h>

#include "test_util.h"

namespace tocsim::app {
namespace {

namespace fs = std::filesystem;

using testing::RunTocsim;

class RerunFromFolder : public ::testing::TestWithParam<const char*> {};

TEST_P(RerunFromFolder, RepeatsTheRunByteForByte) {
  testing::TempDir dir;
  const fs::path first = dir.path() / "first", second = dir.path() / "second";
  const std::string world = (testing::SourceDir() / "worlds/six_robots.yaml").string();
  // short runs, unless the flag under test is the duration
  const std::string param = GetParam();
  const std::string duration = param.rfind("--duration", 0) == 0 ? "" : " --duration 0.05";
  std::string out;
  ASSERT_EQ(
      RunTocsim("run " + world + " -q" + duration + " --out " + first.string() + " " + param, &out),
      0)
      << out;
  ASSERT_EQ(
      RunTocsim("run " + (first / "world.yaml").string() + " -q --out " + second.string(), &out), 0)
      << out;
  for (const char* file : {"trace.csv", "summary.json", "world.yaml"}) {
    const std::string a = testing::ReadFile(first / file), b = testing::ReadFile(second / file);
    EXPECT_FALSE(a.empty()) << file;
    EXPECT_TRUE(a == b) << GetParam() << ": " << file << " differs";
  }
}

INSTANTIATE_TEST_SUITE_P(EveryOverrideFlag, RerunFromFolder,
                         ::testing::Values("--law consensus", "--gain 2.5", "--alpha-max inf",
                                           "--engine bullet", "--duration 0.03", "--dt 0.002",
                                           "--seed 9 --set noise.speed_std=0.05", "--log-every 7",
                                           "--wheel-inertia", "--set graph.topology=ring",
                                           "--set 'graph.pinned=[0, 2]' --set robots[3].v=0.3"));

TEST(RerunFromFolder, OverridesShowInTheRunFolderWorld) {
  testing::TempDir dir;
  const std::string world = (testing::SourceDir() / "worlds/six_robots.yaml").string();
  std::string out;
  ASSERT_EQ(RunTocsim("run " + world + " -q --duration 0.02 --dt 0.002 --law consensus --out " +
                          (dir.path() / "r").string(),
                      &out),
            0)
      << out;
  const std::string yaml = testing::ReadFile(dir.path() / "r/world.yaml");
  EXPECT_NE(yaml.find("duration: 0.02\n"), std::string::npos) << yaml;
  EXPECT_NE(yaml.find("dt: 0.002\n"), std::string::npos) << yaml;
  EXPECT_NE(yaml.find("law: consensus"), std::string::npos) << yaml;
}

TEST(SetFlag, ErrorNamesTheOverrideAndWritesNothing) {
  testing::TempDir dir;
  const std::string world = (testing::SourceDir() / "worlds/six_robots.yaml").string();
  std::string out;
  EXPECT_EQ(RunTocsim("run " + world + " -q --set graph.topolgy=ring --out " +
                          (dir.path() / "r").string(),
                      &out),
            2);
  EXPECT_EQ(
      out.rfind(
          "--set graph.topolgy=ring: error: graph.topolgy: unknown key (did you mean 'topology'?)",
          0),
      0u)
      << out;
  EXPECT_FALSE(fs::exists(dir.path() / "r"));
  EXPECT_EQ(
      RunTocsim("compare " + world + " -q --set tau_max=abc --out " + (dir.path() / "c").string(),
                &out),
      2);
  EXPECT_NE(out.find("--set tau_max=abc: error: tau_max: expected a finite number"),
            std::string::npos)
      << out;
}

}  // namespace
}  // namespace tocsim::app
