// The Slurm backend against a real cluster (scripts/slurm-local.sh, started by the ctest fixture
// `slurm_cluster`; label `slurm`). The array tasks run a stand-in for tocsim that records which run
// it was given, so these tests see exactly what Slurm ran.
#include <gtest/gtest.h>

#include <cstdlib>
#include <set>
#include <string>

#include "app/slurm_backend.h"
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

// RunOnSlurm: submits what is pending, waits, then gathers; --no-wait returns before the gather
TEST_F(SlurmCluster, RunOnSlurmGathersOnceTheArrayEnded) {
  SlurmSweep sweep{"t", job_.sweep_dir, 4, {0, 1, 3}, job_.tocsim};
  int gathers = 0;
  std::set<std::string> ran_at_gather;
  auto gather = [&] {
    ++gathers;
    ran_at_gather = Ran();
    return 7;
  };
  EXPECT_EQ(RunOnSlurm(sweep, options_, true, gather), 7) << "the gather's exit code";
  EXPECT_EQ(gathers, 1);
  EXPECT_EQ(ran_at_gather, (std::set<std::string>{"0", "1", "3"}));

  sweep.pending_runs = {};
  EXPECT_EQ(RunOnSlurm(sweep, options_, true, gather), 7) << "nothing pending: only the gather";
  EXPECT_EQ(gathers, 2);

  options_.wait = false;
  sweep.pending_runs = {2};
  EXPECT_EQ(RunOnSlurm(sweep, options_, true, gather), 0);
  EXPECT_EQ(gathers, 2) << "--no-wait does not gather";
}

TEST_F(SlurmCluster, RunOnSlurmWithoutSbatchIsBadInputAndSubmitsNothing) {
  const std::string path = std::getenv("PATH");
  setenv("PATH", (dir_.path() / "empty").c_str(), 1);
  SlurmSweep sweep{"t", job_.sweep_dir, 1, {0}, job_.tocsim};
  const int code = RunOnSlurm(sweep, options_, true, [] { return 0; });
  setenv("PATH", path.c_str(), 1);
  EXPECT_EQ(code, 2);
  EXPECT_FALSE(std::filesystem::exists(job_.sweep_dir / "slurm"));
}

}  // namespace
}  // namespace tocsim::app
