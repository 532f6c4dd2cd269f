#include "render/camera.h"

#include <algorithm>
#include <cmath>

#include <Eigen/Geometry>

namespace tocsim::render {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kFovDeg = 40.0;            // vertical field of view of every mode
constexpr double kFollowAzimuthDeg = 30.0;  // follow: looking along +x turned 30 deg towards +y
constexpr double kFollowElevationDeg = 38.0;
constexpr double kMinHalfSpan_m = 0.6;  // never frame less than a 1.2 m wide patch

double Rad(double deg) { return deg * kPi / 180.0; }

// centre and half extents (x, y) of the robots' ground positions (and their slots' in a formation
// run), padded by the robot size
void FormationBox(const SceneSetup& setup, const RobotExtent& ext, const FrameState& frame,
                  Eigen::Vector2d* centre, Eigen::Vector2d* half) {
  if (frame.robots.empty()) {
    *centre = Eigen::Vector2d::Zero();
    *half = Eigen::Vector2d::Constant(kMinHalfSpan_m);
    return;
  }
  Eigen::Vector2d lo(frame.robots[0].x_m, frame.robots[0].y_m), hi = lo;
  for (const RobotPose& r : frame.robots) {
    lo = lo.cwiseMin(Eigen::Vector2d(r.x_m, r.y_m));
    hi = hi.cwiseMax(Eigen::Vector2d(r.x_m, r.y_m));
  }
  // a formation run frames the slots too: a robot far from its slot keeps its ring in view
  if (setup.formation) {
    for (const model::Pose2& s : frame.slots) {
      lo = lo.cwiseMin(Eigen::Vector2d(s.x_m, s.y_m));
      hi = hi.cwiseMax(Eigen::Vector2d(s.x_m, s.y_m));
    }
  }
  *centre = 0.5 * (lo + hi);
  *half = (0.5 * (hi - lo)).array() + 1.5 * ext.radius_m;
  *half = half->cwiseMax(Eigen::Vector2d::Constant(kMinHalfSpan_m));
}

}  // namespace

core::Result<CameraMode> ParseCameraMode(const std::string& name) {
  if (name == "follow") return CameraMode::kFollow;
  if (name == "top") return CameraMode::kTop;
  if (name == "chase") return CameraMode::kChase;
  return core::BadInput("", 0, "--camera", "expected follow, top or chase, got '" + name + "'");
}

std::optional<Eigen::Vector2d> Camera::Project(const Eigen::Vector3d& p_W) const {
  const Eigen::Vector4d clip = proj * view * p_W.homogeneous();
  if (clip.w() <= 0.0) return std::nullopt;
  const Eigen::Vector3d ndc = clip.head<3>() / clip.w();
  if (ndc.z() < -1.0 || ndc.z() > 1.0) return std::nullopt;
  // OpenGL's window transform, then flip y so rows count from the top
  return Eigen::Vector2d((ndc.x() + 1.0) * 0.5 * width, (1.0 - ndc.y()) * 0.5 * height);
}

Camera LookAt(const Eigen::Vector3d& p_WE, const Eigen::Vector3d& p_WT, const Eigen::Vector3d& up_W,
              double fov_deg, int width, int height, double near_m, double far_m) {
  Camera c;
  c.p_WE = p_WE;
  c.width = width;
  c.height = height;
  // gluLookAt: the eye looks down its -z axis
  const Eigen::Vector3d f = (p_WT - p_WE).normalized();
  const Eigen::Vector3d s = f.cross(up_W).normalized();
  const Eigen::Vector3d u = s.cross(f);
  c.view.setIdentity();
  c.view.block<1, 3>(0, 0) = s.transpose();
  c.view.block<1, 3>(1, 0) = u.transpose();
  c.view.block<1, 3>(2, 0) = -f.transpose();
  c.view(0, 3) = -s.dot(p_WE);
  c.view(1, 3) = -u.dot(p_WE);
  c.view(2, 3) = f.dot(p_WE);
  // gluPerspective
  const double aspect = static_cast<double>(width) / height;
  const double t = 1.0 / std::tan(Rad(fov_deg) / 2.0);
  c.proj.setZero();
  c.proj(0, 0) = t / aspect;
  c.proj(1, 1) = t;
  c.proj(2, 2) = (far_m + near_m) / (near_m - far_m);
  c.proj(2, 3) = 2.0 * far_m * near_m / (near_m - far_m);
  c.proj(3, 2) = -1.0;
  return c;
}

