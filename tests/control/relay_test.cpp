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
