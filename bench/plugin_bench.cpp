// What a controller plugin costs per tick: the same law (timeopt-local) built in, as the
// C plugin of examples/plugins loaded into the process, and as that plugin isolated in a child
// process (`controller: {plugin: ..., isolate: true}`, torques over a pipe). The ideal engine
// steps, so the law's own cost and the plugin's transport are most of the tick.
#include <cstdio>
#include <cstdlib>
#include <string>

#include <benchmark/benchmark.h>

#include "factory/factory.h"
#include "io/world_reader.h"
#include "sim/simulation.h"

namespace {

using namespace tocsim;

constexpr int kTicks = 2000;

enum Mode : int { kBuiltIn = 0, kInProcess = 1, kIsolated = 2 };

std::string Controller(int mode) {
  const std::string plugin = TIMEOPT_LOCAL_C_PLUGIN;
  switch (mode) {
    case kBuiltIn:
      return "{law: timeopt-local, gain: 1.0}";
    case kInProcess:
      return "{plugin: " + plugin + ", gain: 1.0}";
    default:
      return "{plugin: " + plugin + ", gain: 1.0, isolate: true}";
  }
}

// n burgers on a ring graph, under the given controller
model::World PluginWorld(int n, int mode) {
  const std::string yaml =
      "name: bench\nrobot: models/burger/burger.urdf\ntau_max: 0.02\ndt: 0.001\nduration: " +
      std::to_string(kTicks * 0.001) +
      "\nreference: {v: 0.2, omega: 0.3}\ncontroller: " + Controller(mode) +
      "\ngraph: {topology: ring, pinned: [0]}\nrobots: {count: " + std::to_string(n) +
      ", spacing: 0.6, v: [0.0, 0.2], omega: [-0.5, 0.5]}\n";
  auto w = io::LoadWorldFromText(yaml, std::string(TOCSIM_SOURCE_DIR) + "/bench.yaml");
  if (!w) {
    std::fprintf(stderr, "%s\n", w.error().ToString().c_str());
    std::abort();
  }
  return *w;
}

// args: robots, mode (0 built in, 1 plugin in the process, 2 isolated plugin)
void BM_PluginTick(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  const int mode = static_cast<int>(state.range(1));
  const model::World w = PluginWorld(n, mode);
  double loop_s = 0.0;
  for (auto _ : state) {
    auto e = factory::MakeEngine(w, "ideal", {.threads = 1});
    auto c = factory::MakeController(w);
    if (!e || !c) std::abort();
    auto summary = sim::Simulate(w, **e, **c, {});
    if (!summary || summary->stop) std::abort();
    loop_s += summary->wall_time_s;
  }
  const double ticks = static_cast<double>(kTicks + 1) * static_cast<double>(state.iterations());
  state.counters["us_per_tick"] = 1e6 * loop_s / ticks;
  state.counters["robot_ticks_per_s"] = static_cast<double>(n) * ticks / loop_s;
}

BENCHMARK(BM_PluginTick)
    ->ArgsProduct({{6, 100}, {kBuiltIn, kInProcess, kIsolated}})
    ->UseRealTime()
    ->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
