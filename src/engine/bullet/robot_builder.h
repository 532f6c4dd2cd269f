#pragma once
/// \file The robot's Bullet model (private to src/engine/bullet/): each URDF link's principal
/// inertia and compound collision shape, made once per world, and each robot's btMultiBody,
/// colliders and joint limits made from them. The builder owns every object it makes; the engine
/// keeps the handles (island.h) and moves them between islands.
///
/// Frames as in bullet_engine.cpp: B a robot's base link frame, L a link frame, I a link's URDF
/// inertial frame, P the principal-axis frame at its centre of mass (Bullet's link frame).

#include <memory>
#include <vector>

#include <Eigen/Geometry>

#include "engine/bullet/island.h"
#include "model/diff_drive_params.h"
#include "model/robot_description.h"
#include "model/world_spec.h"

namespace tocsim::engine {

/// A link's mass properties as Bullet wants them: principal moments and the principal frame P.
struct PrincipalInertia {
  Eigen::Vector3d moments_kgm2 = Eigen::Vector3d::Zero();
  Eigen::Isometry3d X_LP = Eigen::Isometry3d::Identity();
};

/// The full URDF tensor diagonalised: I_I = V D V^T, so the principal frame P has R_IP = V.
PrincipalInertia Diagonalise(const model::Link& link);

/// The radius about the base's centre of mass of a sphere that holds the robot in every joint
/// configuration (X_BP: the base's principal frame in B).
double RobotReach(const model::RobotDescription& robot, const Eigen::Isometry3d& X_BP);

class RobotBuilder {
 public:
  /// Diagonalises each link's inertia and makes its collision shapes. The URDF reader has
  /// rejected collision meshes already.
  RobotBuilder(const model::RobotDescription& robot, const model::BulletSpec& bullet,
               const model::GroundSpec& ground);
  RobotBuilder(const RobotBuilder&) = delete;
  RobotBuilder& operator=(const RobotBuilder&) = delete;

  /// One robot resting on the ground at s's pose, its base and wheels moving at s's (v, omega)
  /// without slip, with its colliders (user index: the robot's number, the count built before)
  /// and the limits of its revolute joints other than the wheels. It joins no world. `v`: its
  /// departures from the URDF (a heterogeneous team: masses and inertias scaled, wider wheels,
  /// its own ground friction); `params`, its parameters (the URDF's scaled by v); `pitch_rad`,
  /// its resting pitch about the axle (model::RestPitch: 0 on the URDF's wheels).
  RobotHandles Build(const model::InitialState& s, const model::RobotVariation& v,
                     const model::DiffDriveParams& params, double pitch_rad);
  void Reserve(std::size_t robots) { bodies_.reserve(robots); }

  /// The base's principal frame P in B (Bullet's base frame).
  const Eigen::Isometry3d& X_BP() const { return inertia_[0].X_LP; }
  /// The base origin's height at rest for wheels of radius r_m: the wheel centres one radius above
  /// the ground (m).
  double RestHeight(double r_m) const { return robot_.BaseRestHeight(r_m); }

 private:
  void BuildShapes();
  // link li's compound shape with its cylinders' and spheres' radii times radius_scale (owned by
  // shapes_)
  btCompoundShape* MakeLinkShape(std::size_t li, double radius_scale);
  // a wheel link's shape for wheels radius_scale times as wide: made once per scale
  btCompoundShape* WheelShape(std::size_t li, double radius_scale);
  // the robot's tree of links and joints, masses and inertias times mass_scale, without pose or
  // colliders
  std::unique_ptr<btMultiBody> MakeMultiBody(double mass_scale) const;
  void SetInitialState(const model::InitialState& s, const model::DiffDriveParams& params,
                       double pitch_rad, const RobotHandles& h) const;
  void AddColliders(const model::RobotVariation& v, RobotHandles* h);
  void AddJointLimits(RobotHandles* h);

  model::RobotDescription robot_;
  model::BulletSpec bullet_;  // the robot colliders point at its robot_friction
  model::GroundSpec ground_;
  std::vector<PrincipalInertia> inertia_;                  // per URDF link
  std::vector<std::unique_ptr<btCollisionShape>> shapes_;  // children, then compounds
  std::vector<btCompoundShape*> link_shape_;               // per URDF link, null when none
  std::vector<std::pair<std::pair<std::size_t, double>, btCompoundShape*>> wheel_shapes_;
  std::vector<std::unique_ptr<btMultiBody>> bodies_;
  std::vector<std::unique_ptr<btMultiBodyLinkCollider>> colliders_;
  std::vector<std::unique_ptr<btMultiBodyJointLimitConstraint>> limits_;
};

}  // namespace tocsim::engine
