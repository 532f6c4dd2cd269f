// `tocsim render` and `tocsim run --video` end to end: frame counts and sizes checked with
// ffprobe and stb_image, and the errors for a folder without a trace, a too coarse trace and a
// missing ffmpeg.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include "io/urdf_reader.h"
#include "render/camera.h"
#include "render/frame_player.h"
#include "render/scene.h"

// third-party code: its own warnings are not ours
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#define STB_IMAGE_STATIC
#define STB_IMAGE_IMPLEMENTATION
#include <stb/stb_image.h>
#pragma GCC diagnostic pop

namespace tocsim::render {
namespace {

namespace fs = std::filesystem;
const std::string kSource = TOCSIM_SOURCE_DIR;
const std::string kExe = TOCSIM_EXE;

struct Outcome {
  int exit_code = -1;
  std::string output;  // stdout and stderr together
};

Outcome Shell(const std::string& cmd, const fs::path& log) {
  const int status = std::system((cmd + " > '" + log.string() + "' 2>&1").c_str());
  std::ifstream in(log);
  std::stringstream text;
  text << in.rdbuf();
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, text.str()};
}

class RenderCommand : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new fs::path(fs::temp_directory_path() /
                        ("tocsim_render_test_" + std::to_string(::getpid())));
    fs::create_directories(*dir_);
    // half a second of the six-robot world, every tick logged
    const Outcome run =
        Shell(kExe + " run " + kSource + "/worlds/six_robots.yaml --duration 0.5 -q --out " +
                  (*dir_ / "run").string(),
              *dir_ / "run.log");
    ASSERT_EQ(run.exit_code, 0) << run.output;
  }
  static void TearDownTestSuite() {
    fs::remove_all(*dir_);
    delete dir_;
  }
  static fs::path* dir_;
};
fs::path* RenderCommand::dir_ = nullptr;

// "codec,width,height,pix_fmt,frames" of the first video stream
std::string Probe(const fs::path& video, const fs::path& log) {
  const Outcome o = Shell(
      "ffprobe -v error -select_streams v:0 -count_frames -show_entries "
      "stream=codec_name,width,height,pix_fmt,nb_read_frames -of csv=p=0 '" +
          video.string() + "'",
      log);
  EXPECT_EQ(o.exit_code, 0) << o.output;
  std::string s = o.output;
  while (!s.empty() && (s.back() == '\n' || s.back() == '\r')) s.pop_back();
  return s;
}

TEST_F(RenderCommand, PngFramesHaveTheExpectedCountAndSize) {
  const fs::path frames = *dir_ / "frames";
  const Outcome o = Shell(kExe + " render " + (*dir_ / "run").string() + " --frames " +
                              frames.string() + " --width 160 --height 90 --fps 10 -q",
                          *dir_ / "png.log");
  ASSERT_EQ(o.exit_code, 0) << o.output;
  PlaybackSettings p;
  p.fps = 10;
  const std::int64_t expected = FrameCount(0.5, p);
  ASSERT_EQ(expected, 6);  // t = 0, 0.1, ..., 0.5
  int count = 0;
  for (const auto& e : fs::directory_iterator(frames)) {
    ++count;
    int w = 0, h = 0, comp = 0;
    ASSERT_EQ(stbi_info(e.path().c_str(), &w, &h, &comp), 1) << e.path();
    EXPECT_EQ(w, 160);
    EXPECT_EQ(h, 90);
  }
  EXPECT_EQ(count, expected);
  EXPECT_TRUE(fs::exists(frames / "frame_00005.png"));
  EXPECT_FALSE(fs::exists(frames.string() + ".tmp." + std::to_string(::getpid())));
}

TEST_F(RenderCommand, Mp4HasTheExpectedFramesAndSize) {
  const fs::path video = *dir_ / "slow.mp4";
  const Outcome o = Shell(kExe + " render " + (*dir_ / "run").string() + " --out " +
                              video.string() + " --width 320 --height 180 --fps 20 --speed 0.5 -q",
                          *dir_ / "mp4.log");
  ASSERT_EQ(o.exit_code, 0) << o.output;
  // 0.5 s simulated at 0.5 s per video second and 20 fps: a frame every 0.025 s, 21 in all
  EXPECT_EQ(Probe(video, *dir_ / "probe.log"), "h264,320,180,yuv420p,21");
}

TEST_F(RenderCommand, GifIsWritten) {
  const fs::path gif = *dir_ / "short.gif";
  const Outcome o = Shell(kExe + " render " + (*dir_ / "run").string() + " --gif " + gif.string() +
                              " --width 160 --height 90 --fps 10 -q",
                          *dir_ / "gif.log");
  ASSERT_EQ(o.exit_code, 0) << o.output;
  EXPECT_EQ(Probe(gif, *dir_ / "probe_gif.log"), "gif,160,90,bgra,6");
}

