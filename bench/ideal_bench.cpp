// Ideal engine speed at up to a million robots, against two baselines measured
// in the same run: a memory-bandwidth triad (what the memory system can stream) and the engine as
// it was in its first version (an array of per-robot structs, one core), kept below as a reference.
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <string>
#include <vector>

#include <benchmark/benchmark.h>

#include "core/worker_pool.h"
#include "factory/factory.h"
#include "io/world_reader.h"
#include "sim/simulation.h"

namespace {

using namespace tocsim;

// n burgers on a grid, a ring graph
model::World RingWorld(int n, int ticks) {
  const std::string yaml =
      "name: bench\nrobot: models/burger/burger.urdf\ntau_max: 0.02\ndt: 0.001\nduration: " +
      std::to_string(ticks * 0.001) +
      "\nreference: {v: 0.2, omega: 0.3}\ncontroller: {law: timeopt}\n"
      "graph: {topology: ring, pinned: [0]}\nrobots: {count: " +
      std::to_string(n) + ", spacing: 0.6, v: [0.0, 0.2], omega: [-0.5, 0.5]}\n";
  auto w = io::LoadWorldFromText(yaml, std::string(TOCSIM_SOURCE_DIR) + "/bench.yaml");
  if (!w) {
    std::fprintf(stderr, "%s\n", w.error().ToString().c_str());
    std::abort();
  }
  return *w;
}

// the engine in its first version: one struct per robot, sampled by copy, one core
class AosReference {
 public:
  explicit AosReference(const model::World& w)
      : params_(w.params), Cinv_(w.params.Cinv(w.spec.wheel_inertia)) {
    for (const model::InitialState& s : w.spec.robots) {
      model::RobotSample r;
      r.x_m = s.x_m;
      r.y_m = s.y_m;
      r.yaw_rad = s.yaw_rad;
      r.q = params_.WheelSpeeds(s.v_mps, s.omega_radps);
      r.v_mps = params_.V(r.q);
      r.omega_radps = params_.Omega(r.q);
      robots_.push_back(r);
    }
  }
  void Sample(std::vector<model::RobotSample>& out) const {
    std::copy(robots_.begin(), robots_.end(), out.begin());
  }
  void Step(const std::vector<Eigen::Vector2d>& tau, double dt) {
    static const double kNode[3] = {0.5 - std::sqrt(15.0) / 10.0, 0.5,
                                    0.5 + std::sqrt(15.0) / 10.0};
    static const double kWeight[3] = {5.0 / 18.0, 8.0 / 18.0, 5.0 / 18.0};
    for (std::size_t i = 0; i < robots_.size(); ++i) {
      model::RobotSample& r = robots_[i];
      const Eigen::Vector2d q1 = r.q + dt * (Cinv_ * tau[i]);
      const double v0 = r.v_mps, w0 = r.omega_radps;
      const double v1 = params_.V(q1), w1 = params_.Omega(q1);
      double dx = 0.0, dy = 0.0;
      for (int g = 0; g < 3; ++g) {
        const double s = kNode[g] * dt;
        const double v = v0 + (v1 - v0) * kNode[g];
        const double yaw = r.yaw_rad + w0 * s + 0.5 * (w1 - w0) * kNode[g] * s;
        dx += kWeight[g] * v * std::cos(yaw);
        dy += kWeight[g] * v * std::sin(yaw);
      }
      r.x_m += dt * dx;
      r.y_m += dt * dy;
      r.yaw_rad += dt * 0.5 * (w0 + w1);
      r.q = q1;
      r.v_mps = v1;
      r.omega_radps = w1;
      if (!std::isfinite(r.x_m + r.y_m + r.yaw_rad + q1[0] + q1[1])) std::abort();
    }
  }

