// The tick loop and the laws together: bounds and invariants of ALGORITHM.md sections 4 and 5.
#include "sim/simulation.h"

#include <cmath>
#include <limits>
#include <random>

#include <gtest/gtest.h>

#include "control/controller.h"
#include "control/law_table.h"
#include "engine/engine.h"
#include "sim_fixtures.h"

namespace tocsim::sim {
namespace {

// the clamp's output may exceed tau_max by round-off only
constexpr double kTorqueSlack = 1e-12;

// a random world: a random spanning tree rooted at robot 0 plus random extra edges, random
// initial body velocities, one of the laws
model::World RandomWorld(std::mt19937_64& rng, const std::string& law) {
  std::uniform_int_distribution<int> n_dist(1, 7);
  std::uniform_real_distribution<double> v_dist(-0.3, 0.6), w_dist(-2.0, 2.0), u(0.0, 1.0);
  const int n = n_dist(rng);
  std::vector<model::Edge> edges;
  for (int j = 1; j < n; ++j)
    edges.emplace_back(std::uniform_int_distribution<int>(0, j - 1)(rng), j);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j)
      if (i != j && u(rng) < 0.3) edges.emplace_back(i, j);
  std::vector<std::pair<double, double>> vw;
  for (int i = 0; i < n; ++i) vw.emplace_back(v_dist(rng), w_dist(rng));
  return MakeWorld(edges, {0}, vw, law, 0.05 + 0.3 * u(rng), 0.001, 4.0);
}

TEST(Simulate, NoLawBeatsTheLowerBoundOnRandomWorlds) {
  std::mt19937_64 rng(7);
  int converged = 0;
  for (int trial = 0; trial < 40; ++trial) {
    for (const char* law : {"consensus", "consensus-auto", "timeopt", "timeopt-local"}) {
      model::World w = RandomWorld(rng, law == std::string("consensus-auto") ? "consensus" : law);
      w.spec.controller.gain_auto = law == std::string("consensus-auto");
      const model::RunSummary s = RunIdeal(w, nullptr);
      EXPECT_LE(s.max_abs_torque_Nm, w.spec.tau_max_Nm + kTorqueSlack);
      if (!s.convergence_time_s) continue;
      ++converged;
      // C (q_r - q_i) moves by at most tau_max per second per wheel; inside the band it can still
      // be (c1 + |c2|) tol E0 away, so t_c >= T* - (c1 + |c2|) tol E0 / tau_max
      const double band =
          (w.params.c1() + std::abs(w.params.c2())) * w.spec.tol * s.E0 / w.spec.tau_max_Nm;
      EXPECT_GE(*s.convergence_time_s, s.lower_bound_s - band - 1e-12)
          << law << " trial " << trial << " n " << s.n_robots;
    }
  }
  EXPECT_GT(converged, 100);  // the check above must not be vacuous
}

// first tick time at which E is exactly zero up to round-off
double ExactConsensusTime(const Recorder& rec, double dt) {
  const double e0 = rec.error.front();
  for (std::size_t k = 0; k < rec.error.size(); ++k) {
    bool stays = true;
    for (std::size_t m = k; m < rec.error.size() && stays; ++m) stays = rec.error[m] <= 1e-9 * e0;
    if (stays) return static_cast<double>(k) * dt;
  }
  return std::numeric_limits<double>::infinity();
}

TEST(TimeOpt, SingleRobotReachesTheLowerBoundWithinTwoTicks) {
  for (const auto& [v, w] :
       std::vector<std::pair<double, double>>{{0.0, 0.0}, {-0.2, 1.5}, {0.6, -2.0}}) {
    const model::World world = MakeWorld({}, {0}, {{v, w}}, "timeopt", 0.1, 0.001, 1.0);
    Recorder rec;
    const model::RunSummary s = RunIdeal(world, &rec);
    const double t = ExactConsensusTime(rec, world.spec.dt_s);
    EXPECT_GE(t, s.lower_bound_s - 1e-12);
    EXPECT_LE(t, s.lower_bound_s + 2 * world.spec.dt_s) << "v " << v << " omega " << w;
  }
}

TEST(TimeOpt, StarWithEveryRobotPinnedReachesTheLowerBoundWithinTwoTicks) {
  // the reference is the hub of the star and every robot a pinned leaf: H = I, so one global
  // alpha shrinks every error in proportion and all reach zero together at T* (ALGORITHM.md 5)
  const model::World world =
      MakeWorld({}, {0, 1, 2, 3, 4}, {{0.0, 0.0}, {0.1, 1.0}, {-0.2, -1.0}, {0.5, 0.2}, {0.3, 2.5}},
                "timeopt", 0.1, 0.001, 1.5);
  Recorder rec;
  const model::RunSummary s = RunIdeal(world, &rec);
  const double t = ExactConsensusTime(rec, world.spec.dt_s);
  EXPECT_GE(t, s.lower_bound_s - 1e-12);
  EXPECT_LE(t, s.lower_bound_s + 2 * world.spec.dt_s);
}

TEST(TimeOpt, SomeMotorSitsAtTauMaxOnEveryTickUntilTheCapTakesOver) {
  const model::World world = MakeWorld(
      Complete(6), {0}, {{0, 0}, {0.1, 1}, {0.2, -1}, {0.3, 0.5}, {0.4, -0.5}, {0.25, 1.5}},
      "timeopt", 0.1, 0.001, 2.0);
  const double alpha_max = control::ResolveGains(world).alpha_max;
  Recorder rec;
  const model::RunSummary s = RunIdeal(world, &rec);
  int saturated_ticks = 0;
  for (std::size_t k = 0; k < rec.error.size(); ++k) {
    EXPECT_LE(rec.max_tau[k], world.spec.tau_max_Nm + kTorqueSlack);
    if (rec.alpha0[k] < alpha_max) {
      EXPECT_NEAR(rec.max_tau[k], world.spec.tau_max_Nm, 1e-9 * world.spec.tau_max_Nm)
          << "tick " << k;
      ++saturated_ticks;
    }
  }
  EXPECT_GT(saturated_ticks, 10);  // the bang-bang phase exists
  ASSERT_TRUE(s.convergence_time_s.has_value());
  // the first tick is bang-bang whatever the world: E0 > 0 and alpha starts far below the cap
  EXPECT_NEAR(rec.max_tau.front(), world.spec.tau_max_Nm, 1e-9 * world.spec.tau_max_Nm);
}

TEST(TimeOpt, UncappedLawChattersWithinOneTickOfAcceleration) {
  model::World world = MakeWorld(Complete(4), {0}, {{0, 0}, {0.1, 1}, {0.2, -1}, {0.4, 0.5}},
                                 "timeopt", 0.1, 0.001, 2.0);
  world.spec.controller.alpha_max_mode = model::ControllerSpec::AlphaMax::kInf;
  Recorder rec;
  RunIdeal(world, &rec);
  // one tick at tau_max moves a wheel speed by at most dt tau_max / (c1 - |c2|)
  const double bound =
      world.spec.dt_s * world.spec.tau_max_Nm / (world.params.c1() - std::abs(world.params.c2()));
  const std::size_t half = rec.error.size() / 2;
  double worst = 0.0;
  for (std::size_t k = half; k < rec.error.size(); ++k) worst = std::max(worst, rec.error[k]);
  EXPECT_LE(worst, bound * (1.0 + 1e-9));
  EXPECT_GT(worst, 0.0);  // it does chatter: the raw law never settles exactly
  // and the torque keeps flipping at tau_max
  EXPECT_NEAR(rec.max_tau.back(), world.spec.tau_max_Nm, 1e-9);
}

TEST(TimeOpt, WithTheAutoCapErrorNeverGrowsAfterEnteringTheBand) {
  const model::World world = MakeWorld(
      Complete(6), {0}, {{0, 0}, {0.1, 1}, {0.2, -1}, {0.3, 0.5}, {0.4, -0.5}, {0.25, 1.5}},
      "timeopt", 0.1, 0.001, 2.0);
  Recorder rec;
  RunIdeal(world, &rec);
  const double band = world.spec.tol * rec.error.front();
  std::size_t k0 = 0;
  while (k0 < rec.error.size() && rec.error[k0] > band) ++k0;
  ASSERT_LT(k0, rec.error.size());
  for (std::size_t k = k0 + 1; k < rec.error.size(); ++k) {
    EXPECT_LE(rec.error[k], rec.error[k - 1] * (1.0 + 1e-12) + 1e-15) << "tick " << k;
  }
}

TEST(TimeOptLocal, ConvergesOnADirectedChainAndADirectedRing) {
  const std::vector<std::pair<double, double>> vw = {
      {0, 0}, {0.5, 1}, {-0.2, -1}, {0.3, 2}, {0.1, -2}};
  std::vector<model::Edge> chain, ring;
  for (int i = 0; i + 1 < 5; ++i) chain.emplace_back(i, i + 1);
  for (int i = 0; i < 5; ++i) ring.emplace_back(i, (i + 1) % 5);
  for (const auto& edges : {chain, ring}) {
    const model::World world = MakeWorld(edges, {0}, vw, "timeopt-local", 0.1, 0.001, 3.0);
    const model::RunSummary s = RunIdeal(world, nullptr);
    ASSERT_TRUE(s.convergence_time_s.has_value());
    EXPECT_LT(s.final_error, 1e-6 * s.E0);
    EXPECT_LE(s.max_abs_torque_Nm, world.spec.tau_max_Nm + kTorqueSlack);
  }
}

TEST(Consensus, PaperBaselineConvergesAtTheLinearRate) {
  // alpha = 1, k = 1: e(t) ~ exp(-lambda_min(H) t). A single pinned robot has H = 1, so the error
  // leaves the 2 % band at ln(1 / 0.02) s, whatever tau_max (as long as it does not clamp)
  const model::World world = MakeWorld({}, {0}, {{0.2, 0.3}}, "consensus", 10.0, 0.001, 6.0);
  const model::RunSummary s = RunIdeal(world, nullptr);
  ASSERT_TRUE(s.convergence_time_s.has_value());
  // the discrete decay (1 - dt)^k differs from exp(-t) by O(dt) in time
  EXPECT_NEAR(*s.convergence_time_s, std::log(1.0 / 0.02), 0.005);
}

TEST(Simulate, NoiseIsReproducibleAndSeedSensitive) {
  model::World world = MakeWorld(Complete(3), {0}, {{0, 0}, {0.1, 1}, {0.2, -1}}, "timeopt", 0.1);
  world.spec.noise.speed_std_radps = 0.05;
  world.spec.noise.torque_std_Nm = 0.001;
  Recorder a, b, c;
  RunIdeal(world, &a);
  RunIdeal(world, &b);
  world.spec.noise.seed = 2;
  RunIdeal(world, &c);
  EXPECT_EQ(a.error, b.error);
  EXPECT_NE(a.error, c.error);
}

}  // namespace
// run-time stops (README: what a run leaves behind): the loop keeps what it measured up to the
// last good tick and says why, at which tick and for which robot

