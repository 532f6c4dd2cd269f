// Heterogeneous teams (README, "Heterogeneous teams") on the ideal model against closed forms:
// each robot's own least time T*_i with its own C and tau_max, the clamp at each robot's own
// limit, and agreement on the body velocity (not the wheel speed) when wheels differ.
#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include <gtest/gtest.h>

#include "sim_fixtures.h"

namespace tocsim::sim {
namespace {

// robot i's variation; ResolveVariations fills its parameters as the world reader does
model::World Vary(model::World w, const std::vector<model::RobotVariation>& v) {
  w.spec.variations = v;
  model::ResolveVariations(&w);
  return w;
}

// T*_i by hand: ||C_i (q_r,i - q_i(0))||_inf / tau_max,i with robot i's own wheel speeds
double TStar(const model::World& w, int i) {
  const model::DiffDriveParams& p = w.ParamsOf(i);
  const model::ReferenceSegment& ref = w.spec.reference.front();
  const model::InitialState& s = w.spec.robots[static_cast<std::size_t>(i)];
  const Eigen::Vector2d dq =
      p.WheelSpeeds(ref.v_mps, ref.omega_radps) - p.WheelSpeeds(s.v_mps, s.omega_radps);
  return (p.C() * dq).cwiseAbs().maxCoeff() / w.TauMaxOf(i);
}

// every tick's true wheel speeds and clamped torques, per robot
struct PerRobotRecorder : model::TickObserver {
  std::vector<std::vector<Eigen::Vector2d>> q, tau;
  void OnTick(const model::TickView& v) override {
    std::vector<Eigen::Vector2d> qs, ts;
    for (const model::RobotSample& r : v.robots) qs.push_back(r.q);
    for (const Eigen::Vector2d& t : v.tau) ts.push_back(t);
    q.push_back(qs);
    tau.push_back(ts);
  }
};

model::RunSummary RunTeam(const model::World& w, PerRobotRecorder* rec) {
  auto engine = factory::MakeEngine(w, "ideal");
  auto controller = factory::MakeController(w);
  EXPECT_TRUE(engine.ok() && controller.ok());
  if (!engine || !controller) return {};
  SimOptions opt;
  opt.observers.push_back(rec);
  auto s = Simulate(w, **engine, **controller, opt);
  EXPECT_TRUE(s.ok()) << (s.ok() ? "" : s.error().ToString());
  return s.ok() ? *s : model::RunSummary{};
}

// the first time after which robot i's own wheel-speed error stays under 1e-9 of its first
double LandingTime(const model::World& w, const PerRobotRecorder& rec, int i) {
  const model::DiffDriveParams& p = w.ParamsOf(i);
  const model::ReferenceSegment& ref = w.spec.reference.front();
  const Eigen::Vector2d q_r = p.WheelSpeeds(ref.v_mps, ref.omega_radps);
  const auto error = [&](std::size_t k) {
    return (rec.q[k][static_cast<std::size_t>(i)] - q_r).cwiseAbs().maxCoeff();
  };
  const double e0 = error(0);
  std::size_t last_out = 0;
  for (std::size_t k = 0; k < rec.q.size(); ++k) {
    if (error(k) > 1e-9 * e0) last_out = k + 1;
  }
  return static_cast<double>(last_out) * w.spec.dt_s;
}

// three robots that each hear the reference and nobody else: each lands on its own T*_i
const std::vector<model::RobotVariation> kTeam = {
    {2.0, 1.0, std::nullopt, std::nullopt},    // twice the mass: twice the time
    {1.0, 1.0, 0.05, std::nullopt},            // a quarter of the torque
    {0.5, 1.25, std::nullopt, std::nullopt}};  // half the mass on wider wheels

TEST(HeterogeneousTeam, EachIndependentRobotLandsOnItsOwnLeastTime) {
  for (const char* law : {"timeopt-local", "relay"}) {
    SCOPED_TRACE(law);
    const model::World w =
        Vary(MakeWorld({}, {0, 1, 2}, {{0.0, 0.0}, {0.0, 0.0}, {0.1, -0.5}}, law, 0.2, 0.001, 1.5),
             kTeam);
    PerRobotRecorder rec;
    const model::RunSummary s = RunTeam(w, &rec);
    double worst = 0.0;
    for (int i = 0; i < 3; ++i) {
      const double t_star = TStar(w, i), t = LandingTime(w, rec, i);
      worst = std::max(worst, t_star);
      EXPECT_GE(t, t_star - 1e-12) << "robot " << i;
      EXPECT_LE(t, t_star + 2 * w.spec.dt_s) << "robot " << i;
    }
    EXPECT_NEAR(s.lower_bound_s, worst, 1e-12 * worst);
    // the closed forms' ratios: the same start, twice the mass (robot 0 against the URDF's robot
    // with robot 1's torque limit of a quarter: 2 / 4)
    EXPECT_NEAR(TStar(w, 0) / TStar(w, 1), 0.5, 1e-12);
  }
}

TEST(HeterogeneousTeam, EveryRobotIsClampedToItsOwnLimitAndTheBusiestSitsAtIt) {
  // the global law: one alpha for the team puts the motor busiest against its own limit at it
  const model::World w = Vary(MakeWorld(Complete(3), {0}, {{0.0, 0.0}, {0.2, 1.0}, {0.1, -1.0}},
                                        "timeopt", 0.2, 0.001, 0.5),
                              {{1.0, 1.0, 0.2, std::nullopt},
                               {1.3, 1.0, 0.04, std::nullopt},
                               {0.8, 0.9, 0.1, std::nullopt}});
  PerRobotRecorder rec;
  RunTeam(w, &rec);
  const double limits[3] = {0.2, 0.04, 0.1};
  for (std::size_t k = 0; k < rec.tau.size(); ++k) {
    double busiest = 0.0;
    for (std::size_t i = 0; i < 3; ++i) {
      const double share = rec.tau[k][i].cwiseAbs().maxCoeff() / limits[i];
      EXPECT_LE(share, 1.0) << "tick " << k << " robot " << i;
      busiest = std::max(busiest, share);
    }
    if (k < 20) {
      EXPECT_NEAR(busiest, 1.0, 1e-12) << "tick " << k;
    }
  }
}

TEST(HeterogeneousTeam, RobotsWithDifferentWheelsAgreeOnTheBodyVelocity) {
  // a path 0 - 1 - 2 led by robot 0: consensus on the wheel speeds would leave the robot on wider
  // wheels faster; the laws agree on the normalised speeds, so the team agrees on (v, omega)
  for (const char* law : {"consensus", "timeopt", "timeopt-local", "relay"}) {
    SCOPED_TRACE(law);
    model::World path = MakeWorld({{0, 1}, {1, 0}, {1, 2}, {2, 1}}, {0},
                                  {{0.0, 0.0}, {0.1, 0.3}, {0.4, -0.2}}, law, 0.2, 0.001, 3.0);
    path.spec.controller.gain_auto = true;  // k = 1 / (dt max H_ii): the baseline converges too
    const model::World w = Vary(path, {{1.0, 1.0, std::nullopt, std::nullopt},
                                       {1.0, 1.3, std::nullopt, std::nullopt},
                                       {1.2, 0.8, std::nullopt, std::nullopt}});
    PerRobotRecorder rec;
    const model::RunSummary s = RunTeam(w, &rec);
    ASSERT_TRUE(s.convergence_time_s.has_value());
    const model::ReferenceSegment& ref = w.spec.reference.front();
    for (int i = 0; i < 3; ++i) {
      const model::DiffDriveParams& p = w.ParamsOf(i);
      const Eigen::Vector2d& q = rec.q.back()[static_cast<std::size_t>(i)];
      EXPECT_NEAR(p.V(q), ref.v_mps, 1e-6) << "robot " << i;
      EXPECT_NEAR(p.Omega(q), ref.omega_radps, 1e-6) << "robot " << i;
    }
    // and its wheels turn at their own speeds: 1.3 times as wide, 1 / 1.3 as fast
    EXPECT_NEAR(rec.q.back()[1][0] * 1.3, rec.q.back()[0][0], 1e-6);
  }
}

TEST(HeterogeneousTeam, IdenticalVariationsGiveTheSameRunAsNone) {
  // a variation of 1 everywhere is no variation: the reader drops it, and a world that keeps it
  // runs the same numbers (the per-robot path equals the shared one)
  const model::World plain = MakeWorld(Complete(3), {0}, {{0.0, 0.0}, {0.2, 1.0}, {0.1, -1.0}},
                                       "timeopt", 0.2, 0.001, 0.5);
  const model::World same = Vary(plain, std::vector<model::RobotVariation>(3));
  PerRobotRecorder a, b;
  const model::RunSummary sa = RunTeam(plain, &a), sb = RunTeam(same, &b);
  ASSERT_EQ(a.q.size(), b.q.size());
  for (std::size_t k = 0; k < a.q.size(); ++k) {
    for (std::size_t i = 0; i < 3; ++i) EXPECT_EQ(a.q[k][i], b.q[k][i]) << k << " " << i;
  }
  EXPECT_EQ(sa.lower_bound_s, sb.lower_bound_s);
}

}  // namespace
}  // namespace tocsim::sim
