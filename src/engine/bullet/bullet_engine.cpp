// The rigid-body engine: URDF robots as Bullet btMultiBody trees on a static plane, driven by the
// loop's wheel torques held over each tick (ALGORITHM.md section 3).
//
// Frames, Drake's way: W world (z up, ground at z = 0), B a robot's base link frame (URDF: origin
// at the axle midpoint, x forward), L any link frame, I a link's URDF inertial frame, P the
// principal-axis frame at a link's centre of mass (what Bullet calls the link frame), G a shape.
#include "engine/bullet/bullet_engine.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include <BulletDynamics/Featherstone/btMultiBody.h>
#include <BulletDynamics/Featherstone/btMultiBodyConstraintSolver.h>
#include <BulletDynamics/Featherstone/btMultiBodyDynamicsWorld.h>
#include <BulletDynamics/Featherstone/btMultiBodyJointLimitConstraint.h>
#include <BulletDynamics/Featherstone/btMultiBodyLinkCollider.h>
#include <Eigen/Geometry>
#include <btBulletDynamicsCommon.h>

#include "core/check.h"
#include "core/worker_pool.h"
#include "engine/bullet/bullet_math.h"
#include "engine/bullet/energy_audit.h"
#include "engine/bullet/island.h"
#include "engine/bullet/reach_groups.h"
#include "engine/bullet/robot_builder.h"
#include "engine/bullet/robot_contacts.h"
#include "engine/bullet/round_plane_collision.h"
#include "engine/bullet/support.h"
#include "engine/bullet/tip_torques.h"
#include "model/world_override.h"

#ifndef BT_USE_DOUBLE_PRECISION
#error "the Bullet engine must be built with BT_USE_DOUBLE_PRECISION and the -float64 libraries"
#endif

namespace tocsim::engine {
namespace {

/// A robot whose base link tilts more than this from vertical has tipped over.
constexpr double kMaxTilt_deg = 30.0;
/// A base origin farther than this fraction of the wheel radius from its rest height (one wheel
/// radius above the ground) has left the ground or sunk into it.
constexpr double kMaxHeightError_r = 0.5;
/// Pitch or roll past this earns a warning (not a stop): the paper's flat model no longer holds.
constexpr double kTiltWarning_deg = 5.0;
/// Slip that changes sign within a tick and exceeds this at either end (m/s) re-runs the tick:
/// friction then acts one way over a tick whose contact moved the other way part of the time.
constexpr double kSlipReversal_mps = 1.0e-3;
/// Settling before the first tick (support at rest): steps of kSettleStep_s with zero torque.
constexpr int kSettleSteps = 60;
constexpr double kSettleStep_s = 0.001;
constexpr double kRadToDeg = 180.0 / 3.14159265358979323846;
/// Two robots whose links interpenetrate by more than this at the start (m) are a world error: the
/// solver would push them apart with an impulse outside any model (1 mm: far above a resting
/// contact's depth, far below any real overlap).
constexpr double kStartOverlap_m = 1.0e-3;
/// Constraint-force mixing (1/kg: m/s per N s) on every contact of an island whose robots touch
/// each other. A robot on more than three supports is statically indeterminate, and Gauss-Seidel
/// in a fixed order then picks the split of its weight by the order of the robots' rows: robot 0
/// of two mirror-image two-caster robots pushing head-on kept more weight on its wheels and routed
/// the other at 0.49 m/s. A small compliance makes the contact problem strictly convex, so its
/// solution is unique and the order cannot pick it; under a pioneer's weight it adds ~15 um of
/// penetration per contact. Islands of robots that do not touch keep rigid contacts (0).
constexpr double kTouchingCfm = 1.0e-4;
/// Two robots share an island once their bounding spheres, grown by how far they can move in a
/// tick, come closer than this (m): well beyond Bullet's contact breaking distance (a few mm for
/// these shapes), so no contact between robots in different islands can be missed.
constexpr double kMergeGap_m = 0.05;
/// Robots of one island go back to islands of their own once they are this far apart (m): a wider
/// gap than kMergeGap_m, so that two robots side by side do not merge and split on every tick.
constexpr double kSplitGap_m = 0.15;

// Bullet's contact-added hook (process-wide, stateless): two robots' links touch with the
// friction their colliders point at (bullet.robot_friction), no rolling or spinning friction.
// Robot colliders carry user index >= 0 (their robot); the ground carries -1.
bool RobotContactAdded(btManifoldPoint& cp, const btCollisionObjectWrapper* w0, int, int,
                       const btCollisionObjectWrapper* w1, int, int) {
  const btCollisionObject* a = w0->getCollisionObject();
  const btCollisionObject* b = w1->getCollisionObject();
  if (a->getUserIndex() >= 0 && b->getUserIndex() >= 0 && a->getUserPointer() != nullptr) {
    cp.m_combinedFriction = *static_cast<const double*>(a->getUserPointer());
    cp.m_combinedRollingFriction = 0.0;
    cp.m_combinedSpinningFriction = 0.0;
  }
  return true;
}

/// One island's tick: the audit's decision. Written only by the thread running the island, read
/// once all islands are done.
struct IslandTick {
  bool refined = false;   ///< re-run with refine_substeps
  double refine_s = 0.0;  ///< time the re-run took
};

class BulletEngine final : public Engine {
 public:
  BulletEngine(const model::World& world, const EngineOptions& options)
      : robot_(world.robot),
        params_(model::PerRobotOf(world, [&](int i) { return world.ParamsOf(i); })),
        bullet_(world.spec.bullet),
        threads_(core::ResolveThreads(options.threads)) {}

