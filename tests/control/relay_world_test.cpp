// The `relay` law through the tick loop (ALGORITHM.md section 8): it lands within one tick of the
// relay bound T* + d_max dt on the paper's worlds and on random worlds, never exceeds tau_max, is
// still after landing, never lets E grow; with noise its filter keeps it from chattering; after a
// reference step it re-converges at the bound from the state at the switch.
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <random>

#include <gtest/gtest.h>

#include "factory/factory.h"
#include "io/world_reader.h"
#include "sim/simulation.h"
#include "sim_fixtures.h"

namespace tocsim::sim {
namespace {

// E counts as zero below this share of E0: the deadbeat tick lands up to rounding of q and C^-1
constexpr double kLanded = 1e-12;
// tau after landing is e / dt with e rounding-sized
constexpr double kStill = 1e-12;
// the clamp's output may exceed tau_max by round-off only
constexpr double kTorqueSlack = 1e-12;

/// Records E and every torque, on every tick.
struct TorqueRecorder : model::TickObserver {
  std::vector<double> error;
  std::vector<std::vector<Eigen::Vector2d>> tau, q;
  void OnTick(const model::TickView& v) override {
    error.push_back(v.error);
    tau.emplace_back(v.tau.begin(), v.tau.end());
    std::vector<Eigen::Vector2d> qs;
    for (const auto& r : v.robots) qs.push_back(r.q);
    q.push_back(std::move(qs));
  }
  double max_tau(std::size_t k) const {
    double m = 0.0;
    for (const auto& t : tau[k]) m = std::max(m, t.cwiseAbs().maxCoeff());
    return m;
  }
};

model::RunSummary RunRelay(const model::World& w, model::TickObserver* obs,
                           std::unique_ptr<control::Controller> law = nullptr) {
  auto engine = factory::MakeEngine(w, "ideal");
  if (!law) {
    auto made = factory::MakeController(w);
    EXPECT_TRUE(made.ok());
    if (!made) return {};
    law = std::move(*made);
  }
  EXPECT_TRUE(engine.ok());
  SimOptions opt;
  if (obs) opt.observers.push_back(obs);
  auto s = Simulate(w, **engine, *law, opt);
  EXPECT_TRUE(s.ok()) << (s.ok() ? "" : s.error().ToString());
  return s.ok() ? *s : model::RunSummary{};
}

// the first tick from which E stays at zero (up to rounding) to the end of the run
std::size_t LandingTick(const std::vector<double>& error) {
  std::size_t k = error.size();
  while (k > 0 && error[k - 1] <= kLanded * error.front()) --k;
  return k;
}

// the information bound of section 8 computed here, robot by robot: T_d = max_i (d_i dt + T*_i),
// and its tick-rounded value max_i (d_i + ceil(T*_i / dt)) dt
struct Bounds {
  double T_d = 0.0, on_ticks = 0.0;
};
Bounds InformationBounds(const model::World& w) {
  const Eigen::Matrix2d C = w.params.C(w.spec.wheel_inertia);
  const Eigen::Vector2d q_r = w.ReferenceWheelSpeeds(0.0);
  const std::vector<int> hops = w.graph.HopsFromPinned();
  const double dt = w.spec.dt_s;
  Bounds b;
  for (std::size_t i = 0; i < w.spec.robots.size(); ++i) {
    const model::InitialState& r = w.spec.robots[i];
    const Eigen::Vector2d e = q_r - w.params.WheelSpeeds(r.v_mps, r.omega_radps);
    const double t_star = (C * e).cwiseAbs().maxCoeff() / w.spec.tau_max_Nm;
    b.T_d = std::max(b.T_d, hops[i] * dt + t_star);
    b.on_ticks = std::max(b.on_ticks, (hops[i] + std::ceil(t_star / dt - 1e-9)) * dt);
  }
  return b;
}

// the invariants of section 8 on a noiseless ideal run; `what` names the world in failures
void ExpectLandsWithinTheRelayBound(const model::World& w, const std::string& what) {
  TorqueRecorder rec;
  const model::RunSummary s = RunRelay(w, &rec);
  const double dt = w.spec.dt_s, tau_max = w.spec.tau_max_Nm;
  EXPECT_EQ(s.max_hops, w.graph.max_hops());
  const Bounds bounds = InformationBounds(w);
  EXPECT_DOUBLE_EQ(s.relay_bound_s, bounds.T_d) << what;
  EXPECT_LE(s.relay_bound_s, s.lower_bound_s + s.max_hops * dt + 1e-12) << what;
  const std::size_t land = LandingTick(rec.error);
  ASSERT_LT(land, rec.error.size()) << what << ": never lands";
  const double t_land = static_cast<double>(land) * dt;
  // relay lands exactly on the tick-rounded bound, never before T_d
  EXPECT_NEAR(t_land, bounds.on_ticks, 1e-9) << what;
  EXPECT_GE(t_land, s.relay_bound_s - 1e-12) << what;
  ASSERT_TRUE(s.landing_time_s.has_value()) << what;
  EXPECT_LE(*s.landing_time_s, t_land + 1e-12) << what;
  EXPECT_GE(*s.landing_time_s, s.lower_bound_s - 1e-12) << what;
  EXPECT_LE(s.max_abs_torque_Nm, tau_max + kTorqueSlack) << what;
  for (std::size_t k = 0; k < rec.error.size(); ++k) {
    if (k >= land) {
      EXPECT_LE(rec.max_tau(k), kStill * tau_max) << what << " tick " << k;
    }
    if (k > 0) {
      EXPECT_LE(rec.error[k], rec.error[k - 1] + 1e-12 * rec.error.front())
          << what << " tick " << k;
    }
  }
  EXPECT_EQ(s.reversals, 0) << what;
}

TEST(RelayWorld, LandsOnTheTickRoundedInformationBoundOnEveryPaperWorld) {
  int worlds = 0;
  for (const auto& f : std::filesystem::directory_iterator(testing::SourceDir() / "worlds/paper")) {
    if (testing::IsSweepOrManifest(f.path())) continue;  // the paper job's files, not worlds
    auto w = io::LoadWorld(f.path().string());
    ASSERT_TRUE(w.ok()) << f.path();
    w->spec.controller.law = "relay";
    w->spec.noise.speed_std_radps = w->spec.noise.torque_std_Nm = 0.0;
    w->spec.duration_s = 0.5;
    ExpectLandsWithinTheRelayBound(*w, f.path().filename().string());
    // the busiest motor is at tau_max exactly before the deadbeat tick
    const model::RunSummary s = RunRelay(*w, nullptr);
    EXPECT_DOUBLE_EQ(s.max_abs_torque_Nm, w->spec.tau_max_Nm);
    ASSERT_TRUE(s.optimality_ratio.has_value());
    EXPECT_LE(*s.optimality_ratio, 1.0) << f.path();
    ++worlds;
  }
  EXPECT_GE(worlds, 9);
}

// a random world: random directed or undirected graph over a spanning forest from a random pinned
// set, random initial speeds, tau_max and dt
model::World RandomRelayWorld(std::mt19937_64& rng) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const int n = 1 + static_cast<int>(u(rng) * 8);
  const bool directed = u(rng) < 0.5;
  std::vector<int> pinned = {static_cast<int>(u(rng) * n)};
  for (int i = 0; i < n; ++i)
    if (i != pinned[0] && u(rng) < 0.2) pinned.push_back(i);
  // a random tree grown from the pinned robots, then extra edges
  std::vector<int> order(n);
  for (int i = 0; i < n; ++i) order[i] = i;
  std::shuffle(order.begin(), order.end(), rng);
  std::vector<model::Edge> edges;
  std::vector<int> reached(pinned);
  for (int j : order) {
    if (std::find(reached.begin(), reached.end(), j) != reached.end()) continue;
    edges.emplace_back(reached[static_cast<std::size_t>(u(rng) * reached.size())], j);
    reached.push_back(j);
  }
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j)
      if (i != j && u(rng) < 0.15) edges.emplace_back(i, j);
  if (!directed) {
    const std::size_t m = edges.size();
    for (std::size_t e = 0; e < m; ++e) edges.emplace_back(edges[e].second, edges[e].first);
  }
  std::vector<std::pair<double, double>> vw;
  for (int i = 0; i < n; ++i) vw.emplace_back(-0.3 + 0.9 * u(rng), -2.0 + 4.0 * u(rng));
  const double tau_max = 0.02 + 0.3 * u(rng);
  const double dt =
      std::array<double, 4>{0.0005, 0.001, 0.002, 0.005}[static_cast<int>(u(rng) * 4)];
  model::World w = MakeWorld(edges, pinned, vw, "relay", tau_max, dt, 1.0);
  w.spec.reference = {{0.0, -0.2 + 0.6 * u(rng), -1.0 + 2.0 * u(rng)}};
  // long enough to land and then sit still for a while
  const double bound = LowerBound(w, false) + (w.graph.max_hops() + 1) * dt;
  w.spec.duration_s = std::ceil((bound + 30 * dt) / dt) * dt;
  return w;
}