// every robot at rest; step `fail_at` turns robot `bad`'s state into NaN and fails, as the ideal
// model does
class FailingEngine final : public engine::Engine {
 public:
  FailingEngine(int n, int fail_at, int bad) : robots_(n), fail_at_(fail_at), bad_(bad) {}
  std::string name() const override { return "failing"; }
  int size() const override { return static_cast<int>(robots_.size()); }
  void Sample(std::span<model::RobotSample> out) const override {
    std::copy(robots_.begin(), robots_.end(), out.begin());
  }
  core::Status Step(std::span<const Eigen::Vector2d>, double) override {
    if (++steps_ < fail_at_) return core::Ok{};
    robots_[bad_].x_m = std::numeric_limits<double>::quiet_NaN();
    return core::Internal("robot " + std::to_string(bad_) + ": the state became NaN");
  }

 private:
  std::vector<model::RobotSample> robots_;
  int steps_ = 0, fail_at_, bad_;
};

// the consensus law, except that robot `bad` gets an infinite torque from tick `at` on
class InfiniteTorqueAt final : public control::Controller {
 public:
  InfiniteTorqueAt(std::int64_t at, int bad, double dt) : at_(at), bad_(bad), dt_(dt) {}
  std::string name() const override { return "inf-at"; }
  void Compute(const control::TickInput& in, std::span<Eigen::Vector2d> tau,
               std::span<double> alpha) override {
    for (std::size_t i = 0; i < tau.size(); ++i) {
      tau[i] = in.q_r - in.q[i];
      alpha[i] = 1.0;
    }
    if (std::llround(in.t_s / dt_) >= at_) tau[bad_][1] = std::numeric_limits<double>::infinity();
  }