TEST_F(RenderCommand, VideoWhileSimulatingHasTheExpectedFrames) {
  const fs::path video = *dir_ / "live.mp4";
  const Outcome o =
      Shell(kExe + " run " + kSource + "/worlds/six_robots.yaml --duration 0.3 -q --out " +
                (*dir_ / "live").string() + " --video " + video.string() +
                " --width 160 --height 90 --fps 10 --camera top",
            *dir_ / "live.log");
  ASSERT_EQ(o.exit_code, 0) << o.output;
  EXPECT_EQ(Probe(video, *dir_ / "probe_live.log"), "h264,160,90,yuv420p,4");
}

// every library the dynamic loader opened for `cmd` (LD_DEBUG=files), one file per process
std::string LoadedLibraries(const std::string& cmd, const fs::path& dir) {
  fs::create_directories(dir);
  const Outcome o =
      Shell("LD_DEBUG=files LD_DEBUG_OUTPUT=" + (dir / "ld").string() + " " + cmd, dir / "cmd.log");
  EXPECT_EQ(o.exit_code, 0) << o.output;
  std::string all;
  for (const auto& e : fs::directory_iterator(dir)) {
    if (e.path().filename().string().rfind("ld.", 0) != 0) continue;
    std::ifstream in(e.path());
    std::stringstream text;
    text << in.rdbuf();
    all += text.str();
  }
  return all;
}

TEST_F(RenderCommand, OnlyARunThatRendersLoadsOsMesaAndLlvm) {
  // a run without video: the render stack is never mapped (it is most of a small run's start)
  const std::string plain = LoadedLibraries(
      kExe + " run " + kSource + "/worlds/six_robots.yaml --duration 0.05 -q --out " +
          (*dir_ / "plain").string(),
      *dir_ / "ld_plain");
  EXPECT_NE(plain.find("libstdc++"), std::string::npos) << "LD_DEBUG wrote nothing";
  EXPECT_EQ(plain.find("libOSMesa"), std::string::npos);
  EXPECT_EQ(plain.find("libLLVM"), std::string::npos);
  // a render: loaded at its first frame
  const std::string render =
      LoadedLibraries(kExe + " render " + (*dir_ / "run").string() + " --frames " +
                          (*dir_ / "ld_frames").string() + " --width 64 --height 36 --fps 2 -q",
                      *dir_ / "ld_render");
  EXPECT_NE(render.find("libOSMesa"), std::string::npos);
}

// the rows of trace.csv at its first logged time, as name -> value per robot
std::vector<std::map<std::string, double>> FirstTick(const fs::path& trace) {
  std::ifstream in(trace);
  std::string line;
  std::getline(in, line);
  std::vector<std::string> names;
  std::istringstream header(line);
  for (std::string name; std::getline(header, name, ',');) names.push_back(name);
  std::vector<std::map<std::string, double>> rows;
  while (std::getline(in, line)) {
    std::map<std::string, double> row;
    std::istringstream cells(line);
    std::string cell;
    for (std::size_t c = 0; c < names.size() && std::getline(cells, cell, ','); ++c) {
      row[names[c]] = std::strtod(cell.c_str(), nullptr);
    }
    if (!rows.empty() && row.at("t") != rows.front().at("t")) break;
    rows.push_back(row);
  }
  return rows;
}

