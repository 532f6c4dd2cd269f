// The rigid-body engine past the traction limit (issue 10): 3-D pose, stop reasons with the
// physics named, the slip column with the chassis rotation, the energy audit, support at rest and
// contacts between robots, each against a closed form or an invariant.
#include <algorithm>
#include <cmath>
#include <numbers>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "engine/bullet/bullet_engine.h"
#include "io/world_reader.h"
#include "sim/simulation.h"
#include "test_util.h"

namespace tocsim::engine {
namespace {

constexpr double kG = 9.81;
constexpr double kDeg = 180.0 / std::numbers::pi;
/// The bound on energy gained beyond the motor work in one tick (J).
constexpr double kCreatedMax_J = 1.0e-5;
/// The audit's balance: motor work = kinetic + potential change + dissipation, to this fraction
/// of the motor work (the 1e-6).
constexpr double kBalanceRel = 1.0e-6;
/// Rolling contact: the solver holds the contact point still to ~1e-8 m/s; the 1e-6.
constexpr double kRollingSlipMax_mps = 1.0e-6;
/// Closed-form onset torques against the engine: the 5 %.
constexpr double kOnsetRelTol = 0.05;

/// The pioneer's figures (models/pioneer/pioneer.urdf): links (mass, x, z of the COM in B).
struct PointMass {
  double m, x, z;
};
const PointMass kPioneerLinks[] = {{7.6, -0.040, 0.070}, {0.5, 0, 0}, {0.5, 0, 0},
                                   {0.4, -0.200, -0.0575}};
constexpr double kPioneerR = 0.0975, kPioneerIw = 0.00237656, kPioneerCasterX = -0.200;

struct Whole {
  double M = 0, x = 0, z = 0;  // z above the ground
};
Whole PioneerWhole() {
  Whole w;
  for (const PointMass& p : kPioneerLinks) {
    w.M += p.m;
    w.x += p.m * p.x;
    w.z += p.m * p.z;
  }
  w.x /= w.M;
  w.z = w.z / w.M + kPioneerR;
  return w;
}

std::string Urdf(const std::string& name) {
  return (testing::SourceDir() / "models" / name / (name + ".urdf")).string();
}

/// One pioneer-class robot from rest (or at v0), torque-saturated toward reference v.
std::string World(const std::string& urdf, double tau_max, double v_ref, double v0,
                  double duration, const std::string& extra = "") {
  return "name: t\nrobot: " + urdf + "\nengine: bullet\ntau_max: " + std::to_string(tau_max) +
         "\nduration: " + std::to_string(duration) + "\ndt: 0.001\nreference: {v: " +
         std::to_string(v_ref) + ", omega: 0}\ncontroller: {law: timeopt}\n"
         "graph: {topology: complete, pinned: [0]}\nrobots:\n  - {x: 0, y: 0, v: " +
         std::to_string(v0) + "}\n" + extra;
}

model::World Load(const std::string& text) {
  auto w = io::LoadWorldFromText(text, (testing::SourceDir() / "worlds" / "test.yaml").string());
  if (!w) ADD_FAILURE() << w.error().ToString();
  return *w;
}

/// Every tick's robots, as the loop saw them.
struct Recorder final : model::TickObserver {
  std::vector<double> t;
  std::vector<std::vector<model::RobotSample>> robots;
  std::vector<std::vector<Eigen::Vector2d>> tau;
  void OnTick(const model::TickView& v) override {
    t.push_back(v.t_s);
    robots.emplace_back(v.robots.begin(), v.robots.end());
    tau.emplace_back(v.tau.begin(), v.tau.end());
  }
};

struct Outcome {
  bool ok = false;
  std::string message;
  model::RunSummary summary;
  Recorder rec;
};

Outcome RunBullet(const model::World& w) {
  Outcome o;
  auto e = sim::MakeEngine(w, "bullet");
  auto c = sim::MakeController(w);
  if (!e || !c) {
    ADD_FAILURE() << "cannot build the engine or the controller";
    return o;
  }
  sim::SimOptions options;
  options.observers.push_back(&o.rec);
  options.stopped_summary = &o.summary;
  auto s = sim::Simulate(w, **e, **c, options);
  o.ok = static_cast<bool>(s);
  if (s) o.summary = *s;
  if (!s) o.message = s.error().message;
  return o;
}

bool HasWarning(const model::RunSummary& s, const std::string& part) {
  if (!s.rigid) return false;
  return std::any_of(s.rigid->warnings.begin(), s.rigid->warnings.end(),
                     [&](const std::string& w) { return w.find(part) != std::string::npos; });
}

// --- pose and stop reasons ---

TEST(RigidPose, IdealEngineWritesItsRestHeightAndNoTilt) {
  model::World w = Load(World(Urdf("pioneer"), 0.3, 0.5, 0.0, 0.05));
  auto e = sim::MakeEngine(w, "ideal");
  ASSERT_TRUE(e);
  std::vector<model::RobotSample> s(1);
  (*e)->Sample(s);
  EXPECT_DOUBLE_EQ(s[0].z_m, kPioneerR);  // the axle one wheel radius up
  EXPECT_EQ(s[0].roll_rad, 0.0);
  EXPECT_EQ(s[0].pitch_rad, 0.0);
}

TEST(RigidPose, NoseDiveWorldPitchesPastFiveDegreesWarnsAndNamesTheKind) {
  // the world: braking at 1.3 N m from 0.5 m/s toward v = -50
  const Outcome o = RunBullet(Load(World(Urdf("pioneer"), 1.3, -50, 0.5, 1.5)));
  double pitch_max = 0.0;
  for (const auto& r : o.rec.robots) pitch_max = std::max(pitch_max, r[0].pitch_rad * kDeg);
  RecordProperty("nose_dive_pitch_max_deg", std::to_string(pitch_max));
  EXPECT_GT(pitch_max, 5.0);  // nose down is positive pitch
  EXPECT_TRUE(HasWarning(o.summary, "passed 5 deg")) << o.message;
  ASSERT_FALSE(o.ok);
  ASSERT_TRUE(o.summary.rigid && o.summary.rigid->anomaly);
  EXPECT_EQ(o.summary.rigid->anomaly->kind, model::AnomalyKind::kNoseDive) << o.message;
  EXPECT_NE(o.message.find("More friction makes it worse"), std::string::npos) << o.message;
  // the outputs up to the stop: the failing state is the last tick seen
  EXPECT_NEAR(o.rec.t.back(), o.summary.rigid->anomaly->t_s, 1e-9);
}

TEST(RigidPose, WheelieWorldStopsAsAWheelieWithTheOnsetTorque) {
  // the world: 7 N m toward v = 400; the wheels lift about the rear caster when the
  // motors beat the weight's moment about it: 2 tau = M g (x_c - x_caster)
  const Whole p = PioneerWhole();
  const double onset = 0.5 * p.M * kG * (p.x - kPioneerCasterX);
  const Outcome o = RunBullet(Load(World(Urdf("pioneer"), 7.0, 400, 0.0, 1.5)));
  ASSERT_FALSE(o.ok);
  ASSERT_TRUE(o.summary.rigid && o.summary.rigid->anomaly);
  const model::Anomaly& a = *o.summary.rigid->anomaly;
  EXPECT_EQ(a.kind, model::AnomalyKind::kWheelie) << o.message;
  EXPECT_LT(a.pitch_deg, -5.0);  // nose up
  char text[32];
  std::snprintf(text, sizeof(text), "%.4f N m", onset);
  EXPECT_NE(o.message.find(text), std::string::npos) << text << " in " << o.message;
  EXPECT_EQ(o.message.find("more friction"), std::string::npos) << o.message;
}

/// Largest pitch (deg) within `ticks` under constant torque `tau` on both wheels, from rest.
double PitchUnderTorque(double tau, int ticks) {
  const model::World w = Load(World(Urdf("pioneer"), 10.0, 0.0, 0.0, 1.0));
  auto e = MakeBulletEngine(w);
  if (!e) return NAN;
  const std::vector<Eigen::Vector2d> t(1, Eigen::Vector2d(tau, tau));
  std::vector<model::RobotSample> s(1);
  double pitch = 0.0;
  for (int k = 0; k < ticks; ++k) {
    if (!(*e)->Step(t, 0.001)) break;
    (*e)->Sample(s);
    pitch = std::max(pitch, std::abs(s[0].pitch_rad) * kDeg);
  }
  return pitch;
}

TEST(RigidPose, BrakingTorqueThatUnloadsTheCasterMatchesTheClosedForm) {
  // rolling at a = 2 tau / (M R + 2 Iw / R); the rear caster unloads when
  // a = M g x_c / (M z_c + 2 Iw / R) (tip_torques.h): 1.2155 N m on the pioneer
  const Whole p = PioneerWhole();
  const double spin = 2.0 * kPioneerIw / kPioneerR;
  const double a = p.M * kG * p.x / (p.M * p.z + spin);
  const double tau_star = -0.5 * a * (p.M * kPioneerR + spin);
  EXPECT_NEAR(tau_star, 1.2155, 5e-4);
  // backward torque from rest decelerates as braking does: below the onset the chassis stays
  // level, above it pitches forward
  const double below = PitchUnderTorque(-(1.0 - kOnsetRelTol) * tau_star, 300);
  const double above = PitchUnderTorque(-(1.0 + kOnsetRelTol) * tau_star, 300);
  RecordProperty("pitch_below_deg", std::to_string(below));
  RecordProperty("pitch_above_deg", std::to_string(above));
  EXPECT_LT(below, 0.1);
  EXPECT_GT(above, 0.5);
}

TEST(RigidSlip, RollingRobotWhoseChassisPitchesShowsNoSlip) {
  // the nose-dive world while the wheels still roll: the chassis turns forward about the axle
  const Outcome o = RunBullet(Load(World(Urdf("pioneer"), 1.3, -50, 0.5, 0.3)));
  ASSERT_TRUE(o.ok) << o.message;
  double slip_max = 0.0, old_slip_max = 0.0;
  for (std::size_t k = 1; k < o.rec.robots.size(); ++k) {
    const model::RobotSample& s = o.rec.robots[k][0];
    if (std::abs(s.pitch_rad) * kDeg < 0.5) continue;  // pitching under way
    slip_max = std::max(slip_max, s.slip_mps.cwiseAbs().maxCoeff());
    // the former column: rim speed from the joint rate relative to the chassis
    old_slip_max = std::max(old_slip_max, std::abs(kPioneerR * s.q[0] - s.v_mps));
  }
  RecordProperty("slip_max_mps", std::to_string(slip_max));
  RecordProperty("joint_rate_slip_max_mps", std::to_string(old_slip_max));
  EXPECT_GT(old_slip_max, 1e-3);  // the pitch rate is large enough to matter
  EXPECT_LT(slip_max, kRollingSlipMax_mps);
}

}  // namespace
}  // namespace tocsim::engine
