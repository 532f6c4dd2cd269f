// The tick loop one tick at a time (sim::TickLoop): Begin/Finish by hand is Simulate, tick for
// tick, and Begin exposes the state that tick's law sees.
#include <cmath>
#include <limits>

#include <gtest/gtest.h>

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
    EXPECT_EQ(loop.measured_poses()[i].x_m, r.x_m);
  }
  for (int k = 0; k < 5; ++k) {
    const Eigen::Vector2d q_begun = loop.state()[1].q;
    ASSERT_TRUE(loop.Finish().ok());
    EXPECT_EQ(rec.q.back()[1], q_begun) << "tick " << k;
    ASSERT_TRUE(loop.Begin().ok());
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

}  // namespace
}  // namespace tocsim::sim
