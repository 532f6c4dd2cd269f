// Bullet engine speed: robot-ticks per second for 1, 10, 100 and 1000 robots on a grid, running
// the whole tick loop (timeopt law, clamp, metrics, trace.csv of every tick), and the share of the
// wall time spent outside Bullet's own stepSimulation (issue 3 asks for under 5 % at 100 robots).
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <memory>
#include <string>

#include <benchmark/benchmark.h>

#include "engine/bullet/bullet_engine.h"
#include "io/trace_writer.h"
#include "io/world_reader.h"
#include "sim/simulation.h"

namespace {

using namespace tocsim;

// n burgers 0.6 m apart on a grid, a ring graph, run for `ticks` ticks of 1 ms
model::World GridWorld(int n, int ticks) {
  const std::string yaml =
      "name: bench\nrobot: models/burger/burger.urdf\ntau_max: 0.02\ndt: 0.001\nduration: " +
      std::to_string(ticks * 0.001) +
      "\nreference: {v: 0.2, omega: 0.3}\ncontroller: {law: timeopt}\n"
      "graph: {topology: ring, pinned: [0]}\nengine: bullet\n"
      "robots: {count: " +
      std::to_string(n) + ", spacing: 0.6, v: [0.0, 0.2], omega: [-0.5, 0.5]}\n";
  auto w = io::LoadWorldFromText(yaml, std::string(TOCSIM_SOURCE_DIR) + "/bench.yaml");
  if (!w) {
    std::fprintf(stderr, "%s\n", w.error().ToString().c_str());
    std::abort();
  }
  return *w;
}

void BM_BulletTickLoop(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  const int ticks = static_cast<int>(state.range(1));
  const bool with_trace = state.range(2) != 0;
  const model::World world = GridWorld(n, ticks);
  const std::filesystem::path trace_path = std::filesystem::temp_directory_path() /
                                           ("tocsim_bullet_bench_" + std::to_string(n) + ".csv");
  double total_s = 0.0, bullet_s = 0.0;
  std::unique_ptr<engine::Engine> engine;
  for (auto _ : state) {
    // building (and tearing down) the world is not part of a tick
    state.PauseTiming();
    engine.reset();
    auto made = sim::MakeEngine(world, "bullet");
    auto controller = sim::MakeController(world);
    if (!made || !controller) {
      state.SkipWithError("cannot build the world");
      return;
    }
    engine = std::move(*made);
    io::TraceWriter trace(trace_path, 1, world.spec.tick_count(), true);
    sim::SimOptions options;
    if (with_trace) options.observers.push_back(&trace);
    state.ResumeTiming();

    auto summary = sim::Simulate(world, *engine, **controller, options);
    if (!summary) {
      state.SkipWithError(summary.error().ToString().c_str());
      return;
    }
    if (with_trace && !trace.Commit()) state.SkipWithError("trace");
    // the loop's own clock and Bullet's: the counters exclude building the world
    total_s += summary->wall_time_s;
    bullet_s += *engine::BulletStepWallTime(*engine);
  }
  engine.reset();
  std::filesystem::remove(trace_path);
  const double robot_ticks =
      static_cast<double>(n) * ticks * static_cast<double>(state.iterations());
  state.counters["robot_ticks_per_s"] = robot_ticks / total_s;
  state.counters["outside_bullet_share"] = 1.0 - bullet_s / total_s;
  state.counters["robots"] = n;
}

// (robots, ticks, trace.csv on/off): about a second of work each on one core
BENCHMARK(BM_BulletTickLoop)
    ->Args({1, 4000, 1})
    ->Args({10, 1000, 1})
    ->Args({100, 200, 1})
    ->Args({100, 200, 0})
    ->Args({1000, 20, 1})
    ->Unit(benchmark::kMillisecond)
    ->MinTime(1.0);

// the baseline measured in the same run: the same worlds on the ideal engine, no trace, so the
// ratio of the two robot_ticks_per_s counters is the price of rigid bodies
void BM_IdealTickLoop(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  const int ticks = static_cast<int>(state.range(1));
  const model::World world = GridWorld(n, ticks);
  double total_s = 0.0;
  for (auto _ : state) {
    auto engine = sim::MakeEngine(world, "ideal");
    auto controller = sim::MakeController(world);
    auto summary = sim::Simulate(world, **engine, **controller, {});
    if (!summary) {
      state.SkipWithError(summary.error().ToString().c_str());
      return;
    }
    total_s += summary->wall_time_s;
  }
  state.counters["robot_ticks_per_s"] =
      static_cast<double>(n) * ticks * static_cast<double>(state.iterations()) / total_s;
  state.counters["robots"] = n;
}
BENCHMARK(BM_IdealTickLoop)
    ->Args({1, 4000})
    ->Args({10, 1000})
    ->Args({100, 200})
    ->Args({1000, 20})
    ->Unit(benchmark::kMillisecond)
    ->MinTime(0.5);

}  // namespace

BENCHMARK_MAIN();
