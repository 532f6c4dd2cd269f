// trace.csv: the header's columns in order, rows that read back exactly, log_every and the last
// tick, nothing on disk before Commit; profile.json's phases.
#include "io/trace_writer.h"

#include <cmath>
#include <limits>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "io/run_folder.h"
#include "io/trace_reader.h"
#include "test_util.h"

namespace tocsim::io {
namespace {

namespace fs = std::filesystem;
using testing::TempDir;

// two robots whose every field is a distinct awkward number, so a swapped column shows
struct Tick {
  std::vector<model::RobotSample> robots;
  std::vector<Eigen::Vector2d> tau, accel;
  std::vector<double> alpha;
  model::TickView View(std::int64_t k, double t) const {
    return model::TickView{k, t, robots, tau, alpha, accel, 0.0, false};
  }
};

Tick MakeTick(double s) {
  Tick tick;
  for (int i = 0; i < 2; ++i) {
    const double b = s + 100.0 * i;
    model::RobotSample r;
    r.x_m = b + 0.1;
    r.y_m = b + 0.2;
    r.yaw_rad = b + 0.3;
    r.v_mps = b + 0.4;
    r.omega_radps = b + 0.5;
    r.q = {b + 0.6, b + 0.7};
    r.z_m = b + 1.4;
    r.roll_rad = b + 1.5;
    r.pitch_rad = b + 1.6;
    r.slip_mps = {b + 1.7, b + 1.8};
    tick.robots.push_back(r);
    tick.tau.push_back({b + 0.8, b + 0.9});
    tick.alpha.push_back(b + 1.0 / 3.0);
    tick.accel.push_back({b + 1.2, b + 1.3});
  }
  return tick;
}

std::vector<std::string> Split(std::string line) {
  if (!line.empty() && line.back() == '\n') line.pop_back();
  std::vector<std::string> out;
  std::size_t from = 0;
  for (std::size_t comma; (comma = line.find(',', from)) != std::string::npos; from = comma + 1) {
    out.push_back(line.substr(from, comma - from));
  }
  out.push_back(line.substr(from));
  return out;
}

TEST(TraceHeader, StartsWithTheColumnsEveryReaderNeedsAndAddsSlipLast) {
  const std::vector<std::string> plain = Split(TraceHeader(false));
  const std::vector<std::string> slip = Split(TraceHeader(true));
  const std::vector<std::string>& required = TraceRequiredColumns();
  ASSERT_GE(plain.size(), required.size());
  for (std::size_t c = 0; c < required.size(); ++c) EXPECT_EQ(plain[c], required[c]);
  ASSERT_EQ(slip.size(), plain.size() + 2);
  for (std::size_t c = 0; c < plain.size(); ++c) EXPECT_EQ(slip[c], plain[c]);
  EXPECT_EQ(slip[plain.size()], "slipR");
  EXPECT_EQ(slip[plain.size() + 1], "slipL");
}

TEST(TraceWriter, NothingAppearsBeforeCommit) {
  TempDir dir;
  const fs::path path = dir.path() / "trace.csv";
  TraceWriter w(path, 1, 0, false, false);
  ASSERT_TRUE(w.ok());
  const Tick tick = MakeTick(0.0);
  w.OnTick(tick.View(0, 0.0));
  EXPECT_FALSE(fs::exists(path));
  ASSERT_TRUE(w.Commit());
  EXPECT_TRUE(fs::exists(path));
}

TEST(TraceWriter, RowsReadBackExactlyUnderTheirHeaderNames) {
  TempDir dir;
  const fs::path path = dir.path() / "trace.csv";
  const Tick tick = MakeTick(0.125);
  {
    TraceWriter w(path, 1, 0, true, false);
    w.OnTick(tick.View(0, 0.1));
    ASSERT_TRUE(w.Commit());
  }
  auto table = ReadTrace(path);
  ASSERT_TRUE(table) << table.error().ToString();
  ASSERT_EQ(table->rows(), 2u);
  EXPECT_EQ(table->names(), Split(TraceHeader(true)));
  for (std::size_t i = 0; i < 2; ++i) {
    const model::RobotSample& r = tick.robots[i];
    const auto at = [&](const char* name) { return table->column(name)[i]; };
    EXPECT_EQ(at("t"), 0.1);
    EXPECT_EQ(at("robot"), static_cast<double>(i));
    EXPECT_EQ(at("x"), r.x_m);
    EXPECT_EQ(at("y"), r.y_m);
    EXPECT_EQ(at("yaw"), r.yaw_rad);
    EXPECT_EQ(at("v"), r.v_mps);
    EXPECT_EQ(at("omega"), r.omega_radps);
    EXPECT_EQ(at("wR"), r.q[0]);
    EXPECT_EQ(at("wL"), r.q[1]);
    EXPECT_EQ(at("tauR"), tick.tau[i][0]);
    EXPECT_EQ(at("tauL"), tick.tau[i][1]);
    EXPECT_EQ(at("alpha"), tick.alpha[i]);  // 1/3: only the shortest round-trip decimal reads back
    EXPECT_EQ(at("aR"), tick.accel[i][0]);
    EXPECT_EQ(at("aL"), tick.accel[i][1]);
    EXPECT_EQ(at("z"), r.z_m);
    EXPECT_EQ(at("roll"), r.roll_rad);
    EXPECT_EQ(at("pitch"), r.pitch_rad);
    EXPECT_EQ(at("slipR"), r.slip_mps[0]);
    EXPECT_EQ(at("slipL"), r.slip_mps[1]);
  }
}

TEST(TraceWriter, KeepsEveryLogEveryThTickAndAlwaysTheLast) {
  TempDir dir;
  const fs::path path = dir.path() / "trace.csv";
  {
    TraceWriter w(path, 3, 7, false, false);
    for (std::int64_t k = 0; k <= 7; ++k) {
      const Tick tick = MakeTick(static_cast<double>(k));
      w.OnTick(tick.View(k, 0.5 * static_cast<double>(k)));
    }
    ASSERT_TRUE(w.Commit());
  }
  auto table = ReadTrace(path);
  ASSERT_TRUE(table) << table.error().ToString();
  EXPECT_FALSE(table->has("slipR"));
  const std::vector<double> t = table->column("t");
  EXPECT_EQ(t, (std::vector<double>{0.0, 0.0, 1.5, 1.5, 3.0, 3.0, 3.5, 3.5}));  // k = 0, 3, 6, 7
}

TEST(AppendNumber, WritesTheShortestDecimalThatReadsBackAndTheNonFiniteWords) {
  for (double v : {0.1, 1.0 / 3.0, -2.5e-300, 1e22, 0.0}) {
    std::string s;
    AppendNumber(&s, v);
    EXPECT_EQ(std::stod(s), v) << s;
  }
  std::string s;
  AppendNumber(&s, std::numeric_limits<double>::infinity());
  s += ',';
  AppendNumber(&s, -std::numeric_limits<double>::infinity());
  s += ',';
  AppendNumber(&s, std::numeric_limits<double>::quiet_NaN());
  EXPECT_EQ(s, "inf,-inf,nan");
  std::string tenth;
  AppendNumber(&tenth, 0.1);
  EXPECT_EQ(tenth, "0.1");
}

TEST(ProfileJson, ListsThePhasesInLoopOrderWithTheirShareOfTheWallTime) {
  model::RunSummary s;
  s.world = "w";
  s.ticks = 10;
  s.wall_time_s = 2.0;
  s.profile = {.sense_s = 0.1,
               .control_s = 0.2,
               .clamp_s = 0.05,
               .measure_s = 0.15,
               .log_s = 0.25,
               .engine_s = 1.0};
  const nlohmann::json j = nlohmann::json::parse(ProfileJson(s));
  EXPECT_EQ(j["world"], "w");
  EXPECT_EQ(j["ticks"], 10);
  EXPECT_EQ(j["wall_time_s"], 2.0);
  const std::vector<std::string> names = {"sense", "control", "clamp", "measure",
                                          "log",   "engine",  "other"};
  const std::vector<double> seconds = {0.1, 0.2, 0.05, 0.15, 0.25, 1.0, 0.25};
  ASSERT_EQ(j["phases"].size(), names.size());
  double share = 0.0;
  for (std::size_t k = 0; k < names.size(); ++k) {
    EXPECT_EQ(j["phases"][k]["phase"], names[k]);
    EXPECT_NEAR(j["phases"][k]["seconds"].get<double>(), seconds[k], 1e-15) << names[k];
    EXPECT_NEAR(j["phases"][k]["share"].get<double>(), seconds[k] / 2.0, 1e-15) << names[k];
    share += j["phases"][k]["share"].get<double>();
  }
  EXPECT_NEAR(share, 1.0, 1e-12);
}

TEST(ProfileJson, OtherNeverGoesNegative) {
  // timer granularity can make the phases add up to a hair more than the wall time
  model::RunSummary s;
  s.wall_time_s = 1.0;
  s.profile.engine_s = 1.0 + 1e-9;
  const nlohmann::json j = nlohmann::json::parse(ProfileJson(s));
  EXPECT_EQ(j["phases"].back()["phase"], "other");
  EXPECT_EQ(j["phases"].back()["seconds"].get<double>(), 0.0);
}

}  // namespace
}  // namespace tocsim::io
