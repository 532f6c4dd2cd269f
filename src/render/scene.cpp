#include "render/scene.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include <Eigen/Geometry>

namespace tocsim::render {

Eigen::Vector3f RobotColor(int i) {
  // ten well-separated hues (the "tab10" palette), cycled
  static const float kPalette[10][3] = {
      {0.89f, 0.10f, 0.11f}, {1.00f, 0.50f, 0.00f}, {0.17f, 0.63f, 0.17f}, {0.58f, 0.40f, 0.74f},
      {0.09f, 0.75f, 0.81f}, {0.97f, 0.51f, 0.75f}, {0.74f, 0.74f, 0.13f}, {0.55f, 0.34f, 0.29f},
      {0.12f, 0.47f, 0.71f}, {0.50f, 0.50f, 0.50f}};
  const float* c = kPalette[((i % 10) + 10) % 10];
  return {c[0], c[1], c[2]};
}

namespace {

// half extents, along the base frame's axes, of a shape placed by X_BG
Eigen::Vector3d HalfExtents(const model::Geometry& g, const Eigen::Isometry3d& X_BG) {
  const Eigen::Matrix3d R = X_BG.linear();
  switch (g.type) {
    case model::GeometryType::kBox:
      return R.cwiseAbs() * (0.5 * g.box_size_m);
    case model::GeometryType::kCylinder: {
      // a disc of radius r spans r sqrt(1 - a_i^2) along axis i; the length adds |a_i| h
      const Eigen::Vector3d a = R.col(2);
      Eigen::Vector3d e;
      for (int i = 0; i < 3; ++i) {
        e[i] = std::abs(a[i]) * 0.5 * g.length_m +
               g.radius_m * std::sqrt(std::max(0.0, 1.0 - a[i] * a[i]));
      }
      return e;
    }
    case model::GeometryType::kSphere:
      return Eigen::Vector3d::Constant(g.radius_m);
  }
  return Eigen::Vector3d::Zero();
}

}  // namespace

RobotExtent ComputeExtent(const model::RobotDescription& robot) {
  double z_min = std::numeric_limits<double>::infinity();
  double z_max = -z_min;
  double radius = 0.0;
  for (std::size_t l = 0; l < robot.links.size(); ++l) {
    for (const model::Visual& v : robot.links[l].visuals) {
      const Eigen::Isometry3d X_BG = robot.X_BL_zero[l] * v.X_LG;
      const Eigen::Vector3d c = X_BG.translation();
      const Eigen::Vector3d h = HalfExtents(v.geometry, X_BG);
      z_min = std::min(z_min, c.z() - h.z());
      z_max = std::max(z_max, c.z() + h.z());
      // farthest corner of the shape's box from the base z axis
      radius = std::max(radius, std::hypot(std::abs(c.x()) + h.x(), std::abs(c.y()) + h.y()));
    }
  }
  RobotExtent e;
  if (!std::isfinite(z_min)) return e;  // no visuals: nothing to draw
  e.radius_m = radius;
  e.base_height_m = -z_min;
  e.top_m = z_max - z_min;
  return e;
}

SlotRing SlotRingRadii(const RobotExtent& extent) {
  // the pinned ring starts at 1.35 radii; the robot's shadow fades out by 1.25
  return {1.08 * extent.radius_m, 1.3 * extent.radius_m};
}

}  // namespace tocsim::render
