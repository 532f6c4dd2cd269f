// Sweep files: run numbering and every error class, each with its line.
#include "io/sweep_reader.h"

#include <gtest/gtest.h>
#include <sys/stat.h>

#include "test_util.h"

namespace tocsim::io {
namespace {

struct SweepFile : ::testing::Test {
  testing::TempDir dir;
  void SetUp() override { dir.Write("w.yaml", "not read by the sweep reader\n"); }
  core::Result<SweepSpec> Parse(const std::string& text) {
    return ReadSweepFile(dir.Write("s.yaml", text));
  }
  void ExpectError(const std::string& text, int line, const std::string& part) {
    auto s = Parse(text);
    ASSERT_FALSE(s.ok()) << part;
    EXPECT_EQ(s.error().exit_code(), 2);
    const std::string msg = s.error().ToString();
    EXPECT_NE(msg.find("s.yaml:" + std::to_string(line) + ": error: " + part), std::string::npos)
        << msg;
  }
};

TEST_F(SweepFile, RunsAreTheProductLastAxisFastestSeedFastestOfAll) {
  auto s = Parse(
      "world: w.yaml\naxes:\n  tau_max: [0.1, 0.2]\n  graph.topology: [ring, path, star]\nseeds: "
      "[4, 8]\n");
  ASSERT_TRUE(s.ok()) << s.error().ToString();
  EXPECT_EQ(s->name, "s");
  EXPECT_EQ(s->run_count(), 12u);
  const SweepRun r = DecomposeRun(*s, 7);  // point 3 = (0.2, ring), second seed
  EXPECT_EQ(r.value_index, (std::vector<std::size_t>{1, 0}));
  EXPECT_EQ(r.seed_index, 1u);
  const model::WorldOverrides o = PointOverrides(*s, 7);
  ASSERT_EQ(o.size(), 3u);
  EXPECT_EQ(o[0].key + "=" + o[0].value, "tau_max=0.2");
  EXPECT_EQ(o[1].key + "=" + o[1].value, "graph.topology=ring");
  EXPECT_EQ(o[2].key + "=" + o[2].value, "noise.seed=8");
  EXPECT_EQ(o[0].origin_line, 3);
  EXPECT_EQ(o[0].origin_key, "axes.tau_max[1]");
}

TEST_F(SweepFile, SeedCountMeansOneToN) {
  auto s = Parse("world: w.yaml\naxes: {tau_max: [0.1]}\nseeds: 3\n");
  ASSERT_TRUE(s.ok()) << s.error().ToString();
  EXPECT_EQ(s->seeds, (std::vector<std::uint64_t>{1, 2, 3}));
}

TEST_F(SweepFile, ListAndMapValuesKeepTheirShape) {
  auto s = Parse(
      "world: w.yaml\naxes:\n  graph.pinned: [[0, 2], [1]]\n  controller: [{law: timeopt}]\n");
  ASSERT_TRUE(s.ok()) << s.error().ToString();
  EXPECT_EQ(s->axes[0].values[0], "[0, 2]");
  EXPECT_EQ(s->axes[1].values[0], "{law: timeopt}");
}

TEST_F(SweepFile, UnknownKeyGetsDidYouMean) {
  ExpectError("world: w.yaml\naxes: {tau_max: [0.1]}\nseed: 3\n", 3,
              "seed: unknown key (did you mean 'seeds'?)");
}

TEST_F(SweepFile, EmptyAxisIsRefused) {
  ExpectError("world: w.yaml\naxes:\n  tau_max: []\n", 3,
              "axes.tau_max: an empty axis gives no runs");
}

TEST_F(SweepFile, AxisMustBeAList) {
  ExpectError("world: w.yaml\naxes:\n  tau_max: 0.1\n", 3,
              "axes.tau_max: expected a list of values");
}

TEST_F(SweepFile, MoreThanAMillionRunsIsRefused) {
  ExpectError(
      "world: w.yaml\naxes:\n  tau_max: [1, 2, 3, 4, 5, 6, 7, 8, 9, 10]\nseeds: 100001\n", 3,
      "axes: the sweep has 10 x 100001 seeds = 1000010 runs, more than the 1000000 allowed");
}

TEST_F(SweepFile, BadSeeds) {
  ExpectError("world: w.yaml\naxes: {tau_max: [0.1]}\nseeds: 0\n", 3, "seeds: must be at least 1");
  ExpectError("world: w.yaml\naxes: {tau_max: [0.1]}\nseeds: [1, -2]\n", 3,
              "seeds[1]: must be at least 0");
  ExpectError("world: w.yaml\naxes: {noise.seed: [1]}\nseeds: 2\n", 3,
              "seeds: sets 'noise.seed', which axes.noise.seed (line 2) sets too");
}

TEST_F(SweepFile, MissingWorldAndKeys) {
  ExpectError("world: nowhere.yaml\naxes: {tau_max: [0.1]}\n", 1,
              "world: the world 'nowhere.yaml' does not exist");
  ExpectError("world: w.yaml\n", 1, "axes: missing required key");
  ExpectError("world: w.yaml\naxes: {}\n", 2, "axes: expected a map of world keys");
}

TEST_F(SweepFile, ResolvedSweepRoundTrips) {
  auto s = Parse("name: n\nworld: w.yaml\naxes:\n  tau_max: [0.1, 0.2]\nseeds: [5]\n");
  ASSERT_TRUE(s.ok()) << s.error().ToString();
  dir.Write("sweep.json", SweepJson(*s));
  auto back = ReadSweepJson(dir.path() / "sweep.json");
  ASSERT_TRUE(back.ok()) << back.error().ToString();
  EXPECT_EQ(back->run_count(), 2u);
  EXPECT_EQ(back->axes[0].values, s->axes[0].values);
  EXPECT_EQ(back->seeds, s->seeds);
  EXPECT_TRUE(std::filesystem::path(back->world).is_absolute());
}

TEST_F(SweepFile, NamedVariantsSetSeveralKeysTogether) {
  auto s = Parse(
      "world: w.yaml\naxes:\n  law:\n    raw: {controller.law: timeopt, controller.alpha_max: "
      "inf}\n"
      "    linear: {controller.law: consensus}\n  tau_max: [0.1]\n");
  ASSERT_TRUE(s.ok()) << s.error().ToString();
  EXPECT_EQ(s->axes[0].kind, SweepAxis::Kind::kVariants);
  EXPECT_EQ(s->axes[0].values, (std::vector<std::string>{"raw", "linear"}));
  EXPECT_EQ(s->run_count(), 2u);
  const model::WorldOverrides o = PointOverrides(*s, 0);
  ASSERT_EQ(o.size(), 3u);
  EXPECT_EQ(o[0].key + "=" + o[0].value, "controller.law=timeopt");
  EXPECT_EQ(o[1].key + "=" + o[1].value, "controller.alpha_max=inf");
  EXPECT_EQ(o[1].origin_line, 4);
  EXPECT_EQ(o[1].origin_key, "axes.law.raw");
  EXPECT_EQ(PointOverrides(*s, 1)[0].value, "consensus");
}

TEST_F(SweepFile, VariantErrors) {
  ExpectError("world: w.yaml\naxes:\n  law: {}\n", 3, "axes.law: an empty axis gives no runs");
  ExpectError("world: w.yaml\naxes:\n  law:\n    raw: timeopt\n", 4,
              "axes.law.raw: expected a map of the world keys");
}

TEST_F(SweepFile, AWorldListIsTheFirstAxis) {
  dir.Write("sub/v.yaml", "also not read\n");
  auto s = Parse("world: [w.yaml, sub/v.yaml]\naxes:\n  tau_max: [0.1, 0.2]\n");
  ASSERT_TRUE(s.ok()) << s.error().ToString();
  ASSERT_EQ(s->axes.size(), 2u);
  EXPECT_EQ(s->axes[0].key, "world");
  EXPECT_EQ(s->axes[0].values, (std::vector<std::string>{"w.yaml", "sub/v.yaml"}));
  EXPECT_EQ(s->run_count(), 4u);
  EXPECT_EQ(std::filesystem::path(WorldOf(*s, 1)).filename(), "w.yaml");
  EXPECT_EQ(std::filesystem::path(WorldOf(*s, 2)).filename(), "v.yaml");
  EXPECT_EQ(PointOverrides(*s, 2).size(), 1u);  // the world is no override
  ExpectError("world: [w.yaml, nowhere.yaml]\naxes: {tau_max: [0.1]}\n", 1,
              "world[1]: the world 'nowhere.yaml' does not exist");
  ExpectError("world: [w.yaml]\naxes: {world: [0.1]}\n", 2,
              "axes.world: the world list is the axis world already");
  // a name the OS refuses (over 255 bytes) is a world that does not exist, not a filesystem throw
  ExpectError("world: [w.yaml, " + std::string(300, 'x') + ".yaml]\naxes: {tau_max: [0.1]}\n", 1,
              "world[1]: the world '" + std::string(300, 'x') + ".yaml' does not exist");
}

TEST_F(SweepFile, ExtendAndItsDurationChain) {
  auto s = Parse("world: w.yaml\naxes: {tau_max: [0.1]}\nextend: {factor: 4, max_duration: 120}\n");
  ASSERT_TRUE(s.ok()) << s.error().ToString();
  EXPECT_EQ(DurationChain(3.0, s->extend), (std::vector<double>{3.0, 12.0, 48.0, 120.0}));
  EXPECT_EQ(DurationChain(200.0, s->extend), (std::vector<double>{200.0}));
  EXPECT_EQ(DurationChain(3.0, SweepExtend{}), (std::vector<double>{3.0}));
  ExpectError("world: w.yaml\naxes: {tau_max: [0.1]}\nextend: {factor: 1, max_duration: 120}\n", 3,
              "extend.factor: must be > 1");
  ExpectError("world: w.yaml\naxes: {tau_max: [0.1]}\nextend: {factor: 4, max_duraton: 1}\n", 3,
              "extend.max_duraton: unknown key (did you mean 'max_duration'?)");
}

TEST_F(SweepFile, ResolvedSweepKeepsVariantsWorldsAndExtend) {
  auto s = Parse(
      "world: [w.yaml]\naxes:\n  law: {raw: {controller.alpha_max: inf}}\nextend: {factor: 2, "
      "max_duration: 9}\n");
  ASSERT_TRUE(s.ok()) << s.error().ToString();
  dir.Write("sweep.json", SweepJson(*s));
  auto back = ReadSweepJson(dir.path() / "sweep.json");
  ASSERT_TRUE(back.ok()) << back.error().ToString();
  ASSERT_EQ(back->axes.size(), 2u);
  EXPECT_EQ(back->axes[0].kind, SweepAxis::Kind::kWorld);
  EXPECT_EQ(back->axes[1].kind, SweepAxis::Kind::kVariants);
  EXPECT_EQ(back->axes[1].settings[0][0].value, "inf");
  EXPECT_EQ(back->extend.max_duration_s, 9.0);
  EXPECT_EQ(WorldOf(*back, 0),
            std::filesystem::absolute(WorldOf(*s, 0)).lexically_normal().string());
}

}  // namespace
// hardening: a sweep file passes the same text checks as a world file
TEST_F(SweepFile, Latin1IsRefusedWithTheLine) {
  ExpectError("world: w.yaml\nname: caf\xe9\naxes: {tau_max: [0.1]}\n", 2, "invalid UTF-8");
}

TEST_F(SweepFile, SecondDocumentIsRefused) {
  ExpectError("world: w.yaml\naxes: {tau_max: [0.1]}\n---\nworld: w.yaml\n", 3,
              "a second YAML document");
}

TEST_F(SweepFile, DeepNestingSaysSo) {
  ExpectError(
      "world: w.yaml\naxes: {tau_max: " + std::string(100, '[') + std::string(100, ']') + "}\n", 2,
      "collections nested more than 64 deep");
}

TEST_F(SweepFile, AFifoIsRefusedWithoutBlocking) {
  const std::string fifo = (dir.path() / "fifo.yaml").string();
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  auto s = ReadSweepFile(fifo);
  ASSERT_FALSE(s.ok());
  EXPECT_EQ(s.error().exit_code(), 2);
  EXPECT_NE(s.error().ToString().find("not a regular file"), std::string::npos)
      << s.error().ToString();
}

}  // namespace tocsim::io

