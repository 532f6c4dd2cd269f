// Renderer speed: milliseconds per 1280x720 frame for 6 and 100 robots, and the wall time of the
// 2-second six-robot world rendered to MP4 (30 fps, --speed 0.25) next to simulating it alone.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <filesystem>
#include <string>

#include <benchmark/benchmark.h>
#include <sys/resource.h>

#include "app/run_pipeline.h"
#include "io/urdf_reader.h"
#include "render/camera.h"
#include "render/renderer.h"
#include "render/video_recorder.h"

namespace {

using namespace tocsim;

const std::string kSource = TOCSIM_SOURCE_DIR;

// n robots on a square grid 0.6 m apart, a ring graph plus the complete graph for six
render::SceneSetup GridTeam(int n, render::FrameState* frame) {
  auto robot = io::ReadUrdfFile(kSource + "/models/burger/burger.urdf", "burger.urdf");
  if (!robot) {
    std::fprintf(stderr, "%s\n", robot.error().ToString().c_str());
    std::abort();
  }
  render::SceneSetup s;
  s.robot = *robot;
  s.n_robots = n;
  s.pinned = {0};
  s.title = "bench";
  s.law = "timeopt";
  s.tau_max_Nm = 0.05;
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < n; ++j) {
      if (i != j && (n <= 6 || j == (i + 1) % n)) s.edges.push_back({i, j});
    }
  }
  const int side = static_cast<int>(std::ceil(std::sqrt(n)));
  frame->robots.resize(n);
  frame->trails.resize(n);
  frame->t_s = 1.0;
  for (int i = 0; i < n; ++i) {
    render::RobotPose& p = frame->robots[i];
    p.x_m = 0.6 * (i % side);
    p.y_m = 0.6 * (i / side);
    p.yaw_rad = 0.1 * i;
    // a curved trail of 60 points behind each robot
    for (int k = 0; k < 60; ++k) {
      const double a = 0.02 * k;
      frame->trails[i].push_back(
          {p.x_m - 0.5 * std::sin(a), p.y_m - 0.5 * (1 - std::cos(a)), frame->t_s - 0.03 * k});
    }
    std::reverse(frame->trails[i].begin(), frame->trails[i].end());
  }
  return s;
}

