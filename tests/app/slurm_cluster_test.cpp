// The Slurm backend against a real cluster (scripts/slurm-local.sh, started by the ctest fixture
// `slurm_cluster`; label `slurm`). The array tasks run a stand-in for tocsim that records which run
// it was given, so these tests see exactly what Slurm ran.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <set>
#include <string>
#include <thread>

#include <gtest/gtest.h>
#include <sys/wait.h>

#include "app/slurm_backend.h"
#include "app/sweep.h"
#include "io/sweep_reader.h"
#include "test_util.h"

namespace tocsim::app {
namespace {

// a stand-in for `tocsim sweep DIR --task RUN`: touches DIR/ran/RUN, fails for run 5
constexpr const char* kFakeTocsim = R"(#!/bin/sh
mkdir -p "$2/ran" && touch "$2/ran/$4"
[ "$4" != 5 ]
)";

// a wait long enough for a handful of one-line tasks on one node, short enough to fail a hang
constexpr double kWaitTimeoutS = 60.0;

class SlurmCluster : public ::testing::Test {
 protected:
  void SetUp() override {
    if (std::getenv("SLURM_CONF") == nullptr) GTEST_SKIP() << "no cluster (SLURM_CONF unset)";
    const std::string fake = dir_.Write("bin/tocsim", kFakeTocsim);
    std::filesystem::permissions(fake, std::filesystem::perms::owner_all);
    job_ = ArrayJob{"tocsim-test", fake, dir_.path() / "sweep", 1001};
    options_.wait_timeout_s = kWaitTimeoutS;
  }

  std::set<std::string> Ran() const {
    std::set<std::string> runs;
    for (const auto& e : std::filesystem::directory_iterator(job_.sweep_dir / "ran")) {
      runs.insert(e.path().filename().string());
    }
    return runs;
  }

  testing::TempDir dir_;
  ArrayJob job_;
  SlurmOptions options_;
};

TEST_F(SlurmCluster, EveryRunOfTheMapRunsOnceAndAFailedTaskDoesNotHang) {
  options_.max_parallel = 2;
  const core::Result<std::vector<std::string>> ids = SubmitArray(job_, {2, 5, 7}, options_);
  ASSERT_TRUE(ids.ok()) << ids.error().ToString();
  ASSERT_EQ(ids->size(), 1u);
  const core::Result<ArrayProgress> p = WaitForArrays(ids.value(), 3, options_, true);
  ASSERT_TRUE(p.ok()) << p.error().ToString();
  EXPECT_EQ(p->completed, 2u);
  EXPECT_EQ(p->failed, 1u) << "run 5's task exits 1";
  EXPECT_EQ(Ran(), (std::set<std::string>{"2", "5", "7"}));
  EXPECT_EQ(testing::ReadFile(job_.sweep_dir / "slurm" / "job_ids.txt"), ids->front() + "\n");
}

// arrays beyond MaxArraySize are chained with afterany, so the failed run 5 in the first array
// does not leave the others pending forever (the afterok pitfall)
TEST_F(SlurmCluster, ChainedArraysAllRunPastAFailure) {
  job_.max_array_size = 2;
  const core::Result<std::vector<std::string>> ids = SubmitArray(job_, {5, 1, 3, 4, 9}, options_);
  ASSERT_TRUE(ids.ok()) << ids.error().ToString();
  EXPECT_EQ(ids->size(), 3u);
  const core::Result<ArrayProgress> p = WaitForArrays(ids.value(), 5, options_, true);
  ASSERT_TRUE(p.ok()) << p.error().ToString();
  EXPECT_EQ(p->completed + p->failed, 5u);
  EXPECT_EQ(Ran(), (std::set<std::string>{"1", "3", "4", "5", "9"}));
}

TEST_F(SlurmCluster, AHeldArrayEndsTheWaitInsteadOfHanging) {
  options_.sbatch_args = {"--hold"};
  const core::Result<std::vector<std::string>> ids = SubmitArray(job_, {0, 1}, options_);
  ASSERT_TRUE(ids.ok()) << ids.error().ToString();
  const core::Result<ArrayProgress> p = WaitForArrays(ids.value(), 2, options_, true);
  RunProgramCaptured({"scancel", ids->front()});
  ASSERT_TRUE(p.ok()) << p.error().ToString();
  ASSERT_FALSE(p->stuck.empty());
  EXPECT_NE(p->stuck[0].find("JobHeldUser"), std::string::npos) << p->stuck[0];
}

TEST_F(SlurmCluster, ARefusedSubmissionIsBadInputNamingSbatch) {
  options_.partition = "no-such-partition";
  const core::Result<std::vector<std::string>> ids = SubmitArray(job_, {0}, options_);
  ASSERT_FALSE(ids.ok());
  EXPECT_EQ(ids.error().exit_code(), 2);
  EXPECT_NE(ids.error().message.find("sbatch refused"), std::string::npos) << ids.error().message;
  EXPECT_NE(ids.error().message.find("partition"), std::string::npos) << ids.error().message;
}

// a tocsim stand-in for RunSlurm's tasks: run 1 dies without a run folder, as a task that Slurm
// kills at its time limit does; run 0 ends well without one, as a task scancelled while pending
// does not even start: both are failed runs once the arrays have ended
constexpr const char* kDyingTocsim = R"(#!/bin/sh
[ "$4" != 1 ] || kill -KILL $$
)";

