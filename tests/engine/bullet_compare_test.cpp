// Bullet against the paper's model on the paper-like world, and `tocsim compare` end to end.
#include <cstdlib>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "factory/factory.h"
#include "io/world_reader.h"
#include "sim/simulation.h"
#include "test_util.h"

namespace tocsim::engine {
namespace {

/// The bound on the convergence time of Bullet against the ideal model with wheel inertia.
constexpr double kConvergenceRelTol = 0.05;
/// burger's traction limit under forward acceleration: its centre of mass is 9 cm up and 3 cm
/// behind the axle, so accelerating shifts load to the caster and the wheels slip from about
/// 0.045 N m (not mu m g r / 2 = 0.14 N m). 0.02 N m, the paper worlds' value, keeps well below.
constexpr double kBelowTraction_Nm = 0.02;
/// Far above the traction limit: the ideal model converges in T* ~ 1/tau_max, Bullet cannot.
constexpr double kAboveTraction_Nm = 0.5;

model::RunSummary RunOn(model::World w, const std::string& engine) {
  auto e = factory::MakeEngine(w, engine);
  auto c = factory::MakeController(w);
  EXPECT_TRUE(e && c);
  auto s = sim::Simulate(w, **e, **c, {});
  if (!s) ADD_FAILURE() << s.error().ToString();
  return *s;
}

TEST(BulletVsIdeal, PaperWorldConvergesWithinFivePercentOfTheModelWithWheelInertia) {
  auto w = io::LoadWorld(
      (testing::SourceDir() / "worlds" / "paper" / "fig6_8_six_robots.yaml").string());
  ASSERT_TRUE(w) << w.error().ToString();
  ASSERT_EQ(w->spec.controller.law, "timeopt");
  ASSERT_LE(w->spec.tau_max_Nm, kBelowTraction_Nm);
  // the same controller (it knows Iw) on both plants
  w->spec.wheel_inertia = true;
  const model::RunSummary ideal = RunOn(*w, "ideal");
  const model::RunSummary bullet = RunOn(*w, "bullet");
  ASSERT_TRUE(ideal.convergence_time_s && bullet.convergence_time_s);
  RecordProperty("t_c_ideal_iw", std::to_string(*ideal.convergence_time_s));
  RecordProperty("t_c_bullet", std::to_string(*bullet.convergence_time_s));
  EXPECT_NEAR(*bullet.convergence_time_s / *ideal.convergence_time_s, 1.0, kConvergenceRelTol)
      << "bullet " << *bullet.convergence_time_s << " s, ideal+Iw " << *ideal.convergence_time_s;
  EXPECT_LT(bullet.slip_max_mps, 1e-3);
}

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
}  // namespace tocsim::engine
