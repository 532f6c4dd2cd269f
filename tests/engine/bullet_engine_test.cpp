// The Bullet engine against closed forms: straight-line and spin-in-place accelerations
// with wheel inertia, rest, rolling, loading of the shipped robots, anomalies and determinism.
#include "engine/bullet/bullet_engine.h"

#include <cmath>
#include <numbers>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "engine_trace.h"
#include "io/world_reader.h"
#include "test_util.h"

namespace tocsim::engine {
namespace {

/// Straight-line acceleration: the contact solver converges to the rolling constraint to ~1e-6
/// relative; 1 % is the issue's bound and leaves room for the pitch the drive torque induces.
constexpr double kForwardAccelRelTol = 0.01;
/// Yaw acceleration in place: the issue's 2 %.
constexpr double kYawAccelRelTol = 0.02;
/// A robot at rest with no torque must not creep: under 1 mm over 10 s.
constexpr double kRestDriftMax_m = 1.0e-3;
/// Heading change under equal torques: the left-right symmetric contact gives round-off only.
constexpr double kHeadingDriftMax_rad = 1.0e-6;
/// Centre displacement while spinning in place for 50 ms: the rigid body's centre of mass sits
/// behind the axle (burger: 3 cm), so m d omega^2 pushes the centre a few micrometres, a term the
/// closed form omits; 0.1 mm is well above that and far below any real drift.
constexpr double kSpinCentreMax_m = 1.0e-4;
/// With zero rolling friction a rolling robot keeps its speed up to the solver's contact
/// compliance: 0.1 % over 2 s.
constexpr double kRollingSpeedRelTol = 1.0e-3;

/// A world text with one robot of `urdf` (path relative to worlds/) at rest.
std::string OneRobotWorld(const std::string& urdf, double v = 0.0, double omega = 0.0,
                          const std::string& extra = "") {
  return "name: test\nrobot: " + urdf +
         "\ntau_max: 0.05\nduration: 1.0\ndt: 0.001\nreference: {v: 0.2, omega: 0.0}\n"
         "controller: {law: timeopt}\ngraph: {topology: complete, pinned: [0]}\nrobots:\n"
         "  - {x: 0.0, y: 0.0, yaw: 0.3, v: " +
         std::to_string(v) + ", omega: " + std::to_string(omega) + "}\n" + extra;
}

model::World Load(const std::string& text) {
  auto w = io::LoadWorldFromText(text, (testing::SourceDir() / "worlds" / "test.yaml").string());
  if (!w) ADD_FAILURE() << w.error().ToString();
  return *w;
}

std::unique_ptr<Engine> Make(const model::World& w) {
  auto e = MakeBulletEngine(w);
  if (!e) ADD_FAILURE() << e.error().ToString();
  return std::move(*e);
}

/// Holds the torques [tauR, tauL] on every robot for `ticks` ticks of dt and returns robot 0.
model::RobotSample Drive(Engine& e, double tau_r, double tau_l, int ticks, double dt) {
  std::vector<Eigen::Vector2d> tau(e.size(), Eigen::Vector2d(tau_r, tau_l));
  for (int k = 0; k < ticks; ++k) {
    const core::Status s = e.Step(tau, dt);
    if (!s) {
      ADD_FAILURE() << s.error().ToString();
      break;
    }
  }
  std::vector<model::RobotSample> out(e.size());
  e.Sample(out);
  return out[0];
}

struct Case {
  const char* urdf;
  double tau_Nm;  // well below the traction limit of the robot under load transfer
};
const Case kRobots[] = {{"../models/burger/burger.urdf", 0.01},
                        {"../models/pioneer/pioneer.urdf", 0.3}};

TEST(BulletEngine, EqualTorquesAccelerateAsTheClosedFormWithWheelInertia) {
  for (const Case& c : kRobots) {
    SCOPED_TRACE(c.urdf);
    const model::World w = Load(OneRobotWorld(c.urdf));
    const model::DiffDriveParams& p = w.params;
    auto e = Make(w);
    const double T = 0.2;
    const model::RobotSample s = Drive(*e, c.tau_Nm, c.tau_Nm, 200, 0.001);
    // v' = 2 tau / (m r + 2 Iw / r)
    const double expected = 2.0 * c.tau_Nm / (p.m_kg * p.r_m + 2.0 * p.Iw_kgm2 / p.r_m);
    const double measured = s.v_mps / T;
    RecordProperty(std::string("forward_accel_rel_error_") + w.robot.name,
                   std::to_string((measured / expected - 1.0) * 1e6) + " ppm");
    EXPECT_NEAR(measured / expected, 1.0, kForwardAccelRelTol) << measured << " vs " << expected;
    EXPECT_NEAR(s.yaw_rad, 0.3, kHeadingDriftMax_rad);
    // rolling without slip: the wheels turn at v / r, and the robot went along its heading
    EXPECT_NEAR(s.q[0] * p.r_m, s.v_mps, 1e-4 * s.v_mps);
    EXPECT_NEAR(std::atan2(s.y_m, s.x_m), 0.3, 1e-5);
  }
}

// a heterogeneous team (README, "Heterogeneous teams"): each robot rests on its own wheels and
// accelerates as the closed form of its own mass and wheels says
TEST(BulletEngine, EachRobotOfAHeterogeneousTeamAcceleratesAsItsOwnClosedForm) {
  for (const Case& c : kRobots) {
    SCOPED_TRACE(c.urdf);
    const model::World w =
        Load("name: test\nrobot: " + std::string(c.urdf) +
             "\ntau_max: 0.5\nduration: 1.0\ndt: 0.001\nreference: {v: 0.2, omega: 0.0}\n"
             "graph: {topology: complete, pinned: [0]}\nrobots:\n"
             "  - {x: 0.0, y: 0.0}\n"
             "  - {x: 0.0, y: 2.0, mass_scale: 1.6}\n"
             "  - {x: 0.0, y: 4.0, wheel_radius_scale: 1.2, mass_scale: 0.7}\n");
    ASSERT_TRUE(w.heterogeneous());
    auto e = Make(w);
    std::vector<model::RobotSample> at_rest(3);
    e->Sample(at_rest);
    std::vector<Eigen::Vector2d> tau(3, Eigen::Vector2d::Constant(c.tau_Nm));
    for (int k = 0; k < 200; ++k) ASSERT_TRUE(e->Step(tau, 0.001));
    std::vector<model::RobotSample> out(3);
    e->Sample(out);
    for (int i = 0; i < 3; ++i) {
      const model::DiffDriveParams& p = w.ParamsOf(i);
      const model::RobotSample& s = out[static_cast<std::size_t>(i)];
      EXPECT_NEAR(at_rest[static_cast<std::size_t>(i)].z_m, w.robot.BaseRestHeight(p.r_m), 1e-4)
          << "robot " << i;
      const double expected = 2.0 * c.tau_Nm / (p.m_kg * p.r_m + 2.0 * p.Iw_kgm2 / p.r_m);
      EXPECT_NEAR(s.v_mps / 0.2 / expected, 1.0, kForwardAccelRelTol) << "robot " << i;
      EXPECT_NEAR(s.q[0] * p.r_m, s.v_mps, 1e-4 * s.v_mps) << "robot " << i;
    }
    // the heavier robot is slower by its mass, the one on wider wheels by its own closed form
    EXPECT_LT(out[1].v_mps, out[0].v_mps);
  }
}

// a robot on wider (narrower) wheels than the URDF's starts tipped onto (off) its casters, at
// rest: with no torque it stays where it is, its wheels still and its pitch what it started with
// (level, the casters would float or sink, and the settle and the run would start from a fall)
TEST(BulletEngine, ARobotOnWiderOrNarrowerWheelsStartsAtRestOnItsCasters) {
  for (const Case& c : kRobots) {
    for (const double scale : {0.9, 1.1}) {  // pioneer on 1.2 rests past the 5 deg tilt warning
      SCOPED_TRACE(std::string(c.urdf) + " wheels x" + std::to_string(scale));
      const model::World w =
          Load("name: test\nrobot: " + std::string(c.urdf) +
               "\ntau_max: 0.01\nduration: 1.0\ndt: 0.001\nreference: {v: 0.0, omega: 0.0}\n"
               "graph: {topology: complete, pinned: [0]}\nrobots:\n"
               "  - {x: 0.0, y: 0.0, wheel_radius_scale: " +
               std::to_string(scale) + "}\n");
      auto e = Make(w);
      std::vector<model::RobotSample> start(1);
      e->Sample(start);
      EXPECT_GT(std::abs(start[0].pitch_rad), 1e-3);  // tipped, not level
      const model::RobotSample s = Drive(*e, 0.0, 0.0, 300, 0.001);
      EXPECT_LT(s.q.cwiseAbs().maxCoeff(), 1e-4);
      EXPECT_NEAR(s.pitch_rad, start[0].pitch_rad, 1e-4);
      EXPECT_NEAR(s.z_m, start[0].z_m, 1e-5);
      EXPECT_LT(std::hypot(s.x_m, s.y_m), 1e-5);
      const model::RigidReport* r = e->rigid_report();
      ASSERT_NE(r, nullptr);
      // the casters carry some of the weight, the wheels the rest
      EXPECT_GT(r->support[0].wheel_load_fraction, 0.3);
      EXPECT_LT(r->support[0].wheel_load_fraction, 0.95);
      EXPECT_TRUE(r->warnings.empty()) << r->warnings.front().message;
    }
  }
}

TEST(BulletEngine, OppositeTorquesSpinInPlaceAsTheClosedForm) {
  for (const Case& c : kRobots) {
    SCOPED_TRACE(c.urdf);
    const model::World w = Load(OneRobotWorld(c.urdf));
    const model::DiffDriveParams& p = w.params;
    auto e = Make(w);
    const double T = 0.05;
    const model::RobotSample s = Drive(*e, c.tau_Nm, -c.tau_Nm, 50, 0.001);
    // omega' = 2 b tau / (r (J + 2 Iw b^2 / r^2))
    const double b = p.b_m, r = p.r_m;
    const double expected =
        2.0 * b * c.tau_Nm / (r * (p.J_kgm2 + 2.0 * p.Iw_kgm2 * b * b / (r * r)));
    const double measured = s.omega_radps / T;
    RecordProperty(std::string("yaw_accel_rel_error_") + w.robot.name,
                   std::to_string((measured / expected - 1.0) * 1e6) + " ppm");
    EXPECT_NEAR(measured / expected, 1.0, kYawAccelRelTol) << measured << " vs " << expected;
    EXPECT_LT(std::hypot(s.x_m, s.y_m), kSpinCentreMax_m);
  }
}

TEST(BulletEngine, RestingRobotDoesNotDrift) {
  const model::World w = Load(OneRobotWorld("../models/burger/burger.urdf"));
  auto e = Make(w);
  const model::RobotSample s = Drive(*e, 0.0, 0.0, 10000, 0.001);  // 10 s
  EXPECT_LT(std::hypot(s.x_m, s.y_m), kRestDriftMax_m);
  EXPECT_NEAR(s.yaw_rad, 0.3, 1e-4);
}

TEST(BulletEngine, RollingRobotKeepsItsSpeedWithoutTorque) {
  for (const Case& c : kRobots) {
    SCOPED_TRACE(c.urdf);
    const model::World w = Load(OneRobotWorld(c.urdf, 0.3, 0.0));
    auto e = Make(w);
    std::vector<model::RobotSample> s0(1);
    e->Sample(s0);
    // the robot starts at its initial velocity with its wheels matching: no slip at t = 0
    EXPECT_NEAR(s0[0].v_mps, 0.3, 1e-12);
    EXPECT_NEAR(s0[0].slip_mps[0], 0.0, 1e-12);
    EXPECT_NEAR(s0[0].slip_mps[1], 0.0, 1e-12);
    const model::RobotSample s = Drive(*e, 0.0, 0.0, 2000, 0.001);
    EXPECT_NEAR(s.v_mps / 0.3, 1.0, kRollingSpeedRelTol);
    EXPECT_NEAR(std::hypot(s.x_m, s.y_m), 0.6, 0.6 * kRollingSpeedRelTol);
    EXPECT_LT(s.slip_mps.cwiseAbs().maxCoeff(), 1e-4);
  }
}

TEST(BulletEngine, TurningRobotStartsWithoutSlip) {
  const model::World w = Load(OneRobotWorld("../models/pioneer/pioneer.urdf", 0.2, 0.8));
  auto e = Make(w);
  std::vector<model::RobotSample> s(1);
  e->Sample(s);
  EXPECT_NEAR(s[0].omega_radps, 0.8, 1e-12);
  EXPECT_NEAR(s[0].q[0], w.params.WheelSpeeds(0.2, 0.8)[0], 1e-12);
  EXPECT_NEAR(s[0].q[1], w.params.WheelSpeeds(0.2, 0.8)[1], 1e-12);
  const model::RobotSample s1 = Drive(*e, 0.0, 0.0, 100, 0.001);
  EXPECT_LT(s1.slip_mps.cwiseAbs().maxCoeff(), 1e-3);
  EXPECT_NEAR(s1.omega_radps, 0.8, 0.05);
}

TEST(BulletEngine, HugeTorqueTipsTheRobotOverAndNamesIt) {
  const model::World w = Load(OneRobotWorld("../models/burger/burger.urdf"));
  auto e = Make(w);
  std::vector<Eigen::Vector2d> tau(1, Eigen::Vector2d(5.0, 5.0));
  core::Status s = core::Ok{};
  for (int k = 0; k < 2000 && s; ++k) s = e->Step(tau, 0.001);
  ASSERT_FALSE(s);
  EXPECT_EQ(s.error().kind, core::ErrorKind::kInternal);
  const std::string msg = s.error().message;
  EXPECT_NE(msg.find("robot 0"), std::string::npos) << msg;
  EXPECT_NE(msg.find("base_link"), std::string::npos) << msg;
  EXPECT_NE(msg.find("tau_max"), std::string::npos) << msg;
}

TEST(BulletEngine, LoadsRotatedWheelFramesCasterAndOffsetInertia) {
  // burger: wheel frames rotated -90 deg about x, a fixed caster link; pioneer: the base inertia
  // origin away from the link frame, the right wheel axis mirrored
  for (const Case& c : kRobots) {
    SCOPED_TRACE(c.urdf);
    const model::World w = Load(OneRobotWorld(c.urdf));
    auto e = Make(w);
    ASSERT_EQ(e->size(), 1);
    EXPECT_TRUE(e->reports_slip());
    // it rests level at its pose after a second on the ground
    const model::RobotSample s = Drive(*e, 0.0, 0.0, 1000, 0.001);
    EXPECT_NEAR(s.yaw_rad, 0.3, 1e-4);
    EXPECT_LT(std::abs(s.v_mps), 1e-5);
  }
  EXPECT_EQ(Load(OneRobotWorld("../models/pioneer/pioneer.urdf")).robot.right_sign, -1.0);
}

// --- URDF errors reach the user with the file and line, through the world loader ---

std::string BadUrdfWorld(const testing::TempDir& dir, const std::string& urdf) {
  dir.Write("robot.urdf", urdf);
  return dir.Write("world.yaml", OneRobotWorld("robot.urdf"));
}

const char* kUrdfHead = R"(<?xml version="1.0"?>
<robot name="bad">
  <link name="base_link">
    <inertial><mass value="2"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial>
  </link>
)";

std::string Wheel(const std::string& side, const std::string& geometry, const std::string& mass) {
  const std::string y = side == "left" ? "0.1" : "-0.1";
  return "  <joint name=\"" + side +
         "_wheel_joint\" type=\"continuous\">\n    <parent link=\"base_link\"/><child link=\"" +
         side + "_wheel\"/>\n    <origin xyz=\"0 " + y +
         " 0\" rpy=\"-1.5707963267948966 0 0\"/><axis xyz=\"0 0 1\"/>\n  </joint>\n" +
         "  <link name=\"" + side + "_wheel\">\n    <inertial><mass value=\"" + mass +
         "\"/><inertia ixx=\"1e-4\" ixy=\"0\" ixz=\"0\" iyy=\"1e-4\" iyz=\"0\" "
         "izz=\"1e-4\"/></inertial>\n" +
         "    <collision><geometry>" + geometry + "</geometry></collision>\n  </link>\n";
}
const char* kCylinder = "<cylinder radius=\"0.05\" length=\"0.02\"/>";

TEST(BulletEngineLoading, MissingWheelJointNamesTheFile) {
  testing::TempDir dir;
  const std::string path =
      BadUrdfWorld(dir, std::string(kUrdfHead) + Wheel("left", kCylinder, "0.1") + "</robot>\n");
  auto w = io::LoadWorld(path);
  ASSERT_FALSE(w);
  EXPECT_EQ(w.error().exit_code(), 2);
  EXPECT_NE(w.error().ToString().find("robot.urdf"), std::string::npos) << w.error().ToString();
  EXPECT_NE(w.error().ToString().find("right"), std::string::npos) << w.error().ToString();
}

TEST(BulletEngineLoading, MeshNamesTheLinkAndLine) {
  testing::TempDir dir;
  const std::string path =
      BadUrdfWorld(dir, std::string(kUrdfHead) + Wheel("left", kCylinder, "0.1") +
                            Wheel("right", "<mesh filename=\"wheel.stl\"/>", "0.1") + "</robot>\n");
  auto w = io::LoadWorld(path);
  ASSERT_FALSE(w);
  const std::string msg = w.error().ToString();
  EXPECT_EQ(w.error().exit_code(), 2);
  EXPECT_NE(msg.find("robot.urdf:"), std::string::npos) << msg;
  EXPECT_GT(w.error().line, 0) << msg;
  EXPECT_NE(msg.find("mesh"), std::string::npos) << msg;
}

TEST(BulletEngineLoading, ZeroOrNegativeMassNamesTheLine) {
  for (const char* mass : {"0", "-1"}) {
    testing::TempDir dir;
    const std::string path =
        BadUrdfWorld(dir, std::string(kUrdfHead) + Wheel("left", kCylinder, "0.1") +
                              Wheel("right", kCylinder, mass) + "</robot>\n");
    auto w = io::LoadWorld(path);
    ASSERT_FALSE(w) << mass;
    const std::string msg = w.error().ToString();
    EXPECT_NE(msg.find("robot.urdf:"), std::string::npos) << msg;
    // the right wheel's <link> (line 18) or its <inertial> (line 19)
    EXPECT_GE(w.error().line, 18) << msg;
    EXPECT_LE(w.error().line, 19) << msg;
    EXPECT_NE(msg.find("mass"), std::string::npos) << msg;
  }
}

// --- determinism: the same world gives the same trace bytes ---

TEST(BulletEngine, SameWorldGivesTheSameTraceBytes) {
  auto w = io::LoadWorld((testing::SourceDir() / "worlds" / "six_robots.yaml").string());
  ASSERT_TRUE(w) << w.error().ToString();
  w->spec.duration_s = 0.3;
  testing::TempDir dir;
  const std::string a = BulletTrace(*w, dir, "a.csv");
  const std::string b = BulletTrace(*w, dir, "b.csv");
  EXPECT_GT(a.size(), 1000u);
  EXPECT_TRUE(a == b);
}

}  // namespace
}  // namespace tocsim::engine
