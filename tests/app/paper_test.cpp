// `tocsim paper` end to end on a tiny manifest (short ideal runs): the rows results.md must hold,
// checked against the runs' own summary.json and against sweep.md's independent statistics.
#include <cstdio>
#include <sstream>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <sys/wait.h>

#include "io/paper_manifest.h"
#include "io/run_folder.h"
#include "test_util.h"

namespace tocsim::app {
namespace {

namespace fs = std::filesystem;

using testing::RunTocsim;

std::string Fmt(const char* format, double v) {
  char buf[64];
  std::snprintf(buf, sizeof(buf), format, v);
  return buf;
}

nlohmann::json Summary(const fs::path& run) {
  return nlohmann::json::parse(testing::ReadFile(run / "summary.json"));
}

// the cells of the markdown row that starts with `start`
std::vector<std::string> Row(const std::string& md, const std::string& start) {
  const std::size_t at = md.find("\n" + start);
  if (at == std::string::npos) return {};
  std::istringstream line(md.substr(at + 1, md.find('\n', at + 1) - at - 1));
  std::vector<std::string> cells;
  std::string cell;
  std::getline(line, cell, '|');
  while (std::getline(line, cell, '|')) cells.push_back(cell.substr(1, cell.size() - 2));
  return cells;
}

struct Paper : ::testing::Test {
  testing::TempDir dir;
  fs::path runs, out;
  std::string manifest;
  void SetUp() override {
    runs = dir.path() / "runs";
    out = dir.path() / "out";
    const std::string world = (testing::SourceDir() / "worlds/six_robots.yaml").string();
    dir.Write("tiny.sweep.yaml",
              "name: tiny\nworld: [" + world +
                  "]\naxes:\n  law:\n    timeopt: {controller.law: timeopt}\n"
                  "    relay: {controller.law: relay}\n  tau_max: [0.05]\n  duration: [0.05]\n"
                  "extend: {factor: 4, max_duration: 0.4}\n");
    dir.Write("seeds.sweep.yaml", "name: s\nworld: " + world +
                                      "\naxes:\n  controller.law: [timeopt]\n  duration: [0.3]\n"
                                      "  noise.speed_std: [0.02]\nseeds: 3\n");
    manifest = dir.Write("paper.yaml", R"(title: Tiny
sweeps: [tiny.sweep.yaml, seeds.sweep.yaml]
facts: tiny
sections:
  - text: "tau_max = {tau_max} N m, dt = {dt} s, up to {extend.max_duration} s."
  - table:
      sweep: tiny
      rows: [world, law]
      columns:
        - {head: t_c, metric: convergence_time, format: "%.3f", none: n.c.}
        - {head: ratio, metric: optimality_ratio, format: "%.2f"}
  - claim:
      figure: Fig. 1
      claim: timeopt is slower than relay.
      paper: 2x
      sweep: tiny
      measures:
        - {what: speed-up, paper: 2x, metric: convergence_time, where: {law: timeopt}, over: {law: relay}, format: "%.3f", check: "> 1"}
  - table:
      sweep: s
      rows: [controller.law]
      columns:
        - {head: converged, stat: converged}
        - {head: mean, metric: convergence_time, stat: mean, format: "%.4g"}
        - {head: ci, metric: convergence_time, stat: ci, format: "+-%.2g"}
  - plots:
      overlay: [{name: o, sweep: tiny, by: law, t_max: 0.2}]
      bars: [{file: b.png, sweep: tiny, title: B, x_label: x, group_by: world, groups: {six-robots: six}, series: law}]
)");
  }
  std::string Args() const {
    return "paper --manifest " + manifest + " --runs " + runs.string() + " --out " + out.string() +
           " -j 2";
  }
};

TEST_F(Paper, ResultsHoldTheRowsOfTheRunsAndTheFactsOfTheData) {
  std::string log;
  ASSERT_EQ(RunTocsim(Args() + " -q", &log), 0) << log;
  const std::string md = testing::ReadFile(out / "results.md");
  // the header's facts are the runs' (the axis's 0.05, not the world file's 0.02)
  EXPECT_NE(md.find("tau_max = 0.05 N m, dt = 0.001 s, up to 0.4 s."), std::string::npos) << md;
  // one row per run, its numbers those of its summary.json
  const nlohmann::json timeopt = Summary(runs / "tiny/runs/0000"),
                       relay = Summary(runs / "tiny/runs/0001");
  ASSERT_TRUE(timeopt["convergence_time"].is_number())
      << "extended until it converged: " << timeopt["duration"];
  EXPECT_GT(timeopt["duration"].get<double>(), 0.05);
  for (const auto& [law, s] : {std::pair{"timeopt", timeopt}, {"relay", relay}}) {
    EXPECT_EQ(Row(md, std::string("| six-robots | ") + law + " |"),
              (std::vector<std::string>{"six-robots", law, Fmt("%.3f", s["convergence_time"]),
                                        Fmt("%.2f", s["optimality_ratio"])}))
        << md;
  }
  // the claim: a ratio of two runs, and its verdict
  const double ratio =
      timeopt["convergence_time"].get<double>() / relay["convergence_time"].get<double>();
  EXPECT_EQ(Row(md, "| speed-up |"),
            (std::vector<std::string>{"speed-up", "2x", Fmt("%.3f", ratio),
                                      ratio > 1 ? "holds" : "does not hold"}));
  // seeds: the same mean and interval as sweep.md computes
  const std::vector<std::string> gathered =
      Row(testing::ReadFile(runs / "s/sweep.md"), "| timeopt |");
  ASSERT_EQ(gathered.size(), 10u);
  EXPECT_EQ(Row(md, "| timeopt | 3 / 3 |"),
            (std::vector<std::string>{"timeopt", "3 / 3", gathered[6], gathered[7]}))
      << md;
  // the plots it links exist
  EXPECT_TRUE(fs::exists(out / "plots/o/laws_wheels.png"));
  EXPECT_TRUE(fs::exists(out / "b.png"));
  EXPECT_NE(md.find("- [plots/o/laws_wheels.png](plots/o/laws_wheels.png)"), std::string::npos);
  // every metric a manifest may name that every run writes is a number in an ideal run's summary
  // (the anomaly's fields only when the run stopped)
  for (const std::string& m : io::SummaryNumberPaths()) {
    if (io::FindSummaryField(m)->engines != "all" || m.rfind("anomaly.", 0) == 0) continue;
    const std::size_t dot = m.find('.');
    const nlohmann::json& v =
        dot == std::string::npos ? timeopt[m] : timeopt[m.substr(0, dot)][m.substr(dot + 1)];
    // a law that approaches exponentially may never land to 1e-9 E0 (landing_time null)
    EXPECT_TRUE(v.is_number() || (m == "landing_time" && v.is_null())) << m;
  }
}

TEST_F(Paper, ASecondRunRunsNothingAndWritesTheSameBytes) {
  std::string log;
  ASSERT_EQ(RunTocsim(Args() + " -q --no-plots", &log), 0) << log;
  const std::string first = testing::ReadFile(out / "results.md");
  ASSERT_EQ(RunTocsim(Args() + " --no-plots", &log), 0) << log;
  EXPECT_NE(log.find("[tiny] 2 runs, 0 to run"), std::string::npos) << log;
  EXPECT_NE(log.find("[s] 3 runs, 0 to run"), std::string::npos) << log;
  EXPECT_EQ(testing::ReadFile(out / "results.md"), first);
}

TEST_F(Paper, ABadManifestOrPointWritesNothing) {
  std::string log;
  dir.Write("paper.yaml",
            "title: T\nsweeps: [tiny.sweep.yaml]\nsections:\n  - text: x\n    colour: red\n");
  EXPECT_EQ(RunTocsim(Args(), &log), 2);
  EXPECT_NE(log.find("paper.yaml:5: error: sections[0].colour: unknown key"), std::string::npos)
      << log;
  // a sweep point the world reader refuses, before any run
  dir.Write("paper.yaml", "title: T\nsweeps: [tiny.sweep.yaml]\nsections: [{text: x}]\n");
  dir.Write("tiny.sweep.yaml",
            "world: " + (testing::SourceDir() / "worlds/six_robots.yaml").string() +
                "\naxes:\n  tau_max: [0.05, -1]\n");
  EXPECT_EQ(RunTocsim(Args(), &log), 2);
  EXPECT_NE(log.find("tiny.sweep.yaml:3: error: axes.tau_max[1]: tau_max: must be positive"),
            std::string::npos)
      << log;
  EXPECT_FALSE(fs::exists(runs));
  EXPECT_FALSE(fs::exists(out));
}

}  // namespace
}  // namespace tocsim::app
