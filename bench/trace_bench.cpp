// Trace output: trace.h5 (HDF5, shuffle + deflate) against trace.csv, written and read in the same
// run. A 100-robot world on the ideal engine; "write" is the whole run with the trace writer as
// its observer, beside the same run with no trace (the baseline, so the writer's cost is the
// difference); "read" is io::ReadTrace of the file the write left, every column. Counters: the
// file's size (MB) and its size per sample per robot (bytes).
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <memory>
#include <string>

#include <benchmark/benchmark.h>
#include <unistd.h>

#include "factory/factory.h"
#include "io/trace_h5.h"
#include "io/trace_reader.h"
#include "io/trace_writer.h"
#include "io/world_reader.h"
#include "sim/simulation.h"

namespace {

using namespace tocsim;

constexpr int kRobots = 100;
constexpr int kTicks = 3000;  // 3 s at dt 1 ms: 3001 samples of 100 robots

const model::World& BenchWorld() {
  static const model::World world = [] {
    const std::string yaml =
        "name: bench\nrobot: models/burger/burger.urdf\ntau_max: 0.02\ndt: 0.001\nduration: " +
        std::to_string(kTicks * 0.001) +
        "\nreference: {v: 0.2, omega: 0.3}\ncontroller: {law: timeopt}\n"
        "graph: {topology: ring, pinned: [0]}\nrobots: {count: " +
        std::to_string(kRobots) +
        ", spacing: 0.6, v: [0.0, 0.2], omega: [-0.5, 0.5]}\n"
        "noise: {seed: 1, speed_std: 0.01, torque_std: 0.0005}\n";
    auto w = io::LoadWorldFromText(yaml, std::string(TOCSIM_SOURCE_DIR) + "/bench.yaml");
    if (!w) {
      std::fprintf(stderr, "%s\n", w.error().ToString().c_str());
      std::abort();
    }
    return *w;
  }();
  return world;
}

std::filesystem::path Dir() {
  static const std::filesystem::path dir = [] {
    auto d = std::filesystem::temp_directory_path() /
             ("tocsim_trace_bench_" + std::to_string(::getpid()));
    std::filesystem::create_directories(d);
    return d;
  }();
  return dir;
}

// format: 0 none (the baseline), 1 csv, 2.. hdf5 at deflate level format - 2
std::filesystem::path PathOf(int format) {
  if (format == 1) return Dir() / "trace.csv";
  return Dir() / ("trace_" + std::to_string(format - 2) + ".h5");
}

std::unique_ptr<io::TraceOutput> Writer(int format) {
  const model::World& w = BenchWorld();
  if (format == 0) return nullptr;
  if (format == 1) {
    return std::make_unique<io::TraceWriter>(PathOf(format), w.spec.log_every, w.spec.tick_count(),
                                             false, false);
  }
  return std::make_unique<io::Hdf5TraceWriter>(PathOf(format), w, false, format - 2);
}

void Run(int format) {
  const model::World& w = BenchWorld();
  auto engine = factory::MakeEngine(w, w.spec.engine, engine::EngineOptions{1});
  auto controller = factory::MakeController(w);
  if (!engine || !controller) std::abort();
  std::unique_ptr<io::TraceOutput> trace = Writer(format);
  sim::SimOptions options;
  if (trace) options.observers.push_back(trace.get());
  auto summary = sim::Simulate(w, **engine, **controller, options);
  if (!summary || (trace && !trace->Commit())) std::abort();
}

void SetLabel(benchmark::State& state, int format) {
  if (format == 0) return state.SetLabel("no trace (baseline)");
  state.SetLabel(format == 1 ? "csv" : "hdf5 deflate " + std::to_string(format - 2));
  const double bytes = static_cast<double>(std::filesystem::file_size(PathOf(format)));
  state.counters["MB"] = bytes / 1e6;
  state.counters["B_per_value_row"] = bytes / ((kTicks + 1.0) * kRobots);
}

void BM_Write(benchmark::State& state) {
  const int format = static_cast<int>(state.range(0));
  for (auto _ : state) Run(format);
  SetLabel(state, format);
}

void BM_Read(benchmark::State& state) {
  const int format = static_cast<int>(state.range(0));
  if (!std::filesystem::exists(PathOf(format))) Run(format);
  for (auto _ : state) {
    auto table = io::ReadTrace(PathOf(format));
    if (!table) std::abort();
    benchmark::DoNotOptimize(table->rows());
  }
  SetLabel(state, format);
}

// none, csv, hdf5 at deflate 0 (shuffle only), 1 (tocsim's: io::kTraceH5Deflate), 4, 6 and 9
BENCHMARK(BM_Write)->Arg(0)->Arg(1)->Arg(2)->Arg(3)->Arg(6)->Arg(8)->Arg(11)->Unit(
    benchmark::kMillisecond);
BENCHMARK(BM_Read)->Arg(1)->Arg(3)->Arg(6)->Unit(benchmark::kMillisecond);

}  // namespace

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  std::filesystem::remove_all(Dir());
  return 0;
}
