#include "engine/bullet/island.h"

#include <algorithm>

#include "core/check.h"

namespace tocsim::engine {

btScalar CountingSolver::solveSingleIteration(int iteration, btCollisionObject** bodies,
                                              int numBodies, btPersistentManifold** manifoldPtr,
                                              int numManifolds, btTypedConstraint** constraints,
                                              int numConstraints,
                                              const btContactSolverInfo& infoGlobal,
                                              btIDebugDraw* debugDrawer) {
  ++sweeps;
  return btMultiBodyConstraintSolver::solveSingleIteration(iteration, bodies, numBodies,
                                                           manifoldPtr, numManifolds, constraints,
                                                           numConstraints, infoGlobal, debugDrawer);
}

// an island holds a few robots: Bullet's default pools of 4096 manifolds and algorithms would
// cost megabytes per island; pools overflow to the heap when a big island needs more
btDefaultCollisionConstructionInfo Island::SmallPools() {
  btDefaultCollisionConstructionInfo info;
  info.m_defaultMaxPersistentManifoldPoolSize = 32;
  info.m_defaultMaxCollisionAlgorithmPoolSize = 32;
  return info;
}

Island::Island(const IslandSetup& setup)
    : config_(SmallPools()),
      dispatcher_(&config_),
      solver_(),
      world_(&dispatcher_, &broadphase_, &solver_, &config_) {
  // closed-form wheel and caster contact with the ground (round_plane_collision.h)
  for (const int type : {CYLINDER_SHAPE_PROXYTYPE, SPHERE_SHAPE_PROXYTYPE}) {
    dispatcher_.registerCollisionCreateFunc(type, STATIC_PLANE_PROXYTYPE, setup.round_plane);
    dispatcher_.registerCollisionCreateFunc(STATIC_PLANE_PROXYTYPE, type, setup.plane_round);
  }

  // gravity, solver, contact parameters
  world_.setGravity(btVector3(0.0, 0.0, -setup.gravity_mps2));
  btContactSolverInfo& info = world_.getSolverInfo();
  info.m_numIterations = setup.bullet.solver_iterations;
  // Bullet's residual is the largest squared velocity change of a row in the last sweep
  info.m_leastSquaresResidualThreshold =
      setup.bullet.solver_tolerance_mps * setup.bullet.solver_tolerance_mps;
  info.m_erp = setup.bullet.contact_erp;
  info.m_erp2 = setup.bullet.contact_erp;
  info.m_frictionERP = setup.bullet.contact_erp;
  info.m_globalCfm = 0.0;
  // two friction directions at every contact: with one, Bullet aligns it with the sliding
  // velocity, which is zero at a rolling contact, so a wheel may get no traction along its track
  info.m_solverMode |= SOLVER_USE_2_FRICTION_DIRECTIONS;

  // the ground: friction 1 so that each link's own coefficient is the contact's
  ground_.setCollisionShape(setup.ground_shape);
  ground_.setFriction(1.0);
  ground_.setRollingFriction(0.0);
  ground_.setSpinningFriction(0.0);
  ground_.setRestitution(setup.ground_restitution);
  world_.addCollisionObject(&ground_, btBroadphaseProxy::StaticFilter,
                            btBroadphaseProxy::AllFilter ^ btBroadphaseProxy::StaticFilter);
}

Island::~Island() {
  // the world holds raw pointers to everything: detach it all before the members go
  while (!robots_.empty()) Remove(robots_.back(), *handles_.back());
  world_.removeCollisionObject(&ground_);
}

void Island::Add(int index, RobotHandles& robot) {
  const auto at = std::lower_bound(robots_.begin(), robots_.end(), index);
  TOCSIM_CHECK(at == robots_.end() || *at != index);
  handles_.insert(handles_.begin() + (at - robots_.begin()), &robot);
  robots_.insert(at, index);
  world_.addMultiBody(robot.body);
  for (btMultiBodyLinkCollider* c : robot.colliders) {
    world_.addCollisionObject(c, btBroadphaseProxy::DefaultFilter, btBroadphaseProxy::AllFilter);
  }
  for (btMultiBodyJointLimitConstraint* l : robot.limits) world_.addMultiBodyConstraint(l);
}

void Island::Remove(int index, RobotHandles& robot) {
  const auto at = std::lower_bound(robots_.begin(), robots_.end(), index);
  TOCSIM_CHECK(at != robots_.end() && *at == index);
  handles_.erase(handles_.begin() + (at - robots_.begin()));
  robots_.erase(at);
  for (btMultiBodyJointLimitConstraint* l : robot.limits) world_.removeMultiBodyConstraint(l);
  for (btMultiBodyLinkCollider* c : robot.colliders) world_.removeCollisionObject(c);
  world_.removeMultiBody(robot.body);
}

void Island::Step(double h_s) {
  world_.stepSimulation(h_s, 0, h_s);
  ++steps_;
}

}  // namespace tocsim::engine
