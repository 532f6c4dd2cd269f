// Parameter derivation (ALGORITHM.md section 1) against values computed by hand.
#include "model/diff_drive_params.h"

#include <gtest/gtest.h>

#include "io/urdf_reader.h"

namespace tocsim::model {
namespace {

// round-off only: every expected value is a short sum of exact decimal products
constexpr double kTol = 1e-12;

// base: 2 kg, COM at (0.03, 0, 0.05), principal inertia (0.01, 0.02, 0.03) in an inertial frame
// rolled +90 deg about x, so its y axis is the base's z axis: I_zz in the base frame is 0.02.
// wheels: 0.1 kg, r = 0.05, joints at (0.05, +-0.12, 0) rolled -90 deg about x (joint z = base y);
// the wheel's inertia (0.0000658, 0.0000658, 0.000125) in its own frame puts its y axis on base -z.
// caster: 0.05 kg sphere on a fixed joint at (-0.1, 0, -0.03), I = 8e-6.
constexpr const char* kUrdf = R"(<?xml version="1.0"?>
<robot name="hand">
  <link name="base_link">
    <inertial>
      <origin xyz="0.03 0 0.05" rpy="1.5707963267948966 0 0"/>
      <mass value="2.0"/>
      <inertia ixx="0.01" ixy="0" ixz="0" iyy="0.02" iyz="0" izz="0.03"/>
    </inertial>
  </link>
  <joint name="left_wheel_joint" type="continuous">
    <parent link="base_link"/><child link="left_wheel"/>
    <origin xyz="0.05 0.12 0" rpy="-1.5707963267948966 0 0"/><axis xyz="0 0 1"/>
  </joint>
  <link name="left_wheel">
    <inertial><mass value="0.1"/>
      <inertia ixx="0.0000658" ixy="0" ixz="0" iyy="0.0000658" iyz="0" izz="0.000125"/></inertial>
    <collision><geometry><cylinder radius="0.05" length="0.02"/></geometry></collision>
  </link>
  <joint name="right_wheel_joint" type="continuous">
    <parent link="base_link"/><child link="right_wheel"/>
    <origin xyz="0.05 -0.12 0" rpy="-1.5707963267948966 0 0"/><axis xyz="0 0 1"/>
  </joint>
  <link name="right_wheel">
    <inertial><mass value="0.1"/>
      <inertia ixx="0.0000658" ixy="0" ixz="0" iyy="0.0000658" iyz="0" izz="0.000125"/></inertial>
    <collision><geometry><cylinder radius="0.05" length="0.02"/></geometry></collision>
  </link>
  <joint name="caster_joint" type="fixed">
    <parent link="base_link"/><child link="caster"/>
    <origin xyz="-0.1 0 -0.03"/>
  </joint>
  <link name="caster">
    <inertial><mass value="0.05"/>
      <inertia ixx="0.000008" ixy="0" ixz="0" iyy="0.000008" iyz="0" izz="0.000008"/></inertial>
    <collision><geometry><sphere radius="0.02"/></geometry></collision>
  </link>
</robot>
)";

TEST(DeriveParams, MatchesHandComputedValuesWithRotatedFrames) {
  auto robot = io::ParseUrdf(kUrdf, "hand.urdf");
  ASSERT_TRUE(robot.ok()) << robot.error().ToString();
  auto p = DeriveParams(*robot);
  ASSERT_TRUE(p.ok()) << p.error().ToString();

  // axle midpoint (0.05, 0, 0): base COM 0.02 behind it, wheels 0.12 aside, caster 0.15 behind
  const double m = 2.0 + 0.1 + 0.1 + 0.05;
  const double J = (0.02 + 2.0 * 0.02 * 0.02) + 2.0 * (0.0000658 + 0.1 * 0.12 * 0.12) +
                   (0.000008 + 0.05 * 0.15 * 0.15);
  EXPECT_NEAR(p->m_kg, m, kTol);
  EXPECT_NEAR(p->J_kgm2, J, kTol);
  EXPECT_NEAR(p->r_m, 0.05, kTol);
  EXPECT_NEAR(p->b_m, 0.12, kTol);  // half of the 0.24 m separation
  EXPECT_NEAR(p->Iw_kgm2, 0.000125, kTol);

  // c1, c2 of eq. 10, and C C^-1 = I
  const double r2 = 0.05 * 0.05;
  EXPECT_NEAR(p->c1(), r2 * m / 4 + r2 * J / (4 * 0.12 * 0.12), kTol);
  EXPECT_NEAR(p->c2(), r2 * m / 4 - r2 * J / (4 * 0.12 * 0.12), kTol);
  EXPECT_TRUE((p->C() * p->Cinv()).isApprox(Eigen::Matrix2d::Identity(), 1e-12));
  EXPECT_NEAR(p->c1(true) - p->c1(), 0.000125, kTol);
}

// a heterogeneous team's robot (README, "Heterogeneous teams"): the URDF with every mass and
// inertia scaled and wider wheels derives the parameters Scaled() gives, with m, J, Iw in
// proportion to the mass, r to the wheels and b unchanged
TEST(DeriveParams, AScaledRobotDerivesTheScaledParameters) {
  auto robot = io::ParseUrdf(kUrdf, "hand.urdf");
  ASSERT_TRUE(robot) << robot.error().ToString();
  const DiffDriveParams p = *DeriveParams(*robot);
  for (const auto& [mass, wheels] : {std::pair{1.0, 1.0}, {1.7, 1.0}, {1.0, 1.25}, {0.6, 0.9}}) {
    const RobotDescription scaled = ScaleRobot(*robot, mass, wheels);
    auto d = DeriveParams(scaled);
    ASSERT_TRUE(d) << d.error().ToString();
    const DiffDriveParams q = p.Scaled(mass, wheels);
    EXPECT_NEAR(d->m_kg, q.m_kg, kTol * q.m_kg);
    EXPECT_NEAR(d->J_kgm2, q.J_kgm2, kTol * q.J_kgm2);
    EXPECT_NEAR(d->Iw_kgm2, q.Iw_kgm2, kTol * q.Iw_kgm2);
    EXPECT_NEAR(d->r_m, q.r_m, kTol * q.r_m);
    EXPECT_EQ(d->b_m, p.b_m);
    EXPECT_NEAR(q.m_kg, mass * 2.25, kTol);  // 2 + 2 * 0.1 + 0.05
    EXPECT_NEAR(q.r_m, wheels * 0.05, kTol);
    // the wheels rest lower or higher by the radius change; the caster does not move
    EXPECT_NEAR(scaled.BaseRestHeight(q.r_m) - robot->BaseRestHeight(p.r_m), q.r_m - p.r_m, kTol);
    const std::size_t caster = static_cast<std::size_t>(robot->FindLink("caster"));
    ASSERT_FALSE(robot->links[caster].collisions.empty());
    EXPECT_EQ(scaled.links[caster].collisions[0].geometry.radius_m,
              robot->links[caster].collisions[0].geometry.radius_m);
  }
}

TEST(DeriveParams, WheelSpeedsInvertEquations5And6) {
  DiffDriveParams p;
  p.m_kg = 1.0;
  p.J_kgm2 = 0.01;
  p.r_m = 0.04;
  p.b_m = 0.1;
  const Eigen::Vector2d q = p.WheelSpeeds(0.3, -0.7);
  EXPECT_NEAR(q[0], (0.3 - 0.1 * 0.7) / 0.04, kTol);
  EXPECT_NEAR(q[1], (0.3 + 0.1 * 0.7) / 0.04, kTol);
  EXPECT_NEAR(p.V(q), 0.3, kTol);
  EXPECT_NEAR(p.Omega(q), -0.7, kTol);
}

TEST(DeriveParams, MirroredAxisGivesForwardSign) {
  std::string urdf = kUrdf;
  // flip the right wheel's joint axis: a positive joint rate now drives it backwards
  const std::string from =
      "<origin xyz=\"0.05 -0.12 0\" rpy=\"-1.5707963267948966 0 0\"/><axis xyz=\"0 0 1\"/>";
  const std::string to =
      "<origin xyz=\"0.05 -0.12 0\" rpy=\"-1.5707963267948966 0 0\"/><axis xyz=\"0 0 -1\"/>";
  urdf.replace(urdf.find(from), from.size(), to);
  auto robot = io::ParseUrdf(urdf, "hand.urdf");
  ASSERT_TRUE(robot.ok()) << robot.error().ToString();
  EXPECT_EQ(robot->left_sign, 1.0);
  EXPECT_EQ(robot->right_sign, -1.0);
}

TEST(DeriveParams, ShippedModelsHavePlausibleParameters) {
  for (const char* name : {"burger", "pioneer"}) {
    const std::string path =
        std::string(TOCSIM_SOURCE_DIR) + "/models/" + name + "/" + name + ".urdf";
    auto robot = io::ReadUrdfFile(path, path);
    ASSERT_TRUE(robot.ok()) << robot.error().ToString();
    auto p = DeriveParams(*robot);
    ASSERT_TRUE(p.ok()) << p.error().ToString();
    EXPECT_GT(p->c1(), std::abs(p->c2())) << name;  // C invertible (ALGORITHM.md section 1)
    EXPECT_EQ(robot->left_sign * robot->right_sign, std::string(name) == "pioneer" ? -1.0 : 1.0);
  }
}

}  // namespace
}  // namespace tocsim::model