TEST_F(SlurmCluster, ATaskSlurmEndedWithoutARunFolderBecomesAFailedRun) {
  const std::string world = (testing::SourceDir() / "worlds/six_robots.yaml").string();
  const std::string file =
      dir_.Write("s.yaml", "world: " + world + "\naxes:\n  tau_max: [0.02, 0.05]\n");
  core::Result<io::SweepSpec> spec = io::ReadSweepFile(file);
  ASSERT_TRUE(spec.ok()) << spec.error().ToString();
  SweepLaunch launch;
  launch.dir = dir_.path() / "sweep";
  launch.spec = spec.value();
  launch.runs = {0, 1};
  launch.quiet = true;
  launch.slurm = options_;
  launch.slurm.task_binary = dir_.Write("bin/dying", kDyingTocsim);
  std::filesystem::permissions(launch.slurm.task_binary, std::filesystem::perms::owner_all);
  const core::Status s = RunSlurm(launch);
  ASSERT_TRUE(s.ok()) << s.error().ToString();
  const std::string lost = testing::ReadFile(RunFolder(launch.dir, launch.spec, 0) / "error.txt");
  EXPECT_NE(lost.find("ended without writing its run folder"), std::string::npos) << lost;
  const std::string error = testing::ReadFile(RunFolder(launch.dir, launch.spec, 1) / "error.txt");
  EXPECT_NE(error.find("slurm task "), std::string::npos) << error;
  EXPECT_NE(error.find(" ended FAILED"), std::string::npos) << error;
  EXPECT_NE(error.find("slurm/logs/"), std::string::npos) << error;
}

// the same 4-run sweep on the local backend and on the cluster, timed for the overhead per run
class SlurmSweep : public SlurmCluster {
 protected:
  void SetUp() override {
    SlurmCluster::SetUp();
    const std::string world = (testing::SourceDir() / "worlds/six_robots.yaml").string();
    sweep_file_ =
        dir_.Write("study.yaml", "name: study\nworld: " + world +
                                     "\naxes:\n  tau_max: [0.02, 0.05]\n  engine: [ideal]\n"
                                     "seeds: 2\n");
  }

  // runs `tocsim ARGS`, returns the exit code and the wall time (s)
  std::pair<int, double> Tocsim(const std::string& args) const {
    const auto start = std::chrono::steady_clock::now();
    const std::string cmd = std::string(TOCSIM_BINARY) + " " + args + " > '" +
                            (dir_.path() / "log.txt").string() + "' 2>&1";
    const int status = std::system(cmd.c_str());
    const double wall_s =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, wall_s};
  }
  std::string Log() const { return testing::ReadFile(dir_.path() / "log.txt"); }
  std::string Out(const char* name) const { return (dir_.path() / name).string(); }

  std::string sweep_file_;
};

