// The renderer against oracles: the camera's own projection says where each robot's marker must
// appear, a robot outside the view changes no pixel, and a known scene matches its committed
// reference image.
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <string>

#include <gtest/gtest.h>

#include "io/urdf_reader.h"
#include "render/camera.h"
#include "render/frame_sink.h"
#include "render/renderer.h"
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

const std::string kSource = TOCSIM_SOURCE_DIR;
// the identity marker is unlit; multisampling and 8-bit rounding move its centre pixel by at most
// a couple of levels, so 10 levels per channel separates it from any other colour in the scene
constexpr int kMarkerColorTol = 10;
// reference comparison: Mesa versions may shift edge pixels slightly; a channel may differ by 16
// levels, and at most 0.5% of pixels may differ by more (a moved robot changes several percent)
constexpr int kReferenceChannelTol = 16;
constexpr double kReferenceOutlierFraction = 0.005;

model::RobotDescription Burger() {
  auto robot = io::ReadUrdfFile(kSource + "/models/burger/burger.urdf", "burger.urdf");
  EXPECT_TRUE(robot.ok()) << robot.error().ToString();
  return *robot;
}

SceneSetup Team(int n) {
  SceneSetup s;
  s.robot = Burger();
  s.n_robots = n;
  for (int i = 0; i + 1 < n; ++i) s.edges.push_back({i, i + 1});
  s.pinned = {0};
  s.title = "test";
  s.law = "timeopt";
  s.tau_max_Nm = 0.05;
  return s;
}

FrameState Frame(const std::vector<RobotPose>& poses) {
  FrameState f;
  f.t_s = 0.5;
  f.robots = poses;
  f.trails.resize(poses.size());
  for (std::size_t i = 0; i < poses.size(); ++i) {
    for (int k = 0; k <= 10; ++k) {
      f.trails[i].push_back({poses[i].x_m - 0.04 * (10 - k), poses[i].y_m, 0.05 * k});
    }
  }
  f.alpha_min = f.alpha_max = 0.5;
  f.max_abs_tau_Nm = 0.05;
  return f;
}

std::unique_ptr<Renderer> MakeRenderer(const SceneSetup& setup, int w, int h, bool hud = true) {
  RenderSettings rs;
  rs.width = w;
  rs.height = h;
  rs.hud = hud;
  auto r = Renderer::Create(setup, rs);
  EXPECT_TRUE(r.ok()) << r.error().ToString();
  return r.ok() ? std::move(*r) : nullptr;
}

int ChannelDiff(const std::uint8_t* a, const Eigen::Vector3f& rgb) {
  int d = 0;
  for (int c = 0; c < 3; ++c) {
    d = std::max(d, std::abs(static_cast<int>(a[c]) - static_cast<int>(std::lround(255 * rgb[c]))));
  }
  return d;
}

const std::vector<RobotPose> kPoses = {
    {0.0, 0.0, 0.0}, {1.0, 0.5, 0.8}, {-0.8, 0.6, -2.0}, {0.4, -0.7, 3.0}};

TEST(Camera, ProjectsTheTargetToTheImageCentre) {
  const Camera c =
      LookAt({3, -2, 2}, {0.5, 0.25, 0}, Eigen::Vector3d::UnitZ(), 40, 640, 360, 0.1, 100);
  const auto p = c.Project({0.5, 0.25, 0});
  ASSERT_TRUE(p);
  EXPECT_NEAR(p->x(), 320.0, 1e-9);
  EXPECT_NEAR(p->y(), 180.0, 1e-9);
  EXPECT_FALSE(c.Project({6, -4, 4}).has_value());  // behind the eye
}

TEST(Camera, FollowKeepsEveryRobotInView) {
  const SceneSetup setup = Team(4);
  FrameState f = Frame(kPoses);
  f.robots[3].x_m = 12.0;  // one far ahead
  for (CameraMode mode : {CameraMode::kFollow, CameraMode::kTop}) {
    const Camera c = FrameCamera(mode, setup, f, 1280, 720);
    for (const RobotPose& r : f.robots) {
      const auto p = c.Project({r.x_m, r.y_m, 0.0});
      ASSERT_TRUE(p);
      EXPECT_GT(p->x(), 0.0);
      EXPECT_LT(p->x(), 1280.0);
      EXPECT_GT(p->y(), 0.0);
      EXPECT_LT(p->y(), 720.0);
    }
  }
}

TEST(Renderer, EachRobotsMarkerIsWhereTheCameraProjectsIt) {
  const SceneSetup setup = Team(4);
  const FrameState f = Frame(kPoses);
  const RobotExtent ext = ComputeExtent(setup.robot);
  auto renderer = MakeRenderer(setup, 640, 360, /*hud=*/false);
  ASSERT_TRUE(renderer);
  for (CameraMode mode : {CameraMode::kTop, CameraMode::kFollow}) {
    const Camera cam = FrameCamera(mode, setup, f, 640, 360);
    const Image& img = renderer->Render(f, cam);
    for (int i = 0; i < 4; ++i) {
      const auto p = cam.Project({f.robots[i].x_m, f.robots[i].y_m, ext.top_m + 0.004});
      ASSERT_TRUE(p);
      const int x = static_cast<int>(p->x()), y = static_cast<int>(p->y());
      EXPECT_LE(ChannelDiff(img.at(x, y), RobotColor(i)), kMarkerColorTol)
          << "robot " << i << " at pixel " << x << "," << y;
      // and not its neighbour's colour: the oracle can tell robots apart
      EXPECT_GT(ChannelDiff(img.at(x, y), RobotColor(i + 1)), kMarkerColorTol);
    }
    // half a metre beside robot 0 there is ground, not robot 0
    const auto beside = cam.Project({0.0, -0.4, 0.0});
    ASSERT_TRUE(beside);
    EXPECT_GT(ChannelDiff(img.at(static_cast<int>(beside->x()), static_cast<int>(beside->y())),
                          RobotColor(0)),
              kMarkerColorTol);
  }
}