 private:
  std::int64_t at_;
  int bad_;
  double dt_;
};

TEST(SimulateStops, AnEngineNanKeepsTheTicksBeforeAndNamesTheRobotAndTheTick) {
  const model::World w = MakeWorld(Complete(3), {0}, {{0, 0}, {0.1, 0}, {0.2, 0}}, "timeopt");
  FailingEngine engine(3, 5, 2);
  auto controller = factory::MakeController(w);
  ASSERT_TRUE(controller.ok());
  Recorder rec;
  model::RunSummary stopped;
  SimOptions opt;
  opt.observers.push_back(&rec);
  opt.stopped_summary = &stopped;
  auto s = Simulate(w, engine, **controller, opt);
  ASSERT_FALSE(s.ok());
  EXPECT_EQ(s.error().exit_code(), 1);
  ASSERT_TRUE(stopped.stop);
  EXPECT_EQ(stopped.stop->kind, model::AnomalyKind::kNan);
  EXPECT_EQ(stopped.stop->robot, 2);
  EXPECT_EQ(stopped.stop->tick, 5);
  EXPECT_DOUBLE_EQ(stopped.stop->t_s, 5 * w.spec.dt_s);
  EXPECT_NE(stopped.stop->detail.find("robot 2: the state became NaN"), std::string::npos);
  EXPECT_EQ(rec.error.size(), 5u);  // ticks 0..4: the NaN state is not logged
  for (double e : rec.error) EXPECT_TRUE(std::isfinite(e));
}