// hardening, round three: two axes that set one world value would label a run with a value it did
// not use; a repeated seed would count one run as two samples
namespace tocsim::io {
namespace {

TEST_F(SweepFile, AxesThatSetTheSameValueAreRefusedNamingBoth) {
  ExpectError("world: w.yaml\naxes:\n  tau_max: [0.02, 0.05]\n  v:\n    a: {tau_max: 0.1}\n", 5,
              "axes.v.a: sets 'tau_max', which axes.tau_max (line 3) sets too");
  // one key inside another, in either order and through an index
  ExpectError("world: w.yaml\naxes:\n  graph: ['{topology: ring}']\n  graph.topology: [path]\n", 4,
              "axes.graph.topology: sets 'graph.topology', which axes.graph");
  ExpectError("world: w.yaml\naxes:\n  robots[0].x: [0, 1]\n  robots: ['{count: 3}']\n", 4,
              "axes.robots: sets 'robots'");
  // the seeds set noise.seed, whichever axis also does
  ExpectError("world: w.yaml\naxes:\n  v:\n    a: {noise.seed: 3}\nseeds: 2\n", 5,
              "seeds: sets 'noise.seed', which axes.v.a (line 4) sets too");
  // two keys of one variant run together; two variants of one axis never do
  ExpectError(
      "world: w.yaml\naxes:\n  v:\n    a: {graph: {topology: ring}, graph.topology: path}\n", 4,
      "axes.v.a: sets 'graph.topology'");
  EXPECT_TRUE(Parse("world: w.yaml\naxes:\n  v:\n    a: {tau_max: 0.1}\n    b: {tau_max: 0.2}\n"
                    "  graph.topology: [ring]\n  graph.pinned: ['[0]']\n")
                  .ok());
  // a prefix that is not a key boundary is another key
  EXPECT_TRUE(Parse("world: w.yaml\naxes:\n  tau_max: [0.1]\n  tau_max_extra: [1]\n").ok());
}

TEST_F(SweepFile, RepeatedSeedsAndValuesAreRefused) {
  ExpectError("world: w.yaml\naxes: {tau_max: [0.1]}\nseeds: [1, 2, 1]\n", 3,
              "seeds[2]: seed 1 is listed twice");
  ExpectError("world: w.yaml\naxes:\n  tau_max: [0.1, 0.2, 0.1]\n", 3,
              "axes.tau_max[2]: the value 0.1 is listed twice");
}

TEST_F(SweepFile, AttemptsAreCountedWithoutBuildingTheChain) {
  const SweepExtend e{4.0, 120.0, 1};
  EXPECT_EQ(AttemptCount(3.0, e), DurationChain(3.0, e).size());  // 3, 12, 48, 120
  EXPECT_EQ(AttemptCount(120.0, e), 1u);
  EXPECT_EQ(AttemptCount(30.0, e), 2u);  // 30, 120
  const SweepExtend tiny{1.0000000000000002, 1.0, 1};
  EXPECT_GT(AttemptCount(0.02, tiny), kMaxExtendAttempts);  // ~1.8e16 attempts
  EXPECT_LE(DurationChain(0.02, tiny).size(), kMaxExtendAttempts);
}

TEST_F(SweepFile, AHandEditedResolvedSweepIsRefused) {
  auto s = Parse("world: w.yaml\naxes: {tau_max: [0.1, 0.2]}\nseeds: [1, 2]\n");
  ASSERT_TRUE(s.ok()) << s.error().ToString();
  const std::string json = SweepJson(*s);
  const auto refused = [&](const std::string& from, const std::string& to, const std::string& why) {
    std::string text = json;
    const std::size_t at = text.find(from);
    ASSERT_NE(at, std::string::npos) << from;
    text.replace(at, from.size(), to);
    dir.Write("sweep.json", text);
    auto back = ReadSweepJson(dir.path() / "sweep.json");
    ASSERT_FALSE(back.ok()) << to;
    EXPECT_EQ(back.error().exit_code(), 2);
    EXPECT_NE(back.error().ToString().find(why), std::string::npos) << back.error().ToString();
  };
  refused("\"seeds\": [\n    1,", "\"seeds\": [\n    -1,", "seed -1");  // would wrap to 2^64 - 1
  refused("\"seeds\": [\n    1,\n    2", "\"seeds\": [\n    2,\n    2", "seed 2 twice");
  refused("\"0.1\",", "\"0.2\",", "lists 0.2 twice");
  refused("\"name\": \"s\"", "\"name\": \"../x\"", "name");
}

}  // namespace
}  // namespace tocsim::io
