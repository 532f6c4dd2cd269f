// The command line's own mistakes: exit code 2 and a message that names the flag.
#include <cstdio>
#include <string>

#include <gtest/gtest.h>
#include <sys/wait.h>

#include "io/world_schema.h"
#include "test_util.h"

namespace tocsim::app {
namespace {

struct Outcome {
  int exit_code = -1;
  std::string output;
};

Outcome RunTocsim(const std::string& args) {
  Outcome o;
  o.exit_code = testing::RunTocsim(args, &o.output);
  return o;
}

std::string World() { return (testing::SourceDir() / "worlds/six_robots.yaml").string(); }

void ExpectBadFlag(const std::string& args, const std::string& part) {
  testing::TempDir dir;
  const Outcome o =
      RunTocsim("run " + World() + " -q --out " + (dir.path() / "out").string() + " " + args);
  EXPECT_EQ(o.exit_code, 2) << args << "\n" << o.output;
  EXPECT_NE(o.output.find(part), std::string::npos) << args << "\n" << o.output;
  EXPECT_FALSE(std::filesystem::exists(dir.path() / "out" / "summary.json"));
}

TEST(Cli, UnknownLawNamesTheFlag) {
  ExpectBadFlag("--law fastest", "--law: unknown law 'fastest'");
}
TEST(Cli, UnknownEngineNamesTheFlag) {
  ExpectBadFlag("--engine ode", "--engine: unknown engine 'ode'");
}
TEST(Cli, BadAlphaMax) {
  ExpectBadFlag("--alpha-max huge", "--alpha-max: expected auto, inf or a positive number");
}
TEST(Cli, NegativeDt) { ExpectBadFlag("--dt -1", "must be a positive number"); }
TEST(Cli, NotANumber) { ExpectBadFlag("--duration abc", "'abc' is not a number"); }
TEST(Cli, NegativeSeed) { ExpectBadFlag("--seed -1", "must be a non-negative integer"); }
TEST(Cli, SeedThatIsNotAnInteger) {
  ExpectBadFlag("--seed 1e23", "must be a non-negative integer, got '1e23'");
}
TEST(Cli, SeedOutOfRange) {
  ExpectBadFlag("--seed 18446744073709551616",
                "must be at most 9223372036854775807, got '18446744073709551616'");
}
TEST(Cli, DtLongerThanDuration) { ExpectBadFlag("--dt 3", "is longer than duration"); }

TEST(Cli, EveryCommandHasHelp) {
  for (const char* cmd : {"", "run", "compare", "render", "plot", "paper"}) {
    const Outcome o = RunTocsim(std::string(cmd) + " --help");
    EXPECT_EQ(o.exit_code, 0) << cmd;
    EXPECT_NE(o.output.find("Usage"), std::string::npos) << cmd;
  }
}

// `run --help` ends in the world keys and `schema` prints them, both from io/world_schema.h
TEST(Cli, RunHelpListsEveryWorldKey) {
  const Outcome help = RunTocsim("run --help");
  EXPECT_EQ(help.exit_code, 0);
  EXPECT_NE(help.output.find("World file keys"), std::string::npos);
  EXPECT_NE(help.output.find(io::WorldKeysText()), std::string::npos) << help.output;
  for (const io::WorldKey& k : io::WorldKeys()) {
    EXPECT_NE(help.output.find("  " + std::string(k.path) + " "), std::string::npos) << k.path;
  }
  const Outcome md = RunTocsim("schema --markdown");
  EXPECT_EQ(md.exit_code, 0);
  EXPECT_EQ(md.output, io::WorldKeysMarkdown());
  EXPECT_EQ(RunTocsim("schema --help").exit_code, 0);
}

// the Slurm backend's own mistakes, caught before anything is written or submitted
void ExpectBadSweep(const std::string& env, const std::string& args, const std::string& part) {
  testing::TempDir dir;
  const std::string sweep =
      dir.Write("s.yaml", "world: " + World() + "\naxes:\n  tau_max: [0.02]\n");
  const std::string cmd = env + " " + std::string(TOCSIM_BINARY) + " sweep " + sweep + " --out " +
                          (dir.path() / "out").string() + " " + args;
  std::string output;
  EXPECT_EQ(testing::RunCommand(cmd, &output), 2) << args << "\n" << output;
  EXPECT_NE(output.find(part), std::string::npos) << args << "\n" << output;
  EXPECT_FALSE(std::filesystem::exists(dir.path() / "out")) << args;
}

TEST(Cli, SlurmBackendWithoutSbatchSaysSo) {
  ExpectBadSweep("PATH=/nonexistent", "--backend slurm", "sbatch is not on PATH");
}
TEST(Cli, SlurmFlagsAreChecked) {
  ExpectBadSweep("", "--backend slurm --time 90", "--time: expected HH:MM:SS");
  ExpectBadSweep("", "--backend slurm --max-parallel 0",
                 "--max-parallel: must be a positive integer");
  ExpectBadSweep("", "--backend slurm --sbatch-arg=--array=0-9",
                 "--sbatch-arg: '--array=0-9' is set by tocsim");
  ExpectBadSweep("", "--partition short", "--partition: applies to --backend slurm only");
  ExpectBadSweep("", "--runs-per-task 4", "--runs-per-task: applies to --backend slurm only");
  ExpectBadSweep("", "--backend slurm --runs-per-task 2 --task-time 60", "excludes");
  ExpectBadSweep("", "--backend slurm --cpus-per-task 0",
                 "--cpus-per-task: must be a positive integer");
}

TEST(Cli, MissingWorldFileIsBadInput) {
  const Outcome o = RunTocsim("run /nonexistent/world.yaml");
  EXPECT_EQ(o.exit_code, 2) << o.output;
}

}  // namespace
}  // namespace tocsim::app
