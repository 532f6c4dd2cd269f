// The `relay` law (ALGORITHM.md section 8) one tick at a time: the deadbeat drive against hand
// numbers, the hop counts of the reference relay, the message delivery of the tick loop.
#include <cmath>
#include <limits>
#include <random>
#include <vector>

#include <Eigen/LU>
#include <gtest/gtest.h>

#include "control/controller.h"

namespace tocsim::control {
namespace {

// a law with messages run on the exact ZOH model q += dt C^-1 tau, without the tick loop
struct Bench {
  ControlSetup setup;
  std::unique_ptr<Controller> law;
  std::vector<Eigen::Vector2d> q, tau;
  std::vector<double> alpha, inbox, outbox;
  Eigen::Vector2d q_r = Eigen::Vector2d::Zero();

  Bench(const model::Graph& g, const ControlSetup& s) : setup(s) {
    setup.graph = &g;
    law = std::move(*MakeBuiltinController("relay", setup));
    const int m = law->message_size();
    q.assign(g.size(), Eigen::Vector2d::Zero());
    tau.assign(g.size(), Eigen::Vector2d::Zero());
    alpha.assign(g.size(), 0.0);
    inbox.assign(static_cast<std::size_t>(g.edge_count() * m), std::nan(""));
    outbox.assign(static_cast<std::size_t>(g.size() * m), std::nan(""));
  }
  // one tick: control, deliver, step; returns the torques applied
  const std::vector<Eigen::Vector2d>& Tick() {
    law->Compute(TickInput{0.0, q, q_r, Eigen::Vector2d::Zero(), inbox, outbox}, tau, alpha);
    DeliverMessages(*setup.graph, law->message_size(), outbox, inbox);
    const Eigen::Matrix2d Cinv = setup.params.C().inverse();
    for (std::size_t i = 0; i < q.size(); ++i) q[i] += setup.dt_s * Cinv * tau[i];
    return tau;
  }
  int hops(int i) const { return static_cast<int>(outbox[3 * i + 2]); }
};

// C = [[0.04155, 0.00218], [0.00218, 0.04155]] from r = b = 1: m / 4 = (c1 + c2) / 2,
// J / 4 = (c1 - c2) / 2
ControlSetup IssueSetup() {
  ControlSetup s;
  s.params.r_m = 1.0;
  s.params.b_m = 1.0;
  s.params.m_kg = 2.0 * (0.04155 + 0.00218);
  s.params.J_kgm2 = 2.0 * (0.04155 - 0.00218);
  s.tau_max_Nm = 1.0;
  s.dt_s = 1e-3;
  return s;
}

TEST(Relay, DeadbeatDriveLandsInThreeTicks) {
  const model::Graph g = model::Graph::FromEdges(1, {}, {0});
  Bench b(g, IssueSetup());
  b.q_r = Eigen::Vector2d(0.06, 0.0);
  // ||C r||_inf / (tau_max dt) = 2.493: two full ticks, then 0.493 of one (hand numbers rounded
  // to the digits given, hence the tolerance)
  constexpr double kHand = 5e-7;
  const Eigen::Vector2d expected[] = {{1.0, 0.052467}, {1.0, 0.052467}, {0.493, 0.025866}};
  for (const Eigen::Vector2d& e : expected) {
    const Eigen::Vector2d tau = b.Tick()[0];
    EXPECT_NEAR(tau[0], e[0], kHand);
    EXPECT_NEAR(tau[1], e[1], kHand);
  }
  EXPECT_NEAR(b.q[0][0], 0.06, 1e-15);
  EXPECT_NEAR(b.q[0][1], 0.0, 1e-15);
  for (int k = 0; k < 5; ++k) EXPECT_LE(b.Tick()[0].cwiseAbs().maxCoeff(), 1e-12);
}

TEST(Relay, HopCountsOnADirectedPathAndFirstTorqueAtTickI) {
  const model::Graph g = model::Graph::FromEdges(5, {{0, 1}, {1, 2}, {2, 3}, {3, 4}}, {0});
  Bench b(g, IssueSetup());
  b.q_r = Eigen::Vector2d(0.06, 0.01);
  std::vector<int> first_torque(5, -1);
  for (int k = 0; k < 8; ++k) {
    const auto& tau = b.Tick();
    for (int i = 0; i < 5; ++i) {
      // before the reference arrives a robot's hop count is H_CAP = n = 5 (invalid)
      EXPECT_EQ(b.hops(i), k >= i ? i : 5) << "robot " << i << " tick " << k;
      if (first_torque[i] < 0 && tau[i].cwiseAbs().maxCoeff() > 0.0) first_torque[i] = k;
    }
  }
  for (int i = 0; i < 5; ++i) EXPECT_EQ(first_torque[i], i);
}

TEST(Relay, HopCountsOnARingWithOneEdgeRemoved) {
  // undirected ring 0-1-2-3-4-5-0 without the edge 2-3: robot 3 is reached through 4 and 5
  std::vector<model::Edge> edges;
  for (int i = 0; i < 6; ++i) {
    const int j = (i + 1) % 6;
    if (i == 2) continue;
    edges.emplace_back(i, j);
    edges.emplace_back(j, i);
  }
  const model::Graph g = model::Graph::FromEdges(6, edges, {0});
  Bench b(g, IssueSetup());
  for (int k = 0; k < 6; ++k) b.Tick();
  const std::vector<int> expected = {0, 1, 2, 3, 2, 1};
  for (int i = 0; i < 6; ++i) EXPECT_EQ(b.hops(i), expected[i]) << i;
  EXPECT_EQ(g.HopsFromPinned(), expected);
  EXPECT_EQ(g.max_hops(), 3);
}

TEST(Relay, HopCountsAreTheGraphDistanceOnRandomDirectedGraphs) {
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (int trial = 0; trial < 50; ++trial) {
    const int n = 2 + static_cast<int>(u(rng) * 8);
    std::vector<model::Edge> edges;
    for (int j = 1; j < n; ++j) edges.emplace_back(static_cast<int>(u(rng) * j), j);
    for (int i = 0; i < n; ++i)
      for (int j = 0; j < n; ++j)
        if (i != j && u(rng) < 0.15) edges.emplace_back(i, j);
    std::vector<int> pinned = {0};
    if (u(rng) < 0.5) pinned.push_back(n - 1);
    const model::Graph g = model::Graph::FromEdges(n, edges, pinned);
    Bench b(g, IssueSetup());
    b.q_r = Eigen::Vector2d(0.02, -0.01);
    for (int k = 0; k < n; ++k) b.Tick();
    const std::vector<int> hops = g.HopsFromPinned();
    for (int i = 0; i < n; ++i)
      EXPECT_EQ(b.hops(i), hops[i]) << "trial " << trial << " robot " << i;
  }
}

TEST(Relay, UnpinnedRobotNeverHearingTheReferenceStaysStill) {
  // robot 1 hears only robot 2, which hears only robot 1: a cycle with no pinned robot in it
  const model::Graph g = model::Graph::FromEdges(3, {{1, 2}, {2, 1}}, {0});
  Bench b(g, IssueSetup());
  b.q_r = Eigen::Vector2d(0.06, 0.0);
  for (int k = 0; k < 10; ++k) {
    const auto& tau = b.Tick();
    EXPECT_EQ(tau[1], Eigen::Vector2d::Zero());
    EXPECT_EQ(tau[2], Eigen::Vector2d::Zero());
    EXPECT_EQ(b.hops(1), 3);
  }
}

// One robot far from its reference, fed by hand: tick 0 at rest, then tick 1 with the encoders
// and the gyro as given; returns the torque of tick 1. The busiest wheel sits at its learned limit
// on both ticks (the target is far), so the torque shows whether tick 1 read a slip.
Eigen::Vector2d SecondTickTorque(const Eigen::Vector2d& encoder_change, const double* gyro,
                                 const model::MassInBase& body = {}) {
  const model::Graph g = model::Graph::FromEdges(1, {}, {0});
  ControlSetup setup = IssueSetup();
  setup.graph = &g;
  setup.body = body;
  auto law = std::move(*MakeBuiltinController("relay", setup));
  std::vector<Eigen::Vector2d> q = {Eigen::Vector2d::Zero()}, tau(1);
  std::vector<double> alpha(1), inbox, outbox(3, std::nan(""));
  const Eigen::Vector2d q_r(60.0, 60.0);  // straight: both wheels at the limit
  std::vector<double> pitch_rate = {0.0};
  const auto tick = [&] {
    TickInput in{0.0, q, q_r, Eigen::Vector2d::Zero(), inbox, outbox};
    if (gyro != nullptr) in.pitch_rate = pitch_rate;
    law->Compute(in, tau, alpha);
    return tau[0];
  };
  tick();
  q[0] += encoder_change;
  if (gyro != nullptr) pitch_rate[0] = *gyro;
  return tick();
}

TEST(Relay, TheGyroTellsAPitchingChassisFromASlippingWheel) {
  const ControlSetup s = IssueSetup();
  const Eigen::Matrix2d Cinv = s.params.C().inverse();
  // the first tick, straight and far from the target: both wheels at tau_max; what it does to a
  // gripping wheel's spin (rad/s) is the ZOH step
  const Eigen::Vector2d tau0 = Eigen::Vector2d::Constant(s.tau_max_Nm);
  const Eigen::Vector2d spin = s.dt_s * Cinv * tau0;
  constexpr double kRound = 1e-12;  // the torque is e / (x dt) with x from the same e
  // forward drive torque pitches the chassis nose up (p < 0); an encoder reads the wheel's spin
  // relative to the chassis, spin - p: twice what C predicts, far past the slip margin
  const double p = -spin.maxCoeff();
  const Eigen::Vector2d pitching = spin - Eigen::Vector2d::Constant(p);
  const double zero = 0.0;
  // wheels gripping, chassis pitching, gyro read: no slip, the limit stays at tau_max
  EXPECT_NEAR(SecondTickTorque(pitching, &p).maxCoeff(), s.tau_max_Nm, kRound);
  // the same encoders without a gyro read the chassis's rotation as slip: 0.8 of the torque
  EXPECT_NEAR(SecondTickTorque(pitching, nullptr).maxCoeff(), 0.8 * s.tau_max_Nm, kRound);
  // the same encoders with a level chassis: the wheels did spin up that much, a real slip
  EXPECT_NEAR(SecondTickTorque(pitching, &zero).maxCoeff(), 0.8 * s.tau_max_Nm, kRound);
  // slipping while the chassis pitches: the gyro takes the pitch out and leaves the slip
  const Eigen::Vector2d both = pitching - Eigen::Vector2d::Constant(p);
  EXPECT_NEAR(SecondTickTorque(both, &p).maxCoeff(), 0.8 * s.tau_max_Nm, kRound);
  // gripping with a level chassis, gyro or not: no slip
  EXPECT_NEAR(SecondTickTorque(spin, &zero).maxCoeff(), s.tau_max_Nm, kRound);
  EXPECT_NEAR(SecondTickTorque(spin, nullptr).maxCoeff(), s.tau_max_Nm, kRound);
}

TEST(Relay, TheSwingTermTakesOutWhatAPitchingChassisCostsTheWheels) {
  const ControlSetup s = IssueSetup();
  const Eigen::Matrix2d Cinv = s.params.C().inverse();
  constexpr double kRound = 1e-12;
  // a body whose centre of mass sits 0.2 m above the axle (r = 1 m) and 0.04 m behind it; its
  // chassis pitches nose up from rest to p = -0.1 rad/s in one tick
  const model::MassInBase body{s.params.m_kg, -0.04, 1.2};
  const double p = -0.1, p_mid = 0.5 * p;
  // the centre of mass swings back relative to the axle, a_rel = 0.2 pdot - (-0.04) p_mid^2, and
  // the ground force M a_rel that takes shows at the wheels as -M r a_rel / 2 of torque each:
  // here +0.875 N m, pushing the wheels forward on top of the motors' 1 N m
  const double a_rel = 0.2 * p / s.dt_s + 0.04 * p_mid * p_mid;
  const double swing = -0.5 * s.params.m_kg * s.params.r_m * a_rel;
  const Eigen::Vector2d spin = s.dt_s * Cinv * Eigen::Vector2d::Constant(s.tau_max_Nm + swing);
  const Eigen::Vector2d encoders = spin - Eigen::Vector2d::Constant(p);
  // the law that knows the body expects exactly that: no slip
  EXPECT_NEAR(SecondTickTorque(encoders, &p, body).maxCoeff(), s.tau_max_Nm, kRound);
  // without the body it reads the swing as slip
  EXPECT_NEAR(SecondTickTorque(encoders, &p).maxCoeff(), 0.8 * s.tau_max_Nm, kRound);
  // and a level chassis with the same spin-up is a real slip, body or not
  const double zero = 0.0;
  EXPECT_NEAR(SecondTickTorque(spin, &zero, body).maxCoeff(), 0.8 * s.tau_max_Nm, kRound);
}

TEST(Relay, MeanWheelTorqueStaysUnderTheTipOnsetsOnAStraightLineInQ) {
  const model::Graph g = model::Graph::FromEdges(1, {}, {0});
  ControlSetup setup = IssueSetup();
  setup.tip_onsets.wheelie_Nm = 0.5;
  setup.tip_onsets.nose_dive_Nm = 0.3;
  const Eigen::Matrix2d C = setup.params.C();
  constexpr double kMargin = 0.9;  // relay.cpp's kTipMargin
  struct Case {
    Eigen::Vector2d q_r;
    double onset;  // the onset the mean torque meets: wheelie forward, nose-dive backward
  };
  for (const Case& c : {Case{{0.06, 0.06}, 0.5}, Case{{0.06, 0.0}, 0.5}, Case{{-0.06, -0.02}, 0.3},
                        Case{{-0.01, -0.07}, 0.3}}) {
    Bench b(g, setup);
    b.q_r = c.q_r;
    const Eigen::Vector2d e = C * c.q_r;
    // the unbounded law puts the busiest wheel at tau_max; the bound scales the whole torque so
    // that the mean sits at kMargin of the onset, on the same line in q
    const double mean_free = 0.5 * (e[0] + e[1]) / e.cwiseAbs().maxCoeff() * setup.tau_max_Nm;
    ASSERT_GT(std::abs(mean_free), kMargin * c.onset);  // the bound acts
    const Eigen::Vector2d tau = b.Tick()[0];
    EXPECT_NEAR(std::abs(0.5 * (tau[0] + tau[1])), kMargin * c.onset, 1e-15);
    EXPECT_NEAR(tau[0] * e[1] - tau[1] * e[0], 0.0, 1e-15);  // parallel to e
    // and it still lands exactly, then holds still
    for (int k = 0; k < 20; ++k) {
      const Eigen::Vector2d t = b.Tick()[0];
      EXPECT_LE(std::abs(0.5 * (t[0] + t[1])), kMargin * c.onset + 1e-15);
    }
    EXPECT_NEAR((b.q[0] - c.q_r).cwiseAbs().maxCoeff(), 0.0, 1e-15);
    EXPECT_LE(b.Tick()[0].cwiseAbs().maxCoeff(), 1e-12);
  }
}

TEST(DeliverMessages, EachSlotHoldsWhatItsInNeighbourSent) {
  const model::Graph g = model::Graph::FromEdges(3, {{0, 1}, {2, 1}, {1, 2}}, {0});
  const std::vector<double> outbox = {10, 11, 20, 21, 30, 31};
  std::vector<double> inbox(6, 0.0);
  DeliverMessages(g, 2, outbox, inbox);
  // robot 1 hears 0 then 2 (ascending), robot 2 hears 1
  EXPECT_EQ(inbox, (std::vector<double>{10, 11, 30, 31, 20, 21}));
}

}  // namespace
}  // namespace tocsim::control
