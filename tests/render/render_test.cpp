// The renderer against oracles: the camera's own projection says where each robot's marker must
// appear, a robot outside the view changes no pixel, and a known scene matches its committed
// reference image.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <utility>
#include <vector>

#include <gtest/gtest.h>

#include "io/urdf_reader.h"
#include "render/camera.h"
#include "render/frame_sink.h"
#include "render/leader_path.h"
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
// the leader recovered from slots: a handful of double roundings of metre-sized numbers
constexpr double kLeaderTol_m = 1e-12;
// the integrated leader path against the closed-form circle: 2000 exact arcs, each rounded
constexpr double kArcTol_m = 1e-9;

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
  f.max_tau_ratio = 1.0;  // the busiest motor at its limit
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

// a team of four in a formation, every robot on its slot (a world with `start: slots` at t = 0)
SceneSetup FormationTeam() {
  SceneSetup s = Team(4);
  s.formation = true;
  s.formation_tol_m = 0.02;
  s.leader_path = {{-1.0, 0.0, 0.0, 0.0}, {0.0, 0.0, 0.0, 0.5}, {1.0, 0.0, 0.0, 1.0}};
  return s;
}

FrameState AtSlots(const FrameState& f) {
  FrameState g = f;
  for (const RobotPose& r : f.robots) g.slots.push_back({r.x_m, r.y_m, r.yaw_rad});
  g.leader = {0.0, 0.0, 0.0};
  g.formation_error_m = 0.0;
  return g;
}

// a point half-way across robot i's slot ring, on the side that faces the eye (the robot's body
// leans away from the eye in the picture, so that side of the ring is never behind it)
Eigen::Vector3d RingPoint(const FrameState& f, int i, const Camera& cam, const RobotExtent& ext) {
  const SlotRing ring = SlotRingRadii(ext);
  const Eigen::Vector2d s(f.slots[i].x_m, f.slots[i].y_m);
  Eigen::Vector2d to_eye = cam.p_WE.head<2>() - s;
  to_eye = to_eye.norm() > 1e-6 ? Eigen::Vector2d(to_eye.normalized()) : Eigen::Vector2d(0, -1);
  const Eigen::Vector2d p = s + 0.5 * (ring.inner_m + ring.outer_m) * to_eye;
  return {p.x(), p.y(), 0.0};
}

// the pixel within `reach` pixels of (x, y) closest in colour to `rgb`, as its channel difference
int BestMatchNear(const Image& img, int x, int y, int reach, const Eigen::Vector3f& rgb,
                  const std::uint8_t** best) {
  int d = 256;
  for (int dy = -reach; dy <= reach; ++dy) {
    for (int dx = -reach; dx <= reach; ++dx) {
      const int px = std::clamp(x + dx, 0, img.width - 1),
                py = std::clamp(y + dy, 0, img.height - 1);
      if (ChannelDiff(img.at(px, py), rgb) < d) {
        d = ChannelDiff(img.at(px, py), rgb);
        *best = img.at(px, py);
      }
    }
  }
  return d;
}

TEST(Renderer, EachSlotRingIsWhereTheCameraProjectsIt) {
  const SceneSetup setup = FormationTeam();
  const FrameState f = AtSlots(Frame(kPoses));
  const RobotExtent ext = ComputeExtent(setup.robot);
  auto renderer = MakeRenderer(setup, 640, 360, /*hud=*/false);
  ASSERT_TRUE(renderer);
  // looking straight down the ring is wide and the projected pixel itself is the ring's; in the
  // oblique view a far ring is a couple of pixels wide, so the pixel may be off by one
  for (const auto& [mode, reach] :
       {std::pair{CameraMode::kTop, 0}, std::pair{CameraMode::kFollow, 1}}) {
    const Camera cam = FrameCamera(mode, setup, f, 640, 360);
    const Image& img = renderer->Render(f, cam);
    for (int i = 0; i < 4; ++i) {
      const auto p = cam.Project(RingPoint(f, i, cam, ext));
      ASSERT_TRUE(p);
      const int x = static_cast<int>(p->x()), y = static_cast<int>(p->y());
      const std::uint8_t* best = nullptr;
      EXPECT_LE(BestMatchNear(img, x, y, reach, RobotColor(i), &best), kMarkerColorTol)
          << "slot ring of robot " << i << " near pixel " << x << "," << y << " (camera "
          << static_cast<int>(mode) << ")";
      // and not its neighbour's colour: the oracle can tell the rings apart
      ASSERT_NE(best, nullptr);
      EXPECT_GT(ChannelDiff(best, RobotColor(i + 1)), kMarkerColorTol);
    }
  }
}

