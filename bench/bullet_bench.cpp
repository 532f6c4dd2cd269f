// Bullet engine speed. Every figure prints its baseline from the
// same run: a minimal loop on raw Bullet with the same robots (raw_bullet_loop.cpp), one thread
// against two, the solver's cap against its early exit, the loop without a trace.
//   BM_RawBullet/N/ticks/tol_nm_per_s   the baseline: one Bullet world, one thread
//   BM_Bullet/N/ticks/threads/tol/log   the whole tick loop (timeopt, clamp, metrics, trace.csv
//                                       every `log` ticks, 0 = none) on the Bullet engine
//   BM_Accuracy/tol                     what the early exit costs in accuracy: the straight-line
//                                       closed form (ppm) and the heading drift (rad)
//   BM_TraceWriter/N/log                trace.csv alone: ticks of a 100-robot Bullet run replayed
//                                       into io::TraceWriter (us per tick), against
//   BM_TraceWriterBefore/N/log          the writer as it was in its first version (same bytes)
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <map>
#include <memory>
#include <string>
#include <type_traits>
#include <vector>

#include <benchmark/benchmark.h>
#include <time.h>

#include "core/atomic_file.h"
#include "engine/bullet/bullet_engine.h"
#include "factory/factory.h"
#include "io/trace_writer.h"
#include "io/world_reader.h"
#include "model/trace_column.h"
#include "raw_bullet_loop.h"
#include "sim/simulation.h"

