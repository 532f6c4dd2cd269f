// The rigid-body engine: URDF robots as Bullet btMultiBody trees on a static plane, driven by the
// loop's wheel torques held over each tick (ALGORITHM.md section 3; issue 3).
//
// Frames, Drake's way: W world (z up, ground at z = 0), B a robot's base link frame (URDF: origin
// at the axle midpoint, x forward), L any link frame, I a link's URDF inertial frame, P the
// principal-axis frame at a link's centre of mass (what Bullet calls the link frame), G a shape.
#include "engine/bullet/bullet_engine.h"

#include <chrono>
#include <cmath>
#include <string>
#include <vector>

#include <BulletDynamics/Featherstone/btMultiBody.h>
#include <BulletDynamics/Featherstone/btMultiBodyConstraintSolver.h>
#include <BulletDynamics/Featherstone/btMultiBodyDynamicsWorld.h>
#include <BulletDynamics/Featherstone/btMultiBodyJointLimitConstraint.h>
#include <BulletDynamics/Featherstone/btMultiBodyLinkCollider.h>
#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>
#include <btBulletDynamicsCommon.h>

#include "core/check.h"
#include "engine/bullet/round_plane_collision.h"

#ifndef BT_USE_DOUBLE_PRECISION
#error "the Bullet engine must be built with BT_USE_DOUBLE_PRECISION and the -float64 libraries"
#endif

namespace tocsim::engine {
namespace {

constexpr double kGravity_mps2 = 9.81;
/// Collision margin of boxes and cylinders (m). Bullet's default 0.04 m is larger than a small
/// robot's wheel; the margin sits inside the shape, so the outer surface stays where the URDF says.
constexpr double kShapeMargin_m = 0.0005;
/// A robot whose base link tilts more than this from vertical has tipped over.
constexpr double kMaxTilt_deg = 30.0;
/// A base origin farther than this fraction of the wheel radius from its rest height (one wheel
/// radius above the ground) has left the ground or sunk into it.
constexpr double kMaxHeightError_r = 0.5;
/// Impulse cap per constraint row (N s): effectively none; Bullet's default of 1000 is harmless
/// for small robots but an arbitrary ceiling.
constexpr double kMaxAppliedImpulse_Ns = 1.0e9;

btVector3 ToBt(const Eigen::Vector3d& v) { return btVector3(v.x(), v.y(), v.z()); }
Eigen::Vector3d ToEigen(const btVector3& v) { return {v.x(), v.y(), v.z()}; }
btQuaternion ToBt(const Eigen::Matrix3d& R) {
  const Eigen::Quaterniond q(R);
  return btQuaternion(q.x(), q.y(), q.z(), q.w());
}
btTransform ToBt(const Eigen::Isometry3d& X) {
  return btTransform(ToBt(Eigen::Matrix3d(X.linear())), ToBt(Eigen::Vector3d(X.translation())));
}
Eigen::Isometry3d ToEigen(const btTransform& X) {
  Eigen::Isometry3d out = Eigen::Isometry3d::Identity();
  const btQuaternion q = X.getRotation();
  out.linear() = Eigen::Quaterniond(q.w(), q.x(), q.y(), q.z()).toRotationMatrix();
  out.translation() = ToEigen(X.getOrigin());
  return out;
}

/// A link's mass properties as Bullet wants them: principal moments and the principal frame P.
struct PrincipalInertia {
  Eigen::Vector3d moments_kgm2 = Eigen::Vector3d::Zero();
  Eigen::Isometry3d X_LP = Eigen::Isometry3d::Identity();
};

// diagonalise the full URDF tensor: I_I = V D V^T, so the principal frame P has R_IP = V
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

/// What one robot needs after it is built: the body and where its wheels are.
struct RobotHandles {
  btMultiBody* body = nullptr;
  int right_link = -1, left_link = -1;  ///< Bullet link indices of the wheels
};

class BulletEngine final : public Engine {
 public:
  explicit BulletEngine(const model::World& world)
      : robot_(world.robot),
        params_(world.params),
        bullet_(world.spec.bullet),
        dispatcher_(&collision_config_),
        world_(&dispatcher_, &broadphase_, &solver_, &collision_config_) {}

  ~BulletEngine() override {
    // the world holds raw pointers to everything below: detach it all before members go
    for (auto& c : limits_) world_.removeMultiBodyConstraint(c.get());
    for (auto& c : colliders_) world_.removeCollisionObject(c.get());
    for (auto& b : bodies_) world_.removeMultiBody(b.get());
    if (ground_) world_.removeCollisionObject(ground_.get());
  }

