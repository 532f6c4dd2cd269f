// The checks every input text passes: regular files only, a size cap, UTF-8, XML shape.
#include "io/text_file.h"

#include <fstream>

#include <gtest/gtest.h>
#include <sys/stat.h>

#include "test_util.h"

namespace tocsim::io {
namespace {

using testing::TempDir;

TEST(TextFile, ReadsARegularFile) {
  TempDir dir;
  auto t = ReadInputFile(dir.Write("a.yaml", "x: 1\n"), "a.yaml", "world");
  ASSERT_TRUE(t.ok()) << t.error().ToString();
  EXPECT_EQ(*t, "x: 1\n");
}

TEST(TextFile, MissingFileSaysWhy) {
  auto t = ReadInputFile("/nonexistent/w.yaml", "w.yaml", "world");
  ASSERT_FALSE(t.ok());
  EXPECT_EQ(t.error().exit_code(), 2);
  EXPECT_EQ(t.error().ToString(),
            "w.yaml: error: cannot read the world file: No such file or directory");
}

TEST(TextFile, DeviceIsRefusedWithoutReading) {
  auto t = ReadInputFile("/dev/zero", "/dev/zero", "world");
  ASSERT_FALSE(t.ok());
  EXPECT_EQ(t.error().exit_code(), 2);
  EXPECT_NE(t.error().ToString().find("is a device, not a regular file"), std::string::npos)
      << t.error().ToString();
}

TEST(TextFile, FifoIsRefusedWithoutBlocking) {
  TempDir dir;
  const std::string fifo = (dir.path() / "w.yaml").string();
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  // no writer ever opens it: a blocking open would hang this test
  auto t = ReadInputFile(fifo, "w.yaml", "world");
  ASSERT_FALSE(t.ok());
  EXPECT_NE(t.error().ToString().find("is a FIFO, not a regular file"), std::string::npos)
      << t.error().ToString();
}

TEST(TextFile, FolderIsRefused) {
  TempDir dir;
  auto t = ReadInputFile(dir.path().string(), "d", "URDF");
  ASSERT_FALSE(t.ok());
  EXPECT_NE(t.error().ToString().find("the URDF file is a folder"), std::string::npos)
      << t.error().ToString();
}

TEST(TextFile, FileOverTheCapIsRefusedNamingTheCap) {
  TempDir dir;
  const std::string path = (dir.path() / "big.yaml").string();
  {
    std::ofstream out(path, std::ios::binary);
    out.seekp(static_cast<std::streamoff>(kMaxInputFileBytes));  // sparse: one byte past the cap
    out.put('x');
  }
  auto t = ReadInputFile(path, "big.yaml", "world");
  ASSERT_FALSE(t.ok());
  const std::string msg = t.error().ToString();
  EXPECT_NE(msg.find("67108865 bytes, more than the 64 MB (67108864 bytes)"), std::string::npos)
      << msg;
}

TEST(TextFile, Latin1IsRefusedWithLineAndColumn) {
  auto s = CheckUtf8("a: 1\nname: caf\xE9\n", "w.yaml");
  ASSERT_FALSE(s.ok());
  EXPECT_EQ(s.error().line, 2);
  EXPECT_NE(s.error().ToString().find("w.yaml:2: error: invalid UTF-8 (byte 0xE9 at column 10)"),
            std::string::npos)
      << s.error().ToString();
}

TEST(TextFile, Utf8EdgeCases) {
  EXPECT_TRUE(CheckUtf8("caf\xC3\xA9 \xE2\x82\xAC \xF0\x9F\x98\x80", "f").ok());
  EXPECT_FALSE(CheckUtf8("\xC0\xAF", "f").ok());          // overlong '/'
  EXPECT_FALSE(CheckUtf8("\xED\xA0\x80", "f").ok());      // a surrogate
  EXPECT_FALSE(CheckUtf8("\xF4\x90\x80\x80", "f").ok());  // above U+10FFFF
  EXPECT_FALSE(CheckUtf8("\xE2\x82", "f").ok());          // cut short
  EXPECT_FALSE(CheckUtf8(std::string("a\0b", 3), "f").ok());
}

TEST(TextFile, ControlCharacters) {
  EXPECT_TRUE(HasControlCharacter("a\nb"));
  EXPECT_TRUE(HasControlCharacter("a\x1b[31m"));
  EXPECT_FALSE(HasControlCharacter("six robots \xC3\xA9"));
}

TEST(TextFile, DoctypeIsRefused) {
  auto s = CheckXmlShape("<?xml version=\"1.0\"?>\n<!DOCTYPE robot [<!ENTITY a \"b\">]>\n<robot/>",
                         "r.urdf");
  ASSERT_FALSE(s.ok());
  EXPECT_EQ(s.error().line, 2);
  EXPECT_NE(s.error().ToString().find("DOCTYPE"), std::string::npos);
  EXPECT_NE(s.error().ToString().find("DTD"), std::string::npos);
}

TEST(TextFile, DeepXmlIsRefusedWithTheLine) {
  std::string xml = "<robot>\n";
  for (int k = 0; k < 20000; ++k) xml += "<a>";
  auto s = CheckXmlShape(xml, "r.urdf");
  ASSERT_FALSE(s.ok());
  EXPECT_EQ(s.error().line, 2);
  EXPECT_NE(s.error().ToString().find("nested more than 64 deep"), std::string::npos);
}

TEST(TextFile, ShallowXmlWithCommentsAndQuotesPasses) {
  std::string xml = "<robot name=\"a>b\"><!-- <x><x><x> --><link/><link name='c'></link></robot>";
  for (int k = 0; k < 100; ++k) xml += "<a/>";
  EXPECT_TRUE(CheckXmlShape(xml, "r.urdf").ok());
}

}  // namespace
}  // namespace tocsim::io
