// `tocsim sweep` end to end on the ideal engine with short runs: validation before anything is
// written, identical sweep.csv for -j 1 and -j 2, resume after an interruption, failed runs as
// rows.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <string>

#include <fcntl.h>
#include <gtest/gtest.h>
#include <sys/file.h>
#include <sys/wait.h>
#include <unistd.h>

#include "app/student_t.h"
#include "test_util.h"

namespace tocsim::app {
namespace {

namespace fs = std::filesystem;

using testing::RunTocsim;

std::string World() { return (testing::SourceDir() / "worlds/six_robots.yaml").string(); }

// 8 runs of 0.2 s simulated: 2 tau_max x 2 laws x 2 seeds, with speed noise so seeds differ
std::string SweepText() {
  return "name: t\n"
         "world: " +
         World() +
         "\n"
         "axes:\n"
         "  tau_max: [0.02, 0.05]\n"
         "  controller.law: [timeopt, timeopt-local]\n"
         "  duration: [0.2]\n"
         "  noise.speed_std: [0.02]\n"
         "seeds: 2\n";
}

std::size_t RunFolders(const fs::path& runs) {
  std::size_t n = 0;
  for (const auto& e : fs::directory_iterator(runs)) n += e.path().filename().string()[0] != '.';
  return n;
}

bool AnyHidden(const fs::path& runs) {
  for (const auto& e : fs::directory_iterator(runs)) {
    if (e.path().filename().string()[0] == '.') return true;
  }
  return false;
}

TEST(Sweep, OneAndTwoProcessesGiveTheSameCsv) {
  testing::TempDir dir;
  const std::string sweep = dir.Write("s.yaml", SweepText());
  std::string out;
  ASSERT_EQ(RunTocsim("sweep " + sweep + " -q --no-plots -j 1 --out " + (dir.path() / "a").string(),
                      &out),
            0)
      << out;
  ASSERT_EQ(RunTocsim("sweep " + sweep + " -q --no-plots -j 2 --out " + (dir.path() / "b").string(),
                      &out),
            0)
      << out;
  const std::string a = testing::ReadFile(dir.path() / "a/sweep.csv");
  EXPECT_EQ(a, testing::ReadFile(dir.path() / "b/sweep.csv"));
  // header plus one row per run, numbered in order; the seeds give different noise
  EXPECT_EQ(std::count(a.begin(), a.end(), '\n'), 9);
  EXPECT_EQ(
      a.rfind("run,tau_max,controller.law,duration,noise.speed_std,seed,status,convergence_time,",
              0),
      0u)
      << a;
  EXPECT_NE(a.find("\n7,0.05,timeopt-local,0.2,0.02,2,ok,"), std::string::npos) << a;
  EXPECT_EQ(RunFolders(dir.path() / "a/runs"), 8u);
  EXPECT_TRUE(fs::exists(dir.path() / "a/runs/0007/trace.csv"));
  EXPECT_NE(testing::ReadFile(dir.path() / "a/runs/0000/trace.csv"),
            testing::ReadFile(dir.path() / "a/runs/0001/trace.csv"));
  const std::string md = testing::ReadFile(dir.path() / "a/sweep.md");
  EXPECT_NE(md.find("| 0.05 | timeopt-local | 0.2 | 0.02 | 2 | 0 | 2 |"), std::string::npos) << md;
  EXPECT_NE(md.find("; 8 runs (4 points x 2 seeds): 8 ok, 0 failed."), std::string::npos) << md;
}

TEST(Sweep, RunFolderRepeatsWithTocsimRun) {
  testing::TempDir dir;
  const std::string sweep = dir.Write("s.yaml", SweepText());
  std::string out;
  ASSERT_EQ(
      RunTocsim("sweep " + sweep + " -q --no-plots --out " + (dir.path() / "a").string(), &out), 0)
      << out;
  ASSERT_EQ(RunTocsim("run " + (dir.path() / "a/runs/0005/world.yaml").string() + " -q --out " +
                          (dir.path() / "r").string(),
                      &out),
            0)
      << out;
  EXPECT_EQ(testing::ReadFile(dir.path() / "r/trace.csv"),
            testing::ReadFile(dir.path() / "a/runs/0005/trace.csv"));
}

TEST(Sweep, BadPointIsRefusedBeforeAnythingIsWritten) {
  testing::TempDir dir;
  const std::string sweep = dir.Write(
      "s.yaml",
      "world: " + World() + "\naxes:\n  controller.law: [timeopt]\n  tau_max: [0.02, 0.05, -1]\n");
  std::string out;
  EXPECT_EQ(RunTocsim("sweep " + sweep + " -q --out " + (dir.path() / "a").string(), &out), 2);
  EXPECT_EQ(out, sweep + ":4: error: axes.tau_max[2]: tau_max: must be positive, got -1\n");
  EXPECT_FALSE(fs::exists(dir.path() / "a"));
  // an unknown law is caught too, before any run
  dir.Write("s.yaml", "world: " + World() + "\naxes:\n  controller.law: [timeopt, fastest]\n");
  EXPECT_EQ(RunTocsim("sweep " + sweep + " -q --out " + (dir.path() / "a").string(), &out), 2);
  EXPECT_NE(out.find(":3: error: axes.controller.law[1]: controller.law: unknown law 'fastest'"),
            std::string::npos)
      << out;
  EXPECT_FALSE(fs::exists(dir.path() / "a"));
}

// the rule for refused input: sbatch refusing the array (here a fake sbatch that always
// refuses) exits 2 and leaves no sweep folder; into an existing sweep folder it adds nothing
TEST(Sweep, ASubmitSbatchRefusesLeavesNothingBehind) {
  testing::TempDir dir;
  const std::string sbatch =
      dir.Write("bin/sbatch",
                "#!/bin/sh\necho 'sbatch: error: invalid partition specified: nope' >&2\nexit 1\n");
  fs::permissions(sbatch, fs::perms::owner_all);
  const std::string sweep =
      dir.Write("s.yaml", "name: t\nworld: " + World() + "\naxes:\n  duration: [0.02]\nseeds: 2\n");
  const std::string slurm = "PATH=" + (dir.path() / "bin").string() + ":$PATH " TOCSIM_BINARY +
                            std::string(" sweep ") + sweep + " -q --backend slurm --out ";
  std::string out;
  const fs::path fresh = dir.path() / "fresh";
  EXPECT_EQ(testing::RunCommand(slurm + fresh.string(), &out), 2);
  EXPECT_NE(out.find("sbatch refused the job array: sbatch: error: invalid partition"),
            std::string::npos)
      << out;
  EXPECT_FALSE(fs::exists(fresh));
  // a sweep folder that a local sweep wrote: the refused submit leaves it as it was
  const fs::path done = dir.path() / "done";
  ASSERT_EQ(RunTocsim("sweep " + sweep + " -q --no-plots --out " + done.string()), 0);
  const std::string csv = testing::ReadFile(done / "sweep.csv");
  const std::string md = testing::ReadFile(done / "sweep.md");
  EXPECT_NE(md.find("; 2 runs (1 point x 2 seeds): 2 ok"), std::string::npos) << md;
  EXPECT_EQ(testing::RunCommand(slurm + done.string() + " --force", &out), 2) << out;
  EXPECT_FALSE(fs::exists(done / "slurm"));
  EXPECT_EQ(testing::ReadFile(done / "sweep.csv"), csv);
}

TEST(Sweep, ResumeRunsOnlyWhatIsMissing) {
  testing::TempDir dir;
  const std::string sweep = dir.Write("s.yaml", SweepText());
  const fs::path a = dir.path() / "a", b = dir.path() / "b";
  std::string out;
  ASSERT_EQ(RunTocsim("sweep " + sweep + " -q --no-plots -j 2 --out " + a.string(), &out), 0)
      << out;
  const std::string reference = testing::ReadFile(a / "sweep.csv");
  // a finished copy, then one run damaged and one whose world no longer matches the point
  fs::copy(a, b, fs::copy_options::recursive);
  std::ofstream(b / "runs/0003/summary.json") << "{\"trunc";
  {
    std::string w = testing::ReadFile(b / "runs/0006/world.yaml");
    std::ofstream(b / "runs/0006/world.yaml") << w << "# changed\n";
  }
  ASSERT_EQ(RunTocsim("sweep " + sweep + " --no-plots -j 2 --out " + b.string(), &out), 0) << out;
  EXPECT_NE(out.find("8 runs, 6 done already, 2 to run"), std::string::npos) << out;
  EXPECT_EQ(testing::ReadFile(b / "sweep.csv"), reference);
  ASSERT_EQ(RunTocsim("sweep " + sweep + " --no-plots --force --out " + b.string(), &out), 0)
      << out;
  EXPECT_NE(out.find("0 done already, 8 to run"), std::string::npos) << out;
}

// runs made by another build of tocsim (a rebuilt or upgraded one) are not reused: their numbers
// need not be this build's; the same build reuses them
TEST(Sweep, RunsOfAnotherBuildAreRunAgain) {
  testing::TempDir dir;
  const std::string sweep = dir.Write("s.yaml", SweepText());
  const fs::path a = dir.path() / "a";
  std::string out;
  ASSERT_EQ(RunTocsim("sweep " + sweep + " -q --no-plots -j 2 --out " + a.string(), &out), 0)
      << out;
  const std::string build = testing::ReadFile(a / ".tocsim-build");
  ASSERT_EQ(build.size(), 17u) << build;  // 16 hex digits and a newline
  ASSERT_EQ(RunTocsim("sweep " + sweep + " --no-plots -j 2 --out " + a.string(), &out), 0) << out;
  EXPECT_NE(out.find("8 runs, 8 done already, 0 to run"), std::string::npos) << out;
  // the folder says another build made its runs: every run again, and the folder names this one
  std::ofstream(a / ".tocsim-build") << "0123456789abcdef\n";
  ASSERT_EQ(RunTocsim("sweep " + sweep + " --no-plots -j 2 --out " + a.string(), &out), 0) << out;
  EXPECT_NE(out.find("were not made by this build of tocsim"), std::string::npos) << out;
  EXPECT_NE(out.find("8 runs, 0 done already, 8 to run"), std::string::npos) << out;
  EXPECT_EQ(testing::ReadFile(a / ".tocsim-build"), build);
  // a folder from a tocsim that did not record its build is treated the same way
  fs::remove(a / ".tocsim-build");
  ASSERT_EQ(RunTocsim("sweep " + sweep + " --no-plots -j 2 --out " + a.string(), &out), 0) << out;
  EXPECT_NE(out.find("0 done already, 8 to run"), std::string::npos) << out;
}

TEST(Sweep, InterruptedSweepResumesWhereItStopped) {
  testing::TempDir dir;
  const std::string sweep = dir.Write("s.yaml", SweepText());
  const fs::path b = dir.path() / "b";
  std::string out;
  // interrupt as soon as the first run folder is in place, whatever the machine's speed
  const int rc = RunTocsim(
      "sweep " + sweep + " --no-plots -j 1 --out " + b.string() + " & pid=$!; i=0; until [ -d " +
          (b / "runs/0000").string() +
          " ] || [ $i -ge 600 ]; do sleep 0.05; i=$((i+1)); done; kill -INT $pid; wait $pid",
      &out);
  EXPECT_NE(rc, 0) << out;
  EXPECT_FALSE(AnyHidden(b / "runs")) << "no half-written run folder";
  const std::size_t done = RunFolders(b / "runs");
  ASSERT_EQ(RunTocsim("sweep " + sweep + " --no-plots -j 2 --out " + b.string(), &out), 0) << out;
  EXPECT_NE(out.find("8 runs, " + std::to_string(done) + " done already, " +
                     std::to_string(8 - done) + " to run"),
            std::string::npos)
      << out;
}

TEST(Sweep, AFailingRunIsARowNotACrash) {
  testing::TempDir dir;
  const std::string sweep =
      dir.Write("s.yaml", "world: " + World() +
                              "\naxes:\n  duration: [0.05]\n"
                              "  controller: [{law: timeopt}, {plugin: " COMPUTE_FAILS_PLUGIN
                              "}, {law: consensus}]\n");
  std::string out;
  EXPECT_EQ(RunTocsim("sweep " + sweep + " -q --no-plots -j 2 --out " + (dir.path() / "a").string(),
                      &out),
            1);
  EXPECT_NE(out.find("1 of 3 runs failed"), std::string::npos) << out;
  const std::string csv = testing::ReadFile(dir.path() / "a/sweep.csv");
  EXPECT_NE(csv.find("\n0,0.05,{law: timeopt},1,ok,"), std::string::npos) << csv;
  EXPECT_NE(csv.find("\n1,0.05,{plugin: "), std::string::npos) << csv;
  EXPECT_NE(csv.find(",1,failed,,,,,,,,error: the controller 'broken' failed"), std::string::npos)
      << csv;
  EXPECT_NE(csv.find("\n2,0.05,{law: consensus},1,ok,"), std::string::npos) << csv;
  EXPECT_TRUE(fs::exists(dir.path() / "a/runs/0001/error.txt"));
  // sweep.md says what varied and groups the failures by message
  const std::string md = testing::ReadFile(dir.path() / "a/sweep.md");
  EXPECT_NE(md.find("Varied: `duration` (0.05); `controller` ({law: timeopt}, {plugin: "),
            std::string::npos)
      << md;
  EXPECT_NE(md.find("Failed runs by message:\n\n- 1 run (0001): error: the controller 'broken' "
                    "failed"),
            std::string::npos)
      << md;
  EXPECT_EQ(md.find("Drawn at random"), std::string::npos) << md;
}

// T* of six_robots.yaml is 0.167 s: a 0.1 s run cannot converge, a 0.4 s one does
TEST(Sweep, ARunThatHasNotConvergedIsRunAgainLongerUpToTheCap) {
  testing::TempDir dir;
  // a variant's keys are checked by the world reader, at their line
  const std::string sweep =
      dir.Write("s.yaml", "world: " + World() +
                              "\naxes:\n  law:\n    fast: {controller.law: timeopt}\n"
                              "    bad:\n      controller.lw: timeopt\n");
  std::string out;
  EXPECT_EQ(RunTocsim("sweep " + sweep + " -q --out " + (dir.path() / "x").string(), &out), 2);
  EXPECT_NE(out.find(":6: error: axes.law.bad: controller.lw: unknown key (did you mean 'law'?)"),
            std::string::npos)
      << out;
  EXPECT_FALSE(fs::exists(dir.path() / "x"));
  dir.Write("s.yaml", "world: " + World() +
                          "\naxes:\n  duration: [0.1]\n  tau_max: [0.02, 0.001]\n"
                          "extend: {factor: 4, max_duration: 1}\n");
  const fs::path a = dir.path() / "a";
  ASSERT_EQ(RunTocsim("sweep " + sweep + " -q --no-plots --out " + a.string(), &out), 0) << out;
  // 0.1 s, then 0.4 s: converged
  const std::string s0 = testing::ReadFile(a / "runs/0000/summary.json");
  EXPECT_NE(s0.find("\"duration\": 0.4"), std::string::npos) << s0;
  EXPECT_EQ(s0.find("\"convergence_time\": null"), std::string::npos) << s0;
  // at a twentieth of the torque it never converges: 0.1, 0.4, then the cap
  const std::string s1 = testing::ReadFile(a / "runs/0001/summary.json");
  EXPECT_NE(s1.find("\"duration\": 1.0"), std::string::npos) << s1;
  EXPECT_NE(s1.find("\"convergence_time\": null"), std::string::npos) << s1;
  // an extended run is done: nothing runs again
  ASSERT_EQ(RunTocsim("sweep " + sweep + " --no-plots --out " + a.string(), &out), 0) << out;
  EXPECT_NE(out.find("2 runs, 2 done already, 0 to run"), std::string::npos) << out;
}

TEST(Sweep, TaskAndGatherOnAResolvedFolder) {
  testing::TempDir dir;
  const std::string sweep = dir.Write("s.yaml", SweepText());
  const fs::path a = dir.path() / "a";
  std::string out;
  ASSERT_EQ(RunTocsim("sweep " + sweep + " -q --no-plots --out " + a.string(), &out), 0) << out;
  const std::string reference = testing::ReadFile(a / "sweep.csv");
  fs::remove_all(a / "runs/0002");
  // a gather with a run missing is no result: exit 1, saying so
  ASSERT_EQ(RunTocsim("sweep --gather " + a.string() + " --no-plots", &out), 1) << out;
  EXPECT_NE(out.find("7 ok, 0 failed, 1 not finished"), std::string::npos) << out;
  EXPECT_NE(out.find("1 of 8 runs have no run folder"), std::string::npos) << out;
  ASSERT_EQ(RunTocsim("sweep " + a.string() + " --task 2", &out), 0) << out;
  ASSERT_EQ(RunTocsim("sweep --gather " + a.string() + " --no-plots -q", &out), 0) << out;
  EXPECT_EQ(testing::ReadFile(a / "sweep.csv"), reference);
  EXPECT_EQ(RunTocsim("sweep " + a.string() + " --task 8", &out), 2);
  EXPECT_NE(out.find("--task: run 8 does not exist (the sweep has 8 runs, 0 to 7)"),
            std::string::npos)
      << out;
}

// a task that ends without writing its run folder (a plugin calling exit(1)) is a failed row that
// says how it ended, and the sweep exits 1; an older folder of the run is not taken for its result
TEST(Sweep, ATaskThatWritesNoFolderIsAFailedRow) {
  testing::TempDir dir;
  const std::string sweep =
      dir.Write("s.yaml", "world: " + World() +
                              "\naxes:\n  duration: [0.05]\n"
                              "  controller: [{law: timeopt}, {plugin: " EXITS_PLUGIN "}]\n");
  const fs::path a = dir.path() / "a";
  std::string out;
  EXPECT_EQ(RunTocsim("sweep " + sweep + " -q --no-plots -j 2 --out " + a.string(), &out), 1);
  EXPECT_NE(out.find("1 of 2 runs failed"), std::string::npos) << out;
  const std::string csv = testing::ReadFile(a / "sweep.csv");
  EXPECT_NE(csv.find(",failed,,,,,,,,error: the run exited with code 1 without writing its run "
                     "folder and printed nothing"),
            std::string::npos)
      << csv;
  EXPECT_FALSE(AnyHidden(a / "runs"));
  // --force runs it again: the failed folder of the last time does not count as this time's
  fs::remove(a / "runs/0001/error.txt");
  fs::copy(a / "runs/0000", a / "runs/0001", fs::copy_options::overwrite_existing);
  EXPECT_EQ(RunTocsim("sweep " + sweep + " -q --no-plots --force --out " + a.string(), &out), 1);
  EXPECT_NE(testing::ReadFile(a / "sweep.csv").find("\n1,0.05,{plugin: "), std::string::npos);
  EXPECT_TRUE(fs::exists(a / "runs/0001/error.txt"));
}

// a second sweep into a folder another one is writing is refused, naming the other's pid
TEST(Sweep, ASecondSweepIntoALockedFolderIsRefused) {
  testing::TempDir dir;
  const std::string sweep = dir.Write("s.yaml", SweepText());
  const fs::path a = dir.path() / "a";
  fs::create_directories(a);
  const int fd = ::open((a / ".sweep.lock").c_str(), O_RDWR | O_CREAT, 0644);
  ASSERT_GE(fd, 0);
  ASSERT_EQ(::flock(fd, LOCK_EX), 0);
  ASSERT_EQ(::write(fd, "4242", 4), 4);
  std::string out;
  EXPECT_EQ(RunTocsim("sweep " + sweep + " -q --no-plots --out " + a.string(), &out), 2);
  EXPECT_NE(out.find("error: --out: another tocsim sweep (pid 4242) is running into"),
            std::string::npos)
      << out;
  EXPECT_FALSE(fs::exists(a / "sweep.json")) << "nothing of the first sweep is touched";
  ::close(fd);
  ASSERT_EQ(RunTocsim("sweep " + sweep + " -q --no-plots --out " + a.string(), &out), 0) << out;
  EXPECT_FALSE(fs::exists(a / ".sweep.lock")) << "the lock goes with the sweep";
}

// a run folder that is not its point's (a hand-edited sweep.json) is a failed row, not a relabel
TEST(Sweep, GatherChecksEachRunFolderAgainstItsPoint) {
  testing::TempDir dir;
  const std::string sweep = dir.Write(
      "s.yaml", "world: " + World() + "\naxes:\n  duration: [0.05]\n  tau_max: [0.02, 0.05]\n");
  const fs::path a = dir.path() / "a";
  std::string out;
  ASSERT_EQ(RunTocsim("sweep " + sweep + " -q --no-plots --out " + a.string(), &out), 0) << out;
  std::string json = testing::ReadFile(a / "sweep.json");
  json.replace(json.rfind("\"0.05\""), 6, "\"0.07\"");  // the tau_max value, not the duration
  std::ofstream(a / "sweep.json") << json;
  EXPECT_EQ(RunTocsim("sweep --gather " + a.string() + " --no-plots -q", &out), 1) << out;
  const std::string csv = testing::ReadFile(a / "sweep.csv");
  EXPECT_NE(csv.find("\n0,0.05,0.02,"), std::string::npos) << csv;
  EXPECT_NE(csv.find("\n1,0.05,0.07,1,failed,"), std::string::npos) << csv;
  EXPECT_NE(csv.find("is not the world of this run's point"), std::string::npos) << csv;
}

// every attempt of `extend` is a world the reader accepts, checked before anything runs
TEST(Sweep, ExtendIsCheckedBeforeAnythingRuns) {
  testing::TempDir dir;
  const fs::path a = dir.path() / "a";
  std::string out;
  for (const auto& [extend, says] :
       {std::pair{"{factor: 1.0000000000000002, max_duration: 1}", "billions of attempts"},
        std::pair{"{factor: 2, max_duration: 0.2005}", "0.2005"},
        std::pair{"{factor: 10, max_duration: 1e7}", "extend"}}) {
    const std::string sweep = dir.Write(
        "s.yaml", "world: " + World() + "\naxes:\n  duration: [0.05]\nextend: " + extend + "\n");
    EXPECT_EQ(RunTocsim("sweep " + sweep + " -q --out " + a.string(), &out), 2) << extend;
    EXPECT_NE(out.find("s.yaml:4: error: extend"), std::string::npos) << out;
    EXPECT_NE(out.find(says), std::string::npos) << out;
    EXPECT_FALSE(fs::exists(a));
  }
}

// seeds drive the noise only: with none, two seeds are one run twice, and the sweep says so
TEST(Sweep, SeedsThatCannotChangeAnythingAreAWarning) {
  testing::TempDir dir;
  const std::string quiet =
      dir.Write("q.yaml", "name: q\nworld: " + World() + "\naxes:\n  duration: [0.05]\nseeds: 2\n");
  std::string out;
  ASSERT_EQ(
      RunTocsim("sweep " + quiet + " --no-plots -j 1 --out " + (dir.path() / "q").string(), &out),
      0)
      << out;
  EXPECT_NE(out.find("warning: the 2 seeds of each point cannot change anything"),
            std::string::npos)
      << out;
  EXPECT_NE(testing::ReadFile(dir.path() / "q/sweep.md").find("cannot change anything"),
            std::string::npos);
  // the same with speed noise: the seeds differ, no warning
  const std::string noisy = dir.Write("n.yaml", SweepText());
  ASSERT_EQ(
      RunTocsim("sweep " + noisy + " --no-plots -j 2 --out " + (dir.path() / "n").string(), &out),
      0)
      << out;
  EXPECT_EQ(out.find("cannot change anything"), std::string::npos) << out;
  EXPECT_EQ(testing::ReadFile(dir.path() / "n/sweep.md").find("cannot change anything"),
            std::string::npos);
}

// values drawn at random are something seeds change: no warning, and each seed draws its own
TEST(Sweep, SeedsThatDrawValuesAtRandomAreNotAWarning) {
  testing::TempDir dir;
  const std::string world = dir.Write(
      "w.yaml", "name: w\nrobot: " + (testing::SourceDir() / "models/burger/burger.urdf").string() +
                    "\ntau_max: 0.02\nduration: 0.05\ndt: 0.001\nreference: {v: 0.2, omega: 0.5}\n"
                    "robots: {count: 4, v: {uniform: [0, 0.2]}}\n");
  const std::string sweep =
      dir.Write("r.yaml", "name: r\nworld: " + world + "\naxes:\n  tau_max: [0.02]\nseeds: 2\n");
  std::string out;
  ASSERT_EQ(
      RunTocsim("sweep " + sweep + " --no-plots -j 1 --out " + (dir.path() / "r").string(), &out),
      0)
      << out;
  EXPECT_EQ(out.find("cannot change anything"), std::string::npos) << out;
  EXPECT_NE(testing::ReadFile(dir.path() / "r/runs/0000/world.yaml"),
            testing::ReadFile(dir.path() / "r/runs/0001/world.yaml"));
  // sweep.md names what was drawn and from which distribution
  const std::string md = testing::ReadFile(dir.path() / "r/sweep.md");
  EXPECT_NE(md.find("Varied: `tau_max` (0.02); seeds (`noise.seed`) 1, 2.\n"), std::string::npos)
      << md;
  EXPECT_NE(md.find("Drawn at random from each run's seed: `robots[].v` uniform [0, 0.2].\n"),
            std::string::npos)
      << md;
  EXPECT_EQ(md.find("Failed runs"), std::string::npos) << md;
}

// keep: summary: the run folders have no trace, and the gathered study is the one with traces
TEST(Sweep, KeepSummaryWritesNoTracesAndGathersTheSameStudy) {
  testing::TempDir dir;
  const std::string all = dir.Write("k.yaml", SweepText());
  const std::string summary = dir.Write("k2/k.yaml", SweepText() + "keep: summary\n");
  std::string out;
  ASSERT_EQ(
      RunTocsim("sweep " + all + " --no-plots -j 2 --out " + (dir.path() / "all").string(), &out),
      0)
      << out;
  ASSERT_EQ(
      RunTocsim("sweep " + summary + " --no-plots -j 2 --out " + (dir.path() / "sum").string(),
                &out),
      0)
      << out;
  for (const auto& e : fs::directory_iterator(dir.path() / "sum/runs")) {
    EXPECT_TRUE(fs::exists(e.path() / "summary.json")) << e.path();
    EXPECT_FALSE(fs::exists(e.path() / "trace.csv")) << e.path();
    EXPECT_FALSE(fs::exists(e.path() / "trace.h5")) << e.path();
  }
  EXPECT_TRUE(fs::exists(dir.path() / "all/runs/0000/trace.csv"));
  // timing.csv has each run's CPU time beside its wall time: on one thread, no more than it
  std::istringstream timing(testing::ReadFile(dir.path() / "all/timing.csv"));
  std::string line;
  std::getline(timing, line);
  EXPECT_EQ(line, "run,status,wall_s,cpu_s");
  int rows = 0;
  while (std::getline(timing, line)) {
    const std::size_t wall = line.find(",ok,") + 4, cpu = line.rfind(',') + 1;
    const double wall_s = std::stod(line.substr(wall)), cpu_s = std::stod(line.substr(cpu));
    EXPECT_GT(cpu_s, 0.0) << line;
    EXPECT_LE(cpu_s, wall_s + 0.01) << line;
    ++rows;
  }
  EXPECT_EQ(rows, 8);
  EXPECT_EQ(testing::ReadFile(dir.path() / "sum/sweep.csv"),
            testing::ReadFile(dir.path() / "all/sweep.csv"));
  // a gather again from the folder alone agrees
  ASSERT_EQ(RunTocsim("sweep --gather " + (dir.path() / "sum").string() + " --no-plots", &out), 0)
      << out;
  EXPECT_NE(out.find("8 ok, 0 failed; "), std::string::npos) << out;
  EXPECT_NE(out.find(" s of CPU time in the runs (timing.csv)"), std::string::npos) << out;
  EXPECT_EQ(testing::ReadFile(dir.path() / "sum/sweep.csv"),
            testing::ReadFile(dir.path() / "all/sweep.csv"));
  const std::string bad = dir.Write("b.yaml", SweepText() + "keep: traces\n");
  EXPECT_EQ(RunTocsim("sweep " + bad + " -q --out " + (dir.path() / "b").string(), &out), 2);
  EXPECT_NE(out.find("b.yaml:9: error: keep: expected all"), std::string::npos) << out;
}

// a sweep folder copied off the machine that ran it, its base world gone: the gather checks the
// runs against the folder's copy of the world and writes the same study
TEST(Sweep, GatherWorksOnAFolderCopiedElsewhere) {
  testing::TempDir dir;
  const std::string world =
      dir.Write("src/w.yaml",
                "name: w\nrobot: " + (testing::SourceDir() / "models/burger/burger.urdf").string() +
                    "\ntau_max: 0.02\nduration: 0.05\ndt: 0.001\nreference: {v: 0.2, omega: 0.5}\n"
                    "robots: {count: 3, v: {uniform: [0, 0.2]}}\n");
  const std::string sweep =
      dir.Write("src/s.yaml", "name: s\nworld: w.yaml\naxes:\n  tau_max: [0.02, 0.05]\nseeds: 2\n");
  std::string out;
  ASSERT_EQ(
      RunTocsim("sweep " + sweep + " --no-plots -j 2 --out " + (dir.path() / "s").string(), &out),
      0)
      << out;
  EXPECT_TRUE(fs::exists(dir.path() / "s/worlds/0.yaml"));
  fs::copy(dir.path() / "s", dir.path() / "moved", fs::copy_options::recursive);
  fs::rename(dir.path() / "src", dir.path() / "gone");
  ASSERT_EQ(RunTocsim("sweep --gather " + (dir.path() / "moved").string() + " --no-plots", &out), 0)
      << out;
  for (const char* file : {"sweep.csv", "sweep.md"}) {
    EXPECT_EQ(testing::ReadFile(dir.path() / "moved" / file),
              testing::ReadFile(dir.path() / "s" / file))
        << file;
  }
  // a run folder from another point is still caught
  fs::remove_all(dir.path() / "moved/runs/0000");
  fs::copy(dir.path() / "moved/runs/0003", dir.path() / "moved/runs/0000",
           fs::copy_options::recursive);
  EXPECT_EQ(RunTocsim("sweep --gather " + (dir.path() / "moved").string() + " --no-plots", &out), 1)
      << out;
  EXPECT_NE(testing::ReadFile(dir.path() / "moved/sweep.csv").find("is not the world of this run"),
            std::string::npos);
}

TEST(StudentT, QuantilesMatchTheTable) {
  // two-sided 95 % values from any t table
  EXPECT_NEAR(StudentTQuantile(0.95, 1), 12.7062, 1e-4);
  EXPECT_NEAR(StudentTQuantile(0.95, 4), 2.7764, 1e-4);
  EXPECT_NEAR(StudentTQuantile(0.95, 19), 2.0930, 1e-4);
  EXPECT_NEAR(StudentTQuantile(0.95, 100000), 1.9600, 1e-4);
  const MeanCi m = MeanWithCi({1.0, 2.0, 3.0});
  EXPECT_DOUBLE_EQ(m.mean, 2.0);
  EXPECT_NEAR(*m.half_width, 4.3027 * 1.0 / std::sqrt(3.0), 1e-4);
  EXPECT_FALSE(MeanWithCi({5.0}).half_width.has_value());
}

// the plots a paper can use: units on the axes, a log axis for a quantity spanning a decade, only
// the axes that vary in the key, T* beside t_c, t_c / T* against its bound 1, and E(t)/E0 as the
// mean over seeds with its band, which at t = 0 is exactly 1 (every run starts at E = E0)
TEST(SweepPlots, AxesHaveUnitsBoundsAndTheErrorBandOverSeeds) {
  testing::TempDir dir;
  const std::string sweep = dir.Write("s.yaml", "name: p\nworld: " + World() +
                                                    "\naxes:\n  tau_max: [0.005, 0.05]\n"
                                                    "  controller.law: [timeopt, timeopt-local]\n"
                                                    "  duration: [0.3]\n  noise.speed_std: [0.02]\n"
                                                    "seeds: 2\n");
  const fs::path a = dir.path() / "a";
  std::string out;
  ASSERT_EQ(RunTocsim("sweep " + sweep + " -q -j 2 --out " + a.string(), &out), 0) << out;
  const fs::path gp = a / "plots" / "gnuplot";
  for (const char* png : {"convergence_time_vs_tau_max.png", "optimality_ratio_vs_tau_max.png",
                          "relative_error.png"}) {
    EXPECT_GT(fs::file_size(a / "plots" / png), 1000u) << png;
  }
  const std::string tc = testing::ReadFile(gp / "convergence_time_vs_tau_max.gp");
  EXPECT_NE(tc.find("set xlabel \"tau_max (N m)\""), std::string::npos) << tc;
  EXPECT_NE(tc.find("set logscale x\n"), std::string::npos) << "0.005 to 0.05 is a decade\n" << tc;
  EXPECT_NE(tc.find("title \"T* (controller.law = timeopt)\""), std::string::npos) << tc;
  EXPECT_EQ(tc.find("duration ="), std::string::npos) << "an axis of one value is not in the key";
  const std::string ratio = testing::ReadFile(gp / "optimality_ratio_vs_tau_max.gp");
  EXPECT_NE(ratio.find("no law is faster"), std::string::npos) << ratio;
  // the log axis fits the means, not band edges at or below zero lifted to 1e-16
  const std::string band_gp = testing::ReadFile(gp / "relative_error.gp");
  EXPECT_NE(band_gp.find("set yrange ["), std::string::npos) << band_gp;
  EXPECT_EQ(band_gp.find("1e-16:"), std::string::npos) << band_gp;
  // the band: one block per point (4), rows "t mean lo hi" with lo <= mean <= hi, 1 1 1 at t = 0
  std::istringstream band(testing::ReadFile(gp / "relative_error.dat"));
  std::string line;
  int blocks = 0, rows = 0;
  bool first_row = false;
  while (std::getline(band, line)) {
    if (line.rfind("# tau_max", 0) == 0) {
      ++blocks;
      first_row = true;
      EXPECT_NE(line.find("(2 runs)"), std::string::npos) << line;
      continue;
    }
    if (line.empty() || line[0] == '#') continue;
    double t = 0, mean = 0, lo = 0, hi = 0;
    ASSERT_EQ(std::sscanf(line.c_str(), "%lf %lf %lf %lf", &t, &mean, &lo, &hi), 4) << line;
    EXPECT_LE(lo, mean) << line;
    EXPECT_LE(mean, hi) << line;
    if (first_row) {
      EXPECT_EQ(t, 0.0) << line;
      EXPECT_NEAR(mean, 1.0, 1e-12) << line;
      EXPECT_NEAR(hi - lo, 0.0, 1e-12) << line;
    }
    first_row = false;
    ++rows;
  }
  EXPECT_EQ(blocks, 4);
  EXPECT_GT(rows, 4 * 10);
}

}  // namespace
}  // namespace tocsim::app
