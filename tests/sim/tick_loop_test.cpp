// The tick loop one tick at a time (sim::TickLoop): Begin/Finish by hand is Simulate, tick for
// tick, and Begin exposes the state that tick's law sees.
#include <cmath>
#include <limits>

#include <gtest/gtest.h>

#include "io/world_reader.h"
#include "model/law.h"
#include "sim_fixtures.h"

namespace tocsim::sim {
namespace {

// three robots on a chain, with speed and pose noise so that the noise stream's order is checked
model::World NoisyWorld() {
  model::World w = MakeWorld({{0, 1}, {1, 2}}, {0}, {{0.1, 0.5}, {-0.2, 1.0}, {0.3, -0.5}},
                             "timeopt", 0.1, 0.001, 0.3);
  w.spec.noise.speed_std_radps = 0.01;
  w.spec.noise.pose_std_m = 0.001;
  w.spec.noise.torque_std_Nm = 0.001;
  w.spec.noise.seed = 11;
  return w;
}

TEST(TickLoop, BeginAndFinishByHandAreSimulateBitForBit) {
  const model::World w = NoisyWorld();
  Recorder whole, stepped;
  whole.keep_q = stepped.keep_q = true;
  const model::RunSummary s = RunIdeal(w, &whole);

  auto engine = factory::MakeEngine(w, "ideal");
  auto controller = factory::MakeController(w);
  ASSERT_TRUE(engine.ok() && controller.ok());
  SimOptions opt;
  opt.observers.push_back(&stepped);
  TickLoop loop(w, **engine, **controller, opt);
  std::int64_t finished = 0;
  while (!loop.done()) {
    ASSERT_TRUE(loop.Begin().ok());
    EXPECT_TRUE(loop.begun());
    EXPECT_EQ(loop.tick(), finished);
    EXPECT_EQ(loop.t_s(), static_cast<double>(finished) * w.spec.dt_s);
    ASSERT_TRUE(loop.Finish().ok());
    ++finished;
  }
  // a trace has ticks + 1 samples: the last Finish logs the final state and steps nothing
  EXPECT_EQ(finished, w.spec.tick_count() + 1);
  auto summary = loop.Summarize();
  ASSERT_TRUE(summary.ok());
  ASSERT_EQ(stepped.q.size(), whole.q.size());
  for (std::size_t k = 0; k < whole.q.size(); ++k) {
    for (std::size_t i = 0; i < whole.q[k].size(); ++i) {
      ASSERT_EQ(stepped.q[k][i], whole.q[k][i]) << "tick " << k << " robot " << i;
    }
  }
  EXPECT_EQ(stepped.error, whole.error);
  EXPECT_EQ(stepped.max_tau, whole.max_tau);
  EXPECT_EQ(summary->convergence_time_s, s.convergence_time_s);
  EXPECT_EQ(summary->max_abs_torque_Nm, s.max_abs_torque_Nm);
}

TEST(TickLoop, BeginExposesTheStateTheTickLogs) {
  const model::World w = MakeWorld({{0, 1}}, {0}, {{0.1, 0.5}, {-0.2, 1.0}}, "consensus");
  auto engine = factory::MakeEngine(w, "ideal");
  auto controller = factory::MakeController(w);
  ASSERT_TRUE(engine.ok() && controller.ok());
  Recorder rec;
  rec.keep_q = true;
  SimOptions opt;
  opt.observers.push_back(&rec);
  TickLoop loop(w, **engine, **controller, opt);
  ASSERT_TRUE(loop.Begin().ok());
  // tick 0: the initial body velocities through the wheel map, no noise in this world
  for (int i = 0; i < 2; ++i) {
    const model::InitialState& r = w.spec.robots[i];
    const Eigen::Vector2d q0 = w.params.WheelSpeeds(r.v_mps, r.omega_radps);
    EXPECT_NEAR(loop.state()[i].q[0], q0[0], 1e-12);
    EXPECT_NEAR(loop.state()[i].q[1], q0[1], 1e-12);
    EXPECT_EQ(loop.measured_speeds()[i], loop.state()[i].q);
  }
  // consensus reads no pose: none is measured
  EXPECT_TRUE(loop.measured_poses().empty());
  for (int k = 0; k < 5; ++k) {
    const Eigen::Vector2d q_begun = loop.state()[1].q;
    ASSERT_TRUE(loop.Finish().ok());
    EXPECT_EQ(rec.q.back()[1], q_begun) << "tick " << k;
    ASSERT_TRUE(loop.Begin().ok());
  }
}

// a law that reads poses (relay) sees each robot's, here without noise the true one
TEST(TickLoop, ALawThatReadsPosesGetsThem) {
  const model::World w = MakeWorld({{0, 1}}, {0}, {{0.1, 0.5}, {-0.2, 1.0}}, "relay");
  auto engine = factory::MakeEngine(w, "ideal");
  auto controller = factory::MakeController(w);
  ASSERT_TRUE(engine.ok() && controller.ok());
  ASSERT_TRUE((*controller)->reads_pose());
  const SimOptions opt;  // the loop keeps a reference: it must outlive the loop
  TickLoop loop(w, **engine, **controller, opt);
  ASSERT_TRUE(loop.Begin().ok());
  ASSERT_EQ(loop.measured_poses().size(), 2u);
  for (int i = 0; i < 2; ++i) {
    EXPECT_EQ(loop.measured_poses()[i].x_m, w.spec.robots[i].x_m);
    EXPECT_EQ(loop.measured_poses()[i].y_m, w.spec.robots[i].y_m);
  }
}

TEST(TickLoop, APolledStopEndsTheRunAtTheTickItIsSeen) {
  const model::World w = MakeWorld({{0, 1}}, {0}, {{0.1, 0.5}, {-0.2, 1.0}}, "timeopt");
  auto engine = factory::MakeEngine(w, "ideal");
  auto controller = factory::MakeController(w);
  ASSERT_TRUE(engine.ok() && controller.ok());
  int polls = 0;
  SimOptions opt;
  opt.poll_stop = [&] { return ++polls > 3; };
  TickLoop loop(w, **engine, **controller, opt);
  for (int k = 0; k < 3; ++k) {
    ASSERT_TRUE(loop.Begin().ok());
    ASSERT_TRUE(loop.Finish().ok());
  }
  const core::Status s = loop.Begin();
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.error().message.find("interrupted at t = 0.003"), std::string::npos)
      << s.error().message;
  EXPECT_TRUE(loop.done());
}

// a team of three of the loop's blocks of robots (and the laws'): on two threads the blocks run at
// once and their results are combined in block order, so every tick's state, torque, alpha and
// error, and the summary, are those of one thread, under every built-in law
TEST(TickLoop, ATeamOfSeveralBlocksGivesTheSameBitsOnOneAndTwoThreads) {
  const std::string yaml =
      "name: blocks\nrobot: " + (testing::SourceDir() / "models/burger/burger.urdf").string() +
      "\ntau_max: 0.02\ndt: 0.001\nduration: 0.004\nreference: {v: 0.2, omega: 0.3}\n"
      "graph: {topology: ring, pinned: [0, 20000]}\n"
      "robots: {count: 40000, spacing: 0.6, v: [0.0, 0.2], omega: [-0.5, 0.5]}\n";
  struct Ticks : model::TickObserver {
    std::vector<double> values;  // every robot's wheel speeds, torques and alpha, and E, per tick
    void OnTick(const model::TickView& v) override {
      for (std::size_t i = 0; i < v.robots.size(); ++i) {
        values.insert(values.end(), {v.robots[i].q[0], v.robots[i].q[1], v.tau[i][0], v.tau[i][1],
                                     v.alpha[i], v.accel[i][0]});
      }
      values.push_back(v.error);
    }
  };
  for (const model::LawInfo& law : model::kLaws) {
    model::WorldOverrides o{{"controller.law", std::string(law.name)}};
    auto w = io::LoadWorldFromText(yaml, (testing::SourceDir() / "blocks.yaml").string(), o);
    ASSERT_TRUE(w) << w.error().ToString();
    Ticks one, two;
    model::RunSummary s[2];
    for (int threads : {1, 2}) {
      auto engine = factory::MakeEngine(*w, "ideal", {.threads = threads});
      auto controller = factory::MakeController(*w);
      ASSERT_TRUE(engine && controller);
      SimOptions opt;
      opt.observers.push_back(threads == 1 ? &one : &two);
      auto summary = Simulate(*w, **engine, **controller, opt);
      ASSERT_TRUE(summary) << summary.error().ToString();
      s[threads - 1] = *summary;
    }
    ASSERT_EQ(one.values.size(), 5u * (40000u * 6u + 1u)) << law.name;
    EXPECT_TRUE(one.values == two.values) << law.name;
    EXPECT_EQ(s[0].saturated_fraction, s[1].saturated_fraction) << law.name;
    EXPECT_EQ(s[0].max_abs_torque_Nm, s[1].max_abs_torque_Nm) << law.name;
    EXPECT_EQ(s[0].final_error, s[1].final_error) << law.name;
    EXPECT_EQ(s[0].overshoot_rel, s[1].overshoot_rel) << law.name;
    EXPECT_EQ(s[0].max_crossings, s[1].max_crossings) << law.name;
  }
}

}  // namespace
}  // namespace tocsim::sim
