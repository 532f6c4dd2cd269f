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
  EXPECT_EQ(r.error().ToString().rfind("m.urdf:3: error: link base_link: <collision> uses a mesh", 0), 0u)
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

TEST(UrdfReader, MalformedXmlHasALine) {
  auto r = ParseUrdf("<robot name=\"x\">\n<link name=\"a\">\n</robot>\n", "bad.urdf");
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.error().ToString().find("bad.urdf:"), std::string::npos);
  EXPECT_NE(r.error().ToString().find("malformed XML"), std::string::npos) << r.error().ToString();
}

TEST(UrdfReader, SidewaysAxisRequired) {
  std::string u = testing::SimpleUrdf();
  // a wheel spinning about the vertical cannot drive
  const std::string from = "<origin xyz=\"0 0.1 0\" rpy=\"-1.5707963267948966 0 0\"/><axis xyz=\"0 0 1\"/>";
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
            "<contact><lateral_friction value=\"0.7\"/><rolling_friction value=\"0.01\"/></contact></link>");
  auto r = ParseUrdf(u, "c.urdf");
  ASSERT_TRUE(r.ok()) << r.error().ToString();
  ASSERT_TRUE(r->links[0].contact.lateral.has_value());
  EXPECT_DOUBLE_EQ(*r->links[0].contact.lateral, 0.7);
  EXPECT_DOUBLE_EQ(*r->links[0].contact.rolling, 0.01);
  EXPECT_FALSE(r->links[0].contact.spinning.has_value());
}

}  // namespace
}  // namespace tocsim::io
