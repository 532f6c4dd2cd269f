#pragma once
/// \file One simulation island of the Bullet engine (private to src/engine/bullet/): a Bullet world
/// of its own, with the ground plane and the robots that may touch each other. Islands share no
/// mutable state, so the engine steps them on different threads; a robot's Bullet objects are
/// owned by the engine and move between islands whole (RobotHandles).

#include <cstdint>
#include <vector>

#include <BulletCollision/BroadphaseCollision/btOverlappingPairCache.h>
#include <BulletDynamics/Featherstone/btMultiBody.h>
#include <BulletDynamics/Featherstone/btMultiBodyConstraintSolver.h>
#include <BulletDynamics/Featherstone/btMultiBodyDynamicsWorld.h>
#include <BulletDynamics/Featherstone/btMultiBodyJointLimitConstraint.h>
#include <BulletDynamics/Featherstone/btMultiBodyLinkCollider.h>
#include <btBulletDynamicsCommon.h>

#include "engine/bullet/round_plane_collision.h"
#include "model/world_spec.h"

namespace tocsim::engine {

/// What one robot needs after it is built: the body, where its wheels are, and the objects that
/// go with it when it changes island. The engine owns all of them.
struct RobotHandles {
  btMultiBody* body = nullptr;
  int right_link = -1, left_link = -1;  ///< Bullet link indices of the wheels
  std::vector<btMultiBodyLinkCollider*> colliders;
  std::vector<btMultiBodyJointLimitConstraint*> limits;
  int island = -1;  ///< index into the engine's islands
};

/// Everything an island's world is made from that all islands share (read-only while stepping).
struct IslandSetup {
  model::BulletSpec bullet;
  double gravity_mps2 = 9.81;
  btCollisionShape* ground_shape = nullptr;  ///< the plane z = 0
  double ground_restitution = 0.0;           ///< sqrt of the world's; the links carry the other
  RoundPlaneCollision::CreateFunc* round_plane = nullptr;
  RoundPlaneCollision::CreateFunc* plane_round = nullptr;
};

/// Counts the solver's Gauss-Seidel sweeps (the residual threshold stops them early).
class CountingSolver final : public btMultiBodyConstraintSolver {
 public:
  btScalar solveSingleIteration(int iteration, btCollisionObject** bodies, int numBodies,
                                btPersistentManifold** manifoldPtr, int numManifolds,
                                btTypedConstraint** constraints, int numConstraints,
                                const btContactSolverInfo& infoGlobal,
                                btIDebugDraw* debugDrawer) override;
  std::int64_t sweeps = 0;
};

class Island {
 public:
  explicit Island(const IslandSetup& setup);
  ~Island();  ///< detaches every robot still in the island (their objects outlive it)
  Island(const Island&) = delete;
  Island& operator=(const Island&) = delete;

  /// Adds robot `index` (its body, colliders and limits) to this world; robots() stays sorted.
  void Add(int index, RobotHandles& robot);
  /// Takes robot `index` out of this world.
  void Remove(int index, RobotHandles& robot);
  /// One step of h seconds: exactly one internal Bullet step, no interpolation.
  void Step(double h_s);

  const std::vector<int>& robots() const { return robots_; }
  std::int64_t steps() const { return steps_; }
  std::int64_t solver_sweeps() const { return solver_.sweeps; }
  btMultiBodyDynamicsWorld& world() { return world_; }

 private:
  static btDefaultCollisionConstructionInfo SmallPools();

  btDefaultCollisionConfiguration config_;
  btCollisionDispatcher dispatcher_;
  btDbvtBroadphase broadphase_;
  CountingSolver solver_;
  btMultiBodyDynamicsWorld world_;
  btCollisionObject ground_;
  std::vector<int> robots_;
  std::vector<RobotHandles*> handles_;  ///< parallel to robots_
  std::int64_t steps_ = 0;
};

}  // namespace tocsim::engine
