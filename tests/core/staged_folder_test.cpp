// Output folders appear whole or not at all; a lock keeps a second writer out.
#include "core/staged_folder.h"

#include <fstream>

#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include "test_util.h"

namespace tocsim::core {
namespace {

namespace fs = std::filesystem;
using testing::ReadFile;
using testing::TempDir;

// what a run owns (io::RunOwnedFiles() spells the real list; core cannot see io)
const std::vector<std::string> kOwned = {"trace.csv", "summary.json", "robot.urdf", "world.yaml",
                                         "profile.json"};

void Put(const fs::path& p, const std::string& text) { std::ofstream(p, std::ios::binary) << text; }

int Entries(const fs::path& dir) {
  int n = 0;
  for (auto it = fs::directory_iterator(dir); it != fs::directory_iterator(); ++it) ++n;
  return n;
}

// a pid that surely belongs to no process: a child that has exited and been reaped
pid_t DeadPid() {
  const pid_t pid = ::fork();
  if (pid == 0) ::_exit(0);
  ::waitpid(pid, nullptr, 0);
  return pid;
}

TEST(StagedFolder, NothingAppearsBeforeCommit) {
  TempDir dir;
  const fs::path out = dir.path() / "run";
  {
    auto f = StagedFolder::Open(out, kOwned);
    ASSERT_TRUE(f.ok()) << f.error().ToString();
    Put((*f)->path() / "trace.csv", "t\n");
    EXPECT_FALSE(fs::exists(out));
    EXPECT_EQ((*f)->path().parent_path(), dir.path());
  }
  // dropped without Commit: no folder, no staging, no lock file
  EXPECT_FALSE(fs::exists(out));
  EXPECT_EQ(Entries(dir.path()), 0);
}

TEST(StagedFolder, CommitPutsTheWholeFolderInPlace) {
  TempDir dir;
  const fs::path out = dir.path() / "run";
  auto f = StagedFolder::Open(out, kOwned);
  ASSERT_TRUE(f.ok());
  Put((*f)->path() / "trace.csv", "new\n");
  Put((*f)->path() / "summary.json", "{}\n");
  ASSERT_TRUE((*f)->Commit().ok());
  f = StagedFolder::Open(dir.path() / "other", kOwned);  // releases the first lock
  EXPECT_EQ(ReadFile(out / "trace.csv"), "new\n");
  EXPECT_EQ(Entries(out), 2);
}

TEST(StagedFolder, ReplacingAnOldRunDropsItsFilesAndKeepsTheOthers) {
  TempDir dir;
  const fs::path out = dir.path() / "run";
  fs::create_directories(out / "plots");
  Put(out / "trace.csv", "old\n");
  Put(out / "summary.json", "old\n");
  Put(out / "video.mp4", "video\n");
  Put(out / "profile.json", "old\n");  // a run with --profile, replaced by one without
  {
    auto f = StagedFolder::Open(out, kOwned);
    ASSERT_TRUE(f.ok());
    Put((*f)->path() / "trace.csv", "new\n");
    // before the commit the old folder is untouched
    EXPECT_EQ(ReadFile(out / "summary.json"), "old\n");
    ASSERT_TRUE((*f)->Commit().ok());
  }
  EXPECT_EQ(ReadFile(out / "trace.csv"), "new\n");
  EXPECT_FALSE(fs::exists(out / "summary.json"));  // the old run's summary is not the new run's
  EXPECT_FALSE(fs::exists(out / "profile.json"));  // nor its profile
  EXPECT_EQ(ReadFile(out / "video.mp4"), "video\n");
  EXPECT_TRUE(fs::is_directory(out / "plots"));
  EXPECT_EQ(Entries(dir.path()), 1);  // no staging, old or lock file beside it
}

TEST(StagedFolder, ASecondWriterIsRefusedWithThePid) {
  TempDir dir;
  auto first = StagedFolder::Open(dir.path() / "run", kOwned);
  ASSERT_TRUE(first.ok());
  auto second = StagedFolder::Open(dir.path() / "run", kOwned);
  ASSERT_FALSE(second.ok());
  EXPECT_EQ(second.error().exit_code(), 2);
  EXPECT_NE(
      second.error().ToString().find("another tocsim (pid " + std::to_string(::getpid()) + ")"),
      std::string::npos)
      << second.error().ToString();
}

TEST(StagedFolder, StagingOfADeadProcessIsRemoved) {
  TempDir dir;
  const pid_t dead = DeadPid();
  const fs::path stale = dir.path() / (".run.staging." + std::to_string(dead));
  fs::create_directories(stale);
  Put(stale / ("trace.csv.tmp." + std::to_string(dead)), std::string(1000, 'x'));
  // a live process's staging folder of another name is not ours to touch
  const fs::path live = dir.path() / (".other.staging." + std::to_string(::getppid()));
  fs::create_directories(live);
  auto f = StagedFolder::Open(dir.path() / "run", kOwned);
  ASSERT_TRUE(f.ok());
  EXPECT_FALSE(fs::exists(stale));
  EXPECT_TRUE(fs::exists(live));
}

TEST(StagedFolder, ACutShortSwapKeepsTheUsersFiles) {
  TempDir dir;
  const pid_t dead = DeadPid();
  const fs::path out = dir.path() / "run", old = dir.path() / (".run.old." + std::to_string(dead));
  fs::create_directories(out);
  fs::create_directories(old);
  Put(out / "trace.csv", "new\n");
  Put(old / "trace.csv", "old\n");
  Put(old / "notes.txt", "mine\n");
  auto f = StagedFolder::Open(out, kOwned);
  ASSERT_TRUE(f.ok());
  EXPECT_FALSE(fs::exists(old));
  EXPECT_EQ(ReadFile(out / "notes.txt"), "mine\n");
  EXPECT_EQ(ReadFile(out / "trace.csv"), "new\n");
}

TEST(StagedFolder, BadTargetsAreBadInputWithTheReason) {
  TempDir dir;
  EXPECT_EQ(StagedFolder::Open("", kOwned).error().exit_code(), 2);
  fs::create_symlink(dir.path() / "nowhere", dir.path() / "dangling");
  auto d = StagedFolder::Open(dir.path() / "dangling", kOwned);
  ASSERT_FALSE(d.ok());
  EXPECT_NE(d.error().ToString().find("is a symbolic link to"), std::string::npos);
  EXPECT_NE(d.error().ToString().find("which does not exist"), std::string::npos);
  Put(dir.path() / "file", "x");
  auto f = StagedFolder::Open(dir.path() / "file", kOwned);
  ASSERT_FALSE(f.ok());
  EXPECT_NE(f.error().ToString().find("exists and is not a folder"), std::string::npos);
  auto under = StagedFolder::Open(dir.path() / "file" / "run", kOwned);
  ASSERT_FALSE(under.ok());
  EXPECT_NE(under.error().ToString().find("Not a directory"), std::string::npos)
      << under.error().ToString();
}

}  // namespace
}  // namespace tocsim::core
