// URDF reading errors name the file and the line of the offending element.
#include "io/urdf_reader.h"

#include <gtest/gtest.h>

#include "test_util.h"

namespace tocsim::io {
namespace {

TEST(UrdfReader, ReadsTheSimpleRobot) {
  auto r = ParseUrdf(testing::SimpleUrdf(), "s.urdf");
  ASSERT_TRUE(r.ok()) << r.error().ToString();
  EXPECT_EQ(r->links.size(), 3u);
  EXPECT_EQ(r->joints[r->left_wheel_joint].name, "left_wheel_joint");
  EXPECT_EQ(r->left_sign, 1.0);
  EXPECT_EQ(r->right_sign, 1.0);
}

TEST(UrdfReader, MeshIsRejectedNamingTheLink) {
  std::string u = testing::SimpleUrdf();
  const std::string box = "<box size=\"0.2 0.15 0.05\"/>";
  u.replace(u.find(box), box.size(), "<mesh filename=\"body.stl\"/>");
  auto r = ParseUrdf(u, "m.urdf");
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(
      r.error().ToString().rfind("m.urdf:3: error: link base_link: <collision> uses a mesh", 0), 0u)
      << r.error().ToString();
}

TEST(UrdfReader, NonPositiveMassIsRejectedWithTheLine) {
  std::string u = testing::SimpleUrdf();
  u.replace(u.find("<mass value=\"0.1\"/>"), 19, "<mass value=\"-0.1\"/>");
  auto r = ParseUrdf(u, "m.urdf");
  ASSERT_FALSE(r.ok());
  const std::string msg = r.error().ToString();
  EXPECT_NE(msg.find("m.urdf:11: error: link left_wheel: mass -0.1"), std::string::npos) << msg;
}

// a wheel of 1e-30 kg loads, never turns under a torque and the run would "succeed": refused
TEST(UrdfReader, NegligibleMassIsRejectedWithTheLine) {
  std::string u = testing::SimpleUrdf();
  u.replace(u.find("<mass value=\"0.1\"/>"), 19, "<mass value=\"1e-30\"/>");
  auto r = ParseUrdf(u, "m.urdf");
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error().exit_code(), 2);
  const std::string msg = r.error().ToString();
  EXPECT_NE(msg.find("m.urdf:11: error: link left_wheel: mass 1e-30 kg is negligible"),
            std::string::npos)
      << msg;
  // a light link is fine: a millionth of the robot and more
  std::string light = testing::SimpleUrdf();
  light.replace(light.find("<mass value=\"0.1\"/>"), 19, "<mass value=\"1e-4\"/>");
  EXPECT_TRUE(ParseUrdf(light, "m.urdf").ok());
}

TEST(UrdfReader, MalformedXmlHasALine) {
  auto r = ParseUrdf("<robot name=\"x\">\n<link name=\"a\">\n</robot>\n", "bad.urdf");
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.error().ToString().find("bad.urdf:"), std::string::npos);
  EXPECT_NE(r.error().ToString().find("malformed XML"), std::string::npos) << r.error().ToString();
}

TEST(UrdfReader, SidewaysAxisRequired) {
  std::string u = testing::SimpleUrdf();
  // a wheel spinning about the vertical cannot drive
  const std::string from =
      "<origin xyz=\"0 0.1 0\" rpy=\"-1.5707963267948966 0 0\"/><axis xyz=\"0 0 1\"/>";
  u.replace(u.find(from), from.size(), "<origin xyz=\"0 0.1 0\"/><axis xyz=\"0 0 1\"/>");
  auto r = ParseUrdf(u, "v.urdf");
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.error().ToString().find("joint left_wheel_joint: a wheel axis must point sideways"),
            std::string::npos)
      << r.error().ToString();
}

TEST(UrdfReader, ContactBlockIsRead) {
  std::string u = testing::SimpleUrdf();
  u.replace(u.find("</link>"), 7,
            "<contact><lateral_friction value=\"0.7\"/><rolling_friction "
            "value=\"0.01\"/></contact></link>");
  auto r = ParseUrdf(u, "c.urdf");
  ASSERT_TRUE(r.ok()) << r.error().ToString();
  ASSERT_TRUE(r->links[0].contact.lateral.has_value());
  EXPECT_DOUBLE_EQ(*r->links[0].contact.lateral, 0.7);
  EXPECT_DOUBLE_EQ(*r->links[0].contact.rolling, 0.01);
  EXPECT_FALSE(r->links[0].contact.spinning.has_value());
}

}  // namespace
}  // namespace tocsim::io

