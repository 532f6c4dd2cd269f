#include "model/tip_onsets.h"

#include <algorithm>
#include <cmath>
#include <optional>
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

namespace {

// the wheel axle's midpoint in B
Eigen::Vector3d AxleMid(const RobotDescription& robot) {
  const Joint& jr = robot.joints[static_cast<std::size_t>(robot.right_wheel_joint)];
  const Joint& jl = robot.joints[static_cast<std::size_t>(robot.left_wheel_joint)];
  return 0.5 *
         ((robot.X_BL_zero[static_cast<std::size_t>(jr.parent_link)] * jr.X_PJ).translation() +
          (robot.X_BL_zero[static_cast<std::size_t>(jl.parent_link)] * jl.X_PJ).translation());
}

// fn(p) for the lowest candidate points of every collision shape off the wheels, in B
template <typename Fn>
void ForEachLowPoint(const RobotDescription& robot, const Fn& fn) {
  for (std::size_t l = 0; l < robot.links.size(); ++l) {
    if (OnAWheel(robot, static_cast<int>(l))) continue;
    for (const Collision& col : robot.links[l].collisions) {
      for (const Eigen::Vector3d& p : LowCandidates(col.geometry, robot.X_BL_zero[l] * col.X_LG)) {
        fn(p);
      }
    }
  }
}

}  // namespace

Eigen::Isometry3d RestingBase(const RobotDescription& robot, double wheel_radius_m,
                              double pitch_rad) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.translation().z() = robot.BaseRestHeight(wheel_radius_m);
  if (pitch_rad == 0.0) return X;
  // about the axle: it stays where the level pose has it
  const Eigen::Vector3d axle = AxleMid(robot);
  Eigen::Isometry3d turn = Eigen::Isometry3d::Identity();
  turn.linear() = Eigen::AngleAxisd(pitch_rad, Eigen::Vector3d::UnitY()).toRotationMatrix();
  return X * Eigen::Translation3d(axle) * turn * Eigen::Translation3d(-axle);
}

GroundSupports FindGroundSupports(const RobotDescription& robot, double wheel_radius_m,
                                  double pitch_rad) {
  const Eigen::Isometry3d X = RestingBase(robot, wheel_radius_m, pitch_rad);
  GroundSupports out;
  ForEachLowPoint(robot, [&](const Eigen::Vector3d& p) {
    // its height above the ground with the wheels resting on it
    if ((X * p).z() > kSupportContact_m) return;
    if (p.x() < 0.0) out.rear_x_m = std::min(out.rear_x_m.value_or(p.x()), p.x());
    if (p.x() > 0.0) out.front_x_m = std::max(out.front_x_m.value_or(p.x()), p.x());
  });
  return out;
}

double RestPitch(const RobotDescription& robot, double urdf_radius_m, double wheel_radius_scale) {
  if (wheel_radius_scale == 1.0) return 0.0;
  // the support on the centre of mass's side touching the ground on the URDF's wheels, farthest
  // from the axle, relative to the axle
  const double x_c = WholeRobotMass(robot, 0.0).x_m;
  const Eigen::Vector3d axle = AxleMid(robot);
  const double ground_z = -robot.BaseRestHeight(urdf_radius_m);
  // a sphere's lowest point is not a point of the body: it turns about its centre, so the centre
  // (its radius above the ground) is what turns with the robot
  std::optional<Eigen::Vector3d> support;
  for (std::size_t l = 0; l < robot.links.size(); ++l) {
    if (OnAWheel(robot, static_cast<int>(l))) continue;
    for (const Collision& col : robot.links[l].collisions) {
      const Eigen::Isometry3d X_BG = robot.X_BL_zero[l] * col.X_LG;
      const bool sphere = col.geometry.type == GeometryType::kSphere;
      for (const Eigen::Vector3d& p : LowCandidates(col.geometry, X_BG)) {
        if (p.z() - ground_z > kSupportContact_m || p.x() * x_c <= 0.0) continue;
        if (!support || std::abs(p.x()) > std::abs(support->x())) {
          support = sphere ? Eigen::Vector3d(X_BG.translation()) : p;
        }
      }
    }
  }
  if (!support) return 0.0;
  // it must come down (go up) by the wheels' rise (drop) d: -x sin t + z cos t = z - d about the
  // axle, solved by Newton's method from the level pose
  const Eigen::Vector3d q = *support - axle;
  const double d = (wheel_radius_scale - 1.0) * urdf_radius_m;
  double t = 0.0;
  for (int k = 0; k < 50; ++k) {
    const double f = -q.x() * std::sin(t) + q.z() * std::cos(t) - (q.z() - d);
    const double df = -q.x() * std::cos(t) - q.z() * std::sin(t);
    const double step = f / df;
    t -= step;
    if (std::abs(step) < 1e-15) break;
  }
  return t;
}

TipTorques TipOnsets(const RobotDescription& robot, const DiffDriveParams& params,
                     double pitch_rad) {
  const GroundSupports s = FindGroundSupports(robot, params.r_m, pitch_rad);
  return ComputeTipTorques(WholeRobotMass(robot, robot.BaseRestHeight(params.r_m)), params,
                           s.rear_x_m, s.front_x_m);
}

}  // namespace tocsim::model
