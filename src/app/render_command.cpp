// `tocsim render RUN_DIR`: a finished run's formation as an MP4, a GIF or PNG frames, drawn from
// the run folder alone (trace.csv, summary.json, robot.urdf).
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <limits>
#include <memory>
#include <optional>
#include <vector>

#include "app/commands.h"
#include "app/run_pipeline.h"
#include "io/run_folder.h"
#include "io/trace_reader.h"
#include "io/urdf_reader.h"
#include "render/frame_player.h"
#include "render/frame_sink.h"
#include "render/leader_path.h"
#include "render/renderer.h"
#include "run/progress.h"

namespace tocsim::app {
namespace {

struct RenderArgs {
  std::string run_dir, out, frames, gif, camera = "follow";
  int width = 1280, height = 720, msaa = render::RenderSettings{}.msaa_samples;
  double fps = 30.0, speed = 1.0;
  bool quiet = false;
};

// what summary.json and robot.urdf say about the team
struct RunFolder {
  render::SceneSetup setup;
  std::optional<double> convergence_time_s;
  double dt_s = 0.0;
  std::vector<Eigen::Vector2d> offsets;  ///< formation runs: each robot's [forward, left] (m)
};

core::Result<RunFolder> ReadRunFolder(const std::filesystem::path& dir) {
  auto j = io::Summary::Read(dir);
  if (!j) return j.error();
  RunFolder f;
  auto title = j->RequireText("world");
  auto law = j->RequireText("law");
  auto n = j->RequireNumber("n_robots");
  auto tau_max = j->RequireNumber("tau_max");
  auto dt = j->RequireNumber("dt");
  auto robot_file = j->RequireText("robot_file");
  auto pinned = j->Numbers("graph.pinned");
  auto edges = j->Pairs("graph.edges");
  for (const core::Diagnostic* d :
       {title.ok() ? nullptr : &title.error(), law.ok() ? nullptr : &law.error(),
        n.ok() ? nullptr : &n.error(), tau_max.ok() ? nullptr : &tau_max.error(),
        dt.ok() ? nullptr : &dt.error(), robot_file.ok() ? nullptr : &robot_file.error(),
        pinned.ok() ? nullptr : &pinned.error(), edges.ok() ? nullptr : &edges.error()}) {
    if (d) return *d;
  }
  f.setup.title = *title;
  f.setup.law = *law;
  f.setup.n_robots = static_cast<int>(*n);
  f.setup.tau_max_Nm = *tau_max;
  if (j->Has("robot_tau_max")) {
    auto each = j->Numbers("robot_tau_max");
    if (!each) return each.error();
    if (each->size() != static_cast<std::size_t>(*n)) {
      return core::BadInput((dir / "summary.json").string(), 0, "robot_tau_max",
                            "has " + std::to_string(each->size()) + " limits for " +
                                std::to_string(static_cast<long long>(*n)) + " robots");
    }
    f.setup.robot_tau_max_Nm = *each;
  }
  f.dt_s = *dt;
  f.convergence_time_s = j->Number("convergence_time");
  for (const double p : *pinned) f.setup.pinned.push_back(static_cast<int>(p));
  for (const auto& [a, b] : *edges)
    f.setup.edges.push_back({static_cast<int>(a), static_cast<int>(b)});
  auto wheels = j->Texts("wheel_joints");
  if (!wheels || wheels->size() != 2) {
    return core::BadInput(j->file(), 0, "wheel_joints", "must be a list of two joint names");
  }
  const std::string &left = (*wheels)[0], &right = (*wheels)[1];
  // the formation: the settle band and the offsets (ALGORITHM.md section 9)
  if (j->Has("formation.tol")) {
    f.setup.formation = true;
    f.setup.formation_tol_m = *j->Number("formation.tol");
    auto offsets = j->Pairs("formation.offsets");
    if (!offsets) return offsets.error();
    for (const auto& [x, y] : *offsets) f.offsets.emplace_back(x, y);
  }
  const std::filesystem::path summary_path = j->file();
  if (f.setup.n_robots < 1) {
    return core::BadInput(summary_path.string(), 0, "n_robots", "must be at least 1");
  }
  if (f.setup.formation && static_cast<int>(f.offsets.size()) != f.setup.n_robots) {
    return core::BadInput(summary_path.string(), 0, "formation.offsets",
                          "has " + std::to_string(f.offsets.size()) + " offsets for " +
                              std::to_string(f.setup.n_robots) + " robots");
  }
  for (const auto& [a, b] : f.setup.edges) {
    if (a < 0 || b < 0 || a >= f.setup.n_robots || b >= f.setup.n_robots) {
      return core::BadInput(summary_path.string(), 0, "graph.edges",
                            "edge {" + std::to_string(a) + ", " + std::to_string(b) +
                                "} names a robot the run does not have");
    }
  }
  const std::filesystem::path urdf = dir / *robot_file;
  auto robot = io::ReadUrdfFile(urdf.string(), urdf.string(), left, right);
  if (!robot) return robot.error();
  f.setup.robot = std::move(*robot);
  return f;
}

// the frame size and the playback the flags ask for, checked
struct Playback {
  render::RenderSettings rs;
  render::PlaybackSettings playback;
};

core::Result<Playback> PlaybackFor(const RenderArgs& a) {
  auto camera = render::ParseCameraMode(a.camera);
  if (!camera) return camera.error();
  Playback p;
  p.rs.width = a.width;
  p.rs.height = a.height;
  p.rs.msaa_samples = a.msaa;
  p.playback.fps = a.fps;
  p.playback.speed = a.speed;
  p.playback.camera = *camera;
  if (auto s = render::CheckPlayback(p.playback, p.rs); !s) return s.error();
  return p;
}

// the run folder: a trace first, so that the common mistake gets the plain message
core::Status CheckHasTrace(const std::filesystem::path& dir,
                           const std::filesystem::path& trace_path) {
  if (!std::filesystem::is_directory(dir)) {
    return core::BadInput(dir.string(), 0, "", "no such run folder");
  }
  if (!std::filesystem::exists(trace_path)) {
    return core::BadInput(trace_path.string(), 0, "",
                          "the run folder has no trace to render (run `tocsim run WORLD "
                          "--out " +
                              dir.string() + "` first)");
  }
  return core::Ok{};
}

// every tick lists robots 0..n-1 at one time, and time moves forward; the longest gap between
// two logged ticks (s)
core::Result<double> CheckTicks(const io::CsvTable& T, int n,
                                const std::filesystem::path& trace_path) {
  if (T.rows() == 0 || T.rows() % n != 0) {
    return core::BadInput(trace_path.string(), 0, "",
                          std::to_string(T.rows()) + " rows do not make whole ticks of " +
                              std::to_string(n) + " robots");
  }
  const auto& t = T.column("t");
  const auto& robot = T.column("robot");
  const std::size_t ticks = T.rows() / n;
  double max_gap = 0.0;
  for (std::size_t k = 0; k < ticks; ++k) {
    for (int i = 0; i < n; ++i) {
      const std::size_t row = k * n + i;
      if (robot[row] != i || t[row] != t[k * n]) {
        return core::BadInput(
            trace_path.string(), T.line_of_row(row), "",
            "expected robot " + std::to_string(i) + " at t = " + std::to_string(t[k * n]));
      }
    }
    if (k > 0) {
      const double gap = t[k * n] - t[(k - 1) * n];
      if (!(gap > 0.0)) {
        return core::BadInput(trace_path.string(), T.line_of_row(k * n), "t",
                              "time does not increase");
      }
      max_gap = std::max(max_gap, gap);
    }
  }
  return max_gap;
}

// a pose at least every frame: a coarser log would make the video jump
core::Status CheckLogInterval(double max_gap, const RenderArgs& a, const Playback& p, double dt_s,
                              const std::filesystem::path& trace_path) {
  const double interval = render::FrameInterval(p.playback);
  if (max_gap <= interval * (1.0 + 1e-6)) return core::Ok{};
  char msg[400];
  std::snprintf(msg, sizeof(msg),
                "logged every %.4g s, too coarse for %g fps at --speed %g (a pose every %.4g s); "
                "rerun with --log-every %d or less, or render with a lower --fps or higher "
                "--speed",
                max_gap, a.fps, a.speed, interval,
                std::max(1, static_cast<int>(std::floor(interval / dt_s + 1e-9))));
  return core::BadInput(trace_path.string(), 0, "", msg);
}

// where the frames go: PNG frames, a GIF or a video (default RUN_DIR/video.mp4)
struct Output {
  std::filesystem::path path;
  std::unique_ptr<render::FrameSink> sink;
};

core::Result<Output> OpenOutput(const RenderArgs& a, const std::filesystem::path& dir,
                                const Playback& p) {
  Output o;
  core::Result<std::unique_ptr<render::FrameSink>> s = core::Internal("no output");
  if (!a.frames.empty()) {
    o.path = a.frames;
    s = render::OpenPngFrames(o.path);
  } else {
    o.path = !a.gif.empty()   ? std::filesystem::path(a.gif)
             : !a.out.empty() ? std::filesystem::path(a.out)
                              : dir / "video.mp4";
    const render::VideoFormat format =
        !a.gif.empty() ? render::VideoFormat::kGif : render::FormatForPath(o.path);
    s = render::OpenVideo(o.path, format, p.rs.width, p.rs.height, p.playback.fps);
  }
  if (!s) return s.error();
  o.sink = std::move(*s);
  return o;
}

// the trace's columns a frame needs, looked up once
struct TraceColumns {
  explicit TraceColumns(const io::CsvTable& T)
      : t(T.column("t")),
        x(T.column("x")),
        y(T.column("y")),
        yaw(T.column("yaw")),
        wR(T.column("wR")),
        wL(T.column("wL")),
        tauR(T.column("tauR")),
        tauL(T.column("tauL")),
        alpha(T.column("alpha")),
        // the 3-D pose columns (older traces have none: those robots rest flat)
        has_pose(T.has("z") && T.has("roll") && T.has("pitch")),
        z(ColumnOrEmpty(T, "z")),
        roll(ColumnOrEmpty(T, "roll")),
        pitch(ColumnOrEmpty(T, "pitch")),
        // the slot columns of a formation run
        has_slots(T.has("sx") && T.has("sy") && T.has("syaw")),
        sx(SlotColumnOrEmpty(T, "sx")),
        sy(SlotColumnOrEmpty(T, "sy")),
        syaw(SlotColumnOrEmpty(T, "syaw")) {}

