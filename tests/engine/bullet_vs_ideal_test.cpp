// Bullet against the paper's model on the paper-like world.
#include <string>

#include <gtest/gtest.h>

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

}  // namespace
}  // namespace tocsim::engine