TEST(RelayWorld, LandsOnTheTickRoundedInformationBoundOn300RandomWorlds) {
  std::mt19937_64 rng(2026);
  for (int trial = 0; trial < 300; ++trial) {
    const model::World w = RandomRelayWorld(rng);
    ExpectLandsWithinTheRelayBound(
        w, "trial " + std::to_string(trial) + " (" + std::to_string(w.n_robots()) + " robots)");
    if (HasFailure()) break;  // one world's report is enough
  }
}

model::World PaperWorld(const std::string& name) {
  auto w = io::LoadWorld((testing::SourceDir() / "worlds/paper" / name).string());
  EXPECT_TRUE(w.ok()) << name;
  w->spec.controller.law = "relay";
  return *w;
}

TEST(RelayWorld, WithNoiseItConvergesByTStarAndNeverChattersOver20Seeds) {
  model::World w = PaperWorld("fig9_noise.yaml");
  w.spec.duration_s = 1.0;
  const double tau_max = w.spec.tau_max_Nm, band = w.spec.tol;
  for (std::uint64_t seed = 1; seed <= 20; ++seed) {
    w.spec.noise.seed = seed;
    TorqueRecorder rec;
    const model::RunSummary s = RunRelay(w, &rec);
    ASSERT_TRUE(s.optimality_ratio.has_value()) << "seed " << seed;
    EXPECT_LE(*s.optimality_ratio, 1.0) << "seed " << seed;
    EXPECT_EQ(s.reversals, 0) << "seed " << seed;
    // after the relay bound (every robot has landed once) E stays under a fifth of the band and
    // the torque is a small correction: rms under 3 % of tau_max
    const std::size_t kc =
        static_cast<std::size_t>(std::llround(*s.convergence_time_s / w.spec.dt_s));
    const std::size_t kl = static_cast<std::size_t>(std::ceil(s.relay_bound_s / w.spec.dt_s)) + 1;
    double e_max = 0.0, tau_sq = 0.0;
    std::size_t count = 0;
    for (std::size_t k = kc; k + 1 < rec.error.size(); ++k) {
      if (k < kl) continue;
      e_max = std::max(e_max, rec.error[k]);
      for (const auto& t : rec.tau[k]) tau_sq += t.squaredNorm(), count += 2;
    }
    EXPECT_LT(e_max, 0.2 * band * s.E0) << "seed " << seed;
    std::printf("seed %d: t_c/T* %.4f  steady E/band %.3f  tau rms/tau_max %.4f\n",
                static_cast<int>(seed), *s.optimality_ratio, e_max / (band * s.E0),
                std::sqrt(tau_sq / static_cast<double>(count)) / tau_max);
    EXPECT_LT(std::sqrt(tau_sq / static_cast<double>(count)), 0.03 * tau_max) << "seed " << seed;
  }
}

