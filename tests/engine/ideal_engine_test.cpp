// The ideal engine against closed forms (ALGORITHM.md section 3).
#include <cmath>

#include <gtest/gtest.h>

#include "engine/engine.h"
#include "sim_fixtures.h"

namespace tocsim::sim {
namespace {

TEST(IdealEngine, ZeroOrderHoldUpdateIsExact) {
  const model::World w = MakeWorld({}, {0}, {{0.1, -0.3}}, "timeopt");
  auto engine = engine::MakeIdealEngine(w);
  std::vector<model::RobotSample> s(1);
  engine->Sample(s);
  const Eigen::Vector2d q0 = s[0].q;
  const Eigen::Vector2d tau(0.13, -0.07);
  constexpr int kTicks = 250;
  const double dt = 0.004;
  for (int k = 0; k < kTicks; ++k) ASSERT_TRUE(engine->Step(std::vector{tau}, dt).ok());
  engine->Sample(s);
  // q(t) = q0 + t C^-1 tau under a constant torque, exact up to round-off
  const Eigen::Vector2d expected = q0 + (kTicks * dt) * (w.params.Cinv() * tau);
  EXPECT_NEAR(s[0].q[0], expected[0], 1e-11);
  EXPECT_NEAR(s[0].q[1], expected[1], 1e-11);
}

TEST(IdealEngine, ConstantVelocityCircleIsAccurate) {
  // v and omega constant: the robot runs a circle of radius v / omega from (0, 0), heading +x
  const double v = 0.4, omega = 1.3;
  const model::World w = MakeWorld({}, {0}, {{v, omega}}, "timeopt");
  auto engine = engine::MakeIdealEngine(w);
  const double dt = 0.01;
  for (int k = 0; k < 300; ++k)
    ASSERT_TRUE(engine->Step(std::vector{Eigen::Vector2d(0, 0)}, dt).ok());
  std::vector<model::RobotSample> s(1);
  engine->Sample(s);
  const double t = 300 * dt, R = v / omega;
  EXPECT_NEAR(s[0].x_m, R * std::sin(omega * t), 1e-10);
  EXPECT_NEAR(s[0].y_m, R * (1.0 - std::cos(omega * t)), 1e-10);
  EXPECT_NEAR(s[0].yaw_rad, omega * t, 1e-12);
}

TEST(IdealEngine, AcceleratingStraightLineMatchesKinematics) {
  // equal torques from rest: v(t) = a t with a = r (qdot_R + qdot_L) / 2, x = a t^2 / 2
  const model::World w = MakeWorld({}, {0}, {{0.0, 0.0}}, "timeopt");
  auto engine = engine::MakeIdealEngine(w);
  const Eigen::Vector2d tau(0.05, 0.05);
  const double dt = 0.002;
  for (int k = 0; k < 500; ++k) ASSERT_TRUE(engine->Step(std::vector{tau}, dt).ok());
  std::vector<model::RobotSample> s(1);
  engine->Sample(s);
  const Eigen::Vector2d qdot = w.params.Cinv() * tau;
  const double a = w.params.r_m * (qdot[0] + qdot[1]) / 2.0;
  // the paper's eq. 7: m vdot = (tau_R + tau_L) / r
  EXPECT_NEAR(a, 2.0 * 0.05 / (w.params.m_kg * w.params.r_m), 1e-9);
  EXPECT_NEAR(s[0].x_m, 0.5 * a * 1.0 * 1.0, 1e-10);
  EXPECT_NEAR(s[0].y_m, 0.0, 1e-15);
}

}  // namespace
}  // namespace tocsim::sim
