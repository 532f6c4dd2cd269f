// The Bullet engine's islands and threads: robots that cannot touch are stepped in
// separate worlds on all cores; robots that come within contact distance end up in one world; the
// trace does not depend on the thread count.
#include <cmath>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "engine/bullet/bullet_engine.h"
#include "engine_trace.h"
#include "io/world_reader.h"
#include "test_util.h"

namespace tocsim::engine {
namespace {

/// The burger's front face (its collision box) lies 0.037 m ahead of the base origin
/// (models/burger/burger.urdf: box centre x = -0.032, length 0.138), so two burgers pressed face to
/// face have their base origins 0.074 m apart.
constexpr double kFaceToFace_m = 2.0 * (0.138 / 2.0 - 0.032);
/// Contact compliance and the shapes' margins let pressed boxes overlap by a millimetre or so.
constexpr double kFaceToFaceTol_m = 3.0e-3;
/// Pressed against each other with equal torques, both robots come to rest.
constexpr double kAtRest_mps = 1.0e-3;

model::World Load(const std::string& robots, double duration_s) {
  const std::string text =
      "name: islands\nrobot: ../models/burger/burger.urdf\ntau_max: 0.02\ndt: 0.001\n"
      "duration: " +
      std::to_string(duration_s) +
      "\nreference: {v: 0.2, omega: 0.0}\ncontroller: {law: timeopt}\n"
      "graph: {topology: ring, pinned: [0]}\nengine: bullet\nrobots:\n" +
      robots;
  auto w = io::LoadWorldFromText(text, (testing::SourceDir() / "worlds" / "islands.yaml").string());
  if (!w) ADD_FAILURE() << w.error().ToString();
  return *w;
}

// two robots 0.6 m apart facing each other, both rolling forward at 0.2 m/s
const char kHeadOn[] =
    "  - {x: 0.0, y: 0.0, yaw: 0.0, v: 0.2}\n"
    "  - {x: 0.6, y: 0.0, yaw: 3.141592653589793, v: 0.2}\n";

std::unique_ptr<Engine> Make(const model::World& w, int threads) {
  auto e = MakeBulletEngine(w, EngineOptions{.threads = threads});
  if (!e) ADD_FAILURE() << e.error().ToString();
  return std::move(*e);
}

struct HeadOnResult {
  std::vector<model::RobotSample> final_state;
  BulletStats start, end;
};

// holds 0.01 N m forward on every wheel of both robots for 1.5 s
HeadOnResult DriveHeadOn(int threads) {
  const model::World w = Load(kHeadOn, 1.5);
  auto e = Make(w, threads);
  HeadOnResult r;
  r.start = *GetBulletStats(*e);
  const std::vector<Eigen::Vector2d> tau(2, Eigen::Vector2d(0.01, 0.01));
  for (int k = 0; k < 1500; ++k) {
    const core::Status s = e->Step(tau, 0.001);
    if (!s) {
      ADD_FAILURE() << s.error().ToString();
      break;
    }
  }
  r.final_state.resize(2);
  e->Sample(r.final_state);
  r.end = *GetBulletStats(*e);
  return r;
}

TEST(BulletIslands, HeadOnRobotsOnTwoThreadsStopWhereTheyDoOnOne) {
  const HeadOnResult one = DriveHeadOn(1);
  const HeadOnResult two = DriveHeadOn(2);
  // apart at the start: one island each, stepped on two threads; together once they meet
  EXPECT_EQ(two.start.islands, 2);
  EXPECT_EQ(two.start.threads, 2);
  EXPECT_EQ(two.end.islands, 1);
  EXPECT_EQ(two.end.largest_island, 2);
  for (int i = 0; i < 2; ++i) {
    EXPECT_EQ(one.final_state[i].x_m, two.final_state[i].x_m) << "robot " << i;
    EXPECT_EQ(one.final_state[i].y_m, two.final_state[i].y_m) << "robot " << i;
    EXPECT_EQ(one.final_state[i].yaw_rad, two.final_state[i].yaw_rad) << "robot " << i;
    EXPECT_LT(std::abs(two.final_state[i].v_mps), kAtRest_mps) << "robot " << i;
  }
  // they collided, face to face, instead of passing through each other
  const double gap = two.final_state[1].x_m - two.final_state[0].x_m;
  EXPECT_NEAR(gap, kFaceToFace_m, kFaceToFaceTol_m);
}

TEST(BulletIslands, TraceBytesDoNotDependOnTheThreadCount) {
  // a head-on pair that meets, a pair that starts in contact, and lone robots
  const std::string robots = std::string(kHeadOn) +
                             "  - {x: 0.0, y: 1.0, yaw: 0.0, v: 0.1, omega: 0.5}\n"
                             "  - {x: 0.2, y: 1.0, yaw: 0.0, v: 0.0, omega: -0.5}\n"
                             "  - {x: 0.0, y: -1.0, yaw: 1.0, v: 0.05}\n"
                             "  - {x: 1.0, y: -1.0, yaw: 2.0, v: 0.15, omega: 1.0}\n"
                             "  - {x: 2.0, y: 0.0, yaw: -1.0, v: 0.0, omega: 0.2}\n";
  const model::World w = Load(robots, 1.2);
  testing::TempDir dir;
  BulletStats s1, s2, s8;
  const std::string one = BulletTrace(w, dir, "trace_1.csv", 1, &s1);
  const std::string two = BulletTrace(w, dir, "trace_2.csv", 2, &s2);
  const std::string eight = BulletTrace(w, dir, "trace_8.csv", 8, &s8);
  ASSERT_GT(one.size(), 10000u);
  EXPECT_TRUE(one == two);
  EXPECT_TRUE(one == eight);
  EXPECT_EQ(s8.threads, 8);
  // the run had lone robots and an island of several
  EXPECT_GE(s2.islands, 3);
  EXPECT_GE(s2.largest_island, 2);
}

// pioneers at 9 N m per wheel, `robots` (YAML list items) on Bullet
model::World LoadPioneers(const std::string& robots) {
  const std::string text =
      "name: refine\nrobot: ../models/pioneer/pioneer.urdf\ntau_max: 9.0\ndt: 0.001\n"
      "duration: 0.2\nreference: {v: 0.5, omega: 0.0}\ncontroller: {law: timeopt}\n"
      "graph: {topology: complete, pinned: [0]}\nengine: bullet\nrobots:\n" +
      robots;
  auto w = io::LoadWorldFromText(text, (testing::SourceDir() / "worlds" / "refine.yaml").string());
  if (!w) ADD_FAILURE() << w.error().ToString();
  return *w;
}

// `ticks` ticks: robot 0 rolls on a steady 1 N m; a robot 1, when there is one, has its 9 N m
// reversed every tick, so its wheels slip one way and the other and the audit re-runs its ticks
std::vector<model::RobotSample> DriveCalmAndChattering(const model::World& w, int ticks,
                                                       std::int64_t* refined) {
  auto e = Make(w, 2);
  std::vector<Eigen::Vector2d> tau(w.spec.robots.size(), Eigen::Vector2d(1.0, 1.0));
  for (int k = 0; k < ticks; ++k) {
    if (tau.size() > 1) tau[1] = Eigen::Vector2d::Constant(k % 2 == 0 ? 9.0 : -9.0);
    const core::Status s = e->Step(tau, 0.001);
    if (!s) {
      ADD_FAILURE() << s.error().ToString();
      break;
    }
  }
  std::vector<model::RobotSample> out(w.spec.robots.size());
  e->Sample(out);
  *refined = e->rigid_report()->energy.refined_ticks;
  return out;
}

TEST(BulletIslands, AnIslandReRunsItsTickAloneAndTheOthersKeepTheirs) {
  // the calm robot alone, and beside a chattering one 10 m away (an island of its own)
  const char kCalm[] = "  - {x: 0.0, y: 0.0, yaw: 0.0, v: 0.0}\n";
  std::int64_t refined_alone = -1, refined_pair = -1;
  const auto alone = DriveCalmAndChattering(LoadPioneers(kCalm), 100, &refined_alone);
  const auto pair = DriveCalmAndChattering(
      LoadPioneers(std::string(kCalm) + "  - {x: 10.0, y: 0.0, yaw: 0.0, v: 0.0}\n"), 100,
      &refined_pair);
  // rolling never needs the re-run; the chattering robot's ticks do
  EXPECT_EQ(refined_alone, 0);
  EXPECT_GT(refined_pair, 0);
  // the calm robot's island kept its single-step ticks: the same bits as alone (a re-run of its
  // ticks in finer steps would move it by rounding at least)
  ASSERT_EQ(pair.size(), 2u);
  EXPECT_EQ(pair[0].x_m, alone[0].x_m);
  EXPECT_EQ(pair[0].y_m, alone[0].y_m);
  EXPECT_EQ(pair[0].yaw_rad, alone[0].yaw_rad);
  EXPECT_EQ(pair[0].v_mps, alone[0].v_mps);
  EXPECT_EQ(pair[0].q[0], alone[0].q[0]);
  EXPECT_EQ(pair[0].q[1], alone[0].q[1]);
  EXPECT_GT(alone[0].v_mps, 0.01);
}

// Two burgers side by side, their wheels' outer faces 0.08 + 0.018 / 2 m either side of the base
// origin (models/burger/burger.urdf): closer than 2 x 0.089 m, the wheels interpenetrate by the
// difference. More than a millimetre of that is the world's error, named at its robots key.
constexpr double kWheelOuterFace_m = 0.08 + 0.018 / 2.0;

TEST(BulletStart, RobotsThatOverlapAtTheStartAreAWorldErrorWithTheDepth) {
  const double d = 2.0 * kWheelOuterFace_m - 0.008;  // 8 mm of overlap
  const model::World w =
      Load("  - {x: 0.0, y: 0.0}\n  - {x: 0.0, y: " + std::to_string(d) + "}\n", 0.01);
  auto e = MakeBulletEngine(w, {});
  ASSERT_FALSE(e);
  EXPECT_EQ(e.error().kind, core::ErrorKind::kBadInput);
  EXPECT_EQ(e.error().key, "robots");
  EXPECT_GT(e.error().line, 0);
  EXPECT_NE(e.error().message.find("robots 0 and 1 overlap at the start by 8.00 mm"),
            std::string::npos)
      << e.error().message;
  EXPECT_NE(e.error().message.find("wheel_left_link and wheel_right_link"), std::string::npos)
      << e.error().message;
}

TEST(BulletStart, RobotsHalfAMillimetreApartRun) {
  const double d = 2.0 * kWheelOuterFace_m + 0.0005;
  const model::World w =
      Load("  - {x: 0.0, y: 0.0}\n  - {x: 0.0, y: " + std::to_string(d) + "}\n", 0.01);
  auto e = MakeBulletEngine(w, {});
  ASSERT_TRUE(e) << e.error().ToString();
  // and they share an island, the only place two robots can overlap
  EXPECT_EQ(GetBulletStats(**e)->islands, 1);
}

}  // namespace
}  // namespace tocsim::engine