  const std::vector<double>& ColumnOrEmpty(const io::CsvTable& T, const char* name) const {
    static const std::vector<double> kEmpty;
    return has_pose ? T.column(name) : kEmpty;
  }
  const std::vector<double>& SlotColumnOrEmpty(const io::CsvTable& T, const char* name) const {
    static const std::vector<double> kEmpty;
    return has_slots ? T.column(name) : kEmpty;
  }

  // the slots of tick k of a team of n, F(t) = max_i ||p_i - s_i|| and the leader behind them
  void FillFormation(std::size_t k, int n, const render::LeaderFromSlots& leader,
                     render::TeamSample* sample) const {
    sample->slots.resize(n);
    sample->formation_error_m = 0.0;
    for (int i = 0; i < n; ++i) {
      const std::size_t row = k * n + i;
      sample->slots[i] = {sx[row], sy[row], syaw[row]};
      sample->formation_error_m =
          std::max(sample->formation_error_m, std::hypot(x[row] - sx[row], y[row] - sy[row]));
    }
    sample->leader = leader.Solve(sample->slots);
  }

  // tick k of a team of n into `sample`
  void Fill(std::size_t k, int n, render::TeamSample* sample) const {
    sample->t_s = t[k * n];
    for (int i = 0; i < n; ++i) {
      const std::size_t row = k * n + i;
      model::RobotSample& r = sample->robots[i];
      r.x_m = x[row];
      r.y_m = y[row];
      r.yaw_rad = yaw[row];
      r.z_m = has_pose ? z[row] : std::numeric_limits<double>::quiet_NaN();
      r.roll_rad = has_pose ? roll[row] : 0.0;
      r.pitch_rad = has_pose ? pitch[row] : 0.0;
      r.q = {wR[row], wL[row]};
      sample->tau[i] = {tauR[row], tauL[row]};
      sample->alpha[i] = alpha[row];
    }
  }

