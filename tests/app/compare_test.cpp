// `tocsim compare` end to end: a torque above what friction transmits slips on Bullet and
// converges later than on the ideal model.
#include <cstdlib>
#include <filesystem>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "test_util.h"

namespace tocsim::app {
namespace {

/// Far above burger's traction limit (about 0.045 N m forward, its centre of mass behind the
/// axle): the ideal model converges in T* ~ 1/tau_max, Bullet cannot.
constexpr double kAboveTraction_Nm = 0.5;

TEST(CompareCommand, TorqueAboveTractionShowsSlipAndSlowerConvergence) {
  testing::TempDir dir;
  std::string yaml = testing::ReadFile(testing::SourceDir() / "worlds" / "six_robots.yaml");
  const std::string key = "tau_max: 0.02";
  const auto at = yaml.find(key);
  ASSERT_NE(at, std::string::npos);
  yaml.replace(at, key.size(), "tau_max: " + std::to_string(kAboveTraction_Nm));
  const auto robot = yaml.find("../models/");
  ASSERT_NE(robot, std::string::npos);
  yaml.replace(robot, 10, (testing::SourceDir() / "models").string() + "/");
  const std::string world = dir.Write("slippy.yaml", yaml);
  const std::string out = (dir.path() / "out").string();
  const std::string cmd = std::string(TOCSIM_BINARY) + " compare " + world + " --out " + out +
                          " --duration 1.0 -q > /dev/null";
  ASSERT_EQ(std::system(cmd.c_str()), 0) << cmd;
  const auto j = nlohmann::json::parse(testing::ReadFile(dir.path() / "out" / "compare.json"));
  EXPECT_GT(j["slip_max"].get<double>(), 0.01);
  ASSERT_FALSE(j["convergence_time"]["ideal_iw"].is_null());
  // Bullet either never settles within the run or takes far longer than the ideal model
  if (!j["convergence_ratio"]["bullet_over_ideal_iw"].is_null()) {
    EXPECT_GT(j["convergence_ratio"]["bullet_over_ideal_iw"].get<double>(), 1.5);
  }
  const std::string csv = testing::ReadFile(dir.path() / "out" / "compare.csv");
  EXPECT_EQ(csv.substr(0, csv.find('\n')),
            "t,robot,wR_ideal,wL_ideal,x_ideal,y_ideal,wR_ideal_iw,wL_ideal_iw,x_ideal_iw,"
            "y_ideal_iw,wR_bullet,wL_bullet,x_bullet,y_bullet,slipR_bullet,slipL_bullet");
  for (const char* run : {"ideal", "ideal_iw", "bullet"}) {
    EXPECT_TRUE(std::filesystem::exists(dir.path() / "out" / run / "summary.json")) << run;
  }
}

}  // namespace
}  // namespace tocsim::app