TEST(SimulateStops, ANonFiniteTorqueStopsBeforeItsTickIsLoggedOrClamped) {
  const model::World w = MakeWorld(Complete(3), {0}, {{0, 0}, {0.1, 0}, {0.2, 0}}, "timeopt");
  auto engine = factory::MakeEngine(w, "ideal");
  ASSERT_TRUE(engine.ok());
  InfiniteTorqueAt controller(3, 1, w.spec.dt_s);
  Recorder rec;
  model::RunSummary stopped;
  SimOptions opt;
  opt.observers.push_back(&rec);
  opt.stopped_summary = &stopped;
  auto s = Simulate(w, **engine, controller, opt);
  ASSERT_FALSE(s.ok());
  ASSERT_TRUE(stopped.stop);
  EXPECT_EQ(stopped.stop->kind, model::AnomalyKind::kController);
  EXPECT_EQ(stopped.stop->robot, 1);
  EXPECT_EQ(stopped.stop->tick, 3);
  EXPECT_EQ(rec.max_tau.size(), 3u);
  for (double m : rec.max_tau) EXPECT_LE(m, w.spec.tau_max_Nm + kTorqueSlack);
}

TEST(SimulateStops, WithoutAStoppedSummaryTheStopIsJustTheDiagnostic) {
  const model::World w = MakeWorld(Complete(2), {0}, {{0, 0}, {0.1, 0}}, "timeopt");
  FailingEngine engine(2, 2, 1);
  auto controller = factory::MakeController(w);
  ASSERT_TRUE(controller.ok());
  auto s = Simulate(w, engine, **controller, SimOptions{});
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.error().message.find("robot 1: the state became NaN"), std::string::npos);
}

}  // namespace tocsim::sim
