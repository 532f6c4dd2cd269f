// The laws of ALGORITHM.md section 4, one tick at a time, against hand-computed values.
#include <cmath>
#include <limits>

#include <gtest/gtest.h>

#include "control/controller.h"
#include "control/nominal_torques.h"

namespace tocsim::control {
namespace {

constexpr double kTol = 1e-12;  // round-off only

ControlSetup MakeSetup(const model::Graph& g, double tau_max = 0.5, double alpha_max = 1e9) {
  ControlSetup s;
  s.graph = &g;
  s.params.m_kg = 2.0;
  s.params.J_kgm2 = 0.05;
  s.params.r_m = 0.05;
  s.params.b_m = 0.15;
  s.tau_max_Nm = tau_max;
  s.dt_s = 0.001;
  s.gain = 2.0;
  s.alpha_max = alpha_max;
  return s;
}

TEST(ConsensusLaw, NominalTorqueIsEquation20) {
  // path 0 -> 1 -> 2, robot 0 pinned
  const model::Graph g = model::Graph::FromEdges(3, {{0, 1}, {1, 2}}, {0});
  const ControlSetup s = MakeSetup(g);
  const std::vector<Eigen::Vector2d> q = {{1.0, 2.0}, {3.0, -1.0}, {0.5, 0.5}};
  const Eigen::Vector2d q_r(2.0, 2.0), qdot_r(0.1, -0.2);
  std::vector<Eigen::Vector2d> tau0(3);
  NominalTorques(g, model::PerRobot<Eigen::Matrix2d>(s.params.C()), s.gain, q, q_r, qdot_r, tau0);
  // u_0 = qdot_r - k (q_0 - q_r); u_1 = qdot_r - k (q_1 - q_0); u_2 = qdot_r - k (q_2 - q_1)
  const Eigen::Matrix2d C = s.params.C();
  EXPECT_TRUE(tau0[0].isApprox(C * (qdot_r - 2.0 * (q[0] - q_r)), kTol));
  EXPECT_TRUE(tau0[1].isApprox(C * (qdot_r - 2.0 * (q[1] - q[0])), kTol));
  EXPECT_TRUE(tau0[2].isApprox(C * (qdot_r - 2.0 * (q[2] - q[1])), kTol));
}

TEST(TimeOpt, BusiestMotorOfTheTeamSitsAtTauMax) {
  const model::Graph g = model::Graph::FromEdges(3, {{0, 1}, {0, 2}, {1, 2}, {2, 1}}, {0});
  const ControlSetup s = MakeSetup(g);
  auto c = MakeBuiltinController("timeopt", s);
  ASSERT_TRUE(c.ok());
  const std::vector<Eigen::Vector2d> q = {{0.0, 0.0}, {3.0, -1.0}, {0.5, 8.0}};
  std::vector<Eigen::Vector2d> tau(3);
  std::vector<double> alpha(3);
  (*c)->Compute(TickInput{0.0, q, {2.0, 2.0}, {0.0, 0.0}, {}, {}}, tau, alpha);
  // tau = alpha tau0 with alpha = tau_max / max_j ||tau0_j||_inf, the same for every robot
  std::vector<Eigen::Vector2d> tau0(3);
  NominalTorques(g, model::PerRobot<Eigen::Matrix2d>(s.params.C()), s.gain, q, {2.0, 2.0},
                 {0.0, 0.0}, tau0);
  double peak0 = 0.0;
  for (const auto& t : tau0) peak0 = std::max(peak0, t.cwiseAbs().maxCoeff());
  for (int i = 0; i < 3; ++i) {
    EXPECT_DOUBLE_EQ(alpha[i], s.tau_max_Nm / peak0);
    EXPECT_TRUE(tau[i].isApprox(alpha[i] * tau0[i], kTol)) << i;
  }
}

TEST(TimeOptLocal, EachRobotsBusiestMotorSitsAtTauMax) {
  const model::Graph g = model::Graph::FromEdges(3, {{0, 1}, {1, 2}}, {0});
  const ControlSetup s = MakeSetup(g);
  auto c = MakeBuiltinController("timeopt-local", s);
  ASSERT_TRUE(c.ok());
  const std::vector<Eigen::Vector2d> q = {{0.0, 0.0}, {3.0, -1.0}, {3.5, -1.2}};
  std::vector<Eigen::Vector2d> tau(3);
  std::vector<double> alpha(3);
  (*c)->Compute(TickInput{0.0, q, {2.0, 2.0}, {0.0, 0.0}, {}, {}}, tau, alpha);
  // per robot: tau_i = alpha_i tau0_i with alpha_i = tau_max / ||tau0_i||_inf
  std::vector<Eigen::Vector2d> tau0(3);
  NominalTorques(g, model::PerRobot<Eigen::Matrix2d>(s.params.C()), s.gain, q, {2.0, 2.0},
                 {0.0, 0.0}, tau0);
  for (int i = 0; i < 3; ++i) {
    EXPECT_DOUBLE_EQ(alpha[i], s.tau_max_Nm / tau0[i].cwiseAbs().maxCoeff());
    EXPECT_TRUE(tau[i].isApprox(alpha[i] * tau0[i], kTol)) << i;
    EXPECT_NEAR(tau[i].cwiseAbs().maxCoeff(), s.tau_max_Nm, kTol);
  }
  EXPECT_NE(alpha[1], alpha[2]);
}

TEST(TimeOpt, CapTakesOverNearConsensusAndZeroErrorGivesZeroTorque) {
  const model::Graph g = model::Graph::FromEdges(2, {{0, 1}}, {0});
  const ControlSetup s = MakeSetup(g, 0.5, /*alpha_max=*/std::numeric_limits<double>::infinity());
  auto c = MakeBuiltinController("timeopt", s);
  ASSERT_TRUE(c.ok());
  // at consensus the raw law has alpha = inf and must still return exact zeros, not NaN
  const std::vector<Eigen::Vector2d> q = {{2.0, 2.0}, {2.0, 2.0}};
  std::vector<Eigen::Vector2d> tau(2);
  std::vector<double> alpha(2);
  (*c)->Compute(TickInput{0.0, q, {2.0, 2.0}, {0.0, 0.0}, {}, {}}, tau, alpha);
  EXPECT_EQ(tau[0], Eigen::Vector2d::Zero());
  EXPECT_EQ(tau[1], Eigen::Vector2d::Zero());
  EXPECT_TRUE(std::isinf(alpha[0]));

  // with a finite cap and a tiny error, alpha is the cap and the torque is below tau_max
  const ControlSetup capped = MakeSetup(g, 0.5, 10.0);
  auto c2 = MakeBuiltinController("timeopt", capped);
  const std::vector<Eigen::Vector2d> q2 = {{2.0, 2.001}, {2.0, 2.0}};
  (*c2)->Compute(TickInput{0.0, q2, {2.0, 2.0}, {0.0, 0.0}, {}, {}}, tau, alpha);
  EXPECT_EQ(alpha[0], 10.0);
  EXPECT_LT(tau[0].cwiseAbs().maxCoeff(), 0.5);
}

TEST(Registry, UnknownLawIsBadInput) {
  const model::Graph g = model::Graph::FromEdges(1, {}, {0});
  auto c = MakeBuiltinController("timeoptimal", MakeSetup(g));
  ASSERT_FALSE(c.ok());
  EXPECT_EQ(c.error().exit_code(), 2);
  EXPECT_NE(c.error().message.find("unknown law 'timeoptimal'"), std::string::npos);
  // a near miss gets the nearest name
  auto near = MakeBuiltinController("timeopt_local", MakeSetup(g));
  ASSERT_FALSE(near.ok());
  EXPECT_NE(near.error().message.find("unknown law 'timeopt_local'; built-in laws: consensus, "
                                      "timeopt, timeopt-local, relay (did "
                                      "you mean 'timeopt-local'?); or a law of your own"),
            std::string::npos)
      << near.error().message;
}

TEST(Gains, NoOvershootGainIsOneOverDtMaxH) {
  // undirected path of 3 pinned at 0: H diag = (2, 2, 1)
  const model::Graph g = model::Graph::FromEdges(3, {{0, 1}, {1, 0}, {1, 2}, {2, 1}}, {0});
  EXPECT_DOUBLE_EQ(NoOvershootGain(g, 0.001), 1.0 / (0.001 * 2.0));
}

}  // namespace
}  // namespace tocsim::control