// CPU time of the whole process, llvmpipe's rasteriser threads included (ms)
double ProcessCpuMs() {
  timespec ts{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return 1e3 * static_cast<double>(ts.tv_sec) + 1e-6 * static_cast<double>(ts.tv_nsec);
}

// range(0): robots; range(1): MSAA samples (4 is what the commands use); range(2): 0 for the
// baseline, a frame that is only cleared, resolved and read back
void BM_Frame1280x720(benchmark::State& state) {
  render::FrameState frame;
  const render::SceneSetup setup = GridTeam(static_cast<int>(state.range(0)), &frame);
  render::RenderSettings rs;
  rs.msaa_samples = static_cast<int>(state.range(1));
  rs.scene = state.range(2) != 0;
  auto renderer = render::Renderer::Create(setup, rs);
  if (!renderer) {
    state.SkipWithError(renderer.error().ToString().c_str());
    return;
  }
  const render::Camera cam =
      render::FrameCamera(render::CameraMode::kFollow, setup, frame, 1280, 720);
  const double cpu0 = ProcessCpuMs();
  for (auto _ : state) {
    const render::Image& image = (*renderer)->Render(frame, cam);
    benchmark::DoNotOptimize(image.rgb.data());
  }
  // what a loaded machine does not change much: CPU per frame over all threads
  state.counters["cpu_ms"] = (ProcessCpuMs() - cpu0) / static_cast<double>(state.iterations());
}
// llvmpipe rasterises on worker threads: wall time is the measure
BENCHMARK(BM_Frame1280x720)
    ->Args({6, 4, 0})
    ->Args({6, 4, 1})
    ->Args({100, 4, 1})
    ->Args({6, 0, 0})
    ->Args({6, 0, 1})
    ->Args({100, 0, 1})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->MinTime(2.0);

// the six-robot world simulated alone, and simulated while recording 1280x720 MP4 at 30 fps in
// real time (2 s simulated: 61 frames); realtime_x > 1 is faster than real time
void SixRobots(benchmark::State& state, bool video) {
  auto world = app::LoadWorldWithOverrides(kSource + "/worlds/six_robots.yaml", {});
  if (!world) {
    state.SkipWithError(world.error().ToString().c_str());
    return;
  }
  const std::filesystem::path out = std::filesystem::temp_directory_path() / "tocsim_render_bench";
  std::int64_t frames = 0;
  double wall_s = 0.0;
  for (auto _ : state) {
    const auto t0 = std::chrono::steady_clock::now();
    app::RunRequest req;
    req.out_dir = out;
    req.quiet = true;
    std::unique_ptr<render::VideoRecorder> rec;
    if (video) {
      render::PlaybackSettings playback;
      playback.speed = 1.0;
      auto r = render::VideoRecorder::Open(*world, out / "six_robots.mp4", {}, playback);
      if (!r) {
        state.SkipWithError(r.error().ToString().c_str());
        return;
      }
      rec = std::move(*r);
      req.extra_observers.push_back(rec.get());
    }
    auto summary = app::RunWorld(*world, req);
    if (!summary) {
      state.SkipWithError(summary.error().ToString().c_str());
      return;
    }
    if (rec) {
      if (auto s = rec->Finish(); !s) {
        state.SkipWithError(s.error().ToString().c_str());
        return;
      }
      frames = rec->frames_written();
    }
    wall_s += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  }
  state.counters["realtime_x"] =
      world->spec.duration_s * static_cast<double>(state.iterations()) / wall_s;
  if (video) state.counters["frames"] = static_cast<double>(frames);
  std::filesystem::remove_all(out);
}

void BM_SimulateSixRobots(benchmark::State& state) { SixRobots(state, false); }
void BM_SimulateAndRenderMp4SixRobots(benchmark::State& state) { SixRobots(state, true); }
BENCHMARK(BM_SimulateSixRobots)->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(3);
BENCHMARK(BM_SimulateAndRenderMp4SixRobots)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->Iterations(1);

// CPU seconds of the children waited for so far (the tocsim command and its ffmpeg)
double ChildrenCpuS() {
  rusage u{};
  getrusage(RUSAGE_CHILDREN, &u);
  return u.ru_utime.tv_sec + u.ru_stime.tv_sec + 1e-6 * (u.ru_utime.tv_usec + u.ru_stime.tv_usec);
}

// `tocsim render` of the six-robot world's run folder to 1280x720 30 fps MP4, end to end (trace
// reading, rendering, ffmpeg), as a multiple of real time; range(0): --msaa
void BM_RenderCommandSixRobots(benchmark::State& state) {
  auto world = app::LoadWorldWithOverrides(kSource + "/worlds/six_robots.yaml", {});
  if (!world) {
    state.SkipWithError(world.error().ToString().c_str());
    return;
  }
  const std::filesystem::path dir =
      std::filesystem::temp_directory_path() / "tocsim_render_command_bench";
  app::RunRequest req;
  req.out_dir = dir;
  req.quiet = true;
  if (auto summary = app::RunWorld(*world, req); !summary) {
    state.SkipWithError(summary.error().ToString().c_str());
    return;
  }
  const std::string cmd = std::string(TOCSIM_EXE) + " render " + dir.string() + " -q --msaa " +
                          std::to_string(state.range(0)) + " > /dev/null";
  double wall_s = 0.0, cpu_s = 0.0;
  for (auto _ : state) {
    const double cpu0 = ChildrenCpuS();
    const auto t0 = std::chrono::steady_clock::now();
    if (std::system(cmd.c_str()) != 0) {
      state.SkipWithError(("failed: " + cmd).c_str());
      return;
    }
    wall_s += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    cpu_s += ChildrenCpuS() - cpu0;
  }
  const double video_s = world->spec.duration_s * static_cast<double>(state.iterations());
  state.counters["realtime_x"] = video_s / wall_s;
  // CPU seconds (all threads, tocsim and ffmpeg) per second of video: what a loaded machine hides
  state.counters["cpu_s_per_video_s"] = cpu_s / video_s;
  std::filesystem::remove_all(dir);
}
BENCHMARK(BM_RenderCommandSixRobots)
    ->Arg(4)
    ->Arg(0)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->Iterations(3);

}  // namespace

BENCHMARK_MAIN();