  core::Status Build(const model::World& world);

  std::string name() const override { return "bullet"; }
  int size() const override { return static_cast<int>(robots_.size()); }
  bool reports_slip() const override { return true; }
  void Sample(std::span<model::RobotSample> out) const override;
  core::Status Step(std::span<const Eigen::Vector2d> tau, double dt_s) override;

  double step_wall_time_s() const { return step_wall_time_s_; }

 private:
  core::Status BuildShapes();
  RobotHandles BuildRobot(const model::InitialState& s);
  core::Status CheckRobot(int i) const;

  // X_WB: the base link frame's pose in the world
  Eigen::Isometry3d BasePose(const btMultiBody& mb) const;

  model::RobotDescription robot_;
  model::DiffDriveParams params_;
  model::BulletSpec bullet_;
  model::GroundSpec ground_spec_;
  std::vector<PrincipalInertia> inertia_;                  // per URDF link
  std::vector<std::unique_ptr<btCollisionShape>> shapes_;  // children, then compounds
  std::vector<btCompoundShape*> link_shape_;               // per URDF link, null when none
  Eigen::Vector3d p_BR_ = Eigen::Vector3d::Zero();         // right wheel centre in B
  Eigen::Vector3d p_BL_ = Eigen::Vector3d::Zero();         // left wheel centre in B
  double rest_height_m_ = 0.0;

  btDefaultCollisionConfiguration collision_config_;
  btCollisionDispatcher dispatcher_;
  RoundPlaneCollision::CreateFunc round_plane_, plane_round_;
  btDbvtBroadphase broadphase_;
  btMultiBodyConstraintSolver solver_;
  btMultiBodyDynamicsWorld world_;
  std::unique_ptr<btCollisionShape> ground_shape_;
  std::unique_ptr<btCollisionObject> ground_;
  std::vector<std::unique_ptr<btMultiBody>> bodies_;
  std::vector<std::unique_ptr<btMultiBodyLinkCollider>> colliders_;
  std::vector<std::unique_ptr<btMultiBodyJointLimitConstraint>> limits_;
  std::vector<RobotHandles> robots_;
  double step_wall_time_s_ = 0.0;
};

core::Status BulletEngine::BuildShapes() {
  inertia_.reserve(robot_.links.size());
  link_shape_.assign(robot_.links.size(), nullptr);
  for (std::size_t li = 0; li < robot_.links.size(); ++li) {
    const model::Link& link = robot_.links[li];
    inertia_.push_back(Diagonalise(link));
    if (link.collisions.empty()) continue;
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
          shape = std::make_unique<btCylinderShapeZ>(
              btVector3(g.radius_m, g.radius_m, 0.5 * g.length_m));
          shape->setMargin(std::min(kShapeMargin_m, 0.25 * std::min(g.radius_m, 0.5 * g.length_m)));
          break;
        }
        case model::GeometryType::kSphere:
          shape = std::make_unique<btSphereShape>(g.radius_m);  // margin = radius, exact
          break;
        case model::GeometryType::kMesh:
          return core::BadInput(robot_.file, link.line, "link " + link.name,
                                "the Bullet engine has no mesh collision (" + g.mesh_file +
                                    "); use box, cylinder or sphere geometry");
      }
      compound->addChildShape(ToBt(X_PL * c.X_LG), shape.get());
      shapes_.push_back(std::move(shape));
    }
    link_shape_[li] = compound.get();
    shapes_.push_back(std::move(compound));
  }
  for (const model::Joint& j : robot_.joints) {
    if (j.type == model::JointType::kOther) {
      return core::BadInput(robot_.file, j.line, "joint " + j.name,
                            "the Bullet engine supports fixed, continuous, revolute and prismatic "
                            "joints only");
    }
  }
  return core::Ok{};
}

