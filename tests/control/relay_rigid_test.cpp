// The `relay` law on rigid bodies (ALGORITHM.md section 8, steps 4 and 5): a pioneer on Bullet
// reversing with a turn, and a reference step at 9 N m. Oracles: the support statics' onset torques
// (model/tip_onsets.h, checked against hand statics in tests/model), the engine's traction bound,
// and the same runs with the tip bound or the gyro taken away, which must fail the same checks.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>

#include <gtest/gtest.h>

#include "factory/factory.h"
#include "io/world_reader.h"
#include "model/tip_onsets.h"
#include "sim/simulation.h"
#include "test_util.h"

namespace tocsim::sim {
namespace {

constexpr double kRadToDeg = 180.0 / 3.14159265358979323846;
constexpr double kTipMargin = 0.9;  // relay.cpp's: the mean torque stays at 0.9 of an onset

/// Robot 0's torques and pitch on every tick.
struct PitchRecorder : model::TickObserver {
  std::vector<Eigen::Vector2d> tau;
  std::vector<double> pitch;
  void OnTick(const model::TickView& v) override {
    tau.push_back(v.tau[0]);
    pitch.push_back(v.robots[0].pitch_rad);
  }
  double mean(std::size_t k) const { return 0.5 * (tau[k][0] + tau[k][1]); }
  double max_pitch_deg() const {
    double m = 0.0;
    for (double p : pitch) m = std::max(m, std::abs(p) * kRadToDeg);
    return m;
  }
};

/// The law it wraps, on encoders alone: the gyro's pitch rate is hidden from it.
class WithoutGyro final : public control::Controller {
 public:
  explicit WithoutGyro(std::unique_ptr<control::Controller> law) : law_(std::move(law)) {}
  std::string name() const override { return law_->name(); }
  int message_size() const override { return law_->message_size(); }
  void Compute(const control::TickInput& in, std::span<Eigen::Vector2d> tau,
               std::span<double> alpha) override {
    control::TickInput blind = in;
    blind.pitch_rate = {};
    law_->Compute(blind, tau, alpha);
  }

