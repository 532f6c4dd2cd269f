// `--set KEY=VALUE`: overrides patch the world's YAML before it is checked, on every key class
// (scalar, nested, list item, whole list), and their errors name the override.
#include <gtest/gtest.h>

#include "io/world_reader.h"
#include "test_util.h"

namespace tocsim::io {
namespace {

using testing::TempDir;

constexpr char kWorld[] =
    "name: t\n"
    "robot: robot.urdf\n"
    "tau_max: 0.5\n"
    "duration: 1.0\n"
    "dt: 0.001\n"
    "reference: {v: 0.3, omega: 0.2}\n"
    "graph: {topology: complete}\n"
    "robots:\n"
    "  - {x: 0, y: 0}\n"
    "  - {x: 1, y: 0, v: 0.1}\n"
    "  - {x: 2, y: 0, omega: 0.5}\n";

struct Overrides : ::testing::Test {
  TempDir dir;
  std::string path;
  void SetUp() override {
    dir.Write("robot.urdf", testing::SimpleUrdf());
    path = dir.Write("world.yaml", kWorld);
  }
  model::World Load(const model::WorldOverrides& o) {
    auto w = LoadWorld(path, o);
    EXPECT_TRUE(w.ok()) << w.error().ToString();
    return w.ok() ? *w : model::World{};
  }
  std::string Error(const model::WorldOverrides& o) {
    auto w = LoadWorld(path, o);
    EXPECT_FALSE(w.ok());
    if (w.ok()) return "";
    EXPECT_EQ(w.error().exit_code(), 2);
    return w.error().ToString();
  }
};

TEST_F(Overrides, ScalarKey) {
  const model::World w = Load({{"tau_max", "0.1"}, {"dt", "0.002"}});
  EXPECT_DOUBLE_EQ(w.spec.tau_max_Nm, 0.1);
  EXPECT_DOUBLE_EQ(w.spec.dt_s, 0.002);
}

TEST_F(Overrides, NestedKeyIsCreatedWhenMissing) {
  const model::World w = Load({{"graph.topology", "ring"}, {"noise.seed", "7"}});
  EXPECT_EQ(w.spec.topology, "ring");
  EXPECT_EQ(w.graph.edge_count(), 6);  // a ring of 3, both ways
  EXPECT_EQ(w.spec.noise.seed, 7u);
}

TEST_F(Overrides, ListValueAndListItem) {
  const model::World w = Load({{"graph.pinned", "[0, 2]"}, {"robots[1].v", "0.25"}});
  EXPECT_EQ(w.spec.pinned, (std::vector<int>{0, 2}));
  EXPECT_DOUBLE_EQ(w.spec.robots[1].v_mps, 0.25);
  EXPECT_DOUBLE_EQ(w.spec.robots[0].v_mps, 0.0);
}

TEST_F(Overrides, WholeListReplacedByAGenerator) {
  const model::World w =
      Load({{"robots", "{count: 200, columns: 20}"}, {"graph.topology", "ring"}});
  EXPECT_EQ(w.n_robots(), 200);
}

TEST_F(Overrides, LaterOverrideWins) {
  EXPECT_DOUBLE_EQ(Load({{"tau_max", "0.1"}, {"tau_max", "0.3"}}).spec.tau_max_Nm, 0.3);
}

TEST_F(Overrides, SourceTextIsThePatchedWorld) {
  const model::World w = Load({{"graph.topology", "ring"}});
  auto again = ParseWorldSpec(w.spec.source_text, path);
  ASSERT_TRUE(again.ok()) << again.error().ToString();
  EXPECT_EQ(again->topology, "ring");
}

TEST_F(Overrides, UnknownKeyGetsDidYouMean) {
  EXPECT_EQ(Error({{"graph.topolgy", "ring"}})
                .rfind("--set graph.topolgy=ring: error: graph.topolgy: unknown key (did you mean "
                       "'topology'?)",
                       0),
            0u);
}

TEST_F(Overrides, BadValueNamesKeyAndFlag) {
  EXPECT_EQ(Error({{"tau_max", "-1"}}),
            "--set tau_max=-1: error: tau_max: must be positive, got -1");
  EXPECT_NE(Error({{"graph.pinned", "[0, 7]"}})
                .find("--set graph.pinned=[0, 7]: error: graph.pinned[1]: robot 7 does not exist"),
            std::string::npos);
}

TEST_F(Overrides, PathThroughAListOrPastItsEnd) {
  EXPECT_NE(Error({{"robots.count", "3"}}).find("robots is a list in the world"),
            std::string::npos);
  EXPECT_NE(Error({{"robots[5].x", "3"}}).find("index 5 is past the end of robots (3 items)"),
            std::string::npos);
  EXPECT_NE(Error({{"tau_max.x", "3"}}).find("tau_max is a single value"), std::string::npos);
}

TEST_F(Overrides, MalformedKeyOrValue) {
  EXPECT_NE(Error({{"graph..topology", "ring"}}).find("not a key path"), std::string::npos);
  EXPECT_NE(Error({{"robots[x]", "1"}}).find("not a key path"), std::string::npos);
  EXPECT_NE(Error({{"graph.pinned", "[0, 2"}}).find("the value is not valid YAML"),
            std::string::npos);
}

TEST_F(Overrides, GraphErrorAfterAGraphOverrideNamesIt) {
  // robot 0 is pinned but the custom edges never reach it from 0: the override made that
  const std::string msg = Error({{"graph", "{topology: custom, edges: [[1, 2]]}"}});
  EXPECT_EQ(
      msg.rfind(
          "--set graph={topology: custom, edges: [[1, 2]]}: error: graph: consensus is impossible",
          0),
      0u)
      << msg;
}

TEST_F(Overrides, ErrorsElsewhereKeepTheFileLine) {
  std::string text = kWorld;
  text.replace(text.find("duration: 1.0"), 13, "duration: 1e-4");
  const std::string bad = dir.Write("bad.yaml", text);
  auto w = LoadWorld(bad, {{"tau_max", "0.1"}});
  ASSERT_FALSE(w.ok());
  EXPECT_EQ(w.error().ToString().rfind(bad + ":5: error: dt: ", 0), 0u) << w.error().ToString();
}

TEST_F(Overrides, OriginReplacesFileAndKey) {
  model::WorldOverride o{"tau_max", "-1"};
  o.origin = "sweep.yaml";
  o.origin_line = 7;
  o.origin_key = "axes.tau_max[2]";
  o.world_key_in_message = true;
  EXPECT_EQ(Error({o}), "sweep.yaml:7: error: axes.tau_max[2]: tau_max: must be positive, got -1");
}

}  // namespace
}  // namespace tocsim::io
