// The support statics (model/tip_onsets.h) against hand statics written from the URDF's numbers:
// moments about the centre of mass, not the closed form's moments about the wheels' contact.
#include "model/tip_onsets.h"

#include <string>

#include <gtest/gtest.h>

#include "io/urdf_reader.h"

namespace tocsim::model {
namespace {

constexpr double kG = 9.81;
// hand numbers are short sums of the URDF's decimals: round-off only
constexpr double kTol = 1e-12;

RobotDescription Shipped(const char* name) {
  const std::string path =
      std::string(TOCSIM_SOURCE_DIR) + "/models/" + name + "/" + name + ".urdf";
  auto robot = io::ReadUrdfFile(path, path);
  EXPECT_TRUE(robot.ok()) << robot.error().ToString();
  return robot.ok() ? *robot : RobotDescription{};
}

// Rolling at acceleration a (> 0 forward), a robot of mass M with its centre of mass at (x_c, z_c)
// from the wheels' contact and one caster at x_k: forces F (traction) and N_w at the contact, N_k
// at the caster; moments about the centre of mass balance the wheels' spin-up 2 Iw a / R:
//   -z_c F + x_c N_w - (x_k - x_c) N_k = 2 Iw a / R,  F = M a,  N_w + N_k = M g.
// The caster's load, solved from these:
double CasterLoad(double a, double M, double x_c, double z_c, double x_k, double R, double Iw) {
  // substitute N_w = M g - N_k: -z_c M a + x_c M g - x_k N_k = 2 Iw a / R
  return (x_c * M * kG - z_c * M * a - 2.0 * Iw * a / R) / x_k;
}

// the braking torque per wheel at which the caster's load reaches zero, by bisection on the
// caster load (no closed form); a wheel's torque at acceleration a is a (M R / 2 + Iw / R)
double BrakingOnset(double M, double x_c, double z_c, double x_k, double R, double Iw) {
  double lo = -100.0, hi = 0.0;  // m/s^2: the load is positive at rest, negative far below
  for (int k = 0; k < 200; ++k) {
    const double mid = 0.5 * (lo + hi);
    (CasterLoad(mid, M, x_c, z_c, x_k, R, Iw) > 0.0 ? hi : lo) = mid;
  }
  return -hi * (M * R / 2.0 + Iw / R);
}

TEST(TipOnsets, PioneerMatchesHandStaticsAndTheReadme) {
  const RobotDescription robot = Shipped("pioneer");
  auto params = DeriveParams(robot);
  ASSERT_TRUE(params.ok());
  // models/pioneer/pioneer.urdf: base 7.6 kg at (-0.040, 0.070), wheels 0.5 kg on the axle,
  // caster 0.4 kg at (-0.200, -0.0575) with radius 0.040; axle 0.0975 m above the ground
  const double M = 7.6 + 0.5 + 0.5 + 0.4, R = 0.0975, Iw = 0.00237656;
  const double x_c = (7.6 * -0.040 + 0.4 * -0.200) / M;
  const double z_c = (7.6 * 0.070 + 0.4 * -0.0575) / M + R;
  const double x_k = -0.200;
  const GroundSupports s = FindGroundSupports(robot, params->r_m);
  ASSERT_TRUE(s.rear_x_m.has_value());
  EXPECT_NEAR(*s.rear_x_m, x_k, kTol);
  EXPECT_FALSE(s.front_x_m.has_value());
  const TipTorques t = TipOnsets(robot, *params);
  ASSERT_TRUE(t.nose_dive_Nm && t.wheelie_Nm);
  // the caster at rest carries a share of the weight (the statics make sense), and unloads under
  // braking at the onset
  EXPECT_GT(CasterLoad(0.0, M, x_c, z_c, x_k, R, Iw), 0.0);
  EXPECT_NEAR(*t.nose_dive_Nm, BrakingOnset(M, x_c, z_c, x_k, R, Iw), 1e-9);
  // the wheels lift about the caster when the motors' reaction beats the weight's moment about it
  EXPECT_NEAR(*t.wheelie_Nm, 0.5 * M * kG * (x_c - x_k), kTol);
  // the numbers the README and the stop messages quote
  EXPECT_NEAR(*t.nose_dive_Nm, 1.2155, 5e-5);
  EXPECT_NEAR(*t.wheelie_Nm, 6.945, 5e-4);
}

TEST(TipOnsets, BurgerMatchesHandStatics) {
  const RobotDescription robot = Shipped("burger");
  auto params = DeriveParams(robot);
  ASSERT_TRUE(params.ok());
  // models/burger/burger.urdf: base 0.825 kg at (-0.032, 0.062), wheels 0.0285 kg, caster
  // 0.005 kg at (-0.081, -0.024) with radius 0.009; wheel radius 0.033
  const double M = 0.825 + 2 * 0.0285 + 0.005, R = 0.033;
  const double x_c = (0.825 * -0.032 + 0.005 * -0.081) / M;
  const double z_c = (0.825 * 0.062 + 0.005 * -0.024) / M + R;
  const double x_k = -0.081;
  const GroundSupports s = FindGroundSupports(robot, params->r_m);
  ASSERT_TRUE(s.rear_x_m.has_value());
  EXPECT_NEAR(*s.rear_x_m, x_k, kTol);
  EXPECT_FALSE(s.front_x_m.has_value());
  const TipTorques t = TipOnsets(robot, *params);
  ASSERT_TRUE(t.nose_dive_Nm && t.wheelie_Nm);
  EXPECT_NEAR(*t.nose_dive_Nm, BrakingOnset(M, x_c, z_c, x_k, R, params->Iw_kgm2), 1e-9);
  EXPECT_NEAR(*t.wheelie_Nm, 0.5 * M * kG * (x_c - x_k), kTol);
}

// a pioneer-like body on a rear caster, with `extra` links (a front caster, a skid, a caster that
// does not reach the ground) fixed to the base
std::string WithLinks(const std::string& extra) {
  return R"(<?xml version="1.0"?>
<robot name="hand">
  <link name="base_link">
    <inertial><origin xyz="-0.04 0 0.07"/><mass value="7.6"/>
      <inertia ixx="0.06" ixy="0" ixz="0" iyy="0.13" iyz="0" izz="0.15"/></inertial>
    <collision><origin xyz="-0.04 0 0.085"/><geometry><box size="0.42 0.26 0.18"/></geometry></collision>
  </link>
  <joint name="left_wheel_joint" type="continuous">
    <parent link="base_link"/><child link="left_wheel"/>
    <origin xyz="0 0.165 0" rpy="-1.5707963267948966 0 0"/><axis xyz="0 0 1"/>
  </joint>
  <link name="left_wheel">
    <inertial><mass value="0.5"/>
      <inertia ixx="0.0013" ixy="0" ixz="0" iyy="0.0013" iyz="0" izz="0.0024"/></inertial>
    <collision><geometry><cylinder radius="0.0975" length="0.047"/></geometry></collision>
  </link>
  <joint name="right_wheel_joint" type="continuous">
    <parent link="base_link"/><child link="right_wheel"/>
    <origin xyz="0 -0.165 0" rpy="-1.5707963267948966 0 0"/><axis xyz="0 0 1"/>
  </joint>
  <link name="right_wheel">
    <inertial><mass value="0.5"/>
      <inertia ixx="0.0013" ixy="0" ixz="0" iyy="0.0013" iyz="0" izz="0.0024"/></inertial>
    <collision><geometry><cylinder radius="0.0975" length="0.047"/></geometry></collision>
  </link>
)" + extra +
         "</robot>\n";
}

std::string FixedLink(const std::string& name, const std::string& xyz, const std::string& rpy,
                      const std::string& geometry) {
  return "<joint name=\"" + name +
         "_joint\" type=\"fixed\"><parent link=\"base_link\"/><child link=\"" + name +
         "\"/><origin xyz=\"" + xyz + "\" rpy=\"" + rpy + "\"/></joint>\n<link name=\"" + name +
         "\"><inertial><mass value=\"0.2\"/><inertia ixx=\"1e-4\" ixy=\"0\" ixz=\"0\" iyy=\"1e-4\" "
         "iyz=\"0\" izz=\"1e-4\"/></inertial><collision><geometry>" +
         geometry + "</geometry></collision></link>\n";
}

GroundSupports SupportsOf(const std::string& extra) {
  auto robot = io::ParseUrdf(WithLinks(extra), "hand.urdf");
  EXPECT_TRUE(robot.ok()) << robot.error().ToString();
  if (!robot.ok()) return {};
  return FindGroundSupports(*robot, 0.0975);
}

TEST(TipOnsets, SupportsAreTheShapesThatReachTheGround) {
  const std::string rear =
      FixedLink("rear", "-0.2 0 -0.0575", "0 0 0", "<sphere radius=\"0.04\"/>");
  // no caster: the wheels alone (the base box stops 5 mm above the axle, 92.5 mm above ground)
  GroundSupports s = SupportsOf("");
  EXPECT_FALSE(s.rear_x_m || s.front_x_m);
  // a front sphere as well
  s = SupportsOf(rear + FixedLink("front", "0.15 0 -0.0675", "0 0 0", "<sphere radius=\"0.03\"/>"));
  EXPECT_NEAR(s.rear_x_m.value_or(0.0), -0.2, kTol);
  EXPECT_NEAR(s.front_x_m.value_or(0.0), 0.15, kTol);
  // a front sphere 5 mm short of the ground does not carry anything
  s = SupportsOf(rear + FixedLink("front", "0.15 0 -0.0625", "0 0 0", "<sphere radius=\"0.03\"/>"));
  EXPECT_FALSE(s.front_x_m.has_value());
  // a skid box 0.04 long centred at x = 0.12 touches along its bottom face: its front edge counts
  s = SupportsOf(rear +
                 FixedLink("skid", "0.12 0 -0.0875", "0 0 0", "<box size=\"0.04 0.02 0.02\"/>"));
  EXPECT_NEAR(s.front_x_m.value_or(0.0), 0.14, kTol);
  // a roller: a cylinder lying across (axis along y) at x = 0.1, touching along its bottom line
  s = SupportsOf(rear + FixedLink("roller", "0.1 0 -0.0775", "1.5707963267948966 0 0",
                                  "<cylinder radius=\"0.02\" length=\"0.05\"/>"));
  EXPECT_NEAR(s.front_x_m.value_or(0.0), 0.1, 1e-9);
  // a puck: a vertical cylinder on its flat face, its front rim at x = 0.1 + 0.02
  s = SupportsOf(rear + FixedLink("puck", "0.1 0 -0.0875", "0 0 0",
                                  "<cylinder radius=\"0.02\" length=\"0.02\"/>"));
  EXPECT_NEAR(s.front_x_m.value_or(0.0), 0.12, kTol);
}

TEST(TipOnsets, AFrontCasterBoundsBrakingByTheWeightsMomentAboutIt) {
  // centre of mass behind the axle on a rear and a front caster: braking unloads the rear caster
  // first (the closed form above), and driving lifts the wheels about the rear one
  MassInBase m{9.0, -0.04, 0.15};
  DiffDriveParams p;
  p.r_m = 0.1;
  p.Iw_kgm2 = 0.0;
  const TipTorques t = ComputeTipTorques(m, p, -0.2, 0.15);
  // Iw = 0: the caster unloads at a = g x_c / z_c, and a wheel's torque is M a R / 2
  EXPECT_NEAR(*t.nose_dive_Nm, 9.0 * kG * 0.04 / 0.15 * 0.1 / 2.0, kTol);
  EXPECT_NEAR(*t.wheelie_Nm, 0.5 * 9.0 * kG * (-0.04 + 0.2), kTol);
  // centre of mass ahead of the axle: driving unloads the front caster, braking pivots about it
  m.x_m = 0.04;
  const TipTorques f = ComputeTipTorques(m, p, -0.2, 0.15);
  EXPECT_NEAR(*f.wheelie_Nm, 9.0 * kG * 0.04 / 0.15 * 0.1 / 2.0, kTol);
  EXPECT_NEAR(*f.nose_dive_Nm, 0.5 * 9.0 * kG * (0.15 - 0.04), kTol);
  // no caster: nothing to tip about
  const TipTorques none = ComputeTipTorques(m, p, std::nullopt, std::nullopt);
  EXPECT_FALSE(none.wheelie_Nm || none.nose_dive_Nm);
}

}  // namespace
}  // namespace tocsim::model