TEST_F(SlurmSweep, SweepCsvEqualsTheLocalBackendsByteForByte) {
  const auto [local_code, local_s] =
      Tocsim("sweep " + sweep_file_ + " --out " + Out("local") + " -j 2 -q --no-plots");
  ASSERT_EQ(local_code, 0) << Log();
  const auto [slurm_code, slurm_s] =
      Tocsim("sweep " + sweep_file_ + " --out " + Out("slurm") +
             " --backend slurm --max-parallel 2 --wait-timeout 120 -q --no-plots");
  ASSERT_EQ(slurm_code, 0) << Log();
  const std::string local_csv = testing::ReadFile(dir_.path() / "local" / "sweep.csv");
  EXPECT_EQ(std::count(local_csv.begin(), local_csv.end(), '\n'), 5) << "a header and 4 runs\n"
                                                                     << local_csv;
  EXPECT_EQ(testing::ReadFile(dir_.path() / "slurm" / "sweep.csv"), local_csv);
  EXPECT_NE(
      testing::ReadFile(dir_.path() / "slurm" / "slurm" / "array.sbatch").find("--array=0-3%2"),
      std::string::npos);
  std::printf("4 runs: local -j 2 %.2f s, slurm --max-parallel 2 %.2f s: %.2f s more per run\n",
              local_s, slurm_s, (slurm_s - local_s) / 4.0);
}

// a sweep named with a space and a quote, into a folder with a space and a '%' (one of sbatch's
// filename patterns): every task runs and writes its log where the script says
TEST_F(SlurmSweep, NamesAndFoldersWithSpacesAndPercentSignsSubmit) {
  const std::string world = (testing::SourceDir() / "worlds/six_robots.yaml").string();
  const std::string file = dir_.Write(
      "odd.yaml", "name: my study's 100%\nworld: " + world + "\naxes:\n  tau_max: [0.02, 0.05]\n");
  const std::string out = Out("my 50%d sweep");
  ASSERT_EQ(Tocsim("sweep " + file + " --out '" + out +
                   "' --backend slurm --wait-timeout 120 -q --no-plots")
                .first,
            0)
      << Log();
  const std::string csv = testing::ReadFile(std::filesystem::path(out) / "sweep.csv");
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 3) << csv;
  EXPECT_EQ(csv.find("failed"), std::string::npos) << csv;
  std::size_t logs = 0;
  for (const auto& e :
       std::filesystem::directory_iterator(std::filesystem::path(out) / "slurm" / "logs"))
    logs += e.path().extension() == ".out";
  EXPECT_EQ(logs, 2u) << "one log per task, %A_%a expanded";
}

TEST_F(SlurmSweep, NoWaitSubmitsThenGatherAggregates) {
  const auto [code, wall_s] =
      Tocsim("sweep " + sweep_file_ + " --out " + Out("s") + " --backend slurm --no-wait");
  ASSERT_EQ(code, 0) << Log();
  EXPECT_NE(Log().find("tocsim sweep --gather"), std::string::npos) << Log();
  EXPECT_FALSE(std::filesystem::exists(dir_.path() / "s" / "sweep.csv")) << "nothing gathered yet";
  std::vector<std::string> ids = {testing::ReadFile(dir_.path() / "s" / "slurm" / "job_ids.txt")};
  ids[0].pop_back();  // the newline
  ASSERT_TRUE(WaitForArrays(ids, 4, options_, true).ok());
  ASSERT_EQ(Tocsim("sweep --gather " + Out("s") + " -q --no-plots").first, 0) << Log();
  ASSERT_EQ(Tocsim("sweep " + sweep_file_ + " --out " + Out("local") + " -q --no-plots").first, 0)
      << Log();
  EXPECT_EQ(testing::ReadFile(dir_.path() / "s" / "sweep.csv"),
            testing::ReadFile(dir_.path() / "local" / "sweep.csv"));
  // everything is done: running it again submits nothing
  ASSERT_EQ(
      Tocsim("sweep " + sweep_file_ + " --out " + Out("s") + " --backend slurm --no-plots").first,
      0)
      << Log();
  EXPECT_EQ(testing::ReadFile(dir_.path() / "s" / "slurm" / "job_ids.txt"), ids[0] + "\n");
}

// batched: 4 runs in 2 tasks of 3 and 1 runs, each task on 2 cores, the same bytes as local
TEST_F(SlurmSweep, BatchedTasksGiveTheLocalBackendsSweepCsv) {
  ASSERT_EQ(Tocsim("sweep " + sweep_file_ + " --out " + Out("local") + " -q --no-plots").first, 0)
      << Log();
  const auto [code, wall_s] =
      Tocsim("sweep " + sweep_file_ + " --out " + Out("batched") +
             " --backend slurm --runs-per-task 3 --cpus-per-task 2 --wait-timeout 120 --no-plots");
  ASSERT_EQ(code, 0) << Log();
  EXPECT_NE(Log().find("submitted 4 runs in 2 tasks"), std::string::npos) << Log();
  EXPECT_EQ(Log().find('\r'), std::string::npos) << "progress into a file is whole lines";
  EXPECT_EQ(testing::ReadFile(dir_.path() / "batched" / "sweep.csv"),
            testing::ReadFile(dir_.path() / "local" / "sweep.csv"));
  EXPECT_EQ(testing::ReadFile(dir_.path() / "batched" / "slurm" / "tasks.txt"), "0 1 2\n3\n");
  std::printf("4 runs in 2 batched tasks: %.2f s\n", wall_s);
}

