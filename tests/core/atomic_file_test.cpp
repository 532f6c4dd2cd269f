// Output files appear whole or not at all: a temporary sibling renamed into place on Commit.
#include "core/atomic_file.h"

#include <fstream>

#include <gtest/gtest.h>

#include "test_util.h"

namespace tocsim::core {
namespace {

namespace fs = std::filesystem;
using testing::ReadFile;
using testing::TempDir;

int Entries(const fs::path& dir) {
  int n = 0;
  for (auto it = fs::directory_iterator(dir); it != fs::directory_iterator(); ++it) ++n;
  return n;
}

TEST(AtomicFile, NothingAppearsBeforeCommitThenTheWholeFile) {
  TempDir dir;
  const fs::path out = dir.path() / "trace.csv";
  {
    AtomicFile f(out);
    ASSERT_TRUE(f.ok());
    f.Write("a,b\n");
    f.Write("1,2\n");
    EXPECT_FALSE(fs::exists(out));
    ASSERT_TRUE(f.Commit());
  }
  EXPECT_EQ(ReadFile(out), "a,b\n1,2\n");
  EXPECT_EQ(Entries(dir.path()), 1);  // the temporary is gone
}

TEST(AtomicFile, DroppedWithoutCommitLeavesNothing) {
  TempDir dir;
  {
    AtomicFile f(dir.path() / "summary.json");
    ASSERT_TRUE(f.ok());
    f.Write("{\"half\": ");
  }
  EXPECT_EQ(Entries(dir.path()), 0);
}

TEST(AtomicFile, AnOldFileStaysWholeUntilTheNewOneReplacesIt) {
  TempDir dir;
  const fs::path out = dir.path() / "out.txt";
  std::ofstream(out, std::ios::binary) << "old";
  AtomicFile f(out);
  ASSERT_TRUE(f.ok());
  f.Write("new contents");
  EXPECT_EQ(ReadFile(out), "old");
  ASSERT_TRUE(f.Commit());
  EXPECT_EQ(ReadFile(out), "new contents");
  EXPECT_EQ(Entries(dir.path()), 1);
}

TEST(AtomicFile, AFolderThatDoesNotExistIsADiagnosticAndNothingIsWritten) {
  TempDir dir;
  const fs::path out = dir.path() / "missing" / "trace.csv";
  AtomicFile f(out);
  EXPECT_FALSE(f.ok());
  f.Write("ignored");
  const Status s = f.Commit();
  ASSERT_FALSE(s);
  EXPECT_NE(s.error().ToString().find("cannot open"), std::string::npos) << s.error().ToString();
  EXPECT_EQ(Entries(dir.path()), 0);
  EXPECT_FALSE(WriteFileAtomically(out, "x"));
  EXPECT_EQ(Entries(dir.path()), 0);
}

TEST(AtomicFile, AFailedRenameRemovesTheTemporaryAndKeepsWhatWasThere) {
  TempDir dir;
  // the target is a folder that is not empty: rename(2) cannot replace it
  const fs::path out = dir.path() / "taken";
  fs::create_directory(out);
  std::ofstream(out / "keep", std::ios::binary) << "kept";
  AtomicFile f(out);
  ASSERT_TRUE(f.ok());
  f.Write("bytes");
  const Status s = f.Commit();
  ASSERT_FALSE(s);
  EXPECT_NE(s.error().ToString().find("cannot rename into"), std::string::npos)
      << s.error().ToString();
  EXPECT_EQ(Entries(dir.path()), 1);  // the folder only: no temporary left behind
  EXPECT_EQ(ReadFile(out / "keep"), "kept");
}

TEST(WriteFileAtomically, WritesExactlyTheBytes) {
  TempDir dir;
  const std::string bytes("one\0two\n", 8);
  ASSERT_TRUE(WriteFileAtomically(dir.path() / "f.bin", bytes));
  EXPECT_EQ(ReadFile(dir.path() / "f.bin"), bytes);
}

}  // namespace
}  // namespace tocsim::core