RobotHandles BulletEngine::BuildRobot(const model::InitialState& s) {
  const int n_links = static_cast<int>(robot_.links.size()) - 1;  // Bullet's links exclude the base
  const PrincipalInertia& base = inertia_[0];
  auto mb = std::make_unique<btMultiBody>(n_links, robot_.links[0].mass_kg, ToBt(base.moments_kgm2),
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
    const double mass = link.mass_kg;
    switch (j.type) {
      case model::JointType::kFixed:
        mb->setupFixed(k - 1, mass, ToBt(child.moments_kgm2), parent_index, rot_parent_to_this,
                       parent_com_to_pivot, pivot_to_com);
        break;
      case model::JointType::kPrismatic:
        mb->setupPrismatic(k - 1, mass, ToBt(child.moments_kgm2), parent_index, rot_parent_to_this,
                           axis, parent_com_to_pivot, pivot_to_com, true);
        break;
      case model::JointType::kContinuous:
      case model::JointType::kRevolute:
      case model::JointType::kOther:  // rejected in BuildShapes
        mb->setupRevolute(k - 1, mass, ToBt(child.moments_kgm2), parent_index, rot_parent_to_this,
                          axis, parent_com_to_pivot, pivot_to_com, true);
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

  // pose: base link resting on the ground (its origin, the axle midpoint, one wheel radius up)
  Eigen::Isometry3d X_WB = Eigen::Isometry3d::Identity();
  X_WB.translation() = Eigen::Vector3d(s.x_m, s.y_m, rest_height_m_);
  X_WB.linear() = Eigen::AngleAxisd(s.yaw_rad, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  const Eigen::Isometry3d X_WP = X_WB * base.X_LP;
  mb->setBaseWorldTransform(ToBt(X_WP));

  // velocity: the base moves at (v, omega) and the wheels roll without slip (eqs. 3, 4)
  const Eigen::Vector3d w_W(0.0, 0.0, s.omega_radps);
  const Eigen::Vector3d v_WBo = s.v_mps * X_WB.linear().col(0);
  const Eigen::Vector3d p_BoPo_W = X_WP.translation() - X_WB.translation();
  mb->setBaseVel(ToBt(Eigen::Vector3d(v_WBo + w_W.cross(p_BoPo_W))));
  mb->setBaseOmega(ToBt(w_W));
  RobotHandles h;
  h.body = mb.get();
  h.right_link = robot_.joints[robot_.right_wheel_joint].child_link - 1;
  h.left_link = robot_.joints[robot_.left_wheel_joint].child_link - 1;
  const Eigen::Vector2d q = params_.WheelSpeeds(s.v_mps, s.omega_radps);
  mb->setJointVel(h.right_link, robot_.right_sign * q[0]);
  mb->setJointVel(h.left_link, robot_.left_sign * q[1]);

  world_.addMultiBody(mb.get());

  // colliders, one per link with shapes, each with its own friction (PyBullet's <contact>)
  const model::GroundSpec& gs = ground_spec_;
  const double restitution = std::sqrt(gs.restitution);  // the ground carries the other factor
  for (int k = 0; k <= n_links; ++k) {
    if (!link_shape_[k]) continue;
    const model::Link& link = robot_.links[k];
    auto col = std::make_unique<btMultiBodyLinkCollider>(mb.get(), k - 1);
    col->setCollisionShape(link_shape_[k]);
    // Bullet multiplies the two bodies' friction; the ground's is 1, so the link's value rules
    col->setFriction(link.contact.lateral.value_or(gs.friction));
    col->setRollingFriction(link.contact.rolling.value_or(gs.rolling_friction));
    col->setSpinningFriction(link.contact.spinning.value_or(gs.spinning_friction));
    col->setRestitution(restitution);
    world_.addCollisionObject(col.get(), btBroadphaseProxy::DefaultFilter,
                              btBroadphaseProxy::AllFilter);
    if (k == 0) {
      mb->setBaseCollider(col.get());
    } else {
      mb->getLink(k - 1).m_collider = col.get();
    }
    colliders_.push_back(std::move(col));
  }
  // revolute limits of joints other than the wheels
  for (int k = 1; k <= n_links; ++k) {
    const model::Joint& j = robot_.joints[robot_.links[k].parent_joint];
    if (j.type == model::JointType::kRevolute && j.lower < j.upper &&
        robot_.links[k].parent_joint != robot_.left_wheel_joint &&
        robot_.links[k].parent_joint != robot_.right_wheel_joint) {
      auto limit =
          std::make_unique<btMultiBodyJointLimitConstraint>(mb.get(), k - 1, j.lower, j.upper);
      world_.addMultiBodyConstraint(limit.get());
      limits_.push_back(std::move(limit));
    }
  }

  // kinematics and collider transforms before the first step
  btAlignedObjectArray<btQuaternion> world_to_local;
  btAlignedObjectArray<btVector3> local_origin;
  mb->forwardKinematics(world_to_local, local_origin);
  mb->updateCollisionObjectWorldTransforms(world_to_local, local_origin);
  bodies_.push_back(std::move(mb));
  return h;
}

core::Status BulletEngine::Build(const model::World& world) {
  ground_spec_ = world.spec.ground;
  if (auto s = BuildShapes(); !s) return s;

  // rest height: the wheel centres sit one radius above the ground
  const model::Joint& jr = robot_.joints[robot_.right_wheel_joint];
  const model::Joint& jl = robot_.joints[robot_.left_wheel_joint];
  p_BR_ = (robot_.X_BL_zero[jr.parent_link] * jr.X_PJ).translation();
  p_BL_ = (robot_.X_BL_zero[jl.parent_link] * jl.X_PJ).translation();
  rest_height_m_ = params_.r_m - 0.5 * (p_BR_.z() + p_BL_.z());

  // closed-form wheel and caster contact with the ground (round_plane_collision.h)
  round_plane_.m_swapped = false;
  plane_round_.m_swapped = true;
  for (const int type : {CYLINDER_SHAPE_PROXYTYPE, SPHERE_SHAPE_PROXYTYPE}) {
    dispatcher_.registerCollisionCreateFunc(type, STATIC_PLANE_PROXYTYPE, &round_plane_);
    dispatcher_.registerCollisionCreateFunc(STATIC_PLANE_PROXYTYPE, type, &plane_round_);
  }

  // the world: gravity, solver, contact parameters
  world_.setGravity(btVector3(0.0, 0.0, -kGravity_mps2));
  btContactSolverInfo& info = world_.getSolverInfo();
  info.m_numIterations = bullet_.solver_iterations;
  info.m_erp = bullet_.contact_erp;
  info.m_erp2 = bullet_.contact_erp;
  info.m_frictionERP = bullet_.contact_erp;
  info.m_globalCfm = 0.0;
  // two friction directions at every contact: with one, Bullet aligns it with the sliding
  // velocity, which is zero at a rolling contact, so a wheel may get no traction along its track
  info.m_solverMode |= SOLVER_USE_2_FRICTION_DIRECTIONS;

  // the ground: friction 1 so that each link's own coefficient is the contact's
  ground_shape_ = std::make_unique<btStaticPlaneShape>(btVector3(0.0, 0.0, 1.0), 0.0);
  ground_ = std::make_unique<btCollisionObject>();
  ground_->setCollisionShape(ground_shape_.get());
  ground_->setFriction(1.0);
  ground_->setRollingFriction(0.0);
  ground_->setSpinningFriction(0.0);
  ground_->setRestitution(std::sqrt(world.spec.ground.restitution));
  world_.addCollisionObject(ground_.get(), btBroadphaseProxy::StaticFilter,
                            btBroadphaseProxy::AllFilter ^ btBroadphaseProxy::StaticFilter);

  robots_.reserve(world.spec.robots.size());
  bodies_.reserve(world.spec.robots.size());
  for (const model::InitialState& s : world.spec.robots) robots_.push_back(BuildRobot(s));
  return core::Ok{};
}

Eigen::Isometry3d BulletEngine::BasePose(const btMultiBody& mb) const {
  return ToEigen(mb.getBaseWorldTransform()) * inertia_[0].X_LP.inverse();
}

void BulletEngine::Sample(std::span<model::RobotSample> out) const {
  TOCSIM_CHECK(out.size() == robots_.size());
  const double r = params_.r_m;
  for (std::size_t i = 0; i < robots_.size(); ++i) {
    const btMultiBody& mb = *robots_[i].body;
    const Eigen::Isometry3d X_WB = BasePose(mb);
    const Eigen::Vector3d p_WPo = ToEigen(mb.getBasePos());
    const Eigen::Vector3d w_W = ToEigen(mb.getBaseOmega());
    // velocity of the base origin from the centre-of-mass velocity (rigid-body transfer)
    const Eigen::Vector3d v_WBo =
        ToEigen(mb.getBaseVel()) + w_W.cross(Eigen::Vector3d(X_WB.translation() - p_WPo));
    // forward: the base x axis projected onto the ground
    Eigen::Vector3d fwd = X_WB.linear().col(0);
    fwd.z() = 0.0;
    fwd.normalize();

    model::RobotSample& s = out[i];
    s.x_m = X_WB.translation().x();
    s.y_m = X_WB.translation().y();
    s.yaw_rad = std::atan2(X_WB.linear()(1, 0), X_WB.linear()(0, 0));
    s.v_mps = v_WBo.dot(fwd);
    s.omega_radps = w_W.z();
    s.q[0] = robot_.right_sign * mb.getJointVel(robots_[i].right_link);
    s.q[1] = robot_.left_sign * mb.getJointVel(robots_[i].left_link);
    // slip: rim speed minus the ground speed of the wheel's contact point along forward
    const Eigen::Vector3d v_WR = v_WBo + w_W.cross(Eigen::Vector3d(X_WB.linear() * p_BR_));
    const Eigen::Vector3d v_WL = v_WBo + w_W.cross(Eigen::Vector3d(X_WB.linear() * p_BL_));
    s.slip_mps[0] = r * s.q[0] - v_WR.dot(fwd);
    s.slip_mps[1] = r * s.q[1] - v_WL.dot(fwd);
  }
}

core::Status BulletEngine::Step(std::span<const Eigen::Vector2d> tau, double dt_s) {
  TOCSIM_CHECK(tau.size() == robots_.size());
  const int substeps = bullet_.substeps;
  const double h = dt_s / substeps;
  for (int sub = 0; sub < substeps; ++sub) {
    // Bullet clears applied forces after every step: apply the held torques each substep
    for (std::size_t i = 0; i < robots_.size(); ++i) {
      btMultiBody& mb = *robots_[i].body;
      mb.addJointTorque(robots_[i].right_link, robot_.right_sign * tau[i][0]);
      mb.addJointTorque(robots_[i].left_link, robot_.left_sign * tau[i][1]);
    }
    const auto start = std::chrono::steady_clock::now();
    // maxSubSteps = 0: exactly one internal step of h, no interpolation
    world_.stepSimulation(h, 0, h);
    step_wall_time_s_ +=
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  }
  for (int i = 0; i < size(); ++i) {
    if (auto s = CheckRobot(i); !s) return s;
  }
  return core::Ok{};
}

core::Status BulletEngine::CheckRobot(int i) const {
  const btMultiBody& mb = *robots_[i].body;
  // the name is built on the failure path only: this runs for every robot on every tick
  const auto who = [&] { return "robot " + std::to_string(i) + " (link " + robot_.links[0].name + ")"; };
  bool finite =
      std::isfinite(mb.getBasePos().length2()) && std::isfinite(mb.getBaseVel().length2()) &&
      std::isfinite(mb.getBaseOmega().length2()) && std::isfinite(mb.getWorldToBaseRot().length2());
  for (int k = 0; k < mb.getNumLinks() && finite; ++k) {
    if (mb.getLink(k).m_jointType == btMultibodyLink::eFixed) continue;
    finite = std::isfinite(mb.getJointVel(k)) && std::isfinite(mb.getJointPos(k));
  }
  if (!finite) {
    return core::Internal(who() +
                          ": the rigid-body state became NaN or infinite (use a smaller dt "
                          "or more bullet.substeps, or a lower tau_max)");
  }
  const Eigen::Isometry3d X_WB = BasePose(mb);
  const double tilt_deg =
      std::acos(std::clamp(X_WB.linear()(2, 2), -1.0, 1.0)) * 180.0 / 3.14159265358979323846;
  if (tilt_deg > kMaxTilt_deg) {
    return core::Internal(who() + ": tipped over (tilt " + std::to_string(tilt_deg) + " deg > " +
                          std::to_string(kMaxTilt_deg) +
                          " deg); lower tau_max, or give the wheels more friction");
  }
  const double z = X_WB.translation().z();
  if (std::abs(z - rest_height_m_) > kMaxHeightError_r * params_.r_m) {
    return core::Internal(who() + ": left the ground (base height " + std::to_string(z) +
                          " m, at rest " + std::to_string(rest_height_m_) +
                          " m); use a smaller dt or more bullet.substeps, a lower tau_max, or "
                          "more friction");
  }
  return core::Ok{};
}

}  // namespace

core::Result<std::unique_ptr<Engine>> MakeBulletEngine(const model::World& world) {
  auto engine = std::make_unique<BulletEngine>(world);
  if (auto s = engine->Build(world); !s) return s.error();
  return std::unique_ptr<Engine>(std::move(engine));
}

std::optional<double> BulletStepWallTime(const Engine& engine) {
  if (const auto* b = dynamic_cast<const BulletEngine*>(&engine)) return b->step_wall_time_s();
  return std::nullopt;
}

}  // namespace tocsim::engine
