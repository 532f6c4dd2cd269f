// What a run leaves behind (README): refused input writes nothing, an interrupted or failed run
// leaves the folder as it was, two runs into one folder cannot interleave.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <functional>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <fcntl.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <signal.h>
#include <sys/file.h>
#include <sys/wait.h>
#include <unistd.h>

#include "test_util.h"

namespace tocsim::app {
namespace {

namespace fs = std::filesystem;
using testing::HasStaging;
using testing::ReadFile;
using testing::Spawn;
using testing::TempDir;
using testing::WaitFor;

struct Outcome {
  int exit_code = -1;
  std::string output;
};

Outcome Shell(const std::string& cmd) {
  Outcome o;
  o.exit_code = testing::RunCommand(cmd, &o.output);
  return o;
}

std::string Tocsim() { return TOCSIM_BINARY; }

// a short world and a long one (hours of simulated time)
std::string WriteWorld(const TempDir& dir, const std::string& name, const std::string& duration) {
  return dir.Write(name + ".yaml",
                   "name: " + name +
                       "\nrobot: " + (testing::SourceDir() / "models/burger/burger.urdf").string() +
                       "\ntau_max: 0.02\nduration: " + duration +
                       "\ndt: 0.001\nreference: {v: 0.2, omega: 0.5}\n"
                       "graph: {topology: ring}\nrobots: {count: 50, v: [0, 0.2]}\n");
}

std::string Listing(const fs::path& dir) {
  std::string out;
  std::vector<std::string> names;
  for (const auto& e : fs::directory_iterator(dir)) names.push_back(e.path().filename().string());
  std::sort(names.begin(), names.end());
  for (const auto& n : names) out += n + " ";
  return out;
}

// starts `cmd` in the background and returns its pid
TEST(RunFolder, EmptyOutIsRefused) {
  TempDir dir;
  const Outcome o = Shell("cd " + dir.path().string() + " && " + Tocsim() + " run " +
                          WriteWorld(dir, "w", "0.01") + " -q --out ''");
  EXPECT_EQ(o.exit_code, 2) << o.output;
  EXPECT_NE(o.output.find("--out: the output folder must not be empty"), std::string::npos)
      << o.output;
  EXPECT_FALSE(fs::exists(dir.path() / "runs"));
}

TEST(RunFolder, DanglingSymlinkOutSaysSo) {
  TempDir dir;
  fs::create_symlink(dir.path() / "missing", dir.path() / "link");
  const Outcome o = Shell(Tocsim() + " run " + WriteWorld(dir, "w", "0.01") + " -q --out " +
                          (dir.path() / "link").string());
  EXPECT_EQ(o.exit_code, 2) << o.output;
  EXPECT_NE(o.output.find("is a symbolic link to"), std::string::npos) << o.output;
}

TEST(RunFolder, UnwritableOutGivesTheReason) {
  TempDir dir;
  dir.Write("file", "x");
  const Outcome o = Shell(Tocsim() + " run " + WriteWorld(dir, "w", "0.01") + " -q --out " +
                          (dir.path() / "file" / "out").string());
  EXPECT_EQ(o.exit_code, 2) << o.output;
  EXPECT_NE(o.output.find("--out: cannot create the folder"), std::string::npos) << o.output;
  EXPECT_NE(o.output.find(": Not a directory"), std::string::npos) << o.output;
}

TEST(RunFolder, RefusedInputWritesNothing) {
  TempDir dir;
  const std::string world = WriteWorld(dir, "w", "0.01");
  const Outcome o =
      Shell(Tocsim() + " run " + world + " -q --gain inf --out " + (dir.path() / "out").string());
  EXPECT_EQ(o.exit_code, 2) << o.output;
  EXPECT_NE(o.output.find("--gain"), std::string::npos) << o.output;
  EXPECT_EQ(Listing(dir.path()), "w.yaml ");
}

TEST(RunFolder, ASecondRunIntoTheSameFolderIsRefusedWithThePid) {
  TempDir dir;
  const fs::path out = dir.path() / "out";
  const pid_t first =
      Spawn(Tocsim() + " run " + WriteWorld(dir, "long", "100000") + " -q --out " + out.string());
  ASSERT_TRUE(WaitFor([&] { return HasStaging(dir.path()); }));
  const Outcome o =
      Shell(Tocsim() + " run " + WriteWorld(dir, "w", "0.01") + " -q --out " + out.string());
  ::kill(first, SIGTERM);
  ::waitpid(first, nullptr, 0);
  EXPECT_EQ(o.exit_code, 2) << o.output;
  EXPECT_NE(o.output.find("another tocsim (pid " + std::to_string(first) + ") is writing into"),
            std::string::npos)
      << o.output;
}

void ExpectInterruptLeavesThePreviousRun(int signal) {
  TempDir dir;
  const fs::path out = dir.path() / "out";
  const std::string run =
      Tocsim() + " run " + WriteWorld(dir, "w", "0.05") + " -q --out " + out.string();
  ASSERT_EQ(Shell(run).exit_code, 0);
  const std::string summary = ReadFile(out / "summary.json"), trace = ReadFile(out / "trace.csv");
  const pid_t pid =
      Spawn(Tocsim() + " run " + WriteWorld(dir, "long", "100000") + " -q --out " + out.string());
  ASSERT_TRUE(WaitFor([&] { return HasStaging(dir.path()); }));
  ::kill(pid, signal);
  int status = 0;
  ::waitpid(pid, &status, 0);
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 1);
  EXPECT_EQ(ReadFile(out / "summary.json"), summary);
  EXPECT_EQ(ReadFile(out / "trace.csv"), trace);
  EXPECT_EQ(Listing(dir.path()), "long.yaml out w.yaml ");
  EXPECT_EQ(Listing(out), "robot.urdf summary.json trace.csv world.yaml ");
}

TEST(RunFolder, ProfileIsPrintedAndWrittenOnlyWhenAsked) {
  TempDir dir;
  const std::string world = WriteWorld(dir, "short", "0.05");
  const fs::path plain = dir.path() / "plain", profiled = dir.path() / "profiled";
  const Outcome a = Shell(Tocsim() + " run " + world + " -q --out " + plain.string());
  const Outcome b = Shell(Tocsim() + " run " + world + " -q --profile --out " + profiled.string());
  ASSERT_EQ(a.exit_code, 0) << a.output;
  ASSERT_EQ(b.exit_code, 0) << b.output;
  EXPECT_FALSE(fs::exists(plain / "profile.json"));
  EXPECT_EQ(a.output.find("profile:"), std::string::npos) << a.output;
  // timing stays out of summary.json: the same bytes with or without the profile
  EXPECT_EQ(ReadFile(plain / "summary.json"), ReadFile(profiled / "summary.json"));
  const nlohmann::json j = nlohmann::json::parse(ReadFile(profiled / "profile.json"));
  EXPECT_EQ(j["ticks"], 50);
  double share = 0.0;
  for (const auto& p : j["phases"]) {
    const std::string name = p["phase"];
    EXPECT_GE(p["seconds"].get<double>(), 0.0) << name;
    share += p["share"].get<double>();
    EXPECT_NE(b.output.find("  " + name + " "), std::string::npos) << name << "\n" << b.output;
  }
  EXPECT_EQ(j["phases"].size(), 7u);
  EXPECT_NEAR(share, 1.0, 1e-9);
}

TEST(RunFolder, SigtermLeavesThePreviousRunAsItWas) {
  ExpectInterruptLeavesThePreviousRun(SIGTERM);
}

TEST(RunFolder, SigintLeavesThePreviousRunAsItWas) { ExpectInterruptLeavesThePreviousRun(SIGINT); }

TEST(RunFolder, InterruptedFirstRunLeavesNoFolder) {
  TempDir dir;
  const fs::path out = dir.path() / "out";
  const pid_t pid =
      Spawn(Tocsim() + " run " + WriteWorld(dir, "long", "100000") + " -q --out " + out.string());
  ASSERT_TRUE(WaitFor([&] { return HasStaging(dir.path()); }));
  ::kill(pid, SIGINT);
  int status = 0;
  ::waitpid(pid, &status, 0);
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 1);
  EXPECT_EQ(Listing(dir.path()), "long.yaml ");
}

