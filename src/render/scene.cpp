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
    case model::GeometryType::kMesh:
      break;  // MeshBounds: a mesh need not be centred on its frame
  }
  return Eigen::Vector3d::Zero();
}

// the box, along the base frame's axes, that holds a mesh placed by X_BG
void MeshBounds(const model::Geometry& g, const Eigen::Isometry3d& X_BG, Eigen::Vector3d* lo,
                Eigen::Vector3d* hi) {
  *lo = Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity());
  *hi = -*lo;
  const std::vector<float>& p = g.mesh->positions;
  for (std::size_t k = 0; k + 2 < p.size(); k += 3) {
    const Eigen::Vector3d v =
        X_BG * Eigen::Vector3d(p[k], p[k + 1], p[k + 2]).cwiseProduct(g.mesh_scale);
    *lo = lo->cwiseMin(v);
    *hi = hi->cwiseMax(v);
  }
}

}  // namespace

RobotExtent ComputeExtent(const model::RobotDescription& robot) {
  double z_min = std::numeric_limits<double>::infinity();
  double z_max = -z_min;
  double radius = 0.0;
  for (std::size_t l = 0; l < robot.links.size(); ++l) {
    for (const model::Visual& v : robot.links[l].visuals) {
      const Eigen::Isometry3d X_BG = robot.X_BL_zero[l] * v.X_LG;
      if (v.geometry.type == model::GeometryType::kMesh) {
        Eigen::Vector3d lo, hi;
        MeshBounds(v.geometry, X_BG, &lo, &hi);
        z_min = std::min(z_min, lo.z());
        z_max = std::max(z_max, hi.z());
        radius = std::max(radius, std::hypot(std::max(std::abs(lo.x()), std::abs(hi.x())),
                                             std::max(std::abs(lo.y()), std::abs(hi.y()))));
        continue;
      }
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