TEST(Renderer, ARunWithoutAFormationDrawsNoRings) {
  // the same frame, slots and all, in a setup without a formation: the slots are ignored, every
  // byte is as if they were absent, and no ring colour sits where the rings would be
  const SceneSetup setup = Team(4);
  const FrameState plain = Frame(kPoses);
  const FrameState with_slots = AtSlots(plain);
  const RobotExtent ext = ComputeExtent(setup.robot);
  auto renderer = MakeRenderer(setup, 640, 360);
  ASSERT_TRUE(renderer);
  for (CameraMode mode : {CameraMode::kTop, CameraMode::kFollow}) {
    const Camera cam = FrameCamera(mode, setup, plain, 640, 360);
    const Image without = renderer->Render(plain, cam);
    const Image& img = renderer->Render(with_slots, cam);
    EXPECT_EQ(img.rgb, without.rgb);
    for (int i = 0; i < 4; ++i) {
      const auto p = cam.Project(RingPoint(with_slots, i, cam, ext));
      ASSERT_TRUE(p);
      EXPECT_GT(
          ChannelDiff(img.at(static_cast<int>(p->x()), static_cast<int>(p->y())), RobotColor(i)),
          kMarkerColorTol)
          << "robot " << i;
    }
  }
}

TEST(Renderer, TheFormationLayerChangesTheFrame) {
  // control for the test above: the same frame with the formation on is a different picture
  const FrameState f = AtSlots(Frame(kPoses));
  auto plain = MakeRenderer(Team(4), 320, 180);
  auto formation = MakeRenderer(FormationTeam(), 320, 180);
  ASSERT_TRUE(plain && formation);
  const Camera cam = FrameCamera(CameraMode::kFollow, Team(4), f, 320, 180);
  EXPECT_NE(plain->Render(f, cam).rgb, formation->Render(f, cam).rgb);
}

// the burger with its body box replaced by a mesh of the same box: the unit cube's 12 triangles,
// scaled by the box size
SceneSetup MeshBodyTeam(int n) {
  SceneSetup s = Team(n);
  model::Geometry& g = s.robot.links[0].visuals.at(0).geometry;
  EXPECT_EQ(g.type, model::GeometryType::kBox);
  auto cube = std::make_shared<model::TriangleMesh>();
  for (int k = 0; k < 8; ++k) {
    cube->positions.insert(cube->positions.end(), {(k & 1) ? 0.5f : -0.5f, (k & 2) ? 0.5f : -0.5f,
                                                   (k & 4) ? 0.5f : -0.5f});
  }
  // each face as two counter-clockwise triangles seen from outside (bit 0 x, bit 1 y, bit 2 z)
  cube->indices = {0, 2, 3, 0, 3, 1, 4, 5, 7, 4, 7, 6, 0, 1, 5, 0, 5, 4,
                   2, 6, 7, 2, 7, 3, 0, 4, 6, 0, 6, 2, 1, 3, 7, 1, 7, 5};
  g.type = model::GeometryType::kMesh;
  g.mesh_scale = g.box_size_m;
  g.mesh = cube;
  return s;
}

TEST(Renderer, AMeshOfTheBoxDrawsAsTheBox) {
  const SceneSetup boxes = Team(4), meshes = MeshBodyTeam(4);
  const RobotExtent a = ComputeExtent(boxes.robot), b = ComputeExtent(meshes.robot);
  EXPECT_NEAR(a.radius_m, b.radius_m, 1e-7);
  EXPECT_NEAR(a.base_height_m, b.base_height_m, 1e-7);
  EXPECT_NEAR(a.top_m, b.top_m, 1e-7);
  const FrameState f = Frame(kPoses);
  const Camera cam = FrameCamera(CameraMode::kFollow, boxes, f, 320, 180);
  auto box_renderer = MakeRenderer(boxes, 320, 180);
  auto mesh_renderer = MakeRenderer(meshes, 320, 180);
  ASSERT_TRUE(box_renderer && mesh_renderer);
  const Image with_box = box_renderer->Render(f, cam);
  const Image& with_mesh = mesh_renderer->Render(f, cam);
  // the same triangles up to each face's diagonal: only pixels on a diagonal may round apart
  std::size_t outliers = 0;
  for (std::size_t k = 0; k < with_box.rgb.size(); k += 3) {
    int d = 0;
    for (int c = 0; c < 3; ++c) {
      d = std::max(d, std::abs(int(with_box.rgb[k + c]) - int(with_mesh.rgb[k + c])));
    }
    if (d > 2) ++outliers;
  }
  EXPECT_LE(outliers, 4u) << outliers << " pixels differ by more than 2 levels";
  // control: a mesh twice the box's height is a different picture
  SceneSetup tall = meshes;
  tall.robot.links[0].visuals[0].geometry.mesh_scale.z() *= 2;
  auto tall_renderer = MakeRenderer(tall, 320, 180);
  ASSERT_TRUE(tall_renderer);
  EXPECT_NE(tall_renderer->Render(f, cam).rgb, with_box.rgb);
}

