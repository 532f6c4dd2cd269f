// The formation layer (docs/ALGORITHM.md section 9) against closed forms and invariants: slots on
// the leader's circle, robots started at their slots stay there, robots started off them settle
// under every law and on both engines, omega = 0 makes every q_i* tend to q_r, and the relay's
// leader estimate is exact from tick d_i on.
#include "control/formation.h"

#include <cmath>
#include <numbers>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "control/controller.h"
#include "io/world_reader.h"
#include "model/formation_spec.h"
#include "sim_fixtures.h"

namespace tocsim::sim {
namespace {

// six burgers, reference {v, omega}, each started up to 0.3 m and 0.4 rad off its slot of a wedge
// with spacing 0.4 (the slots: (0, 0), (-0.28, +-0.28), (-0.57, +-0.57), (-0.85, 0.85)), so no
// path crosses another (on Bullet robots collide)
std::string FormationWorld(const std::string& law, const std::string& extra,
                           const std::string& reference = "{v: 0.2, omega: 0.3}",
                           const std::string& duration = "10.0",
                           const std::string& topology = "path") {
  return "name: formation\nrobot: " +
         (testing::SourceDir() / "models/burger/burger.urdf").string() +
         "\ntau_max: 0.02\nduration: " + duration + "\ndt: 0.001\nreference: " + reference +
         "\ncontroller: {law: " + law + "}\ngraph: {topology: " + topology + ", pinned: [0]}\n" +
         extra +
         "robots:\n"
         "  - {x: 0.0, y: 0.0, yaw: 0.0}\n"
         "  - {x: -0.45, y: 0.40, yaw: 0.3}\n"
         "  - {x: -0.15, y: -0.45, yaw: -0.3}\n"
         "  - {x: -0.75, y: 0.45, yaw: 0.0}\n"
         "  - {x: -0.50, y: -0.80, yaw: 0.4}\n"
         "  - {x: -1.05, y: 0.95, yaw: -0.4}\n";
}

// every tick's F, and the last tick's references and poses
struct FormationRecorder : model::TickObserver {
  std::vector<double> F;
  std::vector<Eigen::Vector2d> q_ref;
  std::vector<model::Pose2> slots;
  void OnTick(const model::TickView& v) override {
    F.push_back(v.formation_error);
    q_ref.assign(v.q_ref.begin(), v.q_ref.end());
    slots.assign(v.slots.begin(), v.slots.end());
  }
};

model::RunSummary RunFormation(const std::string& text, const std::string& engine,
                               FormationRecorder* rec) {
  auto world = io::LoadWorldFromText(text, (testing::SourceDir() / "worlds/f.yaml").string());
  EXPECT_TRUE(world.ok()) << (world.ok() ? "" : world.error().ToString());
  if (!world) return {};
  auto e = factory::MakeEngine(*world, engine);
  auto c = factory::MakeController(*world);
  EXPECT_TRUE(e.ok() && c.ok());
  if (!e || !c) return {};
  SimOptions opt;
  opt.observers.push_back(rec);
  auto s = Simulate(*world, **e, **c, opt);
  EXPECT_TRUE(s.ok()) << (s.ok() ? "" : s.error().ToString());
  return s.ok() ? *s : model::RunSummary{};
}

const std::vector<std::string> kLaws = {"consensus", "timeopt", "timeopt-local", "relay"};

TEST(Formation, SlotsRunTheCircleAboutTheLeadersCentreUnderAConstantTwist) {
  // leader frame: the centre is (0, v/omega); a slot keeps its offset from it and turns with it
  const double v = 0.3, w = 0.4, dt = 1e-3;
  const model::Pose2 origin{1.0, -2.0, 0.7};
  const std::vector<Eigen::Vector2d> offsets = {{0.0, 0.0}, {-0.5, 0.5}, {0.3, -1.2}, {2.0, 0.0}};
  model::Pose2 leader = origin;
  for (int k = 0; k < 10000; ++k) leader = model::AdvancePose(leader, v, w, dt);
  const double t = 10.0;
  const double c0 = std::cos(origin.yaw_rad), s0 = std::sin(origin.yaw_rad);
  const Eigen::Vector2d centre(origin.x_m - s0 * v / w, origin.y_m + c0 * v / w);
  for (const Eigen::Vector2d& d : offsets) {
    const model::Slot slot = model::SlotOf({leader, v, w}, d);
    const double yaw = origin.yaw_rad + w * t;
    const Eigen::Vector2d rel(d[0], d[1] - v / w);  // from the centre, leader frame
    const Eigen::Vector2d expected =
        centre + Eigen::Vector2d(std::cos(yaw) * rel[0] - std::sin(yaw) * rel[1],
                                 std::sin(yaw) * rel[0] + std::cos(yaw) * rel[1]);
    EXPECT_NEAR(slot.pose.x_m, expected[0], 1e-9);
    EXPECT_NEAR(slot.pose.y_m, expected[1], 1e-9);
    // its speed is omega times its radius about the centre
    EXPECT_NEAR(slot.v_mps, std::abs(w) * rel.norm(), 1e-12);
  }
}

TEST(Formation, AnArcBecomesAStraightLineAsOmegaGoesToZero) {
  const model::Pose2 p{0.5, 0.25, 1.0};
  const model::Pose2 line = model::AdvancePose(p, 0.4, 0.0, 0.01);
  EXPECT_DOUBLE_EQ(line.x_m, 0.5 + 0.004 * std::cos(1.0));
  EXPECT_DOUBLE_EQ(line.y_m, 0.25 + 0.004 * std::sin(1.0));
  const model::Pose2 arc = model::AdvancePose(p, 0.4, 1e-12, 0.01);
  EXPECT_NEAR(arc.x_m, line.x_m, 1e-15);
  EXPECT_NEAR(arc.y_m, line.y_m, 1e-15);
}

TEST(Formation, ShapeGeneratorsKeepTheirSpacing) {
  const double s = 0.4;
  for (const char* kind : model::kShapeKinds) {
    const std::vector<Eigen::Vector2d> d = model::ShapeOffsets(kind, 7, s, 0);
    ASSERT_EQ(d.size(), 7u) << kind;
    double closest = 1e9;
    for (std::size_t i = 0; i < d.size(); ++i)
      for (std::size_t j = i + 1; j < d.size(); ++j)
        closest = std::min(closest, (d[i] - d[j]).norm());
    EXPECT_NEAR(closest, s, 1e-12) << kind;
  }
  // a circle's neighbours are `spacing` apart around the leader
  const std::vector<Eigen::Vector2d> c = model::ShapeOffsets("circle", 6, s, 0);
  EXPECT_NEAR(c[0].norm(), s, 1e-12);  // six on a circle: radius = spacing
}

TEST(Formation, RobotsStartedAtTheirSlotsStayThereUnderEveryLaw) {
  for (const std::string& law : kLaws) {
    FormationRecorder rec;
    const model::RunSummary s = RunFormation(
        FormationWorld(law, "formation: {shape: {kind: wedge, spacing: 0.4}, start: slots}\n"),
        "ideal", &rec);
    ASSERT_EQ(rec.F.size(), 10001u) << law;
    EXPECT_LT(*std::max_element(rec.F.begin(), rec.F.end()), 1e-6) << law;
    ASSERT_TRUE(s.formation.has_value());
    EXPECT_EQ(s.formation->settle_time_s, 0.0) << law;
  }
}

TEST(Formation, RobotsStartedOffTheirSlotsSettleAndStayUnderEveryLaw) {
  // the complete graph: on a path the baseline's inner loop (k = 1) has a slowest mode of 0.058 k
  // and settles in about 50 s
  for (const std::string& law : kLaws) {
    FormationRecorder rec;
    const model::RunSummary s =
        RunFormation(FormationWorld(law, "formation: {shape: {kind: wedge, spacing: 0.4}}\n",
                                    "{v: 0.2, omega: 0.3}", "30.0", "complete"),
                     "ideal", &rec);
    ASSERT_TRUE(s.formation.has_value()) << law;
    ASSERT_TRUE(s.formation->settle_time_s.has_value()) << law;
    EXPECT_LT(*s.formation->settle_time_s, 25.0) << law;
    EXPECT_LE(s.formation->final_error_m, 0.02) << law;
    EXPECT_GT(s.formation->max_error_m, 0.2) << law;  // they did start off their slots
  }
}

TEST(Formation, BurgersSettleOnBullet) {
  for (const std::string& law : {std::string("timeopt-local"), std::string("relay")}) {
    FormationRecorder rec;
    const model::RunSummary s =
        RunFormation(FormationWorld(law, "formation: {shape: {kind: wedge, spacing: 0.4}}\n",
                                    "{v: 0.2, omega: 0.3}", "20.0"),
                     "bullet", &rec);
    ASSERT_TRUE(s.formation.has_value()) << law;
    ASSERT_TRUE(s.formation->settle_time_s.has_value()) << law;
    EXPECT_LE(s.formation->final_error_m, 0.02) << law;
  }
}

TEST(Formation, WithoutATurnEveryWheelReferenceTendsToTheLeaders) {
  FormationRecorder rec;
  const std::string text =
      FormationWorld("timeopt-local", "formation: {shape: {kind: line, spacing: 0.4}}\n",
                     "{v: 0.25, omega: 0.0}", "30.0");
  const model::RunSummary s = RunFormation(text, "ideal", &rec);
  auto world = io::LoadWorldFromText(text, (testing::SourceDir() / "worlds/f.yaml").string());
  ASSERT_TRUE(world.ok());
  const Eigen::Vector2d q_r = world->ReferenceWheelSpeeds(0.0);
  ASSERT_EQ(rec.q_ref.size(), 6u);
  for (const Eigen::Vector2d& q : rec.q_ref) EXPECT_LT((q - q_r).cwiseAbs().maxCoeff(), 1e-6);
  EXPECT_FALSE(std::isnan(s.formation->final_error_m));
}

TEST(Formation, TheSummarySaysTStarDoesNotApply) {
  FormationRecorder rec;
  const model::RunSummary s =
      RunFormation(FormationWorld("timeopt", "formation: {shape: {kind: column, spacing: 0.4}}\n",
                                  "{v: 0.2, omega: 0.3}", "1.0"),
                   "ideal", &rec);
  EXPECT_FALSE(s.optimality_ratio.has_value());
  ASSERT_TRUE(s.formation.has_value());
  EXPECT_GT(s.formation->bandwidth_radps, 0.0);
  EXPECT_LE(s.formation->bandwidth_radps, 2.0);
}

// the relay's own leader estimate (its outbox), against the true virtual leader tick by tick
TEST(Formation, RelayLearnsTheLeaderExactlyAfterItsHopDelay) {
  const std::string text =
      FormationWorld("relay", "formation: {shape: {kind: column, spacing: 0.4}}\n",
                     "[{t: 0.0, v: 0.2, omega: 0.3}, {t: 0.05, v: 0.1, omega: -0.4}]", "0.1");
  auto world = io::LoadWorldFromText(text, (testing::SourceDir() / "worlds/f.yaml").string());
  ASSERT_TRUE(world.ok()) << world.error().ToString();
  auto c = factory::MakeController(*world);
  ASSERT_TRUE(c.ok());
  control::Controller& relay = **c;
  const int n = world->n_robots(), m = relay.message_size();
  ASSERT_EQ(m, 6);
  std::vector<double> inbox(static_cast<std::size_t>(world->graph.edge_count() * m), std::nan("")),
      outbox(static_cast<std::size_t>(n * m));
  std::vector<Eigen::Vector2d> q(n, Eigen::Vector2d::Zero()), tau(n);
  std::vector<double> alpha(n);
  std::vector<model::Pose2> pose(n);
  model::Pose2 leader = world->spec.formation.origin;
  const double dt = world->spec.dt_s;
  const int step_tick = 50;
  const std::vector<int> hops = world->graph.HopsFromPinned();
  for (int k = 0; k < 100; ++k) {
    const model::ReferenceSegment& ref = world->spec.ReferenceAt(k * dt);
    const model::LeaderState truth{leader, ref.v_mps, ref.omega_radps};
    control::TickInput in{
        k * dt, q, world->ReferenceWheelSpeeds(k * dt), Eigen::Vector2d::Zero(), inbox, outbox};
    in.pose = pose;
    in.leader = &truth;
    std::fill(outbox.begin(), outbox.end(), std::nan(""));
    relay.Compute(in, tau, alpha);
    for (int i = 0; i < n; ++i) {
      const int d = hops[static_cast<std::size_t>(i)];
      const double* msg = &outbox[static_cast<std::size_t>(i * m)];
      const bool known = k >= d && !(k >= step_tick && k < step_tick + d);
      if (!known) continue;
      EXPECT_EQ(msg[0], leader.x_m) << "robot " << i << " tick " << k;
      EXPECT_EQ(msg[1], leader.y_m) << "robot " << i << " tick " << k;
      EXPECT_EQ(msg[2], leader.yaw_rad) << "robot " << i << " tick " << k;
      // so its slot estimate is the true slot
      const model::Slot est = model::SlotOf({{msg[0], msg[1], msg[2]}, msg[3], msg[4]},
                                            world->spec.formation.offsets[i]);
      const model::Slot real = model::SlotOf(truth, world->spec.formation.offsets[i]);
      EXPECT_EQ(est.pose.x_m, real.pose.x_m);
      EXPECT_EQ(est.pose.yaw_rad, real.pose.yaw_rad);
    }
    // within d_i ticks of the step, the farthest robot still extrapolates the old twist
    if (k == step_tick + 2) {
      const double* far = &outbox[static_cast<std::size_t>((n - 1) * m)];
      EXPECT_NE(far[0], leader.x_m);
    }
    control::DeliverMessages(world->graph, m, outbox, inbox);
    leader = model::AdvancePose(leader, ref.v_mps, ref.omega_radps, dt);
  }
}

}  // namespace
}  // namespace tocsim::sim