// --task-time: no run is done yet, so one is timed here first; the other three then fit in one
// task of a minute, and the sweep is the local backend's
TEST_F(SlurmSweep, ATaskTimeBatchesFromARunTimedFirst) {
  ASSERT_EQ(Tocsim("sweep " + sweep_file_ + " --out " + Out("local") + " -q --no-plots").first, 0)
      << Log();
  ASSERT_EQ(Tocsim("sweep " + sweep_file_ + " --out " + Out("timed") +
                   " --backend slurm --task-time 60 --wait-timeout 120 --no-plots")
                .first,
            0)
      << Log();
  EXPECT_NE(Log().find("timing run 0 here"), std::string::npos) << Log();
  EXPECT_EQ(testing::ReadFile(dir_.path() / "timed" / "slurm" / "tasks.txt"), "1 2 3\n");
  EXPECT_EQ(testing::ReadFile(dir_.path() / "timed" / "sweep.csv"),
            testing::ReadFile(dir_.path() / "local" / "sweep.csv"));
}

// a task cancelled in the middle of its batch: the runs it finished are whole run folders, the
// one it was running leaves none, and the same sweep run again does only that one
TEST_F(SlurmSweep, ATaskCancelledMidBatchLeavesWholeRunFoldersAndARerunFinishesIt) {
  const std::string world = (testing::SourceDir() / "worlds/six_robots.yaml").string();
  // run 2, on Bullet for 60 s, takes seconds: long enough to be cancelled while it runs
  const std::string file =
      dir_.Write("slow.yaml", "name: slow\nworld: " + world +
                                  "\nkeep: summary\naxes:\n  engine: [bullet]\n  duration: [0.1, "
                                  "0.2, 60]\n");
  const std::filesystem::path out = dir_.path() / "slow";
  ASSERT_EQ(Tocsim("sweep " + file + " --out " + out.string() +
                   " --backend slurm --runs-per-task 3 --no-wait -q")
                .first,
            0)
      << Log();
  std::string id = testing::ReadFile(out / "slurm" / "job_ids.txt");
  id.pop_back();
  const auto done = [&](const char* run) {
    return std::filesystem::exists(out / "runs" / run / "summary.json");
  };
  const auto start = std::chrono::steady_clock::now();
  while (!(done("0000") && done("0001")) &&
         std::chrono::steady_clock::now() - start < std::chrono::seconds(60)) {
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  ASSERT_TRUE(done("0000") && done("0001")) << "the batch's first two runs did not finish";
  RunProgramCaptured({"scancel", id});
  ASSERT_TRUE(WaitForArrays({id}, 1, options_, true).ok());
  EXPECT_FALSE(std::filesystem::exists(out / "runs" / "0002")) << "the cancelled run left a folder";
  for (const auto& e : std::filesystem::directory_iterator(out / "runs")) {
    const std::string name = e.path().filename().string();
    if (name[0] == '.') continue;  // a dead task's temporaries, removed by the next sweep
    EXPECT_TRUE(std::filesystem::exists(e.path() / "summary.json")) << name << " is not whole";
  }
  const std::uint64_t first = FolderId(out / "runs" / "0000");
  ASSERT_EQ(Tocsim("sweep " + file + " --out " + out.string() +
                   " --backend slurm --runs-per-task 3 --wait-timeout 120 -q --no-plots")
                .first,
            0)
      << Log();
  EXPECT_EQ(testing::ReadFile(out / "slurm" / "tasks.txt"), "2\n") << "only the cancelled run";
  EXPECT_EQ(FolderId(out / "runs" / "0000"), first) << "a finished run was run again";
  const std::string csv = testing::ReadFile(out / "sweep.csv");
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 4) << csv;
  EXPECT_EQ(csv.find("failed"), std::string::npos) << csv;
  for (const auto& e : std::filesystem::directory_iterator(out / "runs"))
    EXPECT_NE(e.path().filename().string()[0], '.') << "temporaries left: " << e.path();
}

}  // namespace
}  // namespace tocsim::app