  ~BulletEngine() override {
    // the islands' worlds hold raw pointers to the robots' objects: detach them first
    islands_.clear();
  }

  core::Status Build(const model::World& world);

  std::string name() const override { return "bullet"; }
  int size() const override { return static_cast<int>(robots_.size()); }
  bool reports_slip() const override { return true; }
  bool simulates_wheel_inertia() const override { return true; }
  const model::RigidReport* rigid_report() const override { return &report_; }
  core::WorkerPool* workers() const override { return pool_.get(); }
  void Sample(std::span<model::RobotSample> out) const override;
  core::Status Step(std::span<const Eigen::Vector2d> tau, double dt_s) override;

  BulletStats stats() const;

 private:
  core::Status CheckRobot(int i, const Eigen::Vector2d& tau);
  // robots whose links interpenetrate at the start (only robots of one island can): the world's
  // mistake, named at its robots key
  core::Status CheckStartOverlaps(const model::World& world);
  // one tick of island k: its steps, contact scans, energy audit and, when the audit asks, its
  // re-run in finer steps; touches only island k's robots, island_ticks_[k] and island_pairs_[k]
  void TickIsland(int k, std::span<const Eigen::Vector2d> tau, double dt_s);
  // `steps` steps of h on island k, its contacts scanned after each
  void StepIsland(int k, std::span<const Eigen::Vector2d> tau, double h, int steps);
  // sizes the per-robot and per-island state of a tick
  void PrepareTick();
  // every island's tick, each on the thread it is assigned to
  void TickIslands(std::span<const Eigen::Vector2d> tau, double dt_s);
  // islands to threads, largest first onto the least loaded (by robots): thread_islands_
  void AssignIslands();
  // the islands' audits summed in robot order into report_.energy
  void FinishAudit();
  // the islands, from robots that may touch within the next tick of dt
  std::vector<ReachSphere> ReachSpheres(double dt_s, double gap_m) const;
  std::vector<int> TouchGroups(double dt_s) const;
  void Regroup(double dt_s);
  // the solver's error reduction of island k divided by `divisor` (refined re-runs)
  void ScaleErp(int k, double divisor);
  // kTouchingCfm on the islands whose robots touched in the last tick, 0 on the others
  void SetContactCompliance();
  // the solver's early exit on every island (0: run every sweep)
  void SetSolverTolerance(double tolerance_mps);

  // X_WB: the base link frame's pose in the world
  Eigen::Isometry3d BasePose(const btMultiBody& mb) const;
  // base origin velocity and the base's angular velocity in W
  void BaseVelocity(const btMultiBody& mb, Eigen::Vector3d* v_WBo, Eigen::Vector3d* w_W) const;
  // [R, L] slip: minus the contact point's ground velocity along the robot's forward direction.
  // The contact geometry is the last step's start (the solver's view), velocities are now
  Eigen::Vector2d WheelSlip(int i) const;
  // whether a wheel's slip changed sign over the tick, beyond kSlipReversal_mps
  bool SlipReversed(std::span<const int> robots, const TickStart& start) const;
  // island k's robots touching nothing, and its pairs cleared
  void ClearIslandContacts(int k);
  void RecordTilt(int i);
  // settles a copy of the start at rest and measures the support (support.h); restores the start
  void SettleSupport(const model::World& world);

  model::RobotDescription robot_;
  // per robot in a heterogeneous team (README, "Heterogeneous teams"), else one for the team
  model::PerRobot<model::DiffDriveParams> params_;
  model::BulletSpec bullet_;
  Eigen::Vector3d p_BR_ = Eigen::Vector3d::Zero();  // right wheel centre in B
  Eigen::Vector3d p_BL_ = Eigen::Vector3d::Zero();  // left wheel centre in B
  model::PerRobot<double> rest_height_m_;
  double reach_m_ = 0.0;  // bounding radius about the base's centre of mass (RobotReach)

  RoundPlaneCollision::CreateFunc round_plane_, plane_round_;
  std::unique_ptr<btCollisionShape> ground_shape_;
  IslandSetup island_setup_;
  std::unique_ptr<RobotBuilder> builder_;  // owns the robots' multibodies, colliders and limits
  std::vector<RobotHandles> robots_;
  // declared after the robots' objects: the islands detach them when they go
  std::vector<std::unique_ptr<Island>> islands_;
  std::int64_t retired_steps_ = 0, retired_sweeps_ = 0;  // of islands merged away
  int threads_ = 1;
  std::unique_ptr<core::WorkerPool> pool_;
  // per thread, the islands it runs; kept for as long as the grouping holds (Regroup empties it
  // when the islands change), so each thread keeps stepping the same Bullet worlds
  std::vector<std::vector<int>> thread_islands_;