// bytes the process has read so far (rchar of /proc/PID/io); -1 once it is gone
double BytesRead(pid_t pid) {
  std::istringstream io(ReadFile("/proc/" + std::to_string(pid) + "/io"));
  std::string key;
  double value = 0.0;
  while (io >> key >> value) {
    if (key == "rchar:") return value;
  }
  return -1.0;
}

// a world of a million robots (28 MB, under the 64 MB cap) takes seconds to parse; a
// SIGTERM in the middle of it ends the process at once (exit 1) and nothing is written
TEST(RunFolder, ASignalWhileAWorldLoadsExitsAtOnceAndWritesNothing) {
  TempDir dir;
  std::string world =
      "name: big\nrobot: " + (testing::SourceDir() / "models/burger/burger.urdf").string() +
      "\ntau_max: 0.02\nduration: 0.01\ndt: 0.001\nreference: {v: 0.2, omega: 0}\n"
      "graph: {topology: ring}\nrobots:\n";
  for (int k = 0; k < 1'000'000; ++k) world += "  - {x: " + std::to_string(k) + ", y: 0, v: 0}\n";
  const std::string path = dir.Write("big.yaml", world);
  const fs::path out = dir.path() / "out";
  const pid_t pid = Spawn(Tocsim() + " run " + path + " -q --out " + out.string());
  // once it has read a megabyte, the process is in main (whose first act installs the handler)
  // and reading the world: start-up reads only ELF headers and /proc files, far less (a CPU-time
  // threshold was not a sign of this: a sanitizer's start-up alone can use more)
  ASSERT_TRUE(WaitFor([&] { return BytesRead(pid) >= 1e6; }));
  ::kill(pid, SIGTERM);
  int status = 0;
  bool exited = false;
  for (int k = 0; k < 500 && !exited; ++k) {  // 5 s: a fraction of what the parse takes
    exited = ::waitpid(pid, &status, WNOHANG) == pid;
    if (!exited) std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  if (!exited) {
    ::kill(pid, SIGKILL);
    ::waitpid(pid, nullptr, 0);
  }
  ASSERT_TRUE(exited) << "SIGTERM was not honoured while the world was loading";
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 1);
  EXPECT_EQ(Listing(dir.path()), "big.yaml ");
}

