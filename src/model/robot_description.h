#pragma once
/// \file A robot's rigid-body tree as read from its URDF, independent of any parser or engine.
/// Frames follow URDF: each joint's origin places the joint frame J in the parent link frame P,
/// and the child link frame C coincides with J at zero joint angle.

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Geometry>

namespace tocsim::model {

/// The shapes a robot may have. A mesh is a visual only: the URDF reader refuses collision meshes
/// (io/urdf_reader.h), so no engine meets one; the renderer and the viewer draw it.
enum class GeometryType { kBox, kCylinder, kSphere, kMesh };

/// A visual mesh's triangles as its file gives them (its own units, before the URDF's scale).
struct TriangleMesh {
  std::vector<float> positions;        ///< x, y, z per vertex
  std::vector<std::uint32_t> indices;  ///< three vertex indices per triangle
  int vertex_count() const { return static_cast<int>(positions.size() / 3); }
  int triangle_count() const { return static_cast<int>(indices.size() / 3); }
};

/// A collision or visual shape. URDF's cylinder axis is the shape frame's z axis.
struct Geometry {
  GeometryType type = GeometryType::kBox;
  Eigen::Vector3d box_size_m = Eigen::Vector3d::Zero();  ///< full extents along x, y, z
  double radius_m = 0.0;                                 ///< cylinder or sphere
  double length_m = 0.0;                                 ///< cylinder, along z
  // mesh only
  std::string mesh_uri;   ///< the `filename` as the URDF writes it (package://, file:// or a path)
  std::string mesh_path;  ///< the file it was read from
  Eigen::Vector3d mesh_scale = Eigen::Vector3d::Ones();  ///< URDF `scale`: file units to metres
  std::shared_ptr<const TriangleMesh> mesh;              ///< shared by every copy of the robot
};

struct Visual {
  Eigen::Isometry3d X_LG = Eigen::Isometry3d::Identity();  ///< shape frame in the link frame
  Geometry geometry;
  Eigen::Vector4d rgba{0.7, 0.7, 0.7, 1.0};
};

struct Collision {
  Eigen::Isometry3d X_LG = Eigen::Isometry3d::Identity();
  Geometry geometry;
};

/// Friction coefficients from the URDF `<contact>` block (PyBullet's reading); unset ones default
/// from the world's ground settings.
struct ContactFriction {
  std::optional<double> lateral;
  std::optional<double> rolling;
  std::optional<double> spinning;
};

struct Link {
  std::string name;
  int line = 0;  ///< line in the URDF file
  double mass_kg = 0.0;
  Eigen::Isometry3d X_LI =
      Eigen::Isometry3d::Identity();                    ///< inertial frame (its origin is the COM)
  Eigen::Matrix3d inertia_I = Eigen::Matrix3d::Zero();  ///< kg m^2, about the COM, in frame I
  std::vector<Visual> visuals;
  std::vector<Collision> collisions;
  ContactFriction contact;
  int parent_joint = -1;  ///< -1 for the root link
};

/// The joints a diff-drive robot may have: the URDF reader rejects prismatic, planar and floating
/// joints (io/urdf_reader.h), so no engine meets one.
enum class JointType { kFixed, kContinuous, kRevolute };

struct Joint {
  std::string name;
  int line = 0;
  JointType type = JointType::kFixed;
  int parent_link = -1;
  int child_link = -1;
  Eigen::Isometry3d X_PJ = Eigen::Isometry3d::Identity();  ///< joint frame in the parent link frame
  Eigen::Vector3d axis_J = Eigen::Vector3d::UnitX();       ///< unit axis in the joint frame
  double lower = 0.0, upper = 0.0;                         ///< revolute limits (rad)
};

/// The whole tree. Links are ordered so that every parent precedes its children (root first).
struct RobotDescription {
  std::string name;
  std::string file;  ///< the URDF path as the world gave it (for diagnostics)
  std::vector<Link> links;
  std::vector<Joint> joints;

  /// Pose of every link frame in the base (root link) frame at zero joint angles.
  std::vector<Eigen::Isometry3d> X_BL_zero;

  int left_wheel_joint = -1;   ///< index into joints
  int right_wheel_joint = -1;  ///< index into joints
  /// +1 or -1: the sign that turns a positive joint rate into a wheel speed that drives forward.
  double left_sign = 1.0;
  double right_sign = 1.0;

  int FindLink(const std::string& link_name) const;
  int FindJoint(const std::string& joint_name) const;
  /// Height (m) of the base origin above flat ground when both wheel centres sit one wheel radius
  /// `wheel_radius_m` above it (the rest pose of every engine).
  double BaseRestHeight(double wheel_radius_m) const;
};

}  // namespace tocsim::model