TEST(RelayWorld, TheKalmanFilterIsWhatKeepsItFromChattering) {
  // the same noisy world, the same law told there is no noise (q_hat = y) and without the slip
  // back-off (which would read the noise as slip): the deadbeat tick answers every noise sample
  // with a torque of up to C 2 sigma / dt, far above tau_max / 2
  const model::World w = PaperWorld("fig9_noise.yaml");  // 3 s, 6 robots
  control::ControlSetup setup;
  setup.graph = &w.graph;
  setup.params = w.params;
  setup.tau_max_Nm = w.spec.tau_max_Nm;
  setup.dt_s = w.spec.dt_s;
  setup.speed_std_radps = w.spec.noise.speed_std_radps;
  setup.torque_std_Nm = w.spec.noise.torque_std_Nm;
  setup.slip_backoff = false;
  auto filtered_law = control::MakeBuiltinController("relay", setup);
  setup.speed_std_radps = setup.torque_std_Nm = 0.0;
  auto unfiltered_law = control::MakeBuiltinController("relay", setup);
  ASSERT_TRUE(filtered_law.ok() && unfiltered_law.ok());
  const model::RunSummary unfiltered = RunRelay(w, nullptr, std::move(*unfiltered_law));
  const model::RunSummary filtered = RunRelay(w, nullptr, std::move(*filtered_law));
  std::printf("reversals: %lld unfiltered, %lld filtered\n",
              static_cast<long long>(unfiltered.reversals),
              static_cast<long long>(filtered.reversals));
  EXPECT_EQ(filtered.reversals, 0);
  EXPECT_GT(unfiltered.reversals, 1000);
}

