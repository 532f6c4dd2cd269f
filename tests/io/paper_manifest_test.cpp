// The paper manifest: what it reads, and every error class with its file, line and key.
#include "io/paper_manifest.h"

#include <gtest/gtest.h>

#include "test_util.h"

namespace tocsim::io {
namespace {

struct Manifest : ::testing::Test {
  testing::TempDir dir;
  void SetUp() override {
    const std::string world = (testing::SourceDir() / "worlds/six_robots.yaml").string();
    dir.Write("laws.sweep.yaml",
              "name: laws\nworld: [" + world +
                  "]\naxes:\n  law:\n"
                  "    timeopt: {controller.law: timeopt}\n    relay: {controller.law: relay}\n"
                  "  tau_max: [0.02, 0.05]\n");
  }
  // a manifest whose sections are `sections` (YAML lines, indented by two)
  std::string Text(const std::string& sections) {
    return "title: T\nsweeps: [laws.sweep.yaml]\nsections:\n" + sections;
  }
  core::Result<PaperManifest> Read(const std::string& text) {
    return ReadPaperManifest(dir.Write("paper.yaml", text));
  }
  void ExpectError(const std::string& text, int line, const std::string& part) {
    auto m = Read(text);
    ASSERT_FALSE(m.ok()) << part;
    EXPECT_EQ(m.error().exit_code(), 2);
    const std::string msg = m.error().ToString();
    EXPECT_NE(msg.find("paper.yaml:" + std::to_string(line) + ": error: " + part),
              std::string::npos)
        << msg;
  }
};

TEST_F(Manifest, ReadsSweepsSectionsAndWorldNames) {
  auto m = Read(Text(
      "  - text: \"tau_max = {tau_max}\"\n"
      "  - table:\n      sweep: laws\n      where: {world: six-robots}\n      rows: [law, "
      "tau_max]\n"
      "      columns:\n        - {head: t_c, metric: convergence_time, format: \"%.3f s\", none: "
      "n.c.}\n"
      "        - {head: ratio, metric: convergence_time, over: {law: timeopt}, check: \"< 2\"}\n"
      "  - claim:\n      figure: Fig. 1\n      claim: fast\n      paper: 1 s\n      sweep: laws\n"
      "      measures:\n        - {what: t_c, paper: 1 s, metric: convergence_time, stat: "
      "mean}\n"));
  ASSERT_TRUE(m.ok()) << m.error().ToString();
  ASSERT_EQ(m->sweeps.size(), 1u);
  EXPECT_EQ(m->facts, "laws");
  EXPECT_EQ(m->sweeps[0].world_names.at(0).second, "six-robots");
  ASSERT_EQ(m->sections.size(), 3u);
  const PaperTable& t = m->sections[1].table;
  EXPECT_EQ(t.rows, (std::vector<std::string>{"law", "tau_max"}));
  EXPECT_EQ(t.where.at(0), (std::pair<std::string, std::string>{"world", "six-robots"}));
  EXPECT_EQ(t.columns[0].second.none, "n.c.");
  ASSERT_TRUE(t.columns[1].second.over.has_value());
  EXPECT_EQ(t.columns[1].second.check, "< 2");
  EXPECT_EQ(m->sections[2].claim.measures[0].cell.stat, "mean");
}

TEST_F(Manifest, UnknownKeysGetDidYouMean) {
  ExpectError("title: T\nsweeps: [laws.sweep.yaml]\nsectons: []\n", 3,
              "sectons: unknown key (did you mean 'sections'?)");
  ExpectError(Text("  - table:\n      sweep: laws\n      rows: [law]\n      columns:\n        - "
                   "{head: t, metrik: convergence_time}\n"),
              8, "sections[0].table.columns[0].metrik: unknown key (did you mean 'metric'?)");
  ExpectError(Text("  - tabel: {}\n"), 4, "sections[0].tabel: unknown key (did you mean 'table'?)");
}

TEST_F(Manifest, NamesOfSweepsAxesValuesAndMetricsAreChecked) {
  const std::string table = "  - table:\n      sweep: laws\n      rows: [law]\n      columns:\n";
  ExpectError(Text("  - table:\n      sweep: lawz\n      rows: [law]\n      columns: [{head: t, "
                   "metric: lower_bound}]\n"),
              5, "sections[0].table.sweep: no sweep named 'lawz' (did you mean 'laws'?)");
  ExpectError(Text(table + "        - {head: t, metric: convergance_time}\n"), 8,
              "sections[0].table.columns[0].metric: 'convergance_time' is not a number of "
              "summary.json (did you mean 'convergence_time'?)");
  ExpectError(Text(table + "        - {head: t, metric: lower_bound, where: {law: timeop}}\n"), 8,
              "sections[0].table.columns[0].where.law: 'timeop' is not a value of axis law (did "
              "you mean 'timeopt'?)");
  ExpectError(Text(table + "        - {head: t, metric: lower_bound, where: {laws: relay}}\n"), 8,
              "sections[0].table.columns[0].where.laws: 'laws' is not an axis of sweep laws (did "
              "you mean 'law'?)");
  ExpectError(Text("  - table:\n      sweep: laws\n      rows: [law, engine]\n      columns: "
                   "[{head: t, metric: lower_bound}]\n"),
              6, "sections[0].table.rows[1]: 'engine' is not an axis of sweep laws");
  ExpectError("title: T\nsweeps: [nowhere.sweep.yaml]\nsections: []\n", 2,
              "sweeps[0]: the sweep file 'nowhere.sweep.yaml' does not exist");
}

TEST_F(Manifest, FormatsChecksStatsAndPlaceholdersAreChecked) {
  const std::string table = "  - table:\n      sweep: laws\n      rows: [law]\n      columns:\n";
  ExpectError(
      Text(table + "        - {head: t, metric: lower_bound, format: \"%d\"}\n"), 8,
      "sections[0].table.columns[0].format: expected a printf format with one %f, %e or %g");
  ExpectError(Text(table + "        - {head: t, metric: lower_bound, format: \"%s\"}\n"), 8,
              "sections[0].table.columns[0].format: expected a printf format");
  ExpectError(Text(table + "        - {head: t, metric: lower_bound, check: \"about 2\"}\n"), 8,
              "sections[0].table.columns[0].check: expected a comparison such as \"< 2\"");
  ExpectError(Text(table + "        - {head: t, metric: lower_bound, stat: average}\n"), 8,
              "sections[0].table.columns[0].stat: unknown statistic 'average'");
  ExpectError(Text(table + "        - {head: t, stat: mean}\n"), 8,
              "sections[0].table.columns[0].metric: missing required key");
  ExpectError(Text("  - text: \"dt = {dtt} s\"\n"), 4,
              "sections[0].text: unknown placeholder {dtt} (did you mean 'dt'?)");
  ExpectError(Text("  - claim: {figure: F, claim: c, paper: p, sweep: laws}\n"), 4,
              "sections[0].claim.measures: missing required key");
}

TEST_F(Manifest, YamlSyntaxAndMissingFile) {
  ExpectError("title: T\nsweeps: [laws.sweep.yaml\n", 3, "YAML syntax");
  auto m = ReadPaperManifest((dir.path() / "none.yaml").string());
  ASSERT_FALSE(m.ok());
  EXPECT_EQ(m.error().exit_code(), 2);
  EXPECT_NE(m.error().ToString().find("none.yaml: error: cannot read the paper manifest"),
            std::string::npos);
}

}  // namespace
}  // namespace tocsim::io