TEST_F(RenderCommand, AFormationStartedAtItsSlotsShowsEachRingWhereTheCameraProjectsIt) {
  // a world with `start: slots`: frame 0 has every robot on its slot, ringed in its colour
  const fs::path run = *dir_ / "formation";
  const Outcome r = Shell(kExe + " run " + kSource + "/tests/data/render/wedge_at_slots.yaml -q " +
                              "--out " + run.string(),
                          *dir_ / "formation_run.log");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const fs::path frames = *dir_ / "formation_frames";
  const Outcome o = Shell(kExe + " render " + run.string() + " --frames " + frames.string() +
                              " --width 640 --height 360 --fps 10 --camera top -q",
                          *dir_ / "formation_png.log");
  ASSERT_EQ(o.exit_code, 0) << o.output;
  // the camera the command used, from the same setup and the first tick of the trace
  SceneSetup setup;
  auto robot = io::ReadUrdfFile(kSource + "/models/burger/burger.urdf", "burger.urdf");
  ASSERT_TRUE(robot.ok()) << robot.error().ToString();
  setup.robot = *robot;
  setup.formation = true;
  FrameState frame;
  for (const auto& row : FirstTick(run / "trace.csv")) {
    frame.robots.push_back({row.at("x"), row.at("y"), row.at("yaw")});
    frame.slots.push_back({row.at("sx"), row.at("sy"), row.at("syaw")});
  }
  setup.n_robots = static_cast<int>(frame.robots.size());
  ASSERT_EQ(setup.n_robots, 4);
  const Camera cam = FrameCamera(CameraMode::kTop, setup, frame, 640, 360);
  int w = 0, h = 0, comp = 0;
  stbi_uc* img = stbi_load((frames / "frame_00000.png").c_str(), &w, &h, &comp, 3);
  ASSERT_NE(img, nullptr);
  ASSERT_EQ(w, 640);
  const SlotRing ring = SlotRingRadii(ComputeExtent(setup.robot));
  // the unlit ring, within a few levels (multisampling, 8-bit rounding), one pixel of slack
  constexpr int kRingColorTol = 10;
  for (int i = 0; i < setup.n_robots; ++i) {
    // half-way across the ring on the side towards the image centre, clear of the robot's body
    const Eigen::Vector2d s(frame.slots[i].x_m, frame.slots[i].y_m);
    Eigen::Vector2d dir = cam.p_WE.head<2>() - s;
    dir = dir.norm() > 1e-6 ? Eigen::Vector2d(dir.normalized()) : Eigen::Vector2d(0, -1);
    const Eigen::Vector2d q = s + 0.5 * (ring.inner_m + ring.outer_m) * dir;
    const auto p = cam.Project({q.x(), q.y(), 0.0});
    ASSERT_TRUE(p);
    const Eigen::Vector3f c = RobotColor(i);
    int best = 256;
    for (int dy = -1; dy <= 1; ++dy) {
      for (int dx = -1; dx <= 1; ++dx) {
        const int x = std::clamp(static_cast<int>(p->x()) + dx, 0, w - 1);
        const int y = std::clamp(static_cast<int>(p->y()) + dy, 0, h - 1);
        const stbi_uc* px = img + (static_cast<std::size_t>(y) * w + x) * 3;
        int d = 0;
        for (int k = 0; k < 3; ++k) {
          d = std::max(d, std::abs(int(px[k]) - static_cast<int>(std::lround(255 * c[k]))));
        }
        best = std::min(best, d);
      }
    }
    EXPECT_LE(best, kRingColorTol) << "robot " << i << " near pixel " << p->x() << "," << p->y();
  }
  stbi_image_free(img);
}

TEST_F(RenderCommand, AFormationVideoWhileSimulatingHasTheExpectedFrames) {
  const fs::path video = *dir_ / "formation_live.mp4";
  const Outcome o =
      Shell(kExe + " run " + kSource + "/tests/data/render/wedge_at_slots.yaml -q --out " +
                (*dir_ / "formation_live").string() + " --video " + video.string() +
                " --width 160 --height 90 --fps 10",
            *dir_ / "formation_live.log");
  ASSERT_EQ(o.exit_code, 0) << o.output;
  EXPECT_EQ(Probe(video, *dir_ / "probe_formation_live.log"), "h264,160,90,yuv420p,6");
}

// every frame of a video as RGB bytes, decoded by ffmpeg
std::string DecodeRgb(const fs::path& video, const fs::path& log) {
  const fs::path raw = log.string() + ".rgb";
  const Outcome o = Shell("ffmpeg -v error -y -i '" + video.string() +
                              "' -f rawvideo -pix_fmt rgb24 '" + raw.string() + "'",
                          log);
  EXPECT_EQ(o.exit_code, 0) << o.output;
  std::ifstream in(raw, std::ios::binary);
  std::stringstream bytes;
  bytes << in.rdbuf();
  return bytes.str();
}

TEST_F(RenderCommand, AFormationRecordedLiveLooksLikeItsTraceRendered) {
  // the live recorder (slots and leader from the tick, the leader's path integrated from the
  // world) and `tocsim render` (slots from the trace, the leader recovered from them) draw the
  // same frames; the encoder's rounding is the only difference allowed
  constexpr int kChannelTol = 16;             // H.264 at CRF 20 on identical input: a few levels
  constexpr double kOutlierFraction = 0.005;  // as the reference-image comparison
  const fs::path live = *dir_ / "agree_live.mp4", offline = *dir_ / "agree_offline.mp4";
  const std::string size = " --width 320 --height 180 --fps 10";
  const Outcome run =
      Shell(kExe + " run " + kSource + "/tests/data/render/wedge_at_slots.yaml -q --out " +
                (*dir_ / "agree").string() + " --video " + live.string() + size,
            *dir_ / "agree_run.log");
  ASSERT_EQ(run.exit_code, 0) << run.output;
  const Outcome render =
      Shell(kExe + " render " + (*dir_ / "agree").string() + " -q --out " + offline.string() + size,
            *dir_ / "agree_render.log");
  ASSERT_EQ(render.exit_code, 0) << render.output;
  const std::string a = DecodeRgb(live, *dir_ / "agree_live.log");
  const std::string b = DecodeRgb(offline, *dir_ / "agree_offline.log");
  ASSERT_EQ(a.size(), 6u * 320 * 180 * 3);
  ASSERT_EQ(a.size(), b.size());
  std::size_t outliers = 0;
  for (std::size_t k = 0; k < a.size(); k += 3) {
    int d = 0;
    for (int c = 0; c < 3; ++c) {
      d = std::max(d, std::abs(int(static_cast<unsigned char>(a[k + c])) -
                               int(static_cast<unsigned char>(b[k + c]))));
    }
    if (d > kChannelTol) ++outliers;
  }
  EXPECT_LE(static_cast<double>(outliers) / (a.size() / 3), kOutlierFraction) << outliers;
}