namespace tocsim::io {
namespace {

// hardening: values urdfdom accepts or half-parses are refused naming the link

// replaces the first `from` in the simple robot with `to` and expects an error at `line`
void ExpectUrdfError(const std::string& from, const std::string& to, int line,
                     const std::string& part) {
  std::string u = testing::SimpleUrdf();
  ASSERT_NE(u.find(from), std::string::npos) << from;
  u.replace(u.find(from), from.size(), to);
  auto r = ParseUrdf(u, "r.urdf");
  ASSERT_FALSE(r.ok()) << "expected: " << part;
  EXPECT_EQ(r.error().exit_code(), 2);
  const std::string msg = r.error().ToString();
  EXPECT_NE(msg.find("r.urdf:" + std::to_string(line) + ": error: "), std::string::npos) << msg;
  EXPECT_NE(msg.find(part), std::string::npos) << msg;
}

TEST(UrdfHardening, NanInertiaIsRefused) {
  ExpectUrdfError("ixx=\"0.01\"", "ixx=\"nan\"", 4, "link base_link: <inertia> ixx 'nan'");
}

TEST(UrdfHardening, BadBoxIsRefused) {
  ExpectUrdfError("size=\"0.2 0.15 0.05\"", "size=\"-1 0 nan\"", 5,
                  "link base_link: <box> size '-1 0 nan': expected 3 positive finite numbers");
}

TEST(UrdfHardening, ZeroLengthWheelIsRefused) {
  ExpectUrdfError("length=\"0.02\"", "length=\"0\"", 13,
                  "link left_wheel: <cylinder> length '0': expected a positive finite number");
}

TEST(UrdfHardening, NonFiniteMassesAreRefusedAsWritten) {
  for (const char* m : {"nan", "inf", "1e400"}) {
    ExpectUrdfError("<mass value=\"2\"/>", std::string("<mass value=\"") + m + "\"/>", 3,
                    std::string("link base_link: mass ") + m + " kg");
  }
}

TEST(UrdfHardening, TwoParentJointsAreRefused) {
  std::string u = testing::SimpleUrdf();
  u.replace(u.find("<child link=\"right_wheel\"/>"), 27, "<child link=\"left_wheel\"/>");
  auto r = ParseUrdf(u, "r.urdf");
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.error().ToString().find(
                "joint right_wheel_joint: link left_wheel is already the child of joint "
                "left_wheel_joint"),
            std::string::npos)
      << r.error().ToString();
}

TEST(UrdfHardening, BadContactFrictionIsRefused) {
  for (const char* v : {"nan", "-5"}) {
    std::string u = testing::SimpleUrdf();
    u.replace(u.find("</link>"), 7,
              std::string("\n<contact><lateral_friction value=\"") + v + "\"/></contact></link>");
    auto r = ParseUrdf(u, "r.urdf");
    ASSERT_FALSE(r.ok()) << v;
    EXPECT_EQ(r.error().line, 7);
    EXPECT_NE(r.error().ToString().find(
                  std::string("link base_link: <contact><lateral_friction> value '") + v),
              std::string::npos)
        << r.error().ToString();
  }
}

TEST(UrdfHardening, InertiaBreakingTheTriangleInequalityIsRefused) {
  ExpectUrdfError("ixx=\"0.01\" ixy=\"0\" ixz=\"0\" iyy=\"0.01\" iyz=\"0\" izz=\"",
                  "ixx=\"1\" ixy=\"0\" ixz=\"0\" iyy=\"1\" iyz=\"0\" izz=\"100\" x=\"", 4,
                  "triangle inequality");
}

TEST(UrdfHardening, AllZeroInertiaIsRefused) {
  ExpectUrdfError("ixx=\"0.01\" ixy=\"0\" ixz=\"0\" iyy=\"0.01\" iyz=\"0\" izz=\"",
                  "ixx=\"0\" ixy=\"0\" ixz=\"0\" iyy=\"0\" iyz=\"0\" izz=\"0\" x=\"", 4,
                  "link base_link: <inertia> is all zero");
}

TEST(UrdfHardening, NanOriginIsRefused) {
  ExpectUrdfError("<origin xyz=\"0 0.1 0\"", "<origin xyz=\"0 nan 0\"", 9,
                  "joint left_wheel_joint: <origin> xyz '0 nan 0'");
}

TEST(UrdfHardening, DoctypeSaysDtdsAreNotAccepted) {
  std::string u = testing::SimpleUrdf();
  u.insert(u.find("<robot"), "<!DOCTYPE robot [<!ENTITY x \"y\">]>\n");
  auto r = ParseUrdf(u, "r.urdf");
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.error().ToString().find(
                "r.urdf:2: error: <!DOCTYPE> and other declarations are not accepted"),
            std::string::npos)
      << r.error().ToString();
}

TEST(UrdfHardening, AnyUrdfdomErrorFailsTheLoad) {
  // a joint type urdfdom does not know: it logs an error; the load must fail with the joint's line
  ExpectUrdfError("type=\"continuous\"", "type=\"wobbly\"", 7, "urdfdom: ");
}

TEST(UrdfHardening, ShippedRobotsStillLoad) {
  for (const char* robot : {"burger", "pioneer"}) {
    const auto path = testing::SourceDir() / "models" / robot / (std::string(robot) + ".urdf");
    auto r = ReadUrdfFile(path.string(), path.string());
    EXPECT_TRUE(r.ok()) << r.error().ToString();
  }
}

}  // namespace
}  // namespace tocsim::io