Camera FrameCamera(CameraMode mode, const SceneSetup& setup, const FrameState& frame, int width,
                   int height) {
  return FrameCamera(mode, setup, ComputeExtent(setup.robot), frame, width, height);
}

Camera FrameCamera(CameraMode mode, const SceneSetup& setup, const RobotExtent& extent,
                   const FrameState& frame, int width, int height) {
  const double aspect = static_cast<double>(width) / height;
  const double tan_v = std::tan(Rad(kFovDeg) / 2.0);
  const double tan_h = tan_v * aspect;
  Eigen::Vector2d centre, half;
  FormationBox(setup, extent, frame, &centre, &half);
  const Eigen::Vector3d target(centre.x(), centre.y(), 0.0);
  switch (mode) {
    case CameraMode::kTop: {
      // high enough that both half spans fit 85% of their half field of view
      const double h = std::max(half.x() / tan_h, half.y() / tan_v) / 0.85 + extent.top_m;
      return LookAt(target + Eigen::Vector3d(0, 0, h), target, Eigen::Vector3d::UnitY(), kFovDeg,
                    width, height, std::max(0.02, 0.05 * h), 4.0 * h + 50.0);
    }
    case CameraMode::kChase: {
      int lead = setup.pinned.empty() ? 0 : setup.pinned.front();
      if (lead >= static_cast<int>(frame.robots.size())) lead = 0;
      const RobotPose& r = frame.robots.empty() ? RobotPose{} : frame.robots[lead];
      const Eigen::Vector3d p(r.x_m, r.y_m, 0.0);
      const Eigen::Vector3d heading(std::cos(r.yaw_rad), std::sin(r.yaw_rad), 0.0);
      return LookAt(p - 1.4 * heading + Eigen::Vector3d(0, 0, 0.7),
                    p + 0.8 * heading + Eigen::Vector3d(0, 0, 0.05), Eigen::Vector3d::UnitZ(),
                    kFovDeg, width, height, 0.05, 200.0);
    }
    case CameraMode::kFollow:
      break;
  }
  // follow: the closest distance along a fixed oblique direction at which every corner of the
  // formation's box (ground to robot top) lies inside 90% of the frame, by bisection
  const double az = Rad(kFollowAzimuthDeg), el = Rad(kFollowElevationDeg);
  const Eigen::Vector3d dir(std::cos(el) * std::cos(az), std::cos(el) * std::sin(az),
                            -std::sin(el));
  const double top = extent.top_m;
  const auto fits = [&](double dist) {
    const Camera c = LookAt(target - dist * dir, target, Eigen::Vector3d::UnitZ(), kFovDeg, width,
                            height, 0.01, 1e4);
    for (int k = 0; k < 8; ++k) {
      const Eigen::Vector3d p(centre.x() + ((k & 1) ? half.x() : -half.x()),
                              centre.y() + ((k & 2) ? half.y() : -half.y()), (k & 4) ? top : 0.0);
      const auto px = c.Project(p);
      if (!px || std::abs(px->x() / width - 0.5) > 0.45 ||
          std::abs(px->y() / height - 0.5) > 0.45) {
        return false;
      }
    }
    return true;
  };
  double lo = 0.0, hi = 2.0 * half.norm() / std::sin(std::atan(tan_v)) + 1.0;
  while (!fits(hi)) hi *= 2.0;
  for (int it = 0; it < 40; ++it) {
    const double mid = 0.5 * (lo + hi);
    (fits(mid) ? hi : lo) = mid;
  }
  const double dist = hi;
  return LookAt(target - dist * dir, target, Eigen::Vector3d::UnitZ(), kFovDeg, width, height,
                std::max(0.02, 0.02 * dist), 6.0 * dist + 50.0);
}

}  // namespace tocsim::render