TEST_F(RenderCommand, AFolderWithoutATraceIsBadInput) {
  const fs::path empty = *dir_ / "no_trace";
  fs::create_directories(empty);
  const Outcome o =
      Shell(kExe + " render " + empty.string() + " --frames " + (*dir_ / "unused").string(),
            *dir_ / "notrace.log");
  EXPECT_EQ(o.exit_code, 2);
  EXPECT_NE(o.output.find("no_trace/trace.csv: error: the run folder has no trace"),
            std::string::npos)
      << o.output;
  EXPECT_FALSE(fs::exists(*dir_ / "unused"));
}

TEST_F(RenderCommand, ATraceCoarserThanTheFramesIsBadInput) {
  const Outcome run =
      Shell(kExe + " run " + kSource + "/worlds/six_robots.yaml --duration 0.5 -q " +
                "--log-every 100 --out " + (*dir_ / "coarse").string(),
            *dir_ / "coarse_run.log");
  ASSERT_EQ(run.exit_code, 0) << run.output;
  const Outcome o = Shell(
      kExe + " render " + (*dir_ / "coarse").string() + " --out " + (*dir_ / "coarse.mp4").string(),
      *dir_ / "coarse.log");
  EXPECT_EQ(o.exit_code, 2);
  EXPECT_NE(o.output.find("logged every 0.1 s, too coarse for 30 fps"), std::string::npos)
      << o.output;
  EXPECT_NE(o.output.find("--log-every 33"), std::string::npos) << o.output;
  EXPECT_FALSE(fs::exists(*dir_ / "coarse.mp4"));
}

TEST_F(RenderCommand, MissingFfmpegNamesThePackage) {
  const fs::path bin = *dir_ / "empty_bin";
  fs::create_directories(bin);
  const Outcome o = Shell("PATH='" + bin.string() + "' " + kExe + " render " +
                              (*dir_ / "run").string() + " --out " + (*dir_ / "x.mp4").string(),
                          *dir_ / "noffmpeg.log");
  EXPECT_EQ(o.exit_code, 1);
  EXPECT_NE(o.output.find("install the Debian package ffmpeg"), std::string::npos) << o.output;
}

// a robot with visual meshes: its run folder holds the meshes beside robot.urdf, which names
// them there, so the folder still renders once moved away from the model it was run from
TEST_F(RenderCommand, AMeshRobotsRunFolderRendersWhereverItIsMoved) {
  const fs::path run = *dir_ / "mesh_run", moved = *dir_ / "moved" / "mesh_run";
  const Outcome o =
      Shell(kExe + " run " + kSource + "/worlds/six_robots_meshes.yaml --duration 0.2 -q --out " +
                run.string(),
            *dir_ / "mesh_run.log");
  ASSERT_EQ(o.exit_code, 0) << o.output;
  EXPECT_TRUE(fs::is_regular_file(run / "meshes" / "burger_base.stl"));
  EXPECT_TRUE(fs::is_regular_file(run / "meshes" / "tire.obj"));
  std::ifstream urdf(run / "robot.urdf");
  std::stringstream text;
  text << urdf.rdbuf();
  EXPECT_NE(text.str().find("filename=\"meshes/burger_base.stl\""), std::string::npos);
  EXPECT_EQ(text.str().find("filename=\"package://"), std::string::npos);
  fs::create_directories(moved.parent_path());
  fs::rename(run, moved);
  const fs::path frames = *dir_ / "mesh_frames";
  const Outcome r = Shell(kExe + " render " + moved.string() + " --frames " + frames.string() +
                              " --width 160 --height 90 --fps 10 -q",
                          *dir_ / "mesh_render.log");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_EQ(std::distance(fs::directory_iterator(frames), fs::directory_iterator{}), 3);
}

}  // namespace
}  // namespace tocsim::render