  // reporting
  Eigen::Vector3d a_BR_ = Eigen::Vector3d::UnitY(), a_BL_ = Eigen::Vector3d::UnitY();  // axes
  model::PerRobot<TipTorques> tips_;  // each robot's onsets (one for identical robots)
  model::RigidReport report_;
  double t_s_ = 0.0;
  std::vector<unsigned char> tilt_warned_;
  ContactRecord contact_record_;  // robot-robot contacts over the run
  ContactState contacts_;
  std::vector<IslandTick> island_ticks_;                    // per island, this tick
  std::vector<PairContacts> island_pairs_;                  // per island, this tick's robot pairs
  Eigen::Isometry3d X_PB_ = Eigen::Isometry3d::Identity();  // B in Bullet's base frame
  TickAudit audit_;
  std::vector<btTransform> last_step_pose_;  // base COM poses before the last step, for slip
};

core::Status BulletEngine::Build(const model::World& world) {
  builder_ = std::make_unique<RobotBuilder>(robot_, bullet_, world.spec.ground);

  // rest height: the wheel centres sit one radius above the ground
  const model::Joint& jr = robot_.joints[robot_.right_wheel_joint];
  const model::Joint& jl = robot_.joints[robot_.left_wheel_joint];
  p_BR_ = (robot_.X_BL_zero[jr.parent_link] * jr.X_PJ).translation();
  p_BL_ = (robot_.X_BL_zero[jl.parent_link] * jl.X_PJ).translation();
  // each robot's resting pitch and base height: level on the URDF's wheels, tipped onto (or off)
  // its casters on wider (narrower) ones
  const model::PerRobot<double> pitch = model::PerRobotOf(world, [&](int i) {
    return model::RestPitch(robot_, world.params.r_m, world.SpeedScaleOf(i));
  });
  rest_height_m_ = model::PerRobotOf(world, [&](int i) {
    const double p = pitch[static_cast<std::size_t>(i)];
    return p == 0.0 ? builder_->RestHeight(world.ParamsOf(i).r_m)
                    : model::RestingBase(robot_, world.ParamsOf(i).r_m, p).translation().z();
  });
  a_BR_ = robot_.X_BL_zero[jr.parent_link].linear() * jr.X_PJ.linear() * jr.axis_J.normalized();
  a_BL_ = robot_.X_BL_zero[jl.parent_link].linear() * jl.X_PJ.linear() * jl.axis_J.normalized();
  X_PB_ = builder_->X_BP().inverse();
  gContactAddedCallback = &RobotContactAdded;
  // the widest wheels of the team bound every robot's reach
  double widest = 1.0;
  for (const model::RobotVariation& v : world.spec.variations) {
    widest = std::max(widest, v.wheel_radius_scale);
  }
  reach_m_ =
      RobotReach(widest == 1.0 ? robot_ : model::ScaleRobot(robot_, 1.0, widest), builder_->X_BP());

  // what every island's world is made of (island.h): gravity, solver and contact parameters,
  // the ground, and the closed-form wheel and caster contact (round_plane_collision.h)
  round_plane_.m_swapped = false;
  plane_round_.m_swapped = true;
  ground_shape_ = std::make_unique<btStaticPlaneShape>(btVector3(0.0, 0.0, 1.0), 0.0);
  island_setup_.bullet = bullet_;
  island_setup_.gravity_mps2 = kGravity_mps2;
  island_setup_.ground_shape = ground_shape_.get();
  island_setup_.ground_restitution = std::sqrt(world.spec.ground.restitution);
  island_setup_.round_plane = &round_plane_;
  island_setup_.plane_round = &plane_round_;

  // the robots, then the islands of those that may touch in the first tick
  robots_.reserve(world.spec.robots.size());
  builder_->Reserve(world.spec.robots.size());
  for (int i = 0; i < static_cast<int>(world.spec.robots.size()); ++i) {
    const std::size_t u = static_cast<std::size_t>(i);
    robots_.push_back(builder_->Build(
        world.spec.robots[u],
        world.spec.variations.empty() ? model::RobotVariation{} : world.spec.variations[u],
        world.ParamsOf(i), pitch[u]));
  }
  Regroup(world.spec.dt_s);
  // kinematics and collider transforms before the first step, once the colliders are in their
  // islands' worlds (the order in which Bullet then pairs them is the order its solver uses)
  btAlignedObjectArray<btQuaternion> world_to_local;
  btAlignedObjectArray<btVector3> local_origin;
  for (const RobotHandles& r : robots_) {
    r.body->forwardKinematics(world_to_local, local_origin);
    r.body->updateCollisionObjectWorldTransforms(world_to_local, local_origin);
  }
  if (auto s = CheckStartOverlaps(world); !s) return s;
  if (threads_ > 1) pool_ = std::make_unique<core::WorkerPool>(threads_);
  tilt_warned_.assign(robots_.size(), 0);
  SettleSupport(world);
  return core::Ok{};
}

Eigen::Isometry3d BulletEngine::BasePose(const btMultiBody& mb) const {
  return ToEigen(mb.getBaseWorldTransform()) * X_PB_;
}

void BulletEngine::BaseVelocity(const btMultiBody& mb, Eigen::Vector3d* v_WBo,
                                Eigen::Vector3d* w_W) const {
  const Eigen::Isometry3d X_WB = BasePose(mb);
  *w_W = ToEigen(mb.getBaseOmega());
  // the base origin's velocity from the centre-of-mass velocity (rigid-body transfer)
  *v_WBo = ToEigen(mb.getBaseVel()) +
           w_W->cross(Eigen::Vector3d(X_WB.translation() - ToEigen(mb.getBasePos())));
}

Eigen::Vector2d BulletEngine::WheelSlip(int i) const {
  const btMultiBody& mb = *robots_[i].body;
  // the solver holds the contact still in the pose the step started from: measured in the end
  // pose, a turning chassis would show an O(dt) slip that is not there
  const btTransform X_WP =
      last_step_pose_.empty() ? mb.getBaseWorldTransform() : last_step_pose_[i];
  const Eigen::Isometry3d X_WB = ToEigen(X_WP) * X_PB_;
  const Eigen::Vector3d w_W = ToEigen(mb.getBaseOmega());
  const Eigen::Vector3d v_WBo =
      ToEigen(mb.getBaseVel()) +
      w_W.cross(Eigen::Vector3d(X_WB.translation() - ToEigen(X_WP.getOrigin())));
  Eigen::Vector3d fwd = X_WB.linear().col(0);
  fwd.z() = 0.0;
  fwd.normalize();
  const Eigen::Vector3d up = Eigen::Vector3d::UnitZ();
  const auto slip = [&](const Eigen::Vector3d& p_BW, const Eigen::Vector3d& a_B, int link) {
    // the wheel's own angular velocity: the chassis's plus the joint rate about the axle, so a
    // pitching chassis does not show as slip
    const Eigen::Vector3d a_W = X_WB.linear() * a_B;
    const Eigen::Vector3d w_wheel = w_W + mb.getJointVel(link) * a_W;
    const Eigen::Vector3d p_W = X_WB.linear() * p_BW;
    const Eigen::Vector3d v_centre = v_WBo + w_W.cross(p_W);
    // the rim's lowest point: straight down from the centre within the wheel's plane
    Eigen::Vector3d down = -(up - up.dot(a_W) * a_W);
    down.normalize();
    const Eigen::Vector3d v_contact = v_centre + w_wheel.cross(params_[i].r_m * down);
    return -v_contact.dot(fwd);
  };
  return {slip(p_BR_, a_BR_, robots_[i].right_link), slip(p_BL_, a_BL_, robots_[i].left_link)};
}

void BulletEngine::Sample(std::span<model::RobotSample> out) const {
  TOCSIM_CHECK(out.size() == robots_.size());
  for (std::size_t i = 0; i < robots_.size(); ++i) {
    const btMultiBody& mb = *robots_[i].body;
    const Eigen::Isometry3d X_WB = BasePose(mb);
    Eigen::Vector3d v_WBo, w_W;
    BaseVelocity(mb, &v_WBo, &w_W);
    // forward: the base x axis projected onto the ground
    Eigen::Vector3d fwd = X_WB.linear().col(0);
    fwd.z() = 0.0;
    fwd.normalize();

    model::RobotSample& s = out[i];
    const Eigen::Matrix3d& R = X_WB.linear();
    s.x_m = X_WB.translation().x();
    s.y_m = X_WB.translation().y();
    s.z_m = X_WB.translation().z();
    // URDF rpy, R = Rz(yaw) Ry(pitch) Rx(roll)
    s.yaw_rad = std::atan2(R(1, 0), R(0, 0));
    s.pitch_rad = std::asin(std::clamp(-R(2, 0), -1.0, 1.0));
    s.roll_rad = std::atan2(R(2, 1), R(2, 2));
    s.v_mps = v_WBo.dot(fwd);
    s.omega_radps = w_W.z();
    s.pitch_rate_radps = w_W.dot(R.col(1));  // about the chassis's own lateral axis
    s.q[0] = robot_.right_sign * mb.getJointVel(robots_[i].right_link);
    s.q[1] = robot_.left_sign * mb.getJointVel(robots_[i].left_link);
    s.slip_mps = WheelSlip(static_cast<int>(i));
  }
}

bool BulletEngine::SlipReversed(std::span<const int> robots, const TickStart& start) const {
  for (const int i : robots) {
    const Eigen::Vector2d now = WheelSlip(i);
    for (int w = 0; w < 2; ++w) {
      const double a = start.slip[i][w], b = now[w];
      if (a * b < 0.0 && std::max(std::abs(a), std::abs(b)) > kSlipReversal_mps) return true;
    }
  }
  return false;
}

void BulletEngine::StepIsland(int k, std::span<const Eigen::Vector2d> tau, double h, int steps) {
  Island& island = *islands_[k];
  for (int sub = 0; sub < steps; ++sub) {
    if (sub == steps - 1) {
      for (const int i : island.robots()) {
        last_step_pose_[i] = robots_[i].body->getBaseWorldTransform();
      }
    }
    // Bullet clears applied forces after every step: apply the held torques each substep
    for (const int i : island.robots()) {
      btMultiBody& mb = *robots_[i].body;
      mb.addJointTorque(robots_[i].right_link, robot_.right_sign * tau[i][0]);
      mb.addJointTorque(robots_[i].left_link, robot_.left_sign * tau[i][1]);
    }
    island.Step(h);
    ScanContacts(*island.world().getDispatcher(), island.robots(), robots_, X_PB_,
                 robot_.links.size(), h, static_cast<double>(sub + 1) / steps, &contacts_,
                 &island_pairs_[k]);
  }
}

void BulletEngine::TickIsland(int k, std::span<const Eigen::Vector2d> tau, double dt_s) {
  const std::vector<int>& robots = islands_[k]->robots();
  island_ticks_[k].refined = false;
  island_ticks_[k].refine_s = 0.0;
  const int substeps = bullet_.substeps;
  audit_.Save(robots, robots_, [this](int i) { return WheelSlip(i); });
  ClearIslandContacts(k);
  StepIsland(k, tau, dt_s / substeps, substeps);
  const double created =
      audit_.Created(robots, robots_, tau, robot_.right_sign, robot_.left_sign, dt_s / substeps);
  // the audit: an island where slip reversed, or that gained energy, is re-run in finer steps;
  // the other islands keep their tick
  const int refine = bullet_.refine_substeps;
  if (refine <= 1 || !std::isfinite(created)) return;
  if (created <= audit_.RefineThreshold(robots) && !SlipReversed(robots, audit_.start())) return;
  const auto start = std::chrono::steady_clock::now();
  audit_.Restore(robots, robots_);
  ClearIslandContacts(k);
  // the contacts' position correction erp * depth / h must not grow as h shrinks: that would
  // push penetrating bodies apart `refine` times faster and create the energy we re-run for
  ScaleErp(k, refine);
  const int steps = substeps * refine;
  StepIsland(k, tau, dt_s / steps, steps);
  ScaleErp(k, 1.0);
  audit_.Created(robots, robots_, tau, robot_.right_sign, robot_.left_sign, dt_s / steps);
  island_ticks_[k].refined = true;
  island_ticks_[k].refine_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

void BulletEngine::AssignIslands() {
  const int n_islands = static_cast<int>(islands_.size());
  std::vector<int> order(n_islands);
  for (int k = 0; k < n_islands; ++k) order[k] = k;
  std::stable_sort(order.begin(), order.end(), [&](int a, int b) {
    return islands_[a]->robots().size() > islands_[b]->robots().size();
  });
  thread_islands_.assign(pool_->threads(), {});
  std::vector<std::size_t> load(pool_->threads(), 0);
  for (const int k : order) {
    const auto least = std::min_element(load.begin(), load.end()) - load.begin();
    thread_islands_[least].push_back(k);
    load[least] += islands_[k]->robots().size();
  }
}

void BulletEngine::TickIslands(std::span<const Eigen::Vector2d> tau, double dt_s) {
  // islands share no mutable state, so which thread runs an island cannot change the result;
  // keeping the assignment keeps each island's Bullet world in one core's cache, and the tick
  // needs one hand-off and one wait
  const int n_islands = static_cast<int>(islands_.size());
  if (!pool_ || n_islands <= 1) {
    for (int k = 0; k < n_islands; ++k) TickIsland(k, tau, dt_s);
    return;
  }
  if (thread_islands_.empty()) AssignIslands();
  pool_->RunOnEachThread([&](int t) {
    for (const int k : thread_islands_[t]) TickIsland(k, tau, dt_s);
  });
}

void BulletEngine::PrepareTick() {
  const std::size_t n = robots_.size();
  audit_.Resize(n);
  // before any step (a new run, the support settled): slip is measured in the current pose
  if (last_step_pose_.size() != n) {
    last_step_pose_.resize(n);
    for (std::size_t i = 0; i < n; ++i)
      last_step_pose_[i] = robots_[i].body->getBaseWorldTransform();
  }
  // each island clears its own robots' contacts and its IslandTick when its tick starts
  if (contacts_.touches.size() != n) contacts_.Reset(n, robot_.links.size());
  island_ticks_.resize(islands_.size());
  island_pairs_.resize(islands_.size());
}

void BulletEngine::FinishAudit() {
  model::EnergyAudit& audit = report_.energy;
  bool refined = false;
  for (const IslandTick& it : island_ticks_) {
    refined = refined || it.refined;
    audit.refine_wall_time_s += it.refine_s;  // summed over islands: thread time, not wall
  }
  if (refined) ++audit.refined_ticks;
  audit_.Finish(t_s_, &audit);
}

core::Status BulletEngine::Step(std::span<const Eigen::Vector2d> tau, double dt_s) {
  TOCSIM_CHECK(tau.size() == robots_.size());
  PrepareTick();
  SetContactCompliance();
  TickIslands(tau, dt_s);
  FinishAudit();
  t_s_ += dt_s;
  contact_record_.Record(island_pairs_, t_s_, dt_s, &report_);
  for (int i = 0; i < size(); ++i) {
    if (auto s = CheckRobot(i, tau[i]); !s) return s;
    RecordTilt(i);
  }
  Regroup(dt_s);
  return core::Ok{};
}

void BulletEngine::SetSolverTolerance(double tolerance_mps) {
  // Bullet's residual is the largest squared velocity change of a row in the last sweep
  for (auto& island : islands_) {
    island->world().getSolverInfo().m_leastSquaresResidualThreshold = tolerance_mps * tolerance_mps;
  }
}

void BulletEngine::SetContactCompliance() {
  std::vector<unsigned char> touching(islands_.size(), 0);
  for (const auto& [a, b] : contact_record_.touching()) touching[robots_[a].island] = 1;
  for (std::size_t k = 0; k < islands_.size(); ++k) {
    islands_[k]->world().getSolverInfo().m_globalCfm = touching[k] ? kTouchingCfm : 0.0;
  }
}

void BulletEngine::ScaleErp(int k, double divisor) {
  btContactSolverInfo& info = islands_[k]->world().getSolverInfo();
  info.m_erp = bullet_.contact_erp / divisor;
  info.m_erp2 = bullet_.contact_erp / divisor;
  info.m_frictionERP = bullet_.contact_erp / divisor;
}

void BulletEngine::ClearIslandContacts(int k) {
  for (const int i : islands_[k]->robots()) contacts_.touches[i] = 0;
  island_pairs_[k].Clear();
}

void BulletEngine::RecordTilt(int i) {
  if (tilt_warned_[i]) return;
  const Eigen::Matrix3d R = BasePose(*robots_[i].body).linear();
  const double pitch = std::asin(std::clamp(-R(2, 0), -1.0, 1.0));
  const double roll = std::atan2(R(2, 1), R(2, 2));
  if (std::max(std::abs(pitch), std::abs(roll)) * kRadToDeg <= kTiltWarning_deg) return;
  tilt_warned_[i] = 1;
  report_.warnings.push_back({"tilt", TiltWarning(i, t_s_, roll, pitch, tips_[i])});
}

void BulletEngine::SettleSupport(const model::World& world) {
  // settle from the start pose at rest, zero torque; then put the start back exactly
  PrepareTick();
  std::vector<int> all(robots_.size());
  for (std::size_t i = 0; i < all.size(); ++i) all[i] = static_cast<int>(i);
  TickAudit start;  // the start, put back once settled
  start.Resize(robots_.size());
  start.Save(all, robots_, [this](int i) { return WheelSlip(i); });
  for (const RobotHandles& r : robots_) {
    btMultiBody& mb = *r.body;
    mb.setBaseVel(btVector3(0, 0, 0));
    mb.setBaseOmega(btVector3(0, 0, 0));
    for (int k = 0; k < mb.getNumLinks(); ++k) {
      if (mb.getLink(k).m_jointType != btMultibodyLink::eFixed) mb.setJointVel(k, 0.0);
    }
  }
  const std::vector<Eigen::Vector2d> zero(robots_.size(), Eigen::Vector2d::Zero());
  // the support is a measurement: the solver runs its full count of sweeps (a robot on more than
  // three contacts is statically indeterminate, and an early exit leaves its loads unconverged)
  // Identical robots: robot 0's island alone is settled (a cost that does not grow with the
  // team), and its support is every robot's. A heterogeneous team settles every island.
  const bool alike = world.spec.variations.empty();
  SetSolverTolerance(0.0);
  if (alike && !robots_.empty()) StepIsland(robots_[0].island, zero, kSettleStep_s, kSettleSteps);
  for (int k = 0; !alike && k < static_cast<int>(islands_.size()); ++k) {
    StepIsland(k, zero, kSettleStep_s, kSettleSteps);
  }
  SetSolverTolerance(bullet_.solver_tolerance_mps);
  const ContactState c = contacts_;
  contacts_.Reset(robots_.size(), robot_.links.size());
  island_ticks_.clear();
  island_pairs_.clear();
  start.Restore(all, robots_);
  last_step_pose_.clear();
  // no contact remembers the settle: every robot starts its first tick alike
  for (const auto& island : islands_) {
    if (alike && island.get() != islands_[robots_[0].island].get()) continue;
    btDispatcher& d = *island->world().getDispatcher();
    for (int m = 0; m < d.getNumManifolds(); ++m) d.getManifoldByIndexInternal(m)->clearManifold();
  }

  MeasuredSupport m = MeasureSupport(world, robots_, params_, rest_height_m_, c);
  report_.support = std::move(m.support);
  report_.traction_bound_s = m.traction_bound_s;
  if (robots_.empty()) return;
  tips_ = std::move(m.tips);
  if (m.slip_at_rest) report_.warnings.push_back(std::move(*m.slip_at_rest));
}

std::vector<ReachSphere> BulletEngine::ReachSpheres(double dt_s, double gap_m) const {
  std::vector<ReachSphere> out(robots_.size());
  for (std::size_t i = 0; i < robots_.size(); ++i) {
    const btMultiBody& mb = *robots_[i].body;
    // no point of the robot moves faster than |v_com| + |omega| reach
    const double speed = mb.getBaseVel().length() + mb.getBaseOmega().length() * reach_m_;
    out[i].p_WC = ToEigen(mb.getBasePos());
    out[i].radius_m = reach_m_ + speed * dt_s + 0.5 * gap_m;
  }
  return out;
}

std::vector<int> BulletEngine::TouchGroups(double dt_s) const {
  std::vector<int> group = GroupOverlapping(ReachSpheres(dt_s, kMergeGap_m));
  const bool all_single = std::all_of(islands_.begin(), islands_.end(),
                                      [](const auto& isl) { return isl->robots().size() <= 1; });
  if (all_single) return group;
  const std::vector<int> near = GroupOverlapping(ReachSpheres(dt_s, kSplitGap_m));
  // one more union: robots of one island with the same `near` label stay together
  std::vector<int> parent = group;
  const auto find = [&](int i) {
    while (parent[i] != i) i = parent[i] = parent[parent[i]];
    return i;
  };
  for (const auto& isl : islands_) {
    const std::vector<int>& members = isl->robots();
    for (std::size_t a = 1; a < members.size(); ++a) {
      for (std::size_t b = 0; b < a; ++b) {
        if (near[members[a]] != near[members[b]]) continue;
        const int ra = find(members[a]), rb = find(members[b]);
        if (ra != rb) parent[std::max(ra, rb)] = std::min(ra, rb);
        break;
      }
    }
  }
  for (std::size_t i = 0; i < parent.size(); ++i) group[i] = find(static_cast<int>(i));
  return group;
}

void BulletEngine::Regroup(double dt_s) {
  const int n = static_cast<int>(robots_.size());
  const std::vector<int> group = TouchGroups(dt_s);
  std::vector<int> target(n, -1);  // per group leader: its island
  std::vector<bool> claimed(islands_.size(), false);
  bool changed = false;
  for (int g = 0; g < n; ++g) {
    if (group[g] != g) continue;
    const int own = robots_[g].island;
    if (own >= 0 && !claimed[own]) {
      claimed[own] = true;
      target[g] = own;
    } else {
      target[g] = static_cast<int>(islands_.size());
      islands_.push_back(std::make_unique<Island>(island_setup_));
      claimed.push_back(true);
    }
  }
  for (int i = 0; i < n; ++i) {
    RobotHandles& r = robots_[i];
    const int to = target[group[i]];
    if (r.island == to) continue;
    if (r.island >= 0) islands_[r.island]->Remove(i, r);
    islands_[to]->Add(i, r);
    r.island = to;
    changed = true;
  }
  if (!changed) return;
  thread_islands_.clear();
  // drop emptied islands, keeping the order of the others
  std::vector<int> renumber(islands_.size(), -1);
  std::size_t kept = 0;
  for (std::size_t k = 0; k < islands_.size(); ++k) {
    if (islands_[k]->robots().empty()) {
      retired_steps_ += islands_[k]->steps();
      retired_sweeps_ += islands_[k]->solver_sweeps();
      continue;
    }
    renumber[k] = static_cast<int>(kept);
    islands_[kept++] = std::move(islands_[k]);
  }
  islands_.resize(kept);
  for (RobotHandles& r : robots_) r.island = renumber[r.island];
}

core::Status BulletEngine::CheckStartOverlaps(const model::World& world) {
  // the deepest penetration between two robots' links, by a narrow-phase test of each pair of
  // colliders whose bounding boxes meet (contactPairTest: the islands' manifolds and pair caches
  // are left as they were; its scratch memory comes from the island's pools and goes back)
  struct Deepest final : btCollisionWorld::ContactResultCallback {
    double depth_m = 0.0;
    btScalar addSingleResult(btManifoldPoint& cp, const btCollisionObjectWrapper*, int, int,
                             const btCollisionObjectWrapper*, int, int) override {
      depth_m = std::max(depth_m, -static_cast<double>(cp.getDistance()));
      return 0;
    }
  };
  struct Box {
    btVector3 lo, hi;
    bool Meets(const Box& o) const {
      return lo.x() <= o.hi.x() && o.lo.x() <= hi.x() && lo.y() <= o.hi.y() && o.lo.y() <= hi.y() &&
             lo.z() <= o.hi.z() && o.lo.z() <= hi.z();
    }
  };
  // each collider's box, and each robot's around them
  std::vector<std::vector<Box>> link_box(robots_.size());
  std::vector<Box> robot_box(robots_.size());
  for (std::size_t i = 0; i < robots_.size(); ++i) {
    for (const btMultiBodyLinkCollider* c : robots_[i].colliders) {
      Box b;
      c->getCollisionShape()->getAabb(c->getWorldTransform(), b.lo, b.hi);
      if (link_box[i].empty()) robot_box[i] = b;
      robot_box[i].lo.setMin(b.lo);
      robot_box[i].hi.setMax(b.hi);
      link_box[i].push_back(b);
    }
  }
  double worst = kStartOverlap_m;
  int worst_a = -1, worst_b = -1, link_a = -1, link_b = -1;
  for (const auto& island : islands_) {
    const std::vector<int>& members = island->robots();
    for (std::size_t p = 0; p < members.size(); ++p) {
      for (std::size_t q = p + 1; q < members.size(); ++q) {
        const int i = members[p], j = members[q];
        if (!robot_box[i].Meets(robot_box[j])) continue;
        for (std::size_t ca = 0; ca < robots_[i].colliders.size(); ++ca) {
          for (std::size_t cb = 0; cb < robots_[j].colliders.size(); ++cb) {
            if (!link_box[i][ca].Meets(link_box[j][cb])) continue;
            btMultiBodyLinkCollider* a = robots_[i].colliders[ca];
            btMultiBodyLinkCollider* b = robots_[j].colliders[cb];
            Deepest d;
            island->world().contactPairTest(a, b, d);
            if (d.depth_m <= worst) continue;
            worst = d.depth_m;
            worst_a = i, worst_b = j;
            link_a = a->getUserIndex2(), link_b = b->getUserIndex2();
          }
        }
      }
    }
  }
  if (worst_a < 0) return core::Ok{};
  // who placed them: the formation's slots with start: slots, else the robots key; the error is
  // told at the override that set it, or a key under it, when one did
  const bool slots = world.spec.formation.enabled && world.spec.formation.start_at_slots;
  const std::string placed = slots ? "formation.shape" : "robots";
  std::string key = placed;
  for (auto it = world.spec.overrides.rbegin(); it != world.spec.overrides.rend(); ++it) {
    const std::string& k = it->key;
    if (k == placed || k.rfind(placed + ".", 0) == 0 || k.rfind(placed + "[", 0) == 0) {
      key = k;
      break;
    }
  }
  char depth[32];
  std::snprintf(depth, sizeof depth, "%.2f", 1e3 * worst);
  return model::Relocate(
      core::BadInput(world.spec.file, world.spec.LineOf(placed), key,
                     "robots " + std::to_string(worst_a) + " and " + std::to_string(worst_b) +
                         " overlap at the start by " + depth + " mm (links " +
                         robot_.links[link_a].name + " and " + robot_.links[link_b].name + "): " +
                         (slots ? "their slots are too close; widen formation.shape.spacing"
                                : "place them farther apart (robots.spacing, or their x and y)")),
      world.spec.overrides);
}

BulletStats BulletEngine::stats() const {
  BulletStats s;
  s.islands = static_cast<int>(islands_.size());
  s.island_steps = retired_steps_;
  s.solver_iterations = retired_sweeps_;
  for (const auto& isl : islands_) {
    s.largest_island = std::max(s.largest_island, static_cast<int>(isl->robots().size()));
    s.island_steps += isl->steps();
    s.solver_iterations += isl->solver_sweeps();
  }
  s.threads = threads_;
  return s;
}

core::Status BulletEngine::CheckRobot(int i, const Eigen::Vector2d& tau) {
  const btMultiBody& mb = *robots_[i].body;
  const auto stop = [&](const StopState& st, const std::string& what) -> core::Status {
    model::Anomaly a = ClassifyStop(st, tips_[i], what);
    a.robot = i;
    a.t_s = t_s_;
    const std::string message = "robot " + std::to_string(i) + " (link " + robot_.links[0].name +
                                "): " + model::AnomalyName(a.kind) + ": " + a.detail;
    report_.anomaly = std::move(a);
    return core::Internal(message);
  };
  bool finite =
      std::isfinite(mb.getBasePos().length2()) && std::isfinite(mb.getBaseVel().length2()) &&
      std::isfinite(mb.getBaseOmega().length2()) && std::isfinite(mb.getWorldToBaseRot().length2());
  for (int k = 0; k < mb.getNumLinks() && finite; ++k) {
    if (mb.getLink(k).m_jointType == btMultibodyLink::eFixed) continue;
    finite = std::isfinite(mb.getJointVel(k)) && std::isfinite(mb.getJointPos(k));
  }
  StopState st;
  st.tau_sum_Nm = tau[0] + tau[1];
  if (!finite) {
    st.finite = false;
    return stop(st, "NaN");
  }
  const Eigen::Isometry3d X_WB = BasePose(mb);
  const Eigen::Matrix3d& R = X_WB.linear();
  st.pitch_rad = std::asin(std::clamp(-R(2, 0), -1.0, 1.0));
  st.roll_rad = std::atan2(R(2, 1), R(2, 2));
  st.z_m = X_WB.translation().z();
  st.speed_mps = mb.getBaseVel().length();
  for (int k = 0; k < mb.getNumLinks(); ++k) {
    if (mb.getLink(k).m_jointType == btMultibodyLink::eFixed) continue;
    st.joint_speed_capped = st.joint_speed_capped ||
                            std::abs(mb.getJointVel(k)) >= 0.999 * bullet_.max_joint_speed_radps;
  }
  st.touches_anything = contacts_.touches[i] != 0;
  // the tilt first: a pitching robot also moves its base origin up or down
  const double tilt_deg = std::acos(std::clamp(R(2, 2), -1.0, 1.0)) * kRadToDeg;
  st.tilted = tilt_deg > kMaxTilt_deg;
  if (st.tilted) {
    return stop(
        st, "tilt " + std::to_string(tilt_deg) + " deg > " + std::to_string(kMaxTilt_deg) + " deg");
  }
  if (std::abs(st.z_m - rest_height_m_[i]) > kMaxHeightError_r * params_[i].r_m) {
    return stop(st, "base height " + std::to_string(st.z_m) + " m, at rest " +
                        std::to_string(rest_height_m_[i]) + " m");
  }
  return core::Ok{};
}

}  // namespace

core::Result<std::unique_ptr<Engine>> MakeBulletEngine(const model::World& world,
                                                       const EngineOptions& options) {
  auto engine = std::make_unique<BulletEngine>(world, options);
  if (auto s = engine->Build(world); !s) return s.error();
  return std::unique_ptr<Engine>(std::move(engine));
}

}  // namespace tocsim::engine

namespace tocsim::engine {

std::optional<BulletStats> GetBulletStats(const Engine& engine) {
  if (const auto* b = dynamic_cast<const BulletEngine*>(&engine)) return b->stats();
  return std::nullopt;
}

}  // namespace tocsim::engine
