#include "model/diff_drive_params.h"

#include <cmath>

namespace tocsim::model {

double DiffDriveParams::c1(bool wheel_inertia) const {
  const double r2 = r_m * r_m;
  return r2 * m_kg / 4.0 + r2 * J_kgm2 / (4.0 * b_m * b_m) + (wheel_inertia ? Iw_kgm2 : 0.0);
}

double DiffDriveParams::c2() const {
  const double r2 = r_m * r_m;
  return r2 * m_kg / 4.0 - r2 * J_kgm2 / (4.0 * b_m * b_m);
}

Eigen::Matrix2d DiffDriveParams::C(bool wheel_inertia) const {
  Eigen::Matrix2d c;
  c << c1(wheel_inertia), c2(), c2(), c1(wheel_inertia);
  return c;
}

Eigen::Matrix2d DiffDriveParams::Cinv(bool wheel_inertia) const {
  const double a = c1(wheel_inertia), b = c2();
  const double det = a * a - b * b;
  Eigen::Matrix2d ci;
  ci << a / det, -b / det, -b / det, a / det;
  return ci;
}

Eigen::Vector2d DiffDriveParams::WheelSpeeds(double v, double omega) const {
  return {(v + b_m * omega) / r_m, (v - b_m * omega) / r_m};
}

namespace {

// radius of the wheel link's first cylinder or sphere collision, or 0
double WheelRadius(const Link& link) {
  for (const Collision& c : link.collisions) {
    if (c.geometry.type == GeometryType::kCylinder || c.geometry.type == GeometryType::kSphere) {
      return c.geometry.radius_m;
    }
  }
  return 0.0;
}

}  // namespace

core::Result<DiffDriveParams> DeriveParams(const RobotDescription& robot) {
  const Joint& jl = robot.joints[robot.left_wheel_joint];
  const Joint& jr = robot.joints[robot.right_wheel_joint];
  const Link& wl = robot.links[jl.child_link];
  const Link& wr = robot.links[jr.child_link];

  DiffDriveParams p;
  // wheel joint origins in the base frame: X_BP * X_PJ
  const Eigen::Vector3d p_BL = (robot.X_BL_zero[jl.parent_link] * jl.X_PJ).translation();
  const Eigen::Vector3d p_BR = (robot.X_BL_zero[jr.parent_link] * jr.X_PJ).translation();
  p.b_m = 0.5 * (p_BL - p_BR).norm();
  if (!(p.b_m > 1e-6)) {
    return core::BadInput(
        robot.file, jl.line, "joint " + jl.name,
        "the two wheel joints coincide; b (half the wheel separation) would be 0");
  }
  for (const Link* w : {&wl, &wr}) {
    const double radius = WheelRadius(*w);
    if (!(radius > 0.0)) {
      return core::BadInput(
          robot.file, w->line, "link " + w->name,
          "a wheel link needs a <collision> cylinder or sphere to give its radius");
    }
    if (w == &wl)
      p.r_m = radius;
    else if (std::abs(radius - p.r_m) > 1e-9 * p.r_m) {
      return core::BadInput(robot.file, w->line, "link " + w->name,
                            "the wheels have different radii (" + std::to_string(p.r_m) +
                                " m and " + std::to_string(radius) +
                                " m); the paper's model needs equal wheels");
    }
  }

  // m and J: sum over links; J about the vertical through the axle midpoint (parallel axis)
  const Eigen::Vector3d axle_mid = 0.5 * (p_BL + p_BR);
  for (std::size_t i = 0; i < robot.links.size(); ++i) {
    const Link& link = robot.links[i];
    if (link.mass_kg <= 0.0) continue;
    const Eigen::Isometry3d X_BI = robot.X_BL_zero[i] * link.X_LI;
    const Eigen::Matrix3d I_B = X_BI.linear() * link.inertia_I * X_BI.linear().transpose();
    const Eigen::Vector3d d = X_BI.translation() - axle_mid;
    p.m_kg += link.mass_kg;
    p.J_kgm2 += I_B(2, 2) + link.mass_kg * (d.x() * d.x() + d.y() * d.y());
  }

  // wheel spin inertia about its own axle (both wheels assumed alike; take the left one's)
  {
    // the child link frame coincides with the joint frame at zero angle (URDF)
    const Eigen::Isometry3d& X_WI = wl.X_LI;
    const Eigen::Matrix3d I_J = X_WI.linear() * wl.inertia_I * X_WI.linear().transpose();
    const Eigen::Vector3d a = jl.axis_J.normalized();
    const Eigen::Vector3d c = X_WI.translation() - a * a.dot(X_WI.translation());
    p.Iw_kgm2 = a.dot(I_J * a) + wl.mass_kg * c.squaredNorm();
  }
  return p;
}

DiffDriveParams DiffDriveParams::Scaled(double mass_scale, double wheel_radius_scale) const {
  DiffDriveParams p = *this;
  p.m_kg *= mass_scale;
  p.J_kgm2 *= mass_scale;
  p.Iw_kgm2 *= mass_scale;
  p.r_m *= wheel_radius_scale;
  return p;
}

RobotDescription ScaleRobot(const RobotDescription& robot, double mass_scale,
                            double wheel_radius_scale) {
  RobotDescription out = robot;
  for (Link& link : out.links) {
    link.mass_kg *= mass_scale;
    link.inertia_I *= mass_scale;
  }
  for (const int j : {robot.left_wheel_joint, robot.right_wheel_joint}) {
    Link& wheel = out.links[static_cast<std::size_t>(robot.joints[j].child_link)];
    const auto widen = [&](Geometry& g) {
      if (g.type == GeometryType::kCylinder || g.type == GeometryType::kSphere) {
        g.radius_m *= wheel_radius_scale;
      }
    };
    for (Collision& c : wheel.collisions) widen(c.geometry);
    for (Visual& v : wheel.visuals) widen(v.geometry);
  }
  return out;
}

}  // namespace tocsim::model
