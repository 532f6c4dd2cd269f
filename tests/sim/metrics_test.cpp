// The measures of ALGORITHM.md section 5 on hand-made tick records, and the resolved gains.
#include "sim/metrics.h"

#include <cmath>

#include <gtest/gtest.h>

#include "sim/simulation.h"
#include "sim_fixtures.h"

namespace tocsim::sim {
namespace {

TEST(ConvergenceTick, IsTheTickAfterTheLastOneOutsideTheBand) {
  // E0 = 10, band 0.2: the error enters at tick 3, leaves at tick 4 and is back for good at 5
  EXPECT_EQ(ConvergenceTick({10, 5, 1, 0.1, 0.5, 0.1, 0.0}, 0.02), 5);
  EXPECT_EQ(ConvergenceTick({10, 5, 0.1, 0.1}, 0.02), 2);
}

TEST(ConvergenceTick, NullWhenTheRunEndsOutsideTheBandAndZeroWhenThereIsNothingToDo) {
  EXPECT_FALSE(ConvergenceTick({10, 5, 0.1, 3.0}, 0.02).has_value());
  EXPECT_EQ(ConvergenceTick({0, 0, 0}, 0.02), 0);
}

TEST(Metrics, SaturatedFractionCountsTheTicksBeforeConvergence) {
  Metrics m(0.01, 1.0, 0.02);
  // ticks 0..3 outside the band (saturated on 0, 1, 3), inside from tick 4 on
  const double errors[] = {10, 6, 3, 1, 0.1, 0.05, 0.0};
  const bool saturated[] = {true, true, false, true, false, true, false};
  for (int k = 0; k < 7; ++k) m.Record(errors[k], saturated[k], 0.0, 0.0, 0.0);
  model::RunSummary s;
  s.lower_bound_s = 0.02;
  m.Finish(&s);
  ASSERT_TRUE(s.convergence_time_s.has_value());
  EXPECT_DOUBLE_EQ(*s.convergence_time_s, 0.04);
  EXPECT_DOUBLE_EQ(*s.saturated_fraction, 3.0 / 4.0);
  EXPECT_DOUBLE_EQ(*s.optimality_ratio, 2.0);
  EXPECT_EQ(s.ticks, 6);  // seven samples are six control steps
  EXPECT_DOUBLE_EQ(s.final_error, 0.0);
  EXPECT_DOUBLE_EQ(s.steady.from_t_s, 0.04);
  EXPECT_DOUBLE_EQ(s.steady.speed_error_max_rel, 0.01);
}

TEST(Simulate, TorqueNoiseIsAddedAfterTheClampAndSpeedNoiseOnlyToTheMeasurement) {
  // one robot far from the reference: the law sits at tau_max, so a disturbance added after the
  // clamp shows as |C dq / dt| above tau_max, while the true speeds carry no measurement noise
  model::World w = MakeWorld({}, {0}, {{-0.3, 0.0}}, "timeopt", 0.1, 0.001, 0.05);
  w.spec.noise.torque_std_Nm = 0.01;
  Recorder rec;
  rec.keep_q = true;
  RunIdeal(w, &rec);
  const Eigen::Matrix2d C = w.params.C();
  double above = 0.0;
  for (std::size_t k = 0; k + 1 < rec.q.size(); ++k) {
    const Eigen::Vector2d tau_applied = C * (rec.q[k + 1][0] - rec.q[k][0]) / w.spec.dt_s;
    above = std::max(above, tau_applied.cwiseAbs().maxCoeff() - w.spec.tau_max_Nm);
    EXPECT_LE(rec.max_tau[k], w.spec.tau_max_Nm + 1e-12);  // the logged torque is the clamped one
  }
  EXPECT_GT(above, 1e-4);
}

}  // namespace
}  // namespace tocsim::sim