// the extent of the committed mesh robot from its meshes' closed-form shapes
// (scripts/make-burger-meshes.py): body x in [-69, 69] mm about x = -32 mm, z up to 120 mm above
// its origin at 62 mm; tyres of 33 mm radius, 18 mm wide, at y = +-80 mm
TEST(Renderer, AMeshRobotsExtentIsItsMeshesBounds) {
  auto robot = io::ReadUrdfFile(kSource + "/models/burger_description/urdf/burger.urdf", "b.urdf");
  ASSERT_TRUE(robot.ok()) << robot.error().ToString();
  const RobotExtent e = ComputeExtent(*robot);
  EXPECT_NEAR(e.base_height_m, 0.033, 1e-6);
  EXPECT_NEAR(e.top_m, 0.062 + 0.120 + 0.033, 1e-6);
  // the farthest corner of the body's box (the tyres' boxes reach less far)
  EXPECT_NEAR(e.radius_m, std::hypot(0.032 + 0.069, 0.070), 1e-6);
  SceneSetup s = Team(4);
  s.robot = *robot;
  auto renderer = MakeRenderer(s, 640, 360, /*hud=*/false);
  ASSERT_TRUE(renderer);
  const FrameState f = Frame(kPoses);
  const Camera cam = FrameCamera(CameraMode::kTop, s, f, 640, 360);
  const Image& img = renderer->Render(f, cam);
  // the marker on top of each robot, where the camera projects it above the mesh's top
  for (int i = 0; i < 4; ++i) {
    const auto p = cam.Project({f.robots[i].x_m, f.robots[i].y_m, e.top_m + 0.004});
    ASSERT_TRUE(p);
    EXPECT_LE(
        ChannelDiff(img.at(static_cast<int>(p->x()), static_cast<int>(p->y())), RobotColor(i)),
        kMarkerColorTol)
        << "robot " << i;
  }
}

// the reference for anti-aliasing: kJitter x kJitter frames at 4x MSAA, each shifted by a
// fraction of a pixel in clip space, averaged: 4 kJitter^2 samples per pixel with the same
// pixel-sized grid lines as the frames it judges
constexpr int kJitter = 4;

std::vector<double> SupersampledFrame(const SceneSetup& setup, const FrameState& f,
                                      const Camera& cam) {
  RenderSettings rs;
  rs.width = cam.width;
  rs.height = cam.height;
  rs.hud = false;
  auto r = Renderer::Create(setup, rs);
  EXPECT_TRUE(r.ok()) << r.error().ToString();
  std::vector<double> sum(static_cast<std::size_t>(cam.width) * cam.height * 3, 0.0);
  if (!r.ok()) return sum;
  for (int jy = 0; jy < kJitter; ++jy) {
    for (int jx = 0; jx < kJitter; ++jx) {
      Camera shifted = cam;
      Eigen::Matrix4d shift = Eigen::Matrix4d::Identity();
      shift(0, 3) = 2.0 * ((jx + 0.5) / kJitter - 0.5) / cam.width;
      shift(1, 3) = 2.0 * ((jy + 0.5) / kJitter - 0.5) / cam.height;
      shifted.proj = shift * cam.proj;
      const Image& img = (*r)->Render(f, shifted);
      for (std::size_t k = 0; k < sum.size(); ++k) sum[k] += img.rgb[k];
    }
  }
  for (double& v : sum) v /= kJitter * kJitter;
  return sum;
}

double Psnr(const Image& img, const std::vector<double>& reference) {
  if (img.rgb.size() != reference.size()) return 0.0;  // no frame
  double se = 0.0;
  for (std::size_t k = 0; k < reference.size(); ++k) {
    const double d = img.rgb[k] - reference[k];
    se += d * d;
  }
  const double mse = se / static_cast<double>(reference.size());
  return 10.0 * std::log10(255.0 * 255.0 / std::max(mse, 1e-12));
}