namespace {

using namespace tocsim;

constexpr double kSpacing_m = 0.6;

// n burgers (or pioneers: tau_max 1 N m, 1.2 m apart) on a grid, a ring graph, `ticks` ticks of
// 1 ms, the given solver tolerance
model::World GridWorld(int n, int ticks, double tol_mps, bool pioneer = false) {
  const std::string robot =
      pioneer ? "pioneer/pioneer.urdf\ntau_max: 1.0" : "burger/burger.urdf\ntau_max: 0.02";
  const double spacing = pioneer ? 2.0 * kSpacing_m : kSpacing_m;
  const std::string yaml =
      "name: bench\nrobot: models/" + robot +
      "\ndt: 0.001\nduration: " + std::to_string(ticks * 0.001) +
      "\nreference: {v: 0.2, omega: 0.3}\ncontroller: {law: timeopt}\n"
      "graph: {topology: ring, pinned: [0]}\nengine: bullet\nbullet: {solver_tolerance: " +
      std::to_string(tol_mps) + "}\nrobots: {count: " + std::to_string(n) +
      ", spacing: " + std::to_string(spacing) + ", v: [0.0, 0.2], omega: [-0.5, 0.5]}\n";
  auto w = io::LoadWorldFromText(yaml, std::string(TOCSIM_SOURCE_DIR) + "/bench.yaml");
  if (!w) {
    std::fprintf(stderr, "%s\n", w.error().ToString().c_str());
    std::abort();
  }
  return *w;
}

// CPU seconds this process has used, all threads together
double ProcessCpuSeconds() {
  timespec t{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

// range(2) is the tolerance in nm/s (integers only in benchmark arguments)
double TolFromArg(std::int64_t nm_per_s) { return static_cast<double>(nm_per_s) * 1e-9; }

void BM_RawBullet(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  const int ticks = static_cast<int>(state.range(1));
  double build_s = 0.0, step_s = 0.0;
  for (auto _ : state) {
    const bench::RawBulletResult r =
        bench::RunRawBullet(n, ticks, kSpacing_m, TolFromArg(state.range(2)));
    build_s += r.build_s;
    step_s += r.step_s;
  }
  const double it = static_cast<double>(state.iterations());
  state.counters["robot_ticks_per_s"] = n * ticks * it / step_s;
  state.counters["realtime_x"] = ticks * 0.001 * it / step_s;
  state.counters["build_s"] = build_s / it;
}

void RunBullet(benchmark::State& state, bool pioneer) {
  const int n = static_cast<int>(state.range(0));
  const int ticks = static_cast<int>(state.range(1));
  const int threads = static_cast<int>(state.range(2));
  const int log_every = static_cast<int>(state.range(4));
  const model::World world = GridWorld(n, ticks, TolFromArg(state.range(3)), pioneer);
  const std::filesystem::path trace_path = std::filesystem::temp_directory_path() /
                                           ("tocsim_bullet_bench_" + std::to_string(n) + ".csv");
  double total_s = 0.0, bullet_s = 0.0, build_s = 0.0;
  engine::BulletStats stats;
  std::int64_t refined_ticks = 0;
  double cpu_s = 0.0;
  for (auto _ : state) {
    state.PauseTiming();
    const auto t0 = std::chrono::steady_clock::now();
    auto made = factory::MakeEngine(world, "bullet", {.threads = threads});
    build_s += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    auto controller = factory::MakeController(world);
    if (!made || !controller) {
      state.SkipWithError("cannot build the world");
      return;
    }
    std::unique_ptr<io::TraceWriter> trace;
    sim::SimOptions options;
    if (log_every > 0) {
      trace = std::make_unique<io::TraceWriter>(trace_path, log_every, world.spec.tick_count(),
                                                true, false);
      options.observers.push_back(trace.get());
    }
    state.ResumeTiming();
    const double cpu0 = ProcessCpuSeconds();
    auto summary = sim::Simulate(world, **made, **controller, options);
    cpu_s += ProcessCpuSeconds() - cpu0;
    if (!summary) {
      state.SkipWithError(summary.error().ToString().c_str());
      return;
    }
    if (trace && !trace->Commit()) state.SkipWithError("trace");
    total_s += summary->wall_time_s;
    bullet_s += summary->profile.engine_s;  // the loop's actuate/step phase
    stats = *engine::GetBulletStats(**made);
    refined_ticks = (*made)->rigid_report()->energy.refined_ticks;
  }
  std::filesystem::remove(trace_path);
  const double it = static_cast<double>(state.iterations());
  state.counters["robot_ticks_per_s"] = n * ticks * it / total_s;
  state.counters["realtime_x"] = ticks * 0.001 * it / total_s;
  state.counters["outside_bullet_share"] = 1.0 - bullet_s / total_s;
  state.counters["build_s"] = build_s / it;
  state.counters["sweeps_per_step"] =
      static_cast<double>(stats.solver_iterations) / static_cast<double>(stats.island_steps);
  state.counters["islands"] = stats.islands;
  state.counters["us_per_robot_tick"] = 1e6 * total_s / (n * ticks * it);
  state.counters["refined_share"] = static_cast<double>(refined_ticks) / ticks;
  // how many cores the run got: near the thread count on idle cores, lower on a loaded machine
  state.counters["cpu_per_wall"] = cpu_s / total_s;
  state.counters["cpu_us_per_robot_tick"] = 1e6 * cpu_s / (n * ticks * it);
}

void BM_Bullet(benchmark::State& state) { RunBullet(state, false); }
void BM_BulletPioneer(benchmark::State& state) { RunBullet(state, true); }

// (robots, ticks, tol nm/s): Bullet's defaults (no early exit) and tocsim's 1e-6 m/s
// Raw Bullet puts every robot in one world, where building costs the team squared (its pair
// cache) and so does a step at 1000 robots: two ticks suffice there.
BENCHMARK(BM_RawBullet)
    ->Args({100, 200, 0})
    ->Args({100, 200, 1000})
    ->Args({1000, 2, 1000})
    ->Unit(benchmark::kMillisecond)
    ->Iterations(1);

// (robots, ticks, threads, tol nm/s, log_every)
BENCHMARK(BM_Bullet)
    ->Args({100, 200, 1, 0,
            0})  // the cap only, one thread (in its first version, less the pair cache)
    ->Args({100, 200, 1, 1000, 0})   // early exit, one thread
    ->Args({100, 200, 2, 1000, 0})   // early exit, two threads: figure 1
    ->Args({100, 200, 2, 1000, 1})   // with trace.csv of every tick: figure 6
    ->Args({100, 200, 2, 1000, 10})  // trace.csv every 10th tick
    ->Args({1000, 20, 1, 1000, 0})
    ->Args({1000, 20, 2, 1000, 0})  // figure 2
    ->Unit(benchmark::kMillisecond)
    ->Iterations(1);

// (robots, ticks, threads, tol nm/s, log_every): large teams of pioneers, where the energy audit
// decides per island whether a tick is re-run (refined_share: the share of ticks with any island
// re-run; the whole-world audit before re-ran every tick of these runs), best of 3
BENCHMARK(BM_BulletPioneer)
    ->Args({1000, 5, 2, 1000, 0})
    ->Args({3000, 5, 2, 1000, 0})
    ->Args({5000, 5, 2, 1000, 0})
    ->Unit(benchmark::kMillisecond)
    ->Iterations(1)
    ->Repetitions(3);

// pioneers, 1 thread against 2, repeated (best of the repetitions: a shared machine makes any one
// run noisy)
BENCHMARK(BM_BulletPioneer)
    ->Args({100, 200, 1, 1000, 0})
    ->Args({100, 200, 2, 1000, 0})
    ->Args({1000, 20, 1, 1000, 0})
    ->Args({1000, 20, 2, 1000, 0})
    ->Unit(benchmark::kMillisecond)
    ->Iterations(1)
    ->Repetitions(5);

// the straight-line closed form at several tolerances: v' = 2 tau / (m r + 2 Iw / r)
void BM_Accuracy(benchmark::State& state) {
  const double tol = TolFromArg(state.range(0));
  const std::string yaml =
      "name: acc\nrobot: models/burger/burger.urdf\ntau_max: 0.05\nduration: 1\ndt: 0.001\n"
      "reference: {v: 0.2, omega: 0}\nengine: bullet\nbullet: {solver_tolerance: " +
      std::to_string(tol) + "}\nrobots:\n  - {x: 0, y: 0, yaw: 0.3}\n";
  auto w = io::LoadWorldFromText(yaml, std::string(TOCSIM_SOURCE_DIR) + "/acc.yaml");
  if (!w) std::abort();
  const model::DiffDriveParams& p = w->params;
  double rel = 0.0, heading = 0.0;
  for (auto _ : state) {
    auto e = factory::MakeEngine(*w, "bullet", {.threads = 1});
    const std::vector<Eigen::Vector2d> tau(1, Eigen::Vector2d(0.01, 0.01));
    for (int k = 0; k < 200; ++k) {
      if (!(*e)->Step(tau, 0.001)) std::abort();
    }
    std::vector<model::RobotSample> s(1);
    (*e)->Sample(s);
    const double expected = 2.0 * 0.01 / (p.m_kg * p.r_m + 2.0 * p.Iw_kgm2 / p.r_m);
    rel = s[0].v_mps / 0.2 / expected - 1.0;
    heading = s[0].yaw_rad - 0.3;
  }
  state.counters["forward_accel_err_ppm"] = rel * 1e6;
  state.counters["heading_drift_rad"] = heading;
}
BENCHMARK(BM_Accuracy)->Arg(0)->Arg(100)->Arg(1000)->Arg(3000)->Arg(10000)->Iterations(1);

// the ticks of a run, copied as the loop showed them
class TickRecorder final : public model::TickObserver {
 public:
  struct Tick {
    std::int64_t k;
    double t_s;
    std::vector<model::RobotSample> robots;
    std::vector<Eigen::Vector2d> tau, accel;
    std::vector<double> alpha;
  };
  void OnTick(const model::TickView& v) override {
    ticks.push_back({v.k,
                     v.t_s,
                     {v.robots.begin(), v.robots.end()},
                     {v.tau.begin(), v.tau.end()},
                     {v.accel.begin(), v.accel.end()},
                     {v.alpha.begin(), v.alpha.end()}});
  }
  static model::TickView View(const Tick& t) {
    return {.k = t.k,
            .t_s = t.t_s,
            .robots = t.robots,
            .tau = t.tau,
            .alpha = t.alpha,
            .accel = t.accel};
  }
  std::vector<Tick> ticks;
};

// 200 ticks of n robots on Bullet, recorded once per process
const std::vector<TickRecorder::Tick>& RecordedTicks(int n) {
  static std::map<int, TickRecorder> runs;
  TickRecorder& rec = runs[n];
  if (!rec.ticks.empty()) return rec.ticks;
  const model::World world = GridWorld(n, 200, 1e-6);
  auto made = factory::MakeEngine(world, "bullet", {.threads = 1});
  auto controller = factory::MakeController(world);
  if (!made || !controller) std::abort();
  sim::SimOptions options;
  options.observers.push_back(&rec);
  if (!sim::Simulate(world, **made, **controller, options)) std::abort();
  return rec.ticks;
}

// the trace writer in its first version: a number at a time appended to a string, robot index by
// std::to_string, flushed after a tick once over 1 MB
class TraceWriterBefore final : public model::TickObserver {
 public:
  TraceWriterBefore(const std::filesystem::path& path, int log_every, std::int64_t last_tick)
      : file_(path), log_every_(log_every), last_tick_(last_tick) {
    file_.Write(io::TraceHeader(true));
  }
  void OnTick(const model::TickView& view) override {
    if (view.k % log_every_ != 0 && view.k != last_tick_) return;
    for (std::size_t i = 0; i < view.robots.size(); ++i) {
      for (std::size_t c = 0; c < model::TraceColumnCount(true); ++c) {
        if (c > 0) buffer_ += ',';
        const model::TraceColumnInfo& col = model::kTraceColumns[c];
        if (col.column == model::TraceColumn::kRobot) {
          buffer_ += std::to_string(i);
        } else {
          io::AppendNumber(&buffer_, col.get(view, i));
        }
      }
      buffer_ += '\n';
    }
    if (buffer_.size() > (1u << 20) || view.k == last_tick_) {
      file_.Write(buffer_);
      buffer_.clear();
    }
  }
  core::Status Commit() {
    file_.Write(buffer_);
    return file_.Commit();
  }

 private:
  core::AtomicFile file_;
  int log_every_;
  std::int64_t last_tick_;
  std::string buffer_;
};

std::string ReadAll(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

// range(0): robots; range(1): log_every. Counts every tick of the run, logged or not, so the
// figure compares with a Bullet tick directly.
template <class Writer>
void TraceWriterBench(benchmark::State& state, const char* name) {
  const int n = static_cast<int>(state.range(0));
  const int log_every = static_cast<int>(state.range(1));
  const auto& ticks = RecordedTicks(n);
  const std::int64_t last = ticks.back().k;
  const std::filesystem::path path =
      std::filesystem::temp_directory_path() / (std::string("tocsim_") + name + ".csv");
  for (auto _ : state) {
    std::unique_ptr<Writer> w;
    if constexpr (std::is_same_v<Writer, io::TraceWriter>) {
      w = std::make_unique<io::TraceWriter>(path, log_every, last, true, false);
    } else {
      w = std::make_unique<TraceWriterBefore>(path, log_every, last);
    }
    for (const auto& t : ticks) w->OnTick(TickRecorder::View(t));
    if (!w->Commit()) state.SkipWithError("cannot write the trace");
  }
  state.counters["us_per_tick"] = benchmark::Counter(
      static_cast<double>(ticks.size()) * 1e-6,
      benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
  state.counters["bytes_per_tick"] =
      static_cast<double>(std::filesystem::file_size(path)) / static_cast<double>(ticks.size());
  std::filesystem::remove(path);
}

void BM_TraceWriter(benchmark::State& state) {
  TraceWriterBench<io::TraceWriter>(state, "trace_now");
}
void BM_TraceWriterBefore(benchmark::State& state) {
  TraceWriterBench<TraceWriterBefore>(state, "trace_before");
}
// one thread writes: its CPU time (file writes included) is the cost
BENCHMARK(BM_TraceWriterBefore)->Args({100, 1})->Args({100, 10});
BENCHMARK(BM_TraceWriter)->Args({100, 1})->Args({100, 10});

// the writer's bytes are the old writer's bytes, tick for tick (checked before timing anything)
void BM_TraceWriterSameBytes(benchmark::State& state) {
  const auto& ticks = RecordedTicks(100);
  const auto dir = std::filesystem::temp_directory_path();
  for (auto _ : state) {
    io::TraceWriter now(dir / "tocsim_same_now.csv", 1, ticks.back().k, true, false);
    TraceWriterBefore before(dir / "tocsim_same_before.csv", 1, ticks.back().k);
    for (const auto& t : ticks) {
      now.OnTick(TickRecorder::View(t));
      before.OnTick(TickRecorder::View(t));
    }
    if (!now.Commit() || !before.Commit()) state.SkipWithError("cannot write the trace");
  }
  const bool same = ReadAll(dir / "tocsim_same_now.csv") == ReadAll(dir / "tocsim_same_before.csv");
  state.counters["identical"] = same ? 1 : 0;
  if (!same) state.SkipWithError("trace bytes differ from the writer in its first version");
  std::filesystem::remove(dir / "tocsim_same_now.csv");
  std::filesystem::remove(dir / "tocsim_same_before.csv");
}
BENCHMARK(BM_TraceWriterSameBytes)->Iterations(1);

}  // namespace

BENCHMARK_MAIN();