// the issue-10 wheelie world: 7 N m on the pioneer toward v = 400 lifts the wheels within a second
TEST(RunFolder, PhysicsStopWritesTheRunUpToTheStopWithWhyWhenAndWho) {
  TempDir dir;
  const fs::path out = dir.path() / "out";
  ASSERT_EQ(Shell(Tocsim() + " run " + WriteWorld(dir, "w", "0.05") + " -q --out " + out.string())
                .exit_code,
            0);
  const std::string world = dir.Write(
      "wheelie.yaml",
      "name: wheelie\nrobot: " + (testing::SourceDir() / "models/pioneer/pioneer.urdf").string() +
          "\nengine: bullet\ntau_max: 7.0\nduration: 1.5\ndt: 0.001\n"
          "reference: {v: 400, omega: 0}\ncontroller: {law: timeopt}\n"
          "graph: {topology: complete, pinned: [0]}\nrobots:\n  - {x: 0, y: 0, v: 0}\n");
  const Outcome o = Shell(Tocsim() + " run " + world + " -q --out " + out.string());
  EXPECT_EQ(o.exit_code, 1) << o.output;
  EXPECT_NE(o.output.find("outputs up to the stop are in"), std::string::npos) << o.output;
  // the stopped run replaced the previous one, whole
  EXPECT_EQ(Listing(out), "robot.urdf summary.json trace.csv world.yaml ");
  EXPECT_EQ(Listing(dir.path()), "out w.yaml wheelie.yaml ");
  const nlohmann::json s = nlohmann::json::parse(ReadFile(out / "summary.json"));
  EXPECT_EQ(s["world"], "wheelie");
  const nlohmann::json& a = s["anomaly"];
  EXPECT_EQ(a["kind"], "wheelie") << a;
  EXPECT_EQ(a["robot"], 0);
  const double t_stop = a["t"].get<double>();
  EXPECT_EQ(a["tick"].get<std::int64_t>(), std::llround(t_stop / 0.001));
  EXPECT_FALSE(a["detail"].get<std::string>().empty());
  // the trace runs from tick 0 to the failing state itself (one robot, one row per tick)
  std::istringstream trace(ReadFile(out / "trace.csv"));
  std::string line, last;
  int rows = -1;
  while (std::getline(trace, line)) {
    ++rows;
    last = line;
  }
  EXPECT_EQ(rows, a["tick"].get<int>() + 1);
  EXPECT_NEAR(std::stod(last.substr(0, last.find(','))), t_stop, 1e-9);
}