// multisampling is anti-aliasing: a 4x MSAA frame is closer to a supersampled frame of the same
// scene than the frame without it (on llvmpipe any sample count above 0 is 4x: 2, 8 and 16 give
// the 4x frame's bytes)
TEST(Renderer, MsaaBringsTheFrameCloserToASupersampledOne) {
  const SceneSetup setup = Team(4);
  const FrameState f = Frame(kPoses);
  const Camera cam = FrameCamera(CameraMode::kFollow, setup, f, 640, 360);
  const std::vector<double> reference = SupersampledFrame(setup, f, cam);
  const auto frame = [&](int msaa) {
    RenderSettings rs;
    rs.width = 640;
    rs.height = 360;
    rs.hud = false;
    rs.msaa_samples = msaa;
    auto r = Renderer::Create(setup, rs);
    EXPECT_TRUE(r.ok()) << r.error().ToString();
    return r.ok() ? (*r)->Render(f, cam) : Image{};
  };
  const Image aliased = frame(0), msaa4 = frame(4);
  std::printf("PSNR against %d samples per pixel: no AA %.2f dB, 4x MSAA %.2f dB\n",
              4 * kJitter * kJitter, Psnr(aliased, reference), Psnr(msaa4, reference));
  EXPECT_GT(Psnr(msaa4, reference), Psnr(aliased, reference) + 3.0);
}

TEST(LeaderPath, LeaderFromSlotsInvertsSlotOf) {
  const std::vector<Eigen::Vector2d> wedge = model::ShapeOffsets("wedge", 6, 0.35, 0);
  for (const model::LeaderState& leader : {model::LeaderState{{0.3, -1.2, 0.7}, 0.2, 0.5},
                                           model::LeaderState{{-2.0, 4.0, -2.9}, 0.2, -0.5},
                                           model::LeaderState{{1.0, 1.0, 3.1}, 0.0, 0.0}}) {
    std::vector<model::Pose2> slots;
    for (const Eigen::Vector2d& d : wedge) slots.push_back(model::SlotOf(leader, d).pose);
    const model::Pose2 got = LeaderFromSlots(wedge).Solve(slots);
    EXPECT_NEAR(got.x_m, leader.pose.x_m, kLeaderTol_m);
    EXPECT_NEAR(got.y_m, leader.pose.y_m, kLeaderTol_m);
    EXPECT_NEAR(model::WrapAngle(got.yaw_rad - leader.pose.yaw_rad), 0.0, kLeaderTol_m);
  }
  // a lone robot on the leader (a one-robot column): the slot is the leader
  const model::Slot lone = model::SlotOf({{0.5, 0.25, 1.0}, 0.2, 0.5}, Eigen::Vector2d::Zero());
  const model::Pose2 got = LeaderFromSlots({Eigen::Vector2d::Zero()}).Solve({&lone.pose, 1});
  EXPECT_NEAR(got.x_m, 0.5, kLeaderTol_m);
  EXPECT_NEAR(got.y_m, 0.25, kLeaderTol_m);
  EXPECT_NEAR(got.yaw_rad, 1.0, kLeaderTol_m);
}

TEST(LeaderPath, AWorldsLeaderRunsTheReferenceCircle) {
  // a constant twist (v, omega) from the origin: a circle of radius v / omega about (0, v / omega)
  model::WorldSpec spec;
  spec.dt_s = 0.001;
  spec.duration_s = 2.0;
  spec.reference = {{0.0, 0.2, 0.5}};
  spec.formation.enabled = true;
  const std::vector<LeaderPoint> path = LeaderPathOfWorld(spec);
  ASSERT_GT(path.size(), 10u);
  const double radius = 0.2 / 0.5;
  for (const LeaderPoint& p : path) {
    EXPECT_NEAR(std::hypot(p.x_m, p.y_m - radius), radius, kArcTol_m) << "t = " << p.t_s;
  }
  // thinned to about one point a centimetre of the 0.4 m of arc, and ending where the run ends
  EXPECT_LE(path.size(), 42u);
  EXPECT_DOUBLE_EQ(path.back().t_s, 2.0);
  EXPECT_NEAR(path.back().x_m, radius * std::sin(0.5 * 2.0), kArcTol_m);
  EXPECT_NEAR(path.back().yaw_rad, 0.5 * 2.0, kArcTol_m);
  spec.formation.enabled = false;
  EXPECT_TRUE(LeaderPathOfWorld(spec).empty());
}

}  // namespace
}  // namespace tocsim::render