  const std::vector<double>&t, &x, &y, &yaw, &wR, &wL, &tauR, &tauL, &alpha;
  const bool has_pose;
  const std::vector<double>&z, &roll, &pitch;
  const bool has_slots;
  const std::vector<double>&sx, &sy, &syaw;
};

// a formation run's summary needs the slot columns in its trace
core::Status CheckFormationColumns(const io::CsvTable& T, const RunFolder& folder,
                                   const std::filesystem::path& trace_path) {
  if (!folder.setup.formation || (T.has("sx") && T.has("sy") && T.has("syaw"))) {
    return core::Ok{};
  }
  return core::BadInput(trace_path.string(), 1, "",
                        "the summary has a formation but the trace has no sx, sy, syaw columns");
}

// the virtual leader over the whole logged run, from each tick's slots
std::vector<render::LeaderPoint> LeaderPathOfTrace(const io::CsvTable& T, const RunFolder& folder) {
  const int n = folder.setup.n_robots;
  const TraceColumns cols(T);
  const render::LeaderFromSlots leader(folder.offsets);
  render::LeaderPathBuilder path;
  render::TeamSample sample;
  for (std::size_t k = 0; k < T.rows() / n; ++k) {
    cols.FillFormation(k, n, leader, &sample);
    path.Add(sample.leader, cols.t[k * n]);
  }
  return path.Finish();
}

// every logged tick through the player, which draws the frames that fall due
core::Status PlayTrace(const io::CsvTable& T, const RunFolder& folder, bool quiet,
                       render::FramePlayer* player) {
  const int n = folder.setup.n_robots;
  const std::size_t ticks = T.rows() / n;
  const TraceColumns cols(T);
  const double t_end = cols.t[(ticks - 1) * n];
  run::Progress progress("[render " + folder.setup.title + "]", quiet);
  // formation: the leader behind each tick's slots
  std::optional<render::LeaderFromSlots> leader;
  if (folder.setup.formation) leader.emplace(folder.offsets);
  render::TeamSample sample;
  sample.robots.resize(n);
  sample.tau.resize(n);
  sample.alpha.resize(n);
  for (std::size_t k = 0; k < ticks; ++k) {
    cols.Fill(k, n, &sample);
    if (leader) cols.FillFormation(k, n, *leader, &sample);
    // the summary's convergence time: the team stays in the band from then on
    sample.converged = folder.convergence_time_s && sample.t_s >= *folder.convergence_time_s;
    if (auto s = player->Push(sample); !s) return s.error();
    // Ctrl-C and kill stop the render; the sink then removes what it wrote
    if (g_interrupted.load()) return core::Internal("interrupted; no output was written");
    progress.Update(t_end > 0 ? sample.t_s / t_end : 1.0);
  }
  progress.Done();
  return core::Ok{};
}

int RenderRun(const RenderArgs& a) {
  const std::filesystem::path dir = a.run_dir;
  const std::filesystem::path trace_path = io::TraceIn(dir);
  auto p = PlaybackFor(a);
  if (!p) return Report(p.error());
  if (auto s = CheckHasTrace(dir, trace_path); !s) return Report(s.error());
  auto folder = ReadRunFolder(dir);
  if (!folder) return Report(folder.error());
  auto trace = io::ReadTrace(trace_path);
  if (!trace) return Report(trace.error());
  auto max_gap = CheckTicks(*trace, folder->setup.n_robots, trace_path);
  if (!max_gap) return Report(max_gap.error());
  if (auto s = CheckLogInterval(*max_gap, a, *p, folder->dt_s, trace_path); !s) {
    return Report(s.error());
  }
  if (auto s = CheckFormationColumns(*trace, *folder, trace_path); !s) return Report(s.error());
  if (folder->setup.formation) folder->setup.leader_path = LeaderPathOfTrace(*trace, *folder);
  if (g_interrupted.load()) return Report(core::Internal("interrupted; no output was written"));
  auto out = OpenOutput(a, dir, *p);
  if (!out) return Report(out.error());
  auto renderer = render::Renderer::Create(folder->setup, p->rs);
  if (!renderer) return Report(renderer.error());
  render::FramePlayer player(folder->setup, p->playback, renderer->get(), out->sink.get());
  if (auto s = PlayTrace(*trace, *folder, a.quiet, &player); !s) return Report(s.error());
  if (g_interrupted.load()) return Report(core::Internal("interrupted; no output was written"));
  if (auto s = out->sink->Finish(); !s) return Report(s.error());
  std::printf("wrote %s (%lld frames, %dx%d, %g fps, speed %g)\n", out->path.string().c_str(),
              static_cast<long long>(player.frames_written()), p->rs.width, p->rs.height, a.fps,
              a.speed);
  return 0;
}

}  // namespace

void RegisterRender(CLI::App& app, Action* action) {
  auto args = std::make_shared<RenderArgs>();
  CLI::App* cmd = app.add_subcommand(
      "render",
      "Render a finished run folder (trace.csv, summary.json, robot.urdf) to an H.264 MP4 "
      "(default RUN_DIR/video.mp4), a GIF or PNG frames. Frames are spaced in simulated time: "
      "fps frames per video second, speed simulated seconds per video second. A run with a "
      "formation also shows each robot's slot as a ring in its colour, the virtual leader's path "
      "(solid so far, faint ahead) and the formation error F(t) in the HUD.");
  cmd->add_option("run_dir", args->run_dir, "Run folder written by `tocsim run`")->required();
  auto* out = cmd->add_option("--out", args->out, "Video file (.mp4; .gif gives a GIF)");
  auto* frames = cmd->add_option("--frames", args->frames, "Folder for frame_00000.png, ...");
  auto* gif = cmd->add_option("--gif", args->gif, "GIF file (keep it short for READMEs)");
  out->excludes(frames)->excludes(gif);
  frames->excludes(gif);
  cmd->add_option("--width", args->width, "Frame width in pixels (default 1280)");
  cmd->add_option("--height", args->height, "Frame height in pixels (default 720)");
  cmd->add_option("--fps", args->fps, "Frames per second of video (default 30)");
  cmd->add_option("--speed", args->speed,
                  "Simulated seconds per video second (default 1; 0.25 = four times slower)");
  cmd->add_option("--camera", args->camera, "follow (whole formation, default) | top | chase");
  AddMsaaOption(cmd, &args->msaa);
  cmd->add_flag("-q,--quiet", args->quiet, "No progress on stderr");
  cmd->callback([args, action] { *action = [args]() -> int { return RenderRun(*args); }; });
}

}  // namespace tocsim::app