// the law's own assumed noise (controller.assumed_speed_std, assumed_torque_std): unset it is the
// world's, bit for bit; told of none on the noisy world its filter is off and its slip margin
// shrinks to the noiseless one, so the noise reads as slip, the learned limits collapse and it
// ends far from the reference; told of three times the noise it still converges without chatter
TEST(RelayWorld, ItsAssumedNoiseDefaultsToTheWorldsAndIsWhatItsFilterUses) {
  model::World w = PaperWorld("fig9_noise.yaml");
  w.spec.duration_s = 1.0;
  const model::RunSummary by_default = RunRelay(w, nullptr);
  model::World told = w;
  told.spec.controller.assumed_speed_std_radps = w.spec.noise.speed_std_radps;
  told.spec.controller.assumed_torque_std_Nm = w.spec.noise.torque_std_Nm;
  const model::RunSummary same = RunRelay(told, nullptr);
  EXPECT_EQ(same.convergence_time_s, by_default.convergence_time_s);
  EXPECT_EQ(same.final_error, by_default.final_error);
  EXPECT_EQ(same.reversals, by_default.reversals);
  told.spec.controller.assumed_speed_std_radps = 0.0;
  told.spec.controller.assumed_torque_std_Nm = 0.0;
  const model::RunSummary none = RunRelay(told, nullptr);
  told.spec.controller.assumed_speed_std_radps = 3.0 * w.spec.noise.speed_std_radps;
  told.spec.controller.assumed_torque_std_Nm = 3.0 * w.spec.noise.torque_std_Nm;
  const model::RunSummary more = RunRelay(told, nullptr);
  std::printf(
      "assumed noise: world's %lld reversals, final E %.3g; none %lld, %.3g; 3x %lld, %.3g\n",
      static_cast<long long>(by_default.reversals), by_default.final_error,
      static_cast<long long>(none.reversals), none.final_error,
      static_cast<long long>(more.reversals), more.final_error);
  EXPECT_EQ(by_default.reversals, 0);
  EXPECT_GT(none.final_error, 100.0 * by_default.final_error);  // 5.78 against 0.0083
  EXPECT_EQ(more.reversals, 0);
  ASSERT_TRUE(more.convergence_time_s.has_value());
  // the keys as a world file gives them, and a negative one refused by name
  const std::string base =
      "name: t\nrobot: " + (testing::SourceDir() / "models/burger/burger.urdf").string() +
      "\ntau_max: 0.02\nduration: 0.01\ndt: 0.001\nreference: {v: 0.1, omega: 0}\n"
      "graph: {topology: complete, pinned: [0]}\nrobots:\n  - {x: 0, y: 0}\n"
      "noise: {speed_std: 0.01}\ncontroller: {law: relay, ";
  auto read = io::LoadWorldFromText(base + "assumed_speed_std: 0.05}\n", "t.yaml");
  ASSERT_TRUE(read.ok()) << read.error().ToString();
  EXPECT_EQ(read->spec.controller.assumed_speed_std_radps, 0.05);
  EXPECT_FALSE(read->spec.controller.assumed_torque_std_Nm.has_value());
  auto bad = io::LoadWorldFromText(base + "assumed_torque_std: -1}\n", "t.yaml");
  ASSERT_FALSE(bad.ok());
  EXPECT_NE(bad.error().ToString().find("controller.assumed_torque_std"), std::string::npos)
      << bad.error().ToString();
}

