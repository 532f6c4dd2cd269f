// The factories: each built-in law and engine by its name, the world's file and line on a
// controller that cannot be made, and the engine's thread count never changing what it computes.
#include "factory/factory.h"

#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "io/world_reader.h"
#include "model/engine_kind.h"
#include "model/law.h"
#include "test_util.h"

namespace tocsim::factory {
namespace {

model::World SixRobots(const model::WorldOverrides& o = {}) {
  auto w = io::LoadWorld((testing::SourceDir() / "worlds" / "six_robots.yaml").string(), o);
  EXPECT_TRUE(w) << w.error().ToString();
  return *w;
}

TEST(Factory, EveryBuiltInLawIsMadeByItsName) {
  for (const model::LawInfo& law : model::kLaws) {
    const model::World w = SixRobots({{"controller.law", std::string(law.name)}});
    auto c = MakeController(w);
    ASSERT_TRUE(c) << law.name << ": " << c.error().ToString();
    EXPECT_EQ((*c)->name(), law.name);
  }
}

TEST(Factory, EveryEngineIsMadeByItsNameAndHoldsTheTeam) {
  const model::World w = SixRobots();
  for (const model::EngineInfo& e : model::kEngines) {
    auto engine = MakeEngine(w, std::string(e.name));
    ASSERT_TRUE(engine) << e.name << ": " << engine.error().ToString();
    EXPECT_EQ((*engine)->name(), e.name);
    EXPECT_EQ((*engine)->size(), 6);
  }
}

TEST(Factory, AnUnknownEngineNamesTheEngines) {
  auto engine = MakeEngine(SixRobots(), "mujoco");
  ASSERT_FALSE(engine);
  EXPECT_EQ(engine.error().key, "engine");
  EXPECT_NE(engine.error().message.find("unknown engine 'mujoco'; engines: ideal, bullet"),
            std::string::npos)
      << engine.error().message;
}

// a law set in code (the API's WithLawAndEngine) that the reader never saw: the factory still
// refuses it, at the world's controller.law
TEST(Factory, AnUnknownLawSetInCodeIsRefused) {
  model::World w = SixRobots();
  w.spec.controller.law = "fastest";
  auto c = MakeController(w);
  ASSERT_FALSE(c);
  EXPECT_EQ(c.error().key, "controller.law");
  EXPECT_NE(c.error().message.find("unknown law 'fastest'"), std::string::npos);
  EXPECT_NE(c.error().file.find("six_robots.yaml"), std::string::npos) << c.error().ToString();
}

// the error points where the plugin was named: here the override, not the world file
TEST(Factory, APluginThatDoesNotLoadIsAnErrorWhereItWasNamed) {
  const model::World w = SixRobots({{"controller", "{plugin: /nonexistent/libno_law.so}"}});
  EXPECT_TRUE(w.spec.controller.law.empty());  // the plugin is the law
  auto c = MakeController(w);
  ASSERT_FALSE(c);
  EXPECT_EQ(c.error().key, "controller.plugin");
  EXPECT_NE(c.error().message.find("libno_law.so"), std::string::npos) << c.error().message;
  EXPECT_EQ(c.error().ToString().rfind("--set controller={plugin: /nonexistent/libno_law.so}: ", 0),
            0u)
      << c.error().ToString();
}

// the engine's threads step islands on more cores, never change a bit of the state
TEST(Factory, BulletOnTwoThreadsSamplesWhatOneThreadDoes) {
  const model::World w =
      SixRobots({{"robots", "{count: 8, columns: 4, spacing: 0.6, v: [0, 0.2], omega: [-1, 1]}"}});
  auto one = MakeEngine(w, "bullet", {.threads = 1});
  auto two = MakeEngine(w, "bullet", {.threads = 2});
  ASSERT_TRUE(one && two);
  const std::vector<Eigen::Vector2d> tau(8, Eigen::Vector2d(0.01, -0.005));
  for (int k = 0; k < 50; ++k) {
    ASSERT_TRUE((*one)->Step(tau, w.spec.dt_s));
    ASSERT_TRUE((*two)->Step(tau, w.spec.dt_s));
  }
  std::vector<model::RobotSample> a(8), b(8);
  (*one)->Sample(a);
  (*two)->Sample(b);
  for (int i = 0; i < 8; ++i) {
    EXPECT_EQ(a[i].x_m, b[i].x_m) << i;
    EXPECT_EQ(a[i].yaw_rad, b[i].yaw_rad) << i;
    EXPECT_EQ(a[i].q, b[i].q) << i;
  }
}

}  // namespace
}  // namespace tocsim::factory
