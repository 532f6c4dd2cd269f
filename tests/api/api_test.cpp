// The C++ API of include/tocsim/tocsim.h, through the shared library as a user links it.
#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>

#include <gtest/gtest.h>
#include <tocsim/tocsim.h>

#include "test_util.h"

namespace {

const std::string kSix = std::string(TOCSIM_SOURCE_DIR) + "/worlds/six_robots.yaml";
const tocsim::Settings kShort = {{"duration", "0.2"}, {"noise.speed_std", "0.01"}};

std::string ReadText(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

TEST(Api, SettingsAreCheckedLikeTheFile) {
  const tocsim::World w =
      tocsim::World::Load(kSix, {{"tau_max", "0.05"}, {"graph.topology", "ring"}});
  EXPECT_EQ(w.tau_max_Nm(), 0.05);
  EXPECT_EQ(w.edges().size(), 12u);  // an undirected ring of six
  try {
    tocsim::World::Load(kSix, {{"dt", "0"}});
    FAIL() << "dt = 0 was accepted";
  } catch (const tocsim::Error& e) {
    EXPECT_EQ(e.kind(), tocsim::Error::Kind::kBadInput);
    EXPECT_EQ(e.exit_code(), 2);
    EXPECT_EQ(e.key(), "dt");
    EXPECT_EQ(e.file(), kSix);
    EXPECT_NE(std::string(e.what()).find("error: dt:"), std::string::npos) << e.what();
  }
}

TEST(Api, InMemoryTraceHoldsWhatTheRunFolderHolds) {
  tocsim::testing::TempDir dir;
  const tocsim::World w = tocsim::World::Load(kSix, kShort);
  const tocsim::RunResult memory = tocsim::Run(w);
  tocsim::RunOptions to_disk;
  to_disk.out = dir.path() / "run";
  const tocsim::RunResult disk = tocsim::Run(w, to_disk);
  const tocsim::RunResult read = tocsim::ReadRun(dir.path() / "run");
  EXPECT_EQ(memory.summary_json, ReadText(dir.path() / "run" / "summary.json"));
  EXPECT_EQ(read.summary_json, memory.summary_json);
  ASSERT_EQ(read.trace.names, memory.trace.names);
  EXPECT_EQ(memory.trace.rows, w.ticks() + 1);
  for (std::size_t c = 0; c < read.trace.names.size(); ++c) {
    EXPECT_EQ(read.trace.columns[c], memory.trace.columns[c]) << read.trace.names[c];
    EXPECT_EQ(disk.trace.columns[c], memory.trace.columns[c]) << read.trace.names[c];
  }
}

TEST(Api, SteppingTheLoggedTorquesRepeatsTheRun) {
  const tocsim::World w = tocsim::World::Load(kSix, kShort);
  const tocsim::RunResult run = tocsim::Run(w);
  tocsim::Simulation::Options options;
  options.controller_name = "timeopt";
  tocsim::Simulation sim(w, options);
  const int n = w.n_robots();
  const auto &tauR = run.trace.column("tauR"), &tauL = run.trace.column("tauL"),
             &alpha = run.trace.column("alpha");
  std::vector<double> tau(2 * n), a(n);
  for (std::int64_t k = 0; !sim.done(); ++k) {
    for (int i = 0; i < n; ++i) {
      tau[2 * i] = tauR[k * n + i];
      tau[2 * i + 1] = tauL[k * n + i];
      a[i] = alpha[k * n + i];
    }
    EXPECT_EQ(sim.Step(tau, a), 0);
  }
  EXPECT_EQ(sim.result().summary_json, run.summary_json);
}

// with a formation, E is against each robot's own reference q_i*, as the loop's: at every tick
// Simulation::error() is max_i |q_i - q_i*| of the trace's wR, wL, wR_ref and wL_ref
TEST(Api, ErrorWithAFormationIsAgainstEachRobotsReference) {
  const tocsim::World w =
      tocsim::World::Load(std::string(TOCSIM_SOURCE_DIR) + "/worlds/formation/wedge_figure8.yaml",
                          {{"duration", "0.05"}, {"log_every", "1"}});
  const tocsim::RunResult run = tocsim::Run(w);
  tocsim::Simulation::Options options;
  options.controller_name = "timeopt-local";
  tocsim::Simulation sim(w, options);
  const int n = w.n_robots();
  const auto &tauR = run.trace.column("tauR"), &tauL = run.trace.column("tauL");
  const auto &wR = run.trace.column("wR"), &wL = run.trace.column("wL");
  const auto &rR = run.trace.column("wR_ref"), &rL = run.trace.column("wL_ref");
  std::vector<double> tau(2 * n);
  bool differs_from_q_r = false;
  for (std::int64_t k = 0; !sim.done(); ++k) {
    double E = 0.0;
    for (int i = 0; i < n; ++i) {
      const std::int64_t r = k * n + i;
      E = std::max({E, std::abs(wR[r] - rR[r]), std::abs(wL[r] - rL[r])});
      tau[2 * i] = tauR[r];
      tau[2 * i + 1] = tauL[r];
      differs_from_q_r = differs_from_q_r || rR[r] != rR[k * n];
    }
    EXPECT_DOUBLE_EQ(sim.error(), E) << "tick " << k;
    sim.Step(tau);
  }
  EXPECT_TRUE(differs_from_q_r);  // the slots' references are not one q_r
}

TEST(Api, OwnLawSeesThePosesAndWithAFormationThePlanAndTheLeader) {
  // wedge_figure8.yaml: robot 1 starts at (-0.6, 0.45, 0.3); the leader at the first pinned
  // robot's start (0, 0, 0) with the first reference segment {v: 0.25, omega: 0.25}
  const tocsim::World w =
      tocsim::World::Load(std::string(TOCSIM_SOURCE_DIR) + "/worlds/formation/wedge_figure8.yaml",
                          {{"duration", "0.003"}});
  const std::size_t n = 6;
  std::int64_t ticks = 0;
  tocsim::RunOptions o;
  o.controller = [&](const tocsim::TickInput& in, std::span<double> tau, std::span<double>) {
    ASSERT_EQ(in.pose.size(), 3 * n);
    ASSERT_EQ(in.q_ref.size(), 2 * n);
    ASSERT_EQ(in.qdot_ref.size(), 2 * n);
    ASSERT_EQ(in.leader.size(), 5u);
    if (in.tick == 0) {
      EXPECT_EQ(in.pose[3], -0.6);
      EXPECT_EQ(in.pose[4], 0.45);
      EXPECT_EQ(in.pose[5], 0.3);
      for (double v : in.qdot_ref) EXPECT_EQ(v, 0.0);  // the rate is 0 at tick 0
      const std::vector<double> leader(in.leader.begin(), in.leader.end());
      EXPECT_EQ(leader, (std::vector<double>{0.0, 0.0, 0.0, 0.25, 0.25}));
    }
    std::fill(tau.begin(), tau.end(), 0.0);
    ++ticks;
  };
  tocsim::Run(w, o);
  EXPECT_EQ(ticks, 4);
  // without a formation: the poses, and no plan or leader
  tocsim::RunOptions plain;
  plain.controller = [&](const tocsim::TickInput& in, std::span<double> tau, std::span<double>) {
    EXPECT_EQ(in.pose.size(), 3 * n);
    EXPECT_TRUE(in.q_ref.empty() && in.qdot_ref.empty() && in.leader.empty());
    std::fill(tau.begin(), tau.end(), 0.0);
  };
  tocsim::Run(tocsim::World::Load(kSix, kShort), plain);
}

TEST(Api, OwnLawSeesTheTickAndNonFiniteTorquesStopTheRun) {
  const tocsim::World w = tocsim::World::Load(kSix, kShort);
  std::int64_t ticks_seen = 0;
  tocsim::RunOptions o;
  o.controller = [&](const tocsim::TickInput& in, std::span<double> tau, std::span<double>) {
    EXPECT_EQ(in.tick, ticks_seen++);
    EXPECT_EQ(in.q.size(), tau.size());
    tau[7] = in.tick == 3 ? NAN : 0.0;
  };
  try {
    tocsim::Run(w, o);
    FAIL() << "a NaN torque was accepted";
  } catch (const tocsim::Error& e) {
    EXPECT_EQ(e.kind(), tocsim::Error::Kind::kSimulation);
    EXPECT_NE(std::string(e.what()).find("tick 3 (t = 0.003 s), robot 3: the controller returned "
                                         "tauL = nan"),
              std::string::npos)
        << e.what();
  }
  EXPECT_EQ(ticks_seen, 4);
}

}  // namespace
