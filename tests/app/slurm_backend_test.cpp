// The Slurm backend's text in and out of Slurm, without a cluster: the array script (run through
// bash with a fake tocsim, as a Slurm task would run it), sbatch's command line, squeue's states.
#include "app/slurm_backend.h"

#include <algorithm>
#include <cstdlib>
#include <string>

#include <gtest/gtest.h>

#include "test_util.h"

namespace tocsim::app {
namespace {

ArrayJob Job(const std::filesystem::path& dir) {
  return ArrayJob{"tocsim-study", "/opt/tocsim bin/tocsim", dir, 1001};
}

TEST(SlurmScript, ArrayLineCoversEveryTaskWithTheThrottle) {
  SlurmOptions options;
  options.max_parallel = 3;
  const std::string s = ArrayScript(Job("/shared/sw"), options, 7);
  EXPECT_NE(s.find("#SBATCH --array=0-6%3\n"), std::string::npos) << s;
  EXPECT_EQ(s.rfind("#!/bin/bash\n", 0), 0u) << "sbatch needs the interpreter line first";
  options.max_parallel = 0;
  EXPECT_NE(ArrayScript(Job("/shared/sw"), options, 7).find("#SBATCH --array=0-6\n"),
            std::string::npos);
}

TEST(SlurmScript, FlagsBecomeDirectivesBeforeTheFirstCommand) {
  SlurmOptions options;
  options.partition = "short";
  options.time_limit = "00:10:00";
  options.sbatch_args = {"--mem=2G", "--account=proj"};
  const std::string s = ArrayScript(Job("/shared/sw"), options, 2);
  const std::size_t first_command = s.find("set -euo pipefail");
  for (const char* line : {"#SBATCH --partition=short\n", "#SBATCH --time=00:10:00\n",
                           "#SBATCH --mem=2G\n", "#SBATCH --account=proj\n"}) {
    const std::size_t at = s.find(line);
    ASSERT_NE(at, std::string::npos) << line << s;
    EXPECT_LT(at, first_command) << "sbatch stops reading #SBATCH at the first command: " << line;
  }
}

// the script as a task runs it: bash, SLURM_ARRAY_TASK_ID set, the offset as its argument; the
// "tocsim" it runs prints its arguments, so the test sees which run each index maps to
TEST(SlurmScript, EachIndexRunsItsRunFromTheTaskMap) {
  testing::TempDir dir;
  const std::string fake = dir.Write("bin/tocsim", "#!/bin/sh\necho \"$@\"\n");
  std::filesystem::permissions(fake, std::filesystem::perms::owner_all);
  ArrayJob job{"tocsim-study", fake, dir.path() / "sweep dir", 1001};
  dir.Write("sweep dir/slurm/tasks.txt", TaskMap(BatchRuns({3, 5, 8, 13}, 1)));
  const std::string script = dir.Write("sweep dir/slurm/array.sbatch", ArrayScript(job, {}, 2));
  auto run_index = [&](int index, int offset) {
    const std::string out = (dir.path() / "out.txt").string();
    const std::string cmd = "SLURM_ARRAY_TASK_ID=" + std::to_string(index) + " bash '" + script +
                            "' " + std::to_string(offset) + " > '" + out + "' 2>&1";
    const int status = std::system(cmd.c_str());
    return std::pair{status, testing::ReadFile(out)};
  };
  const std::string prefix = "sweep " + (dir.path() / "sweep dir").string() + " --task ";
  EXPECT_EQ(run_index(0, 0).second, prefix + "3\n");
  EXPECT_EQ(run_index(1, 0).second, prefix + "5\n");
  EXPECT_EQ(run_index(1, 2).second, prefix + "13\n") << "the second array starts at line 2";
  EXPECT_NE(run_index(2, 2).first, 0) << "an index past the map fails instead of running run 0";
}

TEST(SlurmSubmit, RunsPerTaskFollowFromTheTaskTimeAndTheCostOfARun) {
  EXPECT_EQ(RunsPerTask(300.0, 1.2, 1, 10000), 250);
  EXPECT_EQ(RunsPerTask(300.0, 1.2, 2, 10000), 500) << "two cores run two at once";
  EXPECT_EQ(RunsPerTask(300.0, 1.2, 1, 40), 40) << "no more than there are runs";
  EXPECT_EQ(RunsPerTask(10.0, 60.0, 1, 40), 1) << "a run longer than the task time: one each";
  EXPECT_EQ(RunsPerTask(10.0, 0.0, 1, 40), 40);
}

TEST(SlurmScript, TaskMapHasOneBatchPerLine) {
  EXPECT_EQ(TaskMap(BatchRuns({0, 2, 10}, 1)), "0\n2\n10\n");
  EXPECT_EQ(TaskMap(BatchRuns({0, 2, 10, 11, 12}, 2)), "0 2\n10 11\n12\n");
  EXPECT_EQ(TaskMap(BatchRuns({4, 5}, 10)), "4 5\n");
  EXPECT_TRUE(BatchRuns({}, 3).empty());
}

// a batched task: every run of its line as one --task value each, -j its cores, the --setup lines
// run first (with unset variables allowed, as module scripts need) and a setup that fails stops it
TEST(SlurmScript, ABatchedTaskRunsItsLineOnItsCoresAfterTheSetup) {
  testing::TempDir dir;
  const std::string fake =
      dir.Write("bin/tocsim", "#!/bin/sh\necho \"$FROM_SETUP\" \"$#\" \"$@\"\n");
  std::filesystem::permissions(fake, std::filesystem::perms::owner_all);
  ArrayJob job{"tocsim-study", fake, dir.path() / "sweep", 1001};
  SlurmOptions options;
  options.runs_per_task = 3;
  options.cpus_per_task = 2;
  options.setup = {"[ -z \"$UNSET_BY_ANYONE\" ]", "export FROM_SETUP=loaded"};
  dir.Write("sweep/slurm/tasks.txt", TaskMap(BatchRuns({3, 5, 8, 13}, 3)));
  const std::string text = ArrayScript(job, options, 2);
  EXPECT_NE(text.find("#SBATCH --cpus-per-task=2\n"), std::string::npos) << text;
  const std::string script = dir.Write("sweep/slurm/array.sbatch", text);
  const std::string out = (dir.path() / "out.txt").string();
  auto run_index = [&](int index) {
    const std::string cmd = "SLURM_ARRAY_TASK_ID=" + std::to_string(index) + " bash '" + script +
                            "' 0 > '" + out + "' 2>&1";
    return std::pair{std::system(cmd.c_str()), testing::ReadFile(out)};
  };
  const std::string sweep = (dir.path() / "sweep").string();
  EXPECT_EQ(run_index(0).second, "loaded 8 sweep " + sweep + " --task 3 5 8 -j 2\n");
  EXPECT_EQ(run_index(1).second, "loaded 6 sweep " + sweep + " --task 13 -j 2\n");
  options.setup = {"false"};
  dir.Write("sweep/slurm/array.sbatch", ArrayScript(job, options, 2));
  const auto [status, said] = run_index(0);
  EXPECT_NE(status, 0);
  EXPECT_EQ(said, "") << "a failed setup line must stop the task before tocsim runs";
}

TEST(SlurmScript, AContainerRunsTheImagesTocsimWithTheSweepFolderBound) {
  SlurmOptions options;
  options.container = "/images/tocsim 1.0.sif";
  const std::string s = ArrayScript(Job("/shared/sw"), options, 2);
  EXPECT_NE(s.find("exec apptainer exec --bind '/shared/sw' '/images/tocsim 1.0.sif' tocsim sweep "
                   "'/shared/sw' --task $runs\n"),
            std::string::npos)
      << s;
}

TEST(SlurmSubmit, BigSweepsAreChainedArraysWithinMaxArraySize) {
  const std::vector<ArrayChunk> chunks = SplitIntoArrays(2500, 1000);
  ASSERT_EQ(chunks.size(), 3u);
  EXPECT_EQ(chunks[2].offset, 2000u);
  EXPECT_EQ(chunks[2].count, 500u);
  EXPECT_EQ(SplitIntoArrays(1000, 1000).size(), 1u);
  EXPECT_TRUE(SplitIntoArrays(0, 1000).empty());
}

TEST(SlurmSubmit, LaterArraysWaitForAnyEndNotForSuccess) {
  SlurmOptions options;
  options.max_parallel = 4;
  const auto argv = SbatchCommand(Job("/shared/sw"), "/s/array.sbatch", {1000, 20}, options, "77");
  const std::vector<std::string> expected = {"sbatch",
                                             "--parsable",
                                             "--array=0-19%4",
                                             "--job-name=tocsim-study",
                                             "--output=/shared/sw/slurm/logs/%A_%a.out",
                                             "--dependency=afterany:77",
                                             "/s/array.sbatch",
                                             "1000"};
  EXPECT_EQ(argv, expected);
}

// a sweep named "my study" in a folder with a space and a '%': each is one argv element, the '%'
// doubled so that sbatch does not read "%d" in the folder as a pattern
TEST(SlurmSubmit, NamesAndFoldersWithSpacesAndPercentSignsAreArgumentsNotDirectives) {
  ArrayJob job{"tocsim-my study's 100%", "/opt/tocsim", "/shared/my sweeps/50%done", 1001};
  const auto argv = SbatchCommand(job, "/s/array.sbatch", {0, 3}, {}, "");
  EXPECT_EQ(argv[3], "--job-name=tocsim-my_study_s_100_");
  EXPECT_EQ(argv[4], "--output=/shared/my sweeps/50%%done/slurm/logs/%A_%a.out");
  const std::string script = ArrayScript(job, {}, 3);
  EXPECT_EQ(script.find("#SBATCH --job-name"), std::string::npos) << script;
  EXPECT_EQ(script.find("#SBATCH --output"), std::string::npos) << script;
  EXPECT_NE(script.find("'/shared/my sweeps/50%done'"), std::string::npos) << script;
  EXPECT_EQ(CheckSlurmPath("/shared/my sweeps/50%done"), "");
  EXPECT_NE(CheckSlurmPath("/shared/back\\slash"), "");
  EXPECT_NE(CheckSlurmPath("/shared/line\nbreak"), "");
}

TEST(SlurmSubmit, JobIdFromParsableOutput) {
  EXPECT_EQ(ParseJobId("123\n").value(), "123");
  EXPECT_EQ(ParseJobId("sbatch: warning: something\n4567;cluster2\n").value(), "4567");
  EXPECT_FALSE(ParseJobId("sbatch: error: Batch job submission failed\n").ok());
  EXPECT_FALSE(ParseJobId("").ok());
}

TEST(SlurmSubmit, MaxArraySizeFromTheConfig) {
  EXPECT_EQ(ParseMaxArraySize("MaxArrayCount = 10\nMaxArraySize            = 40001\n", 1001),
            40001u);
  EXPECT_EQ(ParseMaxArraySize("ClusterName = x\n", 1001), 1001u);
}

TEST(SlurmQueue, CountsCompressedPendingTasks) {
  EXPECT_EQ(TasksInJobId("5_3"), 1u);
  EXPECT_EQ(TasksInJobId("5_[0-3%2]"), 4u);
  EXPECT_EQ(TasksInJobId("5_[4-9,12]"), 7u);
  EXPECT_EQ(TasksInJobId("88"), 1u);
}

TEST(SlurmQueue, StatesOfAMixedArray) {
  const ArrayProgress p = ParseSqueue(
      "5_[6-9%2]|PENDING|JobArrayTaskLimit\n5_5|RUNNING|None\n5_1|COMPLETED|None\n"
      "5_0|COMPLETED|None\n5_2|FAILED|NonZeroExitCode\n5_3|TIMEOUT|TimeLimit\n5_4|COMPLETING|"
      "None\n");
  EXPECT_EQ(p.pending, 4u);
  EXPECT_EQ(p.running, 2u);
  EXPECT_EQ(p.completed, 2u);
  EXPECT_EQ(p.failed, 2u);
  EXPECT_TRUE(p.stuck.empty());
  EXPECT_FALSE(p.finished());
  ASSERT_EQ(p.failed_tasks.size(), 2u);
  EXPECT_EQ(p.failed_tasks[0].job_id, "5");
  EXPECT_EQ(p.failed_tasks[0].index, 2u);
  EXPECT_EQ(p.failed_tasks[1].state, "TIMEOUT");
  EXPECT_EQ(p.failed_tasks[1].reason, "TimeLimit");
}

TEST(SlurmQueue, FailedTasksEndTheWait) {
  const ArrayProgress p = ParseSqueue("7_0|FAILED|NonZeroExitCode\n7_1|COMPLETED|None\n");
  EXPECT_TRUE(p.finished()) << "a failed task must not keep the wait going";
  EXPECT_EQ(p.failed, 1u);
}

TEST(SlurmQueue, TasksThatWillNeverStartEndTheWait) {
  for (const char* line :
       {"9_[0-3]|PENDING|DependencyNeverSatisfied", "9_[0-3]|PENDING|JobHeldAdmin",
        "9_1|PENDING|launch failed requeued held", "9_1|REQUEUE_HOLD|None"}) {
    const ArrayProgress p = ParseSqueue(line);
    EXPECT_TRUE(p.finished()) << line;
    ASSERT_EQ(p.stuck.size(), 1u) << line;
    EXPECT_EQ(p.stuck[0].rfind("9_", 0), 0u) << p.stuck[0];
  }
  EXPECT_FALSE(ParseSqueue("9_[0-3]|PENDING|Priority\n").finished());
}

TEST(SlurmFlags, TimeLimits) {
  for (const char* ok : {"00:10:00", "12:00:00", "100:00:00", "2-00:30:00"}) {
    EXPECT_EQ(CheckTimeLimit(ok), "") << ok;
  }
  for (const char* bad :
       {"10", "10:00", "00:60:00", "1:2:3", "x-01:00:00", "00:00:00", "-1:00:00"}) {
    EXPECT_NE(CheckTimeLimit(bad), "") << bad;
  }
}

TEST(SlurmFlags, SbatchArgsAreOptionsTocsimDoesNotOwn) {
  EXPECT_EQ(CheckSbatchArg("--mem=2G"), "");
  EXPECT_EQ(CheckSbatchArg("--qos=debug"), "");
  EXPECT_NE(CheckSbatchArg("mem=2G"), "");
  EXPECT_NE(CheckSbatchArg("--array=0-3"), "");
  EXPECT_NE(CheckSbatchArg("-a0-3"), "");
  EXPECT_NE(CheckSbatchArg("--output=x"), "");
  EXPECT_NE(CheckSbatchArg("--mem=2G\n#SBATCH --array=1"), "");
}

// parses `args` as the flags of a sweep command; the error text, or "" when they parse
std::string ParseFlags(std::vector<std::string> args, SlurmOptions* options) {
  CLI::App sweep("sweep");
  AddSlurmFlags(sweep, options);
  std::reverse(args.begin(), args.end());  // CLI11 takes the arguments last first
  try {
    sweep.parse(args);
  } catch (const CLI::ParseError& e) {
    return e.what();
  }
  return "";
}

TEST(SlurmFlags, ParseFromTheCommandLine) {
  SlurmOptions o;
  EXPECT_EQ(ParseFlags({"--partition", "short", "--time", "01:30:00", "--max-parallel", "8",
                        "--sbatch-arg=--mem=2G", "--sbatch-arg=--qos=debug", "--no-wait",
                        "--wait-timeout", "600"},
                       &o),
            "");
  EXPECT_EQ(o.partition, "short");
  EXPECT_EQ(o.time_limit, "01:30:00");
  EXPECT_EQ(o.max_parallel, 8);
  EXPECT_EQ(o.sbatch_args, (std::vector<std::string>{"--mem=2G", "--qos=debug"}));
  EXPECT_FALSE(o.wait);
  EXPECT_EQ(o.wait_timeout_s, 600.0);
}

TEST(SlurmFlags, MalformedValuesNameTheFlag) {
  const std::vector<std::pair<std::vector<std::string>, std::string>> cases = {
      {{"--time", "90"}, "--time: expected HH:MM:SS"},
      {{"--max-parallel", "0"}, "--max-parallel: must be a positive integer, got '0'"},
      {{"--max-parallel", "two"}, "--max-parallel: must be a positive integer, got 'two'"},
      {{"--sbatch-arg=mem=2G"}, "--sbatch-arg: expected one sbatch option"},
      {{"--sbatch-arg=--array=1-3"}, "--sbatch-arg: '--array=1-3' is set by tocsim"},
      {{"--partition", "a b"}, "--partition: expected one partition name"},
      {{"--wait-timeout", "-5"}, "--wait-timeout: must be a positive number"}};
  for (const auto& [args, message] : cases) {
    SlurmOptions o;
    const std::string error = ParseFlags(args, &o);
    EXPECT_NE(error.find(message), std::string::npos) << args[0] << ": " << error;
  }
}

TEST(SlurmProcess, CapturesOutputAndExitCode) {
  const ProgramOutput out = RunProgramCaptured({"sh", "-c", "echo hi; echo err >&2; exit 3"});
  EXPECT_EQ(out.exit_code, 3);
  EXPECT_EQ(out.output, "hi\nerr\n");
  EXPECT_EQ(RunProgramCaptured({"/nonexistent/program"}).exit_code, 127);
  EXPECT_TRUE(OnPath("sh"));
  EXPECT_FALSE(OnPath("tocsim-no-such-program"));
}

}  // namespace
}  // namespace tocsim::app
