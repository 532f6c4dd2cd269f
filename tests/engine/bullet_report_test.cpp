// The rigid-body engine past the traction limit: 3-D pose, stop reasons with the
// physics named, the slip column with the chassis rotation, the energy audit, support at rest and
// contacts between robots, each against a closed form or an invariant.
#include <algorithm>
#include <cmath>
#include <numbers>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "engine/bullet/bullet_engine.h"
#include "engine/bullet/tip_torques.h"
#include "factory/factory.h"
#include "io/world_reader.h"
#include "sim/simulation.h"
#include "test_util.h"

namespace tocsim::engine {
namespace {

constexpr double kG = 9.81;
constexpr double kDeg = 180.0 / std::numbers::pi;
/// The issue's bound on energy gained beyond the motor work in one tick (J).
constexpr double kCreatedMax_J = 1.0e-5;
/// Rolling: what the audit calls dissipated is physical (the contact holds the wheel still to
/// 1e-8 m/s), under the issue's 1e-4 of the motor work either way.
constexpr double kRollingDissipationRel = 1.0e-4;
/// The audit's balance: motor work = kinetic + potential change + dissipation, to this fraction
/// of the motor work (the issue's 1e-6).
constexpr double kBalanceRel = 1.0e-6;
/// Rolling contact: the solver holds the contact point still to ~1e-8 m/s; the issue's 1e-6.
constexpr double kRollingSlipMax_mps = 1.0e-6;
/// Closed-form onset torques against the engine: the issue's 5 %.
constexpr double kOnsetRelTol = 0.05;

/// The pioneer's figures (models/pioneer/pioneer.urdf): links (mass, x, z of the COM in B).
struct PointMass {
  double m, x, z;
};
const PointMass kPioneerLinks[] = {
    {7.6, -0.040, 0.070}, {0.5, 0, 0}, {0.5, 0, 0}, {0.4, -0.200, -0.0575}};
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
std::string World(const std::string& urdf, double tau_max, double v_ref, double v0, double duration,
                  const std::string& extra = "") {
  return "name: t\nrobot: " + urdf + "\nengine: bullet\ntau_max: " + std::to_string(tau_max) +
         "\nduration: " + std::to_string(duration) +
         "\ndt: 0.001\nreference: {v: " + std::to_string(v_ref) +
         ", omega: 0}\ncontroller: {law: timeopt}\n"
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
  auto e = factory::MakeEngine(w, "bullet");
  auto c = factory::MakeController(w);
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
  return std::any_of(s.warnings.begin(), s.warnings.end(), [&](const model::Warning& w) {
    return w.message.find(part) != std::string::npos;
  });
}

// --- the bound of the plant that runs ---

// Bullet always simulates the wheels' spin inertia: its T* is on C + Iw (issue "Honest
// yardsticks", item 2), computed here from the pioneer's own figures: from rest to v on a straight
// line both wheels need the same torque, (c1 + c2 + Iw) v / r, and T* = that over tau_max
TEST(RigidBound, BulletsLowerBoundUsesTheWheelsSpinInertia) {
  const std::string urdf = (testing::SourceDir() / "models/pioneer/pioneer.urdf").string();
  const model::World w = Load(World(urdf, 1.0, 0.5, 0.0, 0.02));
  const Outcome o = RunBullet(w);
  ASSERT_TRUE(o.ok) << o.message;
  const model::DiffDriveParams& p = w.params;
  EXPECT_NEAR(p.Iw_kgm2, kPioneerIw, 1e-9);
  const double c = p.c1() + p.c2();
  const double expected = (c + kPioneerIw) * 0.5 / kPioneerR / 1.0;
  EXPECT_NEAR(o.summary.lower_bound_s, expected, 1e-9);
  // the ideal engine on the paper's model keeps C without Iw
  auto e = factory::MakeEngine(w, "ideal");
  auto law = factory::MakeController(w);
  ASSERT_TRUE(e.ok() && law.ok());
  auto ideal = sim::Simulate(w, **e, **law, {});
  ASSERT_TRUE(ideal.ok());
  EXPECT_NEAR(ideal->lower_bound_s, c * 0.5 / kPioneerR, 1e-9);
  EXPECT_GT(o.summary.lower_bound_s / ideal->lower_bound_s, 1.0 + kPioneerIw / c - 1e-9);
}

/// The traction model's numbers against the hand closed form: its bisection's 1e-9.
constexpr double kTractionRelTol = 1.0e-9;

/// The pioneer's rolling traction limit, wheels' load transfer onto the rear caster included:
/// M a = mu N_w, N_w = M g (1 - x_c / x_k) - a (M z_c + 2 Iw / R) / |x_k|.
double PioneerTractionAccel(double mu) {
  const Whole p = PioneerWhole();
  const double k = p.M * p.z + 2.0 * kPioneerIw / kPioneerR;
  return mu * p.M * kG * (1.0 - p.x / kPioneerCasterX) / (p.M + mu * k / -kPioneerCasterX);
}

// the traction-aware bound (issue "Honest yardsticks", item 3): from rest at 9 N m the wheels
// would slip at once, so the least time to 0.5 m/s is the traction limit's; at 1 N m it is T*;
// braking from 0.5 m/s the rear caster unloads (nose-dive) before the wheels slip: a = M g x_c /
// (M z_c + 2 Iw / R)
TEST(RigidBound, TractionBoundIsTheClosedFormOfTheLoadedWheels) {
  const Whole p = PioneerWhole();
  const double a_fwd = PioneerTractionAccel(1.0);
  RecordProperty("traction_accel_mps2", std::to_string(a_fwd));
  const Outcome fast = RunBullet(Load(World(Urdf("pioneer"), 9.0, 0.5, 0.0, 0.002)));
  ASSERT_TRUE(fast.ok) << fast.message;
  const model::RigidReport& r = *fast.summary.rigid;
  EXPECT_NEAR(r.support[0].traction_time_s / (0.5 / a_fwd), 1.0, kTractionRelTol);
  EXPECT_NEAR(r.traction_bound_s, r.support[0].traction_time_s, 1e-15);       // pinned: d = 0
  EXPECT_GT(r.support[0].traction_time_s, 4.0 * fast.summary.lower_bound_s);  // 4.5 T*
  const Outcome slow = RunBullet(Load(World(Urdf("pioneer"), 1.0, 0.5, 0.0, 0.002)));
  ASSERT_TRUE(slow.ok) << slow.message;
  EXPECT_NEAR(slow.summary.rigid->support[0].traction_time_s, slow.summary.lower_bound_s, 1e-12);
  const Outcome brake = RunBullet(Load(World(Urdf("pioneer"), 9.0, 0.0, 0.5, 0.002)));
  ASSERT_TRUE(brake.ok) << brake.message;
  const double a_dive = p.M * kG * -p.x / (p.M * p.z + 2.0 * kPioneerIw / kPioneerR);
  EXPECT_NEAR(brake.summary.rigid->support[0].traction_time_s / (0.5 / a_dive), 1.0,
              kTractionRelTol);
}

/// Relay against the traction bound: Bullet's contacts are stiff, not rigid, so it may reach
/// the speed a little before the rigid model says (the issue's audit: 1.02 to 1.07 after it).
constexpr double kTractionBoundSlack = 0.98;

// the bound holds on the engine: relay learns the traction limit and reaches 0.49 m/s (the 2 %
// band) no sooner than the traction-limited time to that speed, and not much later
TEST(RigidBound, RelayReachesTheSpeedNoSoonerThanTheTractionBound) {
  for (const double tau : {2.0, 9.0, 20.0}) {
    SCOPED_TRACE(tau);
    std::string text = World(Urdf("pioneer"), tau, 0.5, 0.0, 0.4);
    text.replace(text.find("law: timeopt"), 12, "law: relay");
    const Outcome o = RunBullet(Load(text));
    ASSERT_TRUE(o.ok) << o.message;
    double reached = -1.0;
    for (std::size_t k = 0; k < o.rec.t.size() && reached < 0.0; ++k) {
      if (o.rec.robots[k][0].v_mps >= 0.49) reached = o.rec.t[k];
    }
    ASSERT_GT(reached, 0.0);
    const double bound = 0.49 / PioneerTractionAccel(1.0);
    RecordProperty("reach_over_traction_bound_" + std::to_string(static_cast<int>(tau)),
                   std::to_string(reached / bound));
    EXPECT_GT(reached, kTractionBoundSlack * bound);
    EXPECT_LT(reached, 1.5 * bound);
  }
}

// --- pose and stop reasons ---

TEST(RigidPose, IdealEngineWritesItsRestHeightAndNoTilt) {
  model::World w = Load(World(Urdf("pioneer"), 0.3, 0.5, 0.0, 0.05));
  auto e = factory::MakeEngine(w, "ideal");
  ASSERT_TRUE(e);
  std::vector<model::RobotSample> s(1);
  (*e)->Sample(s);
  EXPECT_DOUBLE_EQ(s[0].z_m, kPioneerR);  // the axle one wheel radius up
  EXPECT_EQ(s[0].roll_rad, 0.0);
  EXPECT_EQ(s[0].pitch_rad, 0.0);
}

TEST(RigidPose, NoseDiveWorldPitchesPastFiveDegreesWarnsAndNamesTheKind) {
  // the issue's world: braking at 1.3 N m from 0.5 m/s toward v = -50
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
  // the issue's world: 7 N m toward v = 400; the wheels lift about the rear caster when the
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

// a stop names the physics by the state, tilt first (issue "Honest yardsticks", item 6): a
// wheelie whose wheels hop off the ground is still a wheelie, a robot kilometres under the ground
// did not tip over
TEST(RigidPose, StopsAreClassifiedByTiltBeforeContactAndExplosionsAreUnstable) {
  const TipTorques tips{1.0, 1.2};
  StopState hop;
  hop.tilted = true;
  hop.touches_anything = false;
  hop.pitch_rad = -0.6;  // nose up
  hop.tau_sum_Nm = 10.0;
  EXPECT_EQ(ClassifyStop(hop, tips, "tilt").kind, model::AnomalyKind::kWheelie);
  StopState lift = hop;  // reversing: the wheels lift about the front caster, nose down
  lift.pitch_rad = 0.6;
  lift.tau_sum_Nm = -10.0;
  EXPECT_EQ(ClassifyStop(lift, tips, "tilt").kind, model::AnomalyKind::kNoseDive);
  StopState launched;
  launched.touches_anything = false;
  launched.z_m = 0.5;
  EXPECT_EQ(ClassifyStop(launched, tips, "height").kind, model::AnomalyKind::kAirborne);
  StopState exploded;
  exploded.tilted = true;
  exploded.z_m = -1e143;
  const model::Anomaly a = ClassifyStop(exploded, tips, "tilt");
  EXPECT_EQ(a.kind, model::AnomalyKind::kUnstable);
  EXPECT_EQ(std::string(model::AnomalyName(a.kind)), "unstable");
  EXPECT_EQ(a.detail.find("centre of mass"), std::string::npos) << a.detail;
  StopState nan;
  nan.finite = false;
  EXPECT_EQ(ClassifyStop(nan, tips, "NaN").kind, model::AnomalyKind::kUnstable);
}

// the issue's reproduction: tau_max 1e150 N m blows the state up; the run says unstable, and a
// run that stopped says it did not converge
TEST(RigidPose, AnAbsurdTorqueIsUnstableAndAStoppedRunHasNoConvergenceTime) {
  const Outcome o = RunBullet(Load(World(Urdf("pioneer"), 1e150, 0.5, 0.0, 0.5)));
  ASSERT_FALSE(o.ok);
  ASSERT_TRUE(o.summary.rigid && o.summary.rigid->anomaly);
  EXPECT_EQ(o.summary.rigid->anomaly->kind, model::AnomalyKind::kUnstable) << o.message;
  EXPECT_FALSE(o.summary.convergence_time_s.has_value());
  const Outcome dive = RunBullet(Load(World(Urdf("pioneer"), 1.3, -50, 0.5, 1.5)));
  ASSERT_FALSE(dive.ok);
  EXPECT_FALSE(dive.summary.convergence_time_s.has_value());
  EXPECT_FALSE(dive.summary.optimality_ratio.has_value());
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

// --- the energy audit ---

struct EnergyCase {
  const char* what;
  double tau_Nm, v_ref_mps, duration_s;
};
// rolling (under the 1.99 N m slip onset), sliding (torque saturated toward a far reference),
// and the controller reversing the torque every tick while the wheels slip and grip
const EnergyCase kEnergyCases[] = {
    {"rolling", 1.0, 400.0, 0.5}, {"sliding", 4.0, 400.0, 0.3}, {"slip_reversing", 9.0, 0.5, 0.5}};

TEST(RigidEnergy, AuditBalancesTheMotorWorkAndNeverCreatesEnergy) {
  for (const EnergyCase& c : kEnergyCases) {
    SCOPED_TRACE(c.what);
    const Outcome o =
        RunBullet(Load(World(Urdf("pioneer"), c.tau_Nm, c.v_ref_mps, 0.0, c.duration_s)));
    ASSERT_TRUE(o.ok) << o.message;
    ASSERT_TRUE(o.summary.rigid);
    const model::EnergyAudit& e = o.summary.rigid->energy;
    // the motor work from what the loop saw: the torque held over tick k at the mid-tick speed
    // (q_k + q_{k+1}) / 2, one step per tick
    double work = 0.0;
    for (std::size_t k = 0; k + 1 < o.rec.robots.size(); ++k) {
      work += 0.001 * o.rec.tau[k][0].dot(0.5 * (o.rec.robots[k][0].q + o.rec.robots[k + 1][0].q));
    }
    RecordProperty(std::string("created_max_J_") + c.what, std::to_string(e.created_max_J));
    RecordProperty(std::string("dissipated_J_") + c.what, std::to_string(e.dissipated_J));
    RecordProperty(std::string("refined_ticks_") + c.what, std::to_string(e.refined_ticks));
    // (a re-run tick turns the joint in finer steps: the trace no longer gives its work)
    if (e.refined_ticks == 0) {
      EXPECT_NEAR(e.motor_work_J, work, kBalanceRel * std::abs(work));
    }
    EXPECT_NEAR(e.motor_work_J - e.kinetic_change_J - e.potential_change_J - e.dissipated_J, 0.0,
                kBalanceRel * std::abs(work));
    // friction only dissipates: rolling, where it is ~0, to the audit's rounding
    EXPECT_GE(e.dissipated_J, -kRollingDissipationRel * std::abs(work));
    EXPECT_LT(e.created_max_J, kCreatedMax_J);
  }
}

/// Rolling energy against its closed forms: 0.1 % (the chassis's small pitch and the contact's
/// compliance are outside them).
constexpr double kRollingKineticRelTol = 1.0e-3;

/// The 9 N m world of the audit (the slip_reversing case): the paper's law chatters between
/// +-9 N m on wheels that slip and grip.
std::string ChatterWorld(const std::string& extra = "") {
  return World(Urdf("pioneer"), 9.0, 0.5, 0.0, 0.3, extra);
}

// the audit can fail: without the re-run in finer steps the stepped contacts create energy
// (an energy from the full 3-D state shows 3.28 mJ in one tick), and the audit must see it
TEST(RigidEnergy, AuditSeesTheEnergyCreatedWithoutRefinement) {
  const Outcome off = RunBullet(Load(ChatterWorld("bullet: {refine_substeps: 0}\n")));
  ASSERT_TRUE(off.ok) << off.message;
  const model::EnergyAudit& e = off.summary.rigid->energy;
  RecordProperty("created_max_J_refine_off", std::to_string(e.created_max_J));
  RecordProperty("created_ticks_refine_off", std::to_string(e.created_ticks));
  EXPECT_EQ(e.refined_ticks, 0);
  EXPECT_GT(e.created_max_J, 1.0e-3);
  EXPECT_GT(e.created_ticks, 10);
  const Outcome on = RunBullet(Load(ChatterWorld()));
  ASSERT_TRUE(on.ok) << on.message;
  const model::EnergyAudit& r = on.summary.rigid->energy;
  RecordProperty("created_max_J_refine_on", std::to_string(r.created_max_J));
  RecordProperty("refined_ticks_refine_on", std::to_string(r.refined_ticks));
  RecordProperty("dissipated_J_chatter", std::to_string(r.dissipated_J));
  RecordProperty("integrator_J_chatter", std::to_string(r.integrator_J));
  EXPECT_GT(r.refined_ticks, 0);
  EXPECT_LT(r.created_max_J, kCreatedMax_J);
  EXPECT_EQ(r.created_ticks, 0);
}

// rolling from rest at 1 N m: the semi-implicit step's term is 1/2 M_eff dv^2 per tick, with
// M_eff = M + 2 Iw / R^2 (wheels at v / R), computed from the trace's speeds; it is reported
// beside the motor work, not as dissipation
TEST(RigidEnergy, RollingDissipatesNothingAndTheIntegratorTermIsHalfDvMDv) {
  const Outcome o = RunBullet(Load(World(Urdf("pioneer"), 1.0, 400.0, 0.0, 0.5)));
  ASSERT_TRUE(o.ok) << o.message;
  const model::EnergyAudit& e = o.summary.rigid->energy;
  const Whole p = PioneerWhole();
  const double m_eff = p.M + 2.0 * kPioneerIw / (kPioneerR * kPioneerR);
  double half_dv_m_dv = 0.0;
  for (std::size_t k = 0; k + 1 < o.rec.robots.size(); ++k) {
    const double dv = o.rec.robots[k + 1][0].v_mps - o.rec.robots[k][0].v_mps;
    half_dv_m_dv += 0.5 * m_eff * dv * dv;
  }
  RecordProperty("rolling_dissipated_over_work", std::to_string(e.dissipated_J / e.motor_work_J));
  RecordProperty("rolling_integrator_over_work", std::to_string(e.integrator_J / e.motor_work_J));
  EXPECT_LT(std::abs(e.dissipated_J), kRollingDissipationRel * e.motor_work_J);
  EXPECT_NEAR(e.integrator_J / half_dv_m_dv, 1.0, kRollingKineticRelTol);
  EXPECT_EQ(e.refined_ticks, 0);
}

/// Rolling from rest, no slip: kinetic energy 1/2 (M + 2 Iw / R^2) v^2 (wheels spin at v / R).

TEST(RigidEnergy, RollingKineticChangeIsTheClosedForm) {
  const Outcome o = RunBullet(Load(World(Urdf("pioneer"), 1.0, 400.0, 0.0, 0.5)));
  ASSERT_TRUE(o.ok) << o.message;
  const Whole p = PioneerWhole();
  const double v = o.rec.robots.back()[0].v_mps;
  const double expected = 0.5 * (p.M + 2.0 * kPioneerIw / (kPioneerR * kPioneerR)) * v * v;
  EXPECT_NEAR(o.summary.rigid->energy.kinetic_change_J / expected, 1.0, kRollingKineticRelTol);
}

/// Sliding dissipation against friction times slip: the audit also holds the solver's own small
/// loss (0.07 % of the motor work while rolling), well inside the issue's 1 %.
constexpr double kSlidingDissipationRelTol = 0.01;

TEST(RigidEnergy, SlidingDissipationIsFrictionTimesSlip) {
  // 4 N m from rest: the wheels slide at once. Moments about the rear caster's contact, with the
  // wheels' spin: the wheels carry N = (M g (x_c - x_k) - 2 tau) / (-x_k + mu (z_c - R)) together
  const double tau = 4.0, mu = 1.0;
  const Outcome o = RunBullet(Load(World(Urdf("pioneer"), tau, 400.0, 0.0, 0.3)));
  ASSERT_TRUE(o.ok) << o.message;
  const Whole p = PioneerWhole();
  const double N = (p.M * kG * (p.x - kPioneerCasterX) - 2.0 * tau) /
                   (-kPioneerCasterX + mu * (p.z - kPioneerR));
  double integral = 0.0;  // integral of |slipR| + |slipL| dt
  for (std::size_t k = 1; k < o.rec.robots.size(); ++k) {
    integral += 0.001 * o.rec.robots[k][0].slip_mps.cwiseAbs().sum();
  }
  const double expected = mu * 0.5 * N * integral;  // 2 mu (N / 2) integral |slip| per wheel
  RecordProperty("sliding_dissipated_J", std::to_string(o.summary.rigid->energy.dissipated_J));
  RecordProperty("friction_times_slip_J", std::to_string(expected));
  EXPECT_NEAR(o.summary.rigid->energy.dissipated_J / expected, 1.0, kSlidingDissipationRelTol);
}

// --- support at rest ---

/// Settled support against statics: 0.1 % (the solver's contact compliance).
constexpr double kSupportRelTol = 1.0e-3;

/// Share of the weight on the wheels with one caster, from statics: 1 - x_c / x_caster.
double OneCasterWheelShare(const model::World& w) {
  double M = 0, mx = 0;
  for (std::size_t l = 0; l < w.robot.links.size(); ++l) {
    const model::Link& link = w.robot.links[l];
    M += link.mass_kg;
    mx += link.mass_kg * (w.robot.X_BL_zero[l] * link.X_LI.translation()).x();
  }
  // the caster: the link of the caster joint (both shipped robots name it caster_joint)
  const int caster = w.robot.joints[w.robot.FindJoint("caster_joint")].child_link;
  const double x_k = w.robot.X_BL_zero[caster].translation().x();
  return 1.0 - (mx / M) / x_k;
}

TEST(RigidSupport, ShippedRobotsReportTheirWheelShareAndSlipTorque) {
  for (const char* name : {"pioneer", "burger"}) {
    SCOPED_TRACE(name);
    const model::World w = Load(World(Urdf(name), 0.01, 0.0, 0.0, 0.01));
    const Outcome o = RunBullet(w);
    ASSERT_TRUE(o.ok) << o.message;
    ASSERT_EQ(o.summary.rigid->support.size(), 1u);
    const model::Support& s = o.summary.rigid->support[0];
    const double share = OneCasterWheelShare(w);
    RecordProperty(std::string("wheel_load_fraction_") + name,
                   std::to_string(s.wheel_load_fraction));
    RecordProperty(std::string("slip_torque_Nm_") + name, std::to_string(s.slip_torque_Nm));
    EXPECT_NEAR(s.wheel_load_fraction / share, 1.0, kSupportRelTol);
    // mu N r per wheel, mu = ground.friction = 1
    const double slip = 0.5 * share * w.params.m_kg * kG * w.params.r_m;
    EXPECT_NEAR(s.slip_torque_Nm / slip, 1.0, kSupportRelTol);
  }
}

// a heterogeneous team: each robot's support is its own, mu_i N_i r_i with its own mass and
// friction (the share of weight on the wheels does not change with a uniform mass scale), and the
// warning names the robot whose wheels cannot hold tau_max
TEST(RigidSupport, EachRobotOfAHeterogeneousTeamReportsItsOwnSlipTorque) {
  const model::World w = Load(World(Urdf("pioneer"), 0.5, 0.0, 0.0, 0.01,
                                    "  - {x: 0, y: 2, mass_scale: 1.5}\n"
                                    "  - {x: 0, y: 4, friction: 0.05}\n"));
  const Outcome o = RunBullet(w);
  ASSERT_TRUE(o.ok) << o.message;
  ASSERT_EQ(o.summary.rigid->support.size(), 3u);
  const double share = OneCasterWheelShare(w);
  const double mass[3] = {1.0, 1.5, 1.0}, mu[3] = {1.0, 1.0, 0.05};
  for (std::size_t i = 0; i < 3; ++i) {
    const model::Support& s = o.summary.rigid->support[i];
    EXPECT_NEAR(s.wheel_load_fraction / share, 1.0, kSupportRelTol) << "robot " << i;
    const double slip = 0.5 * share * mass[i] * w.params.m_kg * kG * w.params.r_m * mu[i];
    EXPECT_NEAR(s.slip_torque_Nm / slip, 1.0, kSupportRelTol) << "robot " << i;
  }
  const auto warned =
      std::find_if(o.summary.rigid->warnings.begin(), o.summary.rigid->warnings.end(),
                   [](const model::Warning& x) { return x.kind == "slip_at_rest"; });
  ASSERT_NE(warned, o.summary.rigid->warnings.end());
  EXPECT_NE(warned->message.find("robot 2's wheels"), std::string::npos) << warned->message;
}

/// The pioneer with a second, frictionless caster 0.12 m ahead of the axle: statically
/// indeterminate. `base_kg` replaces the base link's 7.6 kg (7.2: a 9 kg robot).
std::string TwoCasterPioneer(double base_kg = 7.6) {
  std::string urdf = testing::ReadFile(Urdf("pioneer"));
  const std::string base = "<mass value=\"7.6\"/>";
  urdf.replace(urdf.find(base), base.size(), "<mass value=\"" + std::to_string(base_kg) + "\"/>");
  const std::string front = R"(  <joint name="front_caster_joint" type="fixed">
    <parent link="base_link"/><child link="front_caster"/>
    <origin xyz="0.120 0 -0.0575" rpy="0 0 0"/>
  </joint>
  <link name="front_caster">
    <inertial><mass value="0.4"/><inertia ixx="0.000256" ixy="0" ixz="0" iyy="0.000256" iyz="0" izz="0.000256"/></inertial>
    <collision><geometry><sphere radius="0.040"/></geometry></collision>
    <contact><lateral_friction value="0.0"/><rolling_friction value="0.0"/><spinning_friction value="0.0"/></contact>
  </link>
</robot>)";
  urdf.replace(urdf.rfind("</robot>"), 8, front);
  return urdf;
}

TEST(RigidSupport, RobotWithTwoCastersReportsItsLowerShareAndWarns) {
  // statically indeterminate: the wheels carry less
  testing::TempDir dir;
  const std::string path = dir.Write("two_casters.urdf", TwoCasterPioneer());
  const model::World one = Load(World(Urdf("pioneer"), 3.0, 0.0, 0.0, 0.01));
  const model::World two = Load(World(path, 3.0, 0.0, 0.0, 0.01));
  const Outcome a = RunBullet(one), b = RunBullet(two);
  ASSERT_TRUE(a.ok && b.ok) << a.message << b.message;
  const double share_one = a.summary.rigid->support[0].wheel_load_fraction;
  const double share_two = b.summary.rigid->support[0].wheel_load_fraction;
  RecordProperty("wheel_load_fraction_two_casters", std::to_string(share_two));
  EXPECT_LT(share_two, share_one - 0.05);
  EXPECT_GT(share_two, 0.0);
  // 3 N m is below the one-caster slip torque (3.39 N m) and above the two-caster one
  EXPECT_FALSE(HasWarning(a.summary, "slip at rest"));
  EXPECT_TRUE(HasWarning(b.summary, "slip at rest"));
}

// --- contacts between robots ---

/// Two robots 1 m apart facing each other at 0.5 m/s, both pinned to v = 0.5: they meet and push.
std::string HeadOn(const std::string& urdf, double tau_max) {
  return "name: headon\nrobot: " + urdf + "\nengine: bullet\ntau_max: " + std::to_string(tau_max) +
         "\nduration: 2.0\ndt: 0.001\nreference: {v: 0.5, omega: 0}\ncontroller: {law: timeopt}\n"
         "graph: {topology: complete, pinned: [0, 1]}\nrobots:\n"
         "  - {x: 0, y: 0, yaw: 0, v: 0.5}\n  - {x: 1, y: 0, yaw: 3.141592653589793, v: 0.5}\n";
}

/// Rest distance: twice the front half-length of the collision box, less the contact's
/// penetration (the solver's ERP keeps it well under 1 mm).
constexpr double kStopGapTol_m = 1.0e-3;
/// The issue's stall: the midpoint moves less than 1 cm over the second after contact.
constexpr double kMidpointDrift_m = 0.01;

TEST(RigidContacts, HeadOnPushesAreReportedAndStallWhereSymmetrySays) {
  // front of the collision box: pioneer x = -0.040 + 0.21, burger -0.032 + 0.069
  const struct {
    const char* name;
    double tau_max_Nm, front_m;
  } kCases[] = {{"pioneer", 1.0, 0.170}, {"burger", 0.05, 0.037}};
  for (const auto& c : kCases) {
    SCOPED_TRACE(c.name);
    const Outcome o = RunBullet(Load(HeadOn(Urdf(c.name), c.tau_max_Nm)));
    ASSERT_TRUE(o.ok) << o.message;
    const model::RobotContacts& rc = o.summary.rigid->contacts;
    ASSERT_TRUE(rc.first_t_s);
    EXPECT_GE(rc.count, 1);
    ASSERT_EQ(rc.pairs.size(), 1u);
    EXPECT_EQ(rc.pairs[0], std::make_pair(0, 1));
    EXPECT_GT(rc.max_force_N, 0.0);
    EXPECT_TRUE(HasWarning(o.summary, "touched"));
    // the second after the first touch: gap and midpoint
    const double t0 = *rc.first_t_s;
    double drift = 0.0, gap = 0.0;
    for (std::size_t k = 0; k < o.rec.t.size(); ++k) {
      if (o.rec.t[k] < t0 || o.rec.t[k] > t0 + 1.0) continue;
      const double mid = 0.5 * (o.rec.robots[k][0].x_m + o.rec.robots[k][1].x_m);
      drift = std::max(drift, std::abs(mid - 0.5));
      gap = o.rec.robots[k][1].x_m - o.rec.robots[k][0].x_m;
    }
    RecordProperty(std::string("midpoint_drift_m_") + c.name, std::to_string(drift));
    RecordProperty(std::string("final_gap_m_") + c.name, std::to_string(gap));
    RecordProperty(std::string("max_force_N_") + c.name, std::to_string(rc.max_force_N));
    EXPECT_LT(drift, kMidpointDrift_m);
    EXPECT_NEAR(gap, 2.0 * c.front_m, kStopGapTol_m);
    // both robots still stand on their wheels: no lift at the bumpers
    EXPECT_LT(std::abs(o.rec.robots.back()[0].pitch_rad) * kDeg, 1.0);
    EXPECT_LT(std::abs(o.rec.robots.back()[1].pitch_rad) * kDeg, 1.0);
  }
}

/// The midpoint of the two-caster push after contact: 1 mm (the issue's).
constexpr double kTwoCasterDrift_m = 1.0e-3;

// two mirror-image 9 kg robots on two casters each push head-on: the solver's pick among the
// equally valid splits of their weight must not decide who wins (without the touching islands'
// compliance robot 0 routed robot 1 at 0.49 m/s, whichever side it started on)
TEST(RigidContacts, TwoCasterHeadOnPushStaysMirrorSymmetric) {
  testing::TempDir dir;
  const std::string urdf = dir.Write("two_casters.urdf", TwoCasterPioneer(7.2));
  for (const bool swapped : {false, true}) {
    SCOPED_TRACE(swapped ? "robot 0 on the right" : "robot 0 on the left");
    std::string text = HeadOn(urdf, 1.0);
    if (swapped) {
      const std::string a = "  - {x: 0, y: 0, yaw: 0, v: 0.5}\n";
      const std::size_t at = text.find(a);
      text.erase(at, a.size());
      text += a;
    }
    const Outcome o = RunBullet(Load(text));
    ASSERT_TRUE(o.ok) << o.message;
    const model::RobotContacts& rc = o.summary.rigid->contacts;
    ASSERT_TRUE(rc.first_t_s);
    double drift = 0.0;
    for (std::size_t k = 0; k < o.rec.t.size(); ++k) {
      if (o.rec.t[k] < *rc.first_t_s || o.rec.t[k] > *rc.first_t_s + 1.0) continue;
      const double mid = 0.5 * (o.rec.robots[k][0].x_m + o.rec.robots[k][1].x_m);
      drift = std::max(drift, std::abs(mid - 0.5));
    }
    RecordProperty(std::string("two_caster_midpoint_drift_m") + (swapped ? "_swapped" : ""),
                   std::to_string(drift));
    EXPECT_LT(drift, kTwoCasterDrift_m);
    EXPECT_EQ(rc.count, 1);
  }
}

/// The head-on impact's impulse against the perfectly inelastic closed form: the wheels' ground
/// friction over the impact tick (mu N dt, 0.07 N s per robot) and the motors' 1 N m add to it.
constexpr double kImpactImpulseRelTol = 0.03;

// two 9 kg pioneers closing at 1 m/s (bumpers frictionless, restitution 0): the bumpers stop
// them with the impulse m1 m2 / (m1 + m2) * 1 m/s = 4.5 N s, delivered within the impact tick;
// summary.json reports it and the force averaged over that tick, 4.5 N s / dt
TEST(RigidContacts, HeadOnImpactReportsTheInelasticImpulseAndTheTickAveragedForce) {
  const Outcome o = RunBullet(Load(HeadOn(Urdf("pioneer"), 1.0)));
  ASSERT_TRUE(o.ok) << o.message;
  const model::RobotContacts& rc = o.summary.rigid->contacts;
  const Whole p = PioneerWhole();
  const double impulse = p.M * p.M / (2.0 * p.M) * 1.0;
  EXPECT_NEAR(impulse, 4.5, 1e-12);
  RecordProperty("max_impulse_Ns", std::to_string(rc.max_impulse_Ns));
  RecordProperty("max_force_N", std::to_string(rc.max_force_N));
  EXPECT_NEAR(rc.max_impulse_Ns / impulse, 1.0, kImpactImpulseRelTol);
  EXPECT_NEAR(rc.max_force_N, rc.max_impulse_Ns / 0.001, 1e-9 * rc.max_force_N);
}

}  // namespace
}  // namespace tocsim::engine
