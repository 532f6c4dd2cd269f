#include "engine/bullet/robot_builder.h"

#include <algorithm>
#include <cmath>

#include <Eigen/Eigenvalues>

#include "core/check.h"
#include "engine/bullet/bullet_math.h"
#include "model/tip_onsets.h"

namespace tocsim::engine {
namespace {

/// Collision margin of boxes and cylinders (m). Bullet's default 0.04 m is larger than a small
/// robot's wheel; the margin sits inside the shape, so the outer surface stays where the URDF says.
constexpr double kShapeMargin_m = 0.0005;
/// Impulse cap per constraint row (N s): effectively none; Bullet's default of 1000 is harmless
/// for small robots but an arbitrary ceiling.
constexpr double kMaxAppliedImpulse_Ns = 1.0e9;

// the radius about the link origin of a sphere that holds every collision shape of `link`
double LinkExtent(const model::Link& link) {
  double extent = 0.0;
  for (const model::Collision& c : link.collisions) {
    const model::Geometry& g = c.geometry;
    double r = g.radius_m;
    if (g.type == model::GeometryType::kBox) r = 0.5 * g.box_size_m.norm();
    if (g.type == model::GeometryType::kCylinder) r = std::hypot(g.radius_m, 0.5 * g.length_m);
    extent = std::max(extent, c.X_LG.translation().norm() + r);
  }
  return extent;
}

}  // namespace

PrincipalInertia Diagonalise(const model::Link& link) {
  PrincipalInertia out;
  out.X_LP = link.X_LI;
  const Eigen::Matrix3d I = 0.5 * (link.inertia_I + link.inertia_I.transpose());
  if (I.isZero(0.0)) return out;
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(I);
  Eigen::Matrix3d V = eig.eigenvectors();
  if (V.determinant() < 0.0) V.col(2) = -V.col(2);  // a proper rotation, not a reflection
  out.moments_kgm2 = eig.eigenvalues().cwiseMax(0.0);
  out.X_LP.linear() = link.X_LI.linear() * V;
  return out;
}

// the radius about the base's centre of mass of a sphere that holds the robot in every joint
// configuration: a link's origin lies on its joint's axis, so it stays within the sum of the joint
// offsets down the tree from the base origin
double RobotReach(const model::RobotDescription& robot, const Eigen::Isometry3d& X_BP) {
  std::vector<double> origin_reach(robot.links.size(), 0.0);
  double reach = LinkExtent(robot.links[0]);
  for (std::size_t k = 1; k < robot.links.size(); ++k) {
    const model::Joint& j = robot.joints[robot.links[k].parent_joint];
    origin_reach[k] = origin_reach[j.parent_link] + j.X_PJ.translation().norm();
    reach = std::max(reach, origin_reach[k] + LinkExtent(robot.links[k]));
  }
  return reach + X_BP.translation().norm();
}

RobotBuilder::RobotBuilder(const model::RobotDescription& robot, const model::BulletSpec& bullet,
                           const model::GroundSpec& ground)
    : robot_(robot), bullet_(bullet), ground_(ground) {
  BuildShapes();
}

void RobotBuilder::BuildShapes() {
  inertia_.reserve(robot_.links.size());
  link_shape_.assign(robot_.links.size(), nullptr);
  for (std::size_t li = 0; li < robot_.links.size(); ++li) {
    inertia_.push_back(Diagonalise(robot_.links[li]));
    if (!robot_.links[li].collisions.empty()) link_shape_[li] = MakeLinkShape(li, 1.0);
  }
}

btCompoundShape* RobotBuilder::MakeLinkShape(std::size_t li, double radius_scale) {
  const model::Link& link = robot_.links[li];
  auto compound = std::make_unique<btCompoundShape>(/*enableDynamicAabbTree=*/false);
  const Eigen::Isometry3d X_PL = inertia_[li].X_LP.inverse();
  for (const model::Collision& c : link.collisions) {
    const model::Geometry& g = c.geometry;
    std::unique_ptr<btCollisionShape> shape;
    switch (g.type) {
      case model::GeometryType::kBox: {
        const Eigen::Vector3d half = 0.5 * g.box_size_m;
        shape = std::make_unique<btBoxShape>(ToBt(half));
        shape->setMargin(std::min(kShapeMargin_m, 0.25 * half.minCoeff()));
        break;
      }
      case model::GeometryType::kCylinder: {
        // URDF's cylinder runs along its shape frame's z axis: Bullet's btCylinderShapeZ, not
        // the default y-axis btCylinderShape
        const double radius = radius_scale * g.radius_m;
        shape = std::make_unique<btCylinderShapeZ>(btVector3(radius, radius, 0.5 * g.length_m));
        shape->setMargin(std::min(kShapeMargin_m, 0.25 * std::min(radius, 0.5 * g.length_m)));
        break;
      }
      case model::GeometryType::kSphere:
        // margin = radius, exact
        shape = std::make_unique<btSphereShape>(radius_scale * g.radius_m);
        break;
      case model::GeometryType::kMesh:
        TOCSIM_CHECK(false && "the URDF reader refuses collision meshes");
        break;
    }
    compound->addChildShape(ToBt(X_PL * c.X_LG), shape.get());
    shapes_.push_back(std::move(shape));
  }
  btCompoundShape* out = compound.get();
  shapes_.push_back(std::move(compound));
  return out;
}

btCompoundShape* RobotBuilder::WheelShape(std::size_t li, double radius_scale) {
  if (radius_scale == 1.0 || link_shape_[li] == nullptr) return link_shape_[li];
  for (const auto& [key, shape] : wheel_shapes_) {
    if (key.first == li && key.second == radius_scale) return shape;
  }
  btCompoundShape* shape = MakeLinkShape(li, radius_scale);
  wheel_shapes_.push_back({{li, radius_scale}, shape});
  return shape;
}

RobotHandles RobotBuilder::Build(const model::InitialState& s, const model::RobotVariation& v,
                                 const model::DiffDriveParams& params, double pitch_rad) {
  std::unique_ptr<btMultiBody> mb = MakeMultiBody(v.mass_scale);
  RobotHandles h;
  h.body = mb.get();
  h.right_link = robot_.joints[robot_.right_wheel_joint].child_link - 1;
  h.left_link = robot_.joints[robot_.left_wheel_joint].child_link - 1;
  SetInitialState(s, params, pitch_rad, h);
  // the robot's objects join a Bullet world when Regroup puts them into an island
  AddColliders(v, &h);
  AddJointLimits(&h);
  bodies_.push_back(std::move(mb));
  return h;
}

std::unique_ptr<btMultiBody> RobotBuilder::MakeMultiBody(double mass_scale) const {
  const int n_links = static_cast<int>(robot_.links.size()) - 1;  // Bullet's links exclude the base
  const PrincipalInertia& base = inertia_[0];
  // a scaled robot keeps its principal frames: s I has the eigenvectors of I
  auto mb = std::make_unique<btMultiBody>(n_links, mass_scale * robot_.links[0].mass_kg,
                                          ToBt(Eigen::Vector3d(mass_scale * base.moments_kgm2)),
                                          /*fixedBase=*/false, /*canSleep=*/false);
  // the tree: URDF link k > 0 is Bullet link k - 1, and parents precede children in both
  for (int k = 1; k <= n_links; ++k) {
    const model::Link& link = robot_.links[k];
    const model::Joint& j = robot_.joints[link.parent_joint];
    const PrincipalInertia& child = inertia_[k];
    const PrincipalInertia& parent = inertia_[j.parent_link];
    // joint frame J in the parent's principal frame, and in the child's (child L = J at q = 0)
    const Eigen::Isometry3d X_PpJ = parent.X_LP.inverse() * j.X_PJ;
    const Eigen::Isometry3d X_PcJ = child.X_LP.inverse();
    const Eigen::Matrix3d R_PcPp = X_PcJ.linear() * X_PpJ.linear().transpose();
    const btQuaternion rot_parent_to_this = ToBt(R_PcPp);
    const btVector3 parent_com_to_pivot = ToBt(Eigen::Vector3d(X_PpJ.translation()));
    const btVector3 pivot_to_com = ToBt(Eigen::Vector3d(-X_PcJ.translation()));
    const btVector3 axis = ToBt(Eigen::Vector3d(X_PcJ.linear() * j.axis_J.normalized()));
    const int parent_index = j.parent_link - 1;
    const double mass = mass_scale * link.mass_kg;
    const btVector3 moments = ToBt(Eigen::Vector3d(mass_scale * child.moments_kgm2));
    switch (j.type) {
      case model::JointType::kFixed:
        mb->setupFixed(k - 1, mass, moments, parent_index, rot_parent_to_this, parent_com_to_pivot,
                       pivot_to_com);
        break;
      case model::JointType::kContinuous:
      case model::JointType::kRevolute:
        mb->setupRevolute(k - 1, mass, moments, parent_index, rot_parent_to_this, axis,
                          parent_com_to_pivot, pivot_to_com, true);
        break;
    }
    // no joint damping or friction: the paper's motors apply exactly tau
    mb->getLink(k - 1).m_jointDamping = 0.0;
    mb->getLink(k - 1).m_jointFriction = 0.0;
  }
  mb->finalizeMultiDof();
  mb->setLinearDamping(0.0);
  mb->setAngularDamping(0.0);
  mb->setUseGyroTerm(true);
  mb->setHasSelfCollision(false);
  mb->setCanSleep(false);
  mb->setMaxCoordinateVelocity(bullet_.max_joint_speed_radps);
  mb->setMaxAppliedImpulse(kMaxAppliedImpulse_Ns);
  return mb;
}

void RobotBuilder::SetInitialState(const model::InitialState& s,
                                   const model::DiffDriveParams& params, double pitch_rad,
                                   const RobotHandles& h) const {
  btMultiBody* mb = h.body;
  // pose: base link resting on the ground (its origin, the axle midpoint, one wheel radius up),
  // pitched about the axle onto its casters when its wheels are not the URDF's
  Eigen::Isometry3d X_WB = Eigen::Isometry3d::Identity();
  const Eigen::Matrix3d R_yaw =
      Eigen::AngleAxisd(s.yaw_rad, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  if (pitch_rad == 0.0) {
    X_WB.translation() = Eigen::Vector3d(s.x_m, s.y_m, RestHeight(params.r_m));
    X_WB.linear() = R_yaw;
  } else {
    X_WB.translation() = Eigen::Vector3d(s.x_m, s.y_m, 0.0);
    X_WB.linear() = R_yaw;
    X_WB = X_WB * model::RestingBase(robot_, params.r_m, pitch_rad);
  }
  const Eigen::Isometry3d X_WP = X_WB * inertia_[0].X_LP;
  mb->setBaseWorldTransform(ToBt(X_WP));

  // velocity: the base moves at (v, omega) and the wheels roll without slip (eqs. 3, 4)
  const Eigen::Vector3d w_W(0.0, 0.0, s.omega_radps);
  const Eigen::Vector3d v_WBo = s.v_mps * R_yaw.col(0);
  const Eigen::Vector3d p_BoPo_W = X_WP.translation() - X_WB.translation();
  mb->setBaseVel(ToBt(Eigen::Vector3d(v_WBo + w_W.cross(p_BoPo_W))));
  mb->setBaseOmega(ToBt(w_W));
  const Eigen::Vector2d q = params.WheelSpeeds(s.v_mps, s.omega_radps);
  mb->setJointVel(h.right_link, robot_.right_sign * q[0]);
  mb->setJointVel(h.left_link, robot_.left_sign * q[1]);
}

void RobotBuilder::AddColliders(const model::RobotVariation& v, RobotHandles* h) {
  btMultiBody* mb = h->body;
  const int n_links = static_cast<int>(robot_.links.size()) - 1;
  // colliders, one per link with shapes, each with its own friction (PyBullet's <contact>)
  const model::GroundSpec& gs = ground_;
  const double friction = v.friction.value_or(gs.friction);
  const double restitution = std::sqrt(gs.restitution);  // the ground carries the other factor
  for (int k = 0; k <= n_links; ++k) {
    if (!link_shape_[k]) continue;
    const model::Link& link = robot_.links[k];
    auto col = std::make_unique<btMultiBodyLinkCollider>(mb, k - 1);
    const bool wheel = k == h->right_link + 1 || k == h->left_link + 1;
    col->setCollisionShape(wheel ? WheelShape(static_cast<std::size_t>(k), v.wheel_radius_scale)
                                 : link_shape_[k]);
    // Bullet multiplies the two bodies' friction; the ground's is 1, so the link's value rules
    col->setFriction(link.contact.lateral.value_or(friction));
    col->setRollingFriction(link.contact.rolling.value_or(gs.rolling_friction));
    col->setSpinningFriction(link.contact.spinning.value_or(gs.spinning_friction));
    col->setRestitution(restitution);
    // robot contacts: which robot and link, and the bumper friction (RobotContactAdded)
    col->setUserIndex(static_cast<int>(bodies_.size()));
    col->setUserIndex2(k);
    col->setUserPointer(&bullet_.robot_friction);
    col->setCollisionFlags(col->getCollisionFlags() |
                           btCollisionObject::CF_CUSTOM_MATERIAL_CALLBACK);
    h->colliders.push_back(col.get());
    if (k == 0) {
      mb->setBaseCollider(col.get());
    } else {
      mb->getLink(k - 1).m_collider = col.get();
    }
    colliders_.push_back(std::move(col));
  }
}

// revolute limits of joints other than the wheels
void RobotBuilder::AddJointLimits(RobotHandles* h) {
  for (int k = 1; k < static_cast<int>(robot_.links.size()); ++k) {
    const model::Joint& j = robot_.joints[robot_.links[k].parent_joint];
    if (j.type == model::JointType::kRevolute && j.lower < j.upper &&
        robot_.links[k].parent_joint != robot_.left_wheel_joint &&
        robot_.links[k].parent_joint != robot_.right_wheel_joint) {
      auto limit =
          std::make_unique<btMultiBodyJointLimitConstraint>(h->body, k - 1, j.lower, j.upper);
      h->limits.push_back(limit.get());
      limits_.push_back(std::move(limit));
    }
  }
}

}  // namespace tocsim::engine
