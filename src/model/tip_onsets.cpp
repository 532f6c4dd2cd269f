#include "model/tip_onsets.h"

#include <algorithm>
#include <cmath>
#include <vector>

namespace tocsim::model {
namespace {

constexpr double kG_mps2 = 9.81;

// true when link l hangs below a wheel joint (the wheel itself, or anything fixed to it)
bool OnAWheel(const RobotDescription& robot, int l) {
  for (int j = robot.links[static_cast<std::size_t>(l)].parent_joint; j >= 0;) {
    if (j == robot.left_wheel_joint || j == robot.right_wheel_joint) return true;
    j = robot.links[static_cast<std::size_t>(robot.joints[static_cast<std::size_t>(j)].parent_link)]
            .parent_joint;
  }
  return false;
}

// the points of a collision shape (pose X_BG in B) that can be its lowest: a sphere's bottom, a
// box's corners, a cylinder's rim points lowest on each cap (the cap's edge toward x when the axis
// is vertical, so a flat cap reports its front and rear)
std::vector<Eigen::Vector3d> LowCandidates(const Geometry& g, const Eigen::Isometry3d& X_BG) {
  std::vector<Eigen::Vector3d> out;
  const Eigen::Vector3d c = X_BG.translation();
  switch (g.type) {
    case GeometryType::kSphere:
      out.push_back(c - g.radius_m * Eigen::Vector3d::UnitZ());
      break;
    case GeometryType::kBox:
      for (int k = 0; k < 8; ++k) {
        const Eigen::Vector3d s((k & 1) ? 0.5 : -0.5, (k & 2) ? 0.5 : -0.5, (k & 4) ? 0.5 : -0.5);
        out.push_back(X_BG * Eigen::Vector3d(s.cwiseProduct(g.box_size_m)));
      }
      break;
    case GeometryType::kCylinder: {
      const Eigen::Vector3d a = X_BG.linear().col(2);
      Eigen::Vector3d down = -(Eigen::Vector3d::UnitZ() - a.z() * a);
      const bool flat_cap = down.norm() < 1e-9;
      if (!flat_cap) down.normalize();
      for (double end : {-0.5, 0.5}) {
        const Eigen::Vector3d cap = c + end * g.length_m * a;
        if (flat_cap) {
          out.push_back(cap + g.radius_m * Eigen::Vector3d::UnitX());
          out.push_back(cap - g.radius_m * Eigen::Vector3d::UnitX());
        } else {
          out.push_back(cap + g.radius_m * down);
        }
      }
      break;
    }
    case GeometryType::kMesh:
      break;  // collision shapes are never meshes (the URDF reader refuses them)
  }
  return out;
}

}  // namespace

MassInBase WholeRobotMass(const RobotDescription& robot, double rest_height_m) {
  MassInBase out;
  double mx = 0.0, mz = 0.0;
  for (std::size_t l = 0; l < robot.links.size(); ++l) {
    const Link& link = robot.links[l];
    const Eigen::Vector3d p_BC = robot.X_BL_zero[l] * link.X_LI.translation();
    out.mass_kg += link.mass_kg;
    mx += link.mass_kg * p_BC.x();
    mz += link.mass_kg * p_BC.z();
  }
  out.x_m = mx / out.mass_kg;
  out.z_ground_m = mz / out.mass_kg + rest_height_m;
  return out;
}

TipTorques ComputeTipTorques(const MassInBase& m, const DiffDriveParams& p,
                             std::optional<double> rear_x, std::optional<double> front_x) {
  const double M = m.mass_kg, R = p.r_m, spin = 2.0 * p.Iw_kgm2 / R;
  const double weight = M * kG_mps2;
  // a support on the centre of mass's side unloads under rolling acceleration (header)
  const double unload =
      std::abs(weight * m.x_m * (M * R + spin) / (2.0 * (M * m.z_ground_m + spin)));
  TipTorques t;
  if (front_x && m.x_m > 0.0) {
    t.wheelie_Nm = unload;
  } else if (rear_x) {
    t.wheelie_Nm = 0.5 * weight * (m.x_m - *rear_x);
  }
  if (rear_x && m.x_m < 0.0) {
    t.nose_dive_Nm = unload;
  } else if (front_x) {
    t.nose_dive_Nm = 0.5 * weight * (*front_x - m.x_m);
  }
  return t;
}

GroundSupports FindGroundSupports(const RobotDescription& robot, double wheel_radius_m) {
  // the ground in B with the wheels resting on it
  const double ground_z = -robot.BaseRestHeight(wheel_radius_m);
  GroundSupports out;
  for (std::size_t l = 0; l < robot.links.size(); ++l) {
    if (OnAWheel(robot, static_cast<int>(l))) continue;
    for (const Collision& col : robot.links[l].collisions) {
      const std::vector<Eigen::Vector3d> points =
          LowCandidates(col.geometry, robot.X_BL_zero[l] * col.X_LG);
      for (const Eigen::Vector3d& p : points) {
        if (p.z() - ground_z > kSupportContact_m) continue;
        if (p.x() < 0.0) out.rear_x_m = std::min(out.rear_x_m.value_or(p.x()), p.x());
        if (p.x() > 0.0) out.front_x_m = std::max(out.front_x_m.value_or(p.x()), p.x());
      }
    }
  }
  return out;
}

TipTorques TipOnsets(const RobotDescription& robot, const DiffDriveParams& params) {
  const GroundSupports s = FindGroundSupports(robot, params.r_m);
  return ComputeTipTorques(WholeRobotMass(robot, robot.BaseRestHeight(params.r_m)), params,
                           s.rear_x_m, s.front_x_m);
}

}  // namespace tocsim::model
