// `tocsim render` and `tocsim run --video` end to end: frame counts and sizes checked with
// ffprobe and stb_image, and the errors for a folder without a trace, a too coarse trace and a
// missing ffmpeg.
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include "render/frame_player.h"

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

}  // namespace
}  // namespace tocsim::render