 private:
  std::unique_ptr<control::Controller> law_;
};

// worlds/pioneer_slip.yaml (one pioneer on Bullet) at `tau_max` toward `reference`
model::World Pioneer(double tau_max, std::vector<model::ReferenceSegment> reference,
                     double duration_s) {
  auto w = io::LoadWorld((testing::SourceDir() / "worlds/pioneer_slip.yaml").string());
  EXPECT_TRUE(w.ok());
  w->spec.tau_max_Nm = tau_max;
  w->spec.reference = std::move(reference);
  w->spec.duration_s = duration_s;
  return *w;
}

struct Law {
  bool tip_bound = true;
  bool gyro = true;
};

// relay as the factory makes it for Bullet, or with the tip bound or the gyro taken away
model::RunSummary RunOnBullet(const model::World& w, Law law, PitchRecorder* rec) {
  control::ControlSetup setup;
  setup.graph = &w.graph;
  setup.params = w.params;
  setup.wheel_inertia = w.spec.wheel_inertia;
  setup.tau_max_Nm = w.spec.tau_max_Nm;
  setup.dt_s = w.spec.dt_s;
  if (law.tip_bound) setup.tip_onsets = model::TipOnsets(w.robot, w.params);
  setup.body = model::WholeRobotMass(w.robot, w.robot.BaseRestHeight(w.params.r_m));
  auto made = control::MakeBuiltinController("relay", setup);
  EXPECT_TRUE(made.ok());
  std::unique_ptr<control::Controller> c = std::move(*made);
  if (!law.gyro) c = std::make_unique<WithoutGyro>(std::move(c));
  auto engine = factory::MakeEngine(w, "bullet");
  EXPECT_TRUE(engine.ok());
  // a run that tips over stops with its summary (summary.stop says why)
  model::RunSummary stopped;
  SimOptions opt;
  opt.observers.push_back(rec);
  opt.stopped_summary = &stopped;
  auto s = Simulate(w, **engine, *c, opt);
  if (!s.ok()) {
    EXPECT_TRUE(stopped.stop.has_value()) << s.error().ToString();
    return stopped;
  }
  return *s;
}

TEST(RelayRigid, TheFactoryGivesRelayTheOnsetsOnBulletOnly) {
  // the factory's relay on Bullet and the hand-made one with the onsets run the same, bit for bit
  model::World w = Pioneer(9.0, {{0.0, -0.5, 0.5}}, 0.05);
  PitchRecorder made, hand;
  auto engine = factory::MakeEngine(w, "bullet");
  auto law = factory::MakeController(w);
  ASSERT_TRUE(engine.ok() && law.ok());
  SimOptions opt;
  opt.observers.push_back(&made);
  ASSERT_TRUE(Simulate(w, **engine, **law, opt).ok());
  RunOnBullet(w, Law{}, &hand);
  EXPECT_EQ(made.tau, hand.tau);
  // on the ideal model the robot cannot pitch: no bound, the busiest wheel at tau_max
  w.spec.engine = "ideal";
  auto ideal = factory::MakeController(w);
  auto ideal_engine = factory::MakeEngine(w, "ideal");
  ASSERT_TRUE(ideal.ok() && ideal_engine.ok());
  PitchRecorder flat;
  SimOptions flat_opt;
  flat_opt.observers.push_back(&flat);
  ASSERT_TRUE(Simulate(w, **ideal_engine, **ideal, flat_opt).ok());
  EXPECT_DOUBLE_EQ(flat.tau[0].cwiseAbs().maxCoeff(), 9.0);
}

// reversing with a turn from rest: braking-direction torque above the nose-dive onset lifts the
// caster; relay keeps the mean torque at 0.9 of the onset on every tick of the approach (its
// learned limit never backs off: nothing slips), the chassis stays level and it reaches the
// reference within the margin of the engine's traction bound
TEST(RelayRigid, ReversingWithATurnStaysLevelAndMeetsTheTractionBound) {
  for (double tau_max : {2.0, 3.2, 9.0}) {
    const model::World w = Pioneer(tau_max, {{0.0, -0.5, 0.5}}, 0.5);
    const double onset = *model::TipOnsets(w.robot, w.params).nose_dive_Nm;
    PitchRecorder rec;
    const model::RunSummary s = RunOnBullet(w, Law{}, &rec);
    ASSERT_FALSE(s.stop.has_value()) << tau_max;
    ASSERT_TRUE(s.convergence_time_s.has_value()) << tau_max;
    ASSERT_TRUE(s.rigid.has_value());
    const double t_c = *s.convergence_time_s, bound = s.rigid->traction_bound_s;
    std::printf(
        "reverse with a turn, %.1f N m: t_c %.4f s = %.3f T* = %.3f traction bound; pitch "
        "max %.2e deg\n",
        tau_max, t_c, t_c / s.lower_bound_s, t_c / bound, rec.max_pitch_deg());
    EXPECT_LT(rec.max_pitch_deg(), 0.01) << tau_max;
    // the traction bound stops at the onset itself; relay at 0.9 of it (and t_c's 2 % band)
    EXPECT_GE(t_c, bound) << tau_max;
    EXPECT_LE(t_c, bound / kTipMargin) << tau_max;
    // the approach: the mean torque at -0.9 onset until the last tenth of the way
    const std::size_t approach = static_cast<std::size_t>(0.8 * bound / w.spec.dt_s);
    for (std::size_t k = 0; k < approach; ++k) {
      EXPECT_NEAR(rec.mean(k), -kTipMargin * onset, 1e-9) << tau_max << " N m, tick " << k;
    }
  }
}

// the case: with the tip bound taken away, reversing with a turn at 3.2 N m lifts the
// caster and pitches the chassis by degrees while nothing slips. On encoders alone the law reads
// the chassis's rotation as slip and its learned limit falls to the floor, 0.02 tau_max; with the
// gyro (its pitch rate and the swing term) the busiest wheel keeps over a quarter of tau_max
TEST(RelayRigid, TheGyroKeepsAPitchingChassisFromReadingAsSlip) {
  const double tau_max = 3.2;
  const model::World w = Pioneer(tau_max, {{0.0, -0.5, 0.5}}, 1.0);
  PitchRecorder with, without;
  const model::RunSummary a = RunOnBullet(w, Law{false, true}, &with);
  const model::RunSummary b = RunOnBullet(w, Law{false, false}, &without);
  ASSERT_TRUE(a.convergence_time_s && b.convergence_time_s);
  // from 0.1 s (the caster is up) to 0.4 s, before the chassis falls back onto its caster (that
  // impact makes the wheels really slip, 0.2-0.3 m/s, with the gyro or without)
  const std::size_t from = 100, to = 400;
  const auto smallest = [&](const PitchRecorder& r) {
    double m = tau_max;
    for (std::size_t k = from; k < to; ++k) m = std::min(m, r.tau[k].cwiseAbs().maxCoeff());
    return m;
  };
  std::printf(
      "no tip bound, 3.2 N m: pitch max %.2f / %.2f deg, slip max %.4f / %.4f m/s, "
      "smallest busiest torque over 0.1 s .. %.3f s %.3f / %.3f N m (with / without "
      "the gyro)\n",
      with.max_pitch_deg(), without.max_pitch_deg(), a.slip_max_mps, b.slip_max_mps, to * 0.001,
      smallest(with), smallest(without));
  EXPECT_GT(with.max_pitch_deg(), 3.0);  // the case is real: the chassis pitches
  EXPECT_GT(without.max_pitch_deg(), 3.0);
  EXPECT_GT(smallest(with), 0.25 * tau_max);
  EXPECT_LT(smallest(without), 2.5 * 0.02 * tau_max);
}

// the reference step at 9 N m: forward and turning, then at 0.75 s back and the other way.
// The braking that follows used to reach 7.76 N m of mean torque, above the 1.2155 N m nose-dive
// onset, and the run stopped (nose_dive, 30 deg at 1.093 s)
TEST(RelayRigid, AReferenceStepAt9NmBrakesUnderTheNoseDiveOnset) {
  const model::World w = Pioneer(9.0, {{0.0, 0.5, 0.5}, {0.75, -0.4, -0.5}}, 1.5);
  const model::TipTorques tips = model::TipOnsets(w.robot, w.params);
  PitchRecorder rec;
  const model::RunSummary s = RunOnBullet(w, Law{}, &rec);
  EXPECT_FALSE(s.stop.has_value()) << (s.stop ? s.stop->detail : "");
  EXPECT_TRUE(s.convergence_time_s.has_value());
  double braking = 0.0, driving = 0.0;
  for (std::size_t k = 0; k < rec.tau.size(); ++k) {
    braking = std::max(braking, -rec.mean(k));
    driving = std::max(driving, rec.mean(k));
  }
  std::printf(
      "reference step, 9 N m: peak braking %.4f N m (onset %.4f), peak drive %.4f N m "
      "(onset %.4f), pitch max %.3f deg, t_c %.4f s\n",
      braking, *tips.nose_dive_Nm, driving, *tips.wheelie_Nm, rec.max_pitch_deg(),
      s.convergence_time_s.value_or(-1.0));
  EXPECT_LE(braking, kTipMargin * *tips.nose_dive_Nm + 1e-12);
  EXPECT_LE(driving, kTipMargin * *tips.wheelie_Nm + 1e-12);
  EXPECT_LT(rec.max_pitch_deg(), 1.0);
  // without the bound the same run tips over, with the gyro or without: the checks above can fail
  for (const bool gyro : {true, false}) {
    PitchRecorder unbounded;
    const model::RunSummary u = RunOnBullet(w, Law{false, gyro}, &unbounded);
    ASSERT_TRUE(u.stop.has_value()) << gyro;
    EXPECT_TRUE(u.stop->kind == model::AnomalyKind::kNoseDive ||
                u.stop->kind == model::AnomalyKind::kTipped)
        << u.stop->detail;
    EXPECT_GT(unbounded.max_pitch_deg(), 29.0) << gyro;
  }
}

}  // namespace
}  // namespace tocsim::sim