TEST(Renderer, ARobotOutsideTheViewDrawsNothing) {
  const Camera cam =
      LookAt({-2, -2, 2}, {0, 0, 0}, Eigen::Vector3d::UnitZ(), 40, 320, 180, 0.05, 200);
  SceneSetup none = Team(1);
  none.n_robots = 0;
  auto empty_renderer = MakeRenderer(none, 320, 180, /*hud=*/false);
  ASSERT_TRUE(empty_renderer);
  const Image empty = empty_renderer->Render(Frame({}), cam);

  auto renderer = MakeRenderer(Team(1), 320, 180, /*hud=*/false);
  ASSERT_TRUE(renderer);
  // far to the side, and behind the camera: trail, shadow and pinned ring included
  for (const RobotPose& outside : {RobotPose{0.0, 30.0, 0.0}, RobotPose{-6.0, -6.0, 1.0}}) {
    const auto p = cam.Project({outside.x_m, outside.y_m, 0.0});
    ASSERT_TRUE(!p || p->x() < -50 || p->x() > 370 || p->y() < -50 || p->y() > 230);
    const Image& img = renderer->Render(Frame({outside}), cam);
    EXPECT_EQ(img.rgb, empty.rgb) << "robot at " << outside.x_m << "," << outside.y_m;
  }
  // control: inside the view it does change the picture
  EXPECT_NE(renderer->Render(Frame({RobotPose{0.0, 0.0, 0.0}}), cam).rgb, empty.rgb);
}

TEST(Renderer, SameSceneSameBytes) {
  const SceneSetup setup = Team(4);
  const FrameState f = Frame(kPoses);
  const Camera cam = FrameCamera(CameraMode::kFollow, setup, f, 320, 180);
  auto a = MakeRenderer(setup, 320, 180);
  auto b = MakeRenderer(setup, 320, 180);
  ASSERT_TRUE(a && b);
  const Image first = a->Render(f, cam);
  EXPECT_EQ(a->Render(f, cam).rgb, first.rgb);
  EXPECT_EQ(b->Render(f, cam).rgb, first.rgb);
}

// TOCSIM_UPDATE_REFERENCE=1 rewrites tests/data/render/known_scene.png (then inspect and commit)
TEST(Renderer, KnownSceneMatchesTheReferenceImage) {
  const SceneSetup setup = Team(4);
  const FrameState f = Frame(kPoses);
  const Camera cam = FrameCamera(CameraMode::kFollow, setup, f, 320, 180);
  auto renderer = MakeRenderer(setup, 320, 180);
  ASSERT_TRUE(renderer);
  const Image& img = renderer->Render(f, cam);
  const std::filesystem::path ref = kSource + "/tests/data/render/known_scene.png";
  const char* update = std::getenv("TOCSIM_UPDATE_REFERENCE");
  if (update != nullptr && std::string(update) == "1") {
    ASSERT_TRUE(WritePng(ref, img).ok());
    GTEST_SKIP() << "rewrote " << ref << "; inspect it and commit it";
  }
  int w = 0, h = 0, comp = 0;
  stbi_uc* data = stbi_load(ref.c_str(), &w, &h, &comp, 3);
  ASSERT_NE(data, nullptr) << ref << " is missing or unreadable; regenerate it with "
                           << "TOCSIM_UPDATE_REFERENCE=1 and commit it";
  ASSERT_EQ(w, img.width);
  ASSERT_EQ(h, img.height);
  std::size_t outliers = 0;
  for (std::size_t k = 0; k < img.rgb.size(); k += 3) {
    int d = 0;
    for (int c = 0; c < 3; ++c) d = std::max(d, std::abs(int(data[k + c]) - int(img.rgb[k + c])));
    if (d > kReferenceChannelTol) ++outliers;
  }
  stbi_image_free(data);
  EXPECT_LE(static_cast<double>(outliers) / (w * h), kReferenceOutlierFraction)
      << outliers << " of " << w * h << " pixels differ by more than " << kReferenceChannelTol;
}

TEST(Renderer, AMovedRobotFailsTheReferenceComparison) {
  // the comparison above must be able to fail: shift one robot by 20 cm and count outliers
  const SceneSetup setup = Team(4);
  const FrameState f = Frame(kPoses);
  FrameState moved = f;
  moved.robots[1].x_m += 0.2;
  const Camera cam = FrameCamera(CameraMode::kFollow, setup, f, 320, 180);
  auto renderer = MakeRenderer(setup, 320, 180);
  ASSERT_TRUE(renderer);
  const Image a = renderer->Render(f, cam);
  const Image& b = renderer->Render(moved, cam);
  std::size_t outliers = 0;
  for (std::size_t k = 0; k < a.rgb.size(); k += 3) {
    int d = 0;
    for (int c = 0; c < 3; ++c) d = std::max(d, std::abs(int(a.rgb[k + c]) - int(b.rgb[k + c])));
    if (d > kReferenceChannelTol) ++outliers;
  }
  EXPECT_GT(static_cast<double>(outliers) / (a.width * a.height), kReferenceOutlierFraction);
}

}  // namespace
}  // namespace tocsim::render