TEST(RunFolder, KilledRunLeavesThePreviousRunAndTheNextRunCleansUp) {
  TempDir dir;
  const fs::path out = dir.path() / "out";
  const std::string run =
      Tocsim() + " run " + WriteWorld(dir, "w", "0.05") + " -q --out " + out.string();
  ASSERT_EQ(Shell(run).exit_code, 0);
  const std::string summary = ReadFile(out / "summary.json");
  const pid_t pid =
      Spawn(Tocsim() + " run " + WriteWorld(dir, "long", "100000") + " -q --out " + out.string());
  ASSERT_TRUE(WaitFor([&] { return HasStaging(dir.path()); }));
  ::kill(pid, SIGKILL);
  ::waitpid(pid, nullptr, 0);
  EXPECT_EQ(ReadFile(out / "summary.json"), summary);  // the old run is still whole
  EXPECT_TRUE(HasStaging(dir.path()));                 // SIGKILL cannot clean up ...
  ASSERT_EQ(Shell(run).exit_code, 0);
  EXPECT_FALSE(HasStaging(dir.path()));  // ... the next run does
  EXPECT_EQ(Listing(dir.path()), "long.yaml out w.yaml ");
}

TEST(RunFolder, WriteFailureLeavesThePreviousRunAsItWas) {
  TempDir dir;
  const fs::path out = dir.path() / "out";
  const std::string world = WriteWorld(dir, "w", "0.5");
  ASSERT_EQ(Shell(Tocsim() + " run " + world + " -q --out " + out.string()).exit_code, 0);
  const std::string summary = ReadFile(out / "summary.json");
  // a file-size limit makes the trace write fail as a full disk would (EFBIG, SIGXFSZ ignored)
  const Outcome o = Shell("trap '' XFSZ; ulimit -f 64; " + Tocsim() + " run " + world +
                          " -q --duration 0.4 --out " + out.string());
  EXPECT_EQ(o.exit_code, 1) << o.output;
  EXPECT_NE(o.output.find("failed"), std::string::npos) << o.output;
  EXPECT_EQ(ReadFile(out / "summary.json"), summary);
  EXPECT_EQ(Listing(dir.path()), "out w.yaml ");
}

TEST(RunFolder, RerunKeepsAVideoAndPlotsInTheFolder) {
  TempDir dir;
  const fs::path out = dir.path() / "out";
  const std::string run =
      Tocsim() + " run " + WriteWorld(dir, "w", "0.05") + " -q --out " + out.string();
  ASSERT_EQ(Shell(run).exit_code, 0);
  dir.Write("out/video.mp4", "not really a video");
  ASSERT_EQ(Shell(run).exit_code, 0);
  EXPECT_EQ(ReadFile(out / "video.mp4"), "not really a video");
  EXPECT_EQ(Listing(out), "robot.urdf summary.json trace.csv video.mp4 world.yaml ");
}

TEST(RunFolder, WorldFileThatIsAFifoIsRefusedAtOnce) {
  TempDir dir;
  const std::string fifo = (dir.path() / "w.yaml").string();
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  const Outcome o = Shell("timeout 20 " + Tocsim() + " run " + fifo + " -q --out " +
                          (dir.path() / "out").string());
  EXPECT_EQ(o.exit_code, 2) << o.output;
  EXPECT_NE(o.output.find("is a FIFO, not a regular file"), std::string::npos) << o.output;
}

TEST(RunFolder, DevZeroIsRefusedAtOnce) {
  TempDir dir;
  const Outcome o =
      Shell("timeout 20 " + Tocsim() + " run /dev/zero -q --out " + (dir.path() / "out").string());
  EXPECT_EQ(o.exit_code, 2) << o.output;
  EXPECT_EQ(Listing(dir.path()), "");
}

}  // namespace
}  // namespace tocsim::app