 private:
  model::DiffDriveParams params_;
  Eigen::Matrix2d Cinv_;
  std::vector<model::RobotSample> robots_;
};

constexpr int kTicks = 5;

std::vector<Eigen::Vector2d> Torques(int n) {
  std::vector<Eigen::Vector2d> tau(n);
  for (int i = 0; i < n; ++i) tau[i] = Eigen::Vector2d(0.01 * std::sin(i), 0.01 * std::cos(i));
  return tau;
}

// engine ticks only (sample + step, as the loop calls them): the reference, one core
void BM_EngineAosReference(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  const model::World w = RingWorld(n, kTicks);
  AosReference e(w);
  const auto tau = Torques(n);
  std::vector<model::RobotSample> out(n);
  for (auto _ : state) {
    e.Sample(out);
    e.Step(tau, 0.001);
    benchmark::ClobberMemory();
  }
  state.counters["robot_ticks_per_s"] =
      benchmark::Counter(static_cast<double>(n) * state.iterations(), benchmark::Counter::kIsRate);
}

// engine ticks only: the structure-of-arrays engine on `threads` threads
void BM_EngineSoa(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  const int threads = static_cast<int>(state.range(1));
  const model::World w = RingWorld(n, kTicks);
  auto e = factory::MakeEngine(w, "ideal", {.threads = threads});
  const auto tau = Torques(n);
  std::vector<model::RobotSample> out(n);
  for (auto _ : state) {
    (*e)->Sample(out);
    if (!(*e)->Step(tau, 0.001)) std::abort();
    benchmark::ClobberMemory();
  }
  state.counters["robot_ticks_per_s"] =
      benchmark::Counter(static_cast<double>(n) * state.iterations(), benchmark::Counter::kIsRate);
  // what a tick must move per robot: torques in (16 B), state in and out (2 x 40 B), the sample
  // out (72 B, plus 72 B read for ownership)
  state.counters["bytes_per_robot_tick"] = 16 + 80 + 144;
}

// the whole tick loop (timeopt on a ring, clamp, metrics), as tocsim run does it without a trace:
// kLoopTicks ticks a run, so that the loop's set-up and summary (about 85 ms at a million robots)
// weigh as they do in a run of some length, not as in one of five ticks
constexpr int kLoopTicks = 50;
void BM_TickLoop(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  const int threads = static_cast<int>(state.range(1));
  const model::World w = RingWorld(n, kLoopTicks);
  double total_s = 0.0;
  for (auto _ : state) {
    auto e = factory::MakeEngine(w, "ideal", {.threads = threads});
    auto c = factory::MakeController(w);
    auto summary = sim::Simulate(w, **e, **c, {});
    if (!summary) std::abort();
    total_s += summary->wall_time_s;
  }
  state.counters["robot_ticks_per_s"] =
      static_cast<double>(n) * (kLoopTicks + 1) * static_cast<double>(state.iterations()) / total_s;
}

// the formation layer's cost (docs/ALGORITHM.md section 9): the tick loop under timeopt-local on a
// ring, with a grid formation (arg 1 = 1) against the same world without one (arg 1 = 0), in the
// same run; wall time of the loop alone, one thread. Straight ahead: a 1,000-robot grid 16 m
// wide cannot turn at tau_max 0.02 N m (its outer slots would need metres per second)
void BM_FormationTickLoop(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  const bool formation = state.range(1) != 0;
  const int ticks = 2000;
  const std::string yaml =
      "name: bench\nrobot: models/burger/burger.urdf\ntau_max: 0.02\ndt: 0.001\nduration: " +
      std::to_string(ticks * 0.001) +
      "\nreference: {v: 0.2, omega: 0.0}\ncontroller: {law: timeopt-local}\n"
      "graph: {topology: ring, pinned: [0]}\nrobots: {count: " +
      std::to_string(n) + ", spacing: 0.6, yaw: 1.5707963267948966}\n" +
      (formation ? "formation: {shape: {kind: grid, spacing: 0.5}}\n" : "");
  auto w = io::LoadWorldFromText(yaml, std::string(TOCSIM_SOURCE_DIR) + "/bench.yaml");
  if (!w) std::abort();
  double total_s = 0.0;
  for (auto _ : state) {
    auto e = factory::MakeEngine(*w, "ideal", {.threads = 1});
    auto c = factory::MakeController(*w);
    auto summary = sim::Simulate(*w, **e, **c, {});
    if (!summary) std::abort();
    total_s += summary->wall_time_s;
  }
  state.counters["robot_ticks_per_s"] =
      static_cast<double>(n) * (ticks + 1) * static_cast<double>(state.iterations()) / total_s;
}

// the memory-bandwidth baseline: a = b + s c over arrays far larger than the caches, on
// `threads` threads; 24 bytes per element (two reads, one write; plus the write's read for
// ownership, which the counter leaves out, as STREAM does)
void BM_Triad(benchmark::State& state) {
  const int threads = static_cast<int>(state.range(0));
  constexpr int kN = 1 << 23;  // 3 x 64 MB
  std::vector<double> a(kN, 0.0), b(kN, 1.0), c(kN, 2.0);
  core::WorkerPool pool(threads);
  constexpr int kChunks = 64;
  for (auto _ : state) {
    pool.ParallelFor(kChunks, [&](int k) {
      const int lo = k * (kN / kChunks), hi = lo + kN / kChunks;
      for (int i = lo; i < hi; ++i) a[i] = b[i] + 3.0 * c[i];
    });
    benchmark::ClobberMemory();
  }
  state.counters["bytes_per_s"] = benchmark::Counter(
      24.0 * kN * static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}

BENCHMARK(BM_Triad)->Arg(1)->Arg(2)->UseRealTime()->Unit(benchmark::kMillisecond);
BENCHMARK(BM_EngineAosReference)->Arg(1000000)->UseRealTime()->Unit(benchmark::kMillisecond);
BENCHMARK(BM_EngineSoa)
    ->Args({1000000, 1})
    ->Args({1000000, 2})
    ->UseRealTime()
    ->Unit(benchmark::kMillisecond);
BENCHMARK(BM_FormationTickLoop)
    ->Args({6, 0})
    ->Args({6, 1})
    ->Args({1000, 0})
    ->Args({1000, 1})
    ->UseRealTime()
    ->Unit(benchmark::kMillisecond);
BENCHMARK(BM_TickLoop)
    ->Args({1000000, 1})
    ->Args({1000000, 2})
    ->UseRealTime()
    ->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