TEST(RelayWorld, AfterAReferenceStepItReconvergesWithin102PercentOfTheNewBound) {
  model::World w = PaperWorld("fig6_8_six_robots.yaml");
  w.spec.noise.speed_std_radps = w.spec.noise.torque_std_Nm = 0.0;
  const double t_step = 0.5;
  w.spec.duration_s = 1.2;
  w.spec.reference = {{0.0, 0.2, 0.5}, {t_step, -0.1, -0.8}};
  TorqueRecorder rec;
  RunRelay(w, &rec);
  const double dt = w.spec.dt_s;
  const std::size_t ks = static_cast<std::size_t>(std::llround(t_step / dt));
  // T*' from the state at the switch, against the new reference
  const Eigen::Matrix2d C = w.params.C();
  const Eigen::Vector2d q_r = w.ReferenceWheelSpeeds(t_step);
  double worst = 0.0;
  for (const Eigen::Vector2d& q : rec.q[ks])
    worst = std::max(worst, (C * (q_r - q)).cwiseAbs().maxCoeff());
  const double t_star = worst / w.spec.tau_max_Nm;
  // re-convergence: from the switch, the first tick after which E <= tol E(t_step) for good
  const double band = w.spec.tol * rec.error[ks];
  std::size_t k = rec.error.size();
  while (k > ks && rec.error[k - 1] <= band) --k;
  ASSERT_LT(k, rec.error.size());
  const double t_again = static_cast<double>(k - ks) * dt;
  EXPECT_GT(t_star, 0.1);  // a real step, not a nudge
  std::printf("reference step: T*' %.4f s, re-converged in %.4f s = %.4f T*'\n", t_star, t_again,
              t_again / t_star);
  EXPECT_LE(t_again, 1.02 * t_star) << "T*' " << t_star;
  EXPECT_GE(t_again, 0.95 * t_star);
}

TEST(RelayWorld, SlippingPioneerOnBulletConvergesWithoutChatterWhereThePaperLawChatters) {
  auto w = io::LoadWorld((testing::SourceDir() / "worlds/pioneer_slip.yaml").string());
  ASSERT_TRUE(w.ok());
  w->spec.duration_s = 0.6;
  auto run = [&](const std::string& law) {
    w->spec.controller.law = law;
    auto engine = factory::MakeEngine(*w, "bullet");
    auto controller = factory::MakeController(*w);
    EXPECT_TRUE(engine.ok() && controller.ok());
    auto s = Simulate(*w, **engine, **controller, SimOptions{});
    EXPECT_TRUE(s.ok()) << (s.ok() ? "" : s.error().ToString());
    return s.ok() ? *s : model::RunSummary{};
  };
  const model::RunSummary relay = run("relay");
  const model::RunSummary paper = run("timeopt");
  std::printf(
      "pioneer slip, Bullet: relay t_c %s s (T* %.4f s), reversals %lld, slip max %.3f m/s;"
      " timeopt t_c %s, reversals %lld, final E %.3f of E0\n",
      relay.convergence_time_s ? std::to_string(*relay.convergence_time_s).c_str() : "none",
      relay.lower_bound_s, static_cast<long long>(relay.reversals), relay.slip_max_mps,
      paper.convergence_time_s ? std::to_string(*paper.convergence_time_s).c_str() : "none",
      static_cast<long long>(paper.reversals), paper.final_error / paper.E0);
  RecordProperty("timeopt_reversals", std::to_string(paper.reversals));
  // the wheels do slip (the case is real), relay settles and stays quiet
  EXPECT_GT(relay.slip_max_mps, 0.1);
  ASSERT_TRUE(relay.convergence_time_s.has_value());
  EXPECT_EQ(relay.reversals, 0);
  EXPECT_LT(relay.final_error, 1e-3 * relay.E0);
  // the paper's law on the same world: chatter at +-tau_max on most ticks, no convergence
  EXPECT_FALSE(paper.convergence_time_s.has_value());
  EXPECT_GT(paper.reversals, 100);
}

TEST(RelayWorld, SlipBackOffNeverTriggersOnTheIdealModel) {
  // the ideal model responds exactly as C predicts: relay must stay at the full tau_max there,
  // also with noise (the slip margin sits 6 sigma above it)
  model::World w = PaperWorld("fig9_noise.yaml");
  const model::RunSummary s = RunRelay(w, nullptr);
  EXPECT_DOUBLE_EQ(s.max_abs_torque_Nm, w.spec.tau_max_Nm);
  EXPECT_EQ(s.saturated_fraction.value_or(0.0), 1.0);
}

}  // namespace
}  // namespace tocsim::sim
