// The baseline for the Bullet benchmarks: a minimal loop written straight on Bullet, with
// the same robots as tocsim's burger (base box, two wheel cylinders on revolute joints, a caster
// sphere; the URDF's masses and inertias) on a grid, in ONE btMultiBodyDynamicsWorld on one
// thread, Bullet's own contact algorithms, constant wheel torques. What tocsim adds or saves
// (islands, threads, its own wheel contact, the controller and the trace) shows as a ratio to it.
#include "raw_bullet_loop.h"

#include <chrono>
#include <cmath>
#include <memory>
#include <vector>

#include <BulletDynamics/Featherstone/btMultiBody.h>
#include <BulletDynamics/Featherstone/btMultiBodyConstraintSolver.h>
#include <BulletDynamics/Featherstone/btMultiBodyDynamicsWorld.h>
#include <BulletDynamics/Featherstone/btMultiBodyLinkCollider.h>
#include <btBulletDynamicsCommon.h>

namespace tocsim::bench {

RawBulletResult RunRawBullet(int robots, int ticks, double spacing_m, double residual_mps) {
  using Clock = std::chrono::steady_clock;
  const auto t0 = Clock::now();
  btDefaultCollisionConfiguration config;
  btCollisionDispatcher dispatcher(&config);
  btDbvtBroadphase broadphase;
  btMultiBodyConstraintSolver solver;
  btMultiBodyDynamicsWorld world(&dispatcher, &broadphase, &solver, &config);
  world.setGravity(btVector3(0, 0, -9.81));
  world.getSolverInfo().m_numIterations = 50;
  world.getSolverInfo().m_leastSquaresResidualThreshold = residual_mps * residual_mps;
  world.getSolverInfo().m_solverMode |= SOLVER_USE_2_FRICTION_DIRECTIONS;

  btStaticPlaneShape ground_shape(btVector3(0, 0, 1), 0);
  btCollisionObject ground;
  ground.setCollisionShape(&ground_shape);
  world.addCollisionObject(&ground, btBroadphaseProxy::StaticFilter,
                           btBroadphaseProxy::AllFilter ^ btBroadphaseProxy::StaticFilter);

  // the burger: base box (centre 3.2 cm behind and 6.2 cm above the axle), wheels 0.033 m
  btBoxShape box(btVector3(0.069, 0.07, 0.08));
  btCylinderShapeZ wheel(btVector3(0.033, 0.033, 0.009));
  btSphereShape caster(0.009);
  std::vector<std::unique_ptr<btMultiBody>> bodies;
  std::vector<std::unique_ptr<btMultiBodyLinkCollider>> colliders;
  const int columns = static_cast<int>(std::ceil(std::sqrt(static_cast<double>(robots))));
  const btQuaternion wheel_rot(btVector3(1, 0, 0), -SIMD_HALF_PI);
  for (int i = 0; i < robots; ++i) {
    auto mb = std::make_unique<btMultiBody>(3, 0.825, btVector3(0.0031075, 0.00306927, 0.00265678),
                                            false, false);
    const btVector3 base_com_to_axle(0.032, 0, -0.062);
    for (int side = 0; side < 2; ++side) {
      const double y = side == 0 ? 0.08 : -0.08;
      mb->setupRevolute(side, 0.0285, btVector3(8.52863e-06, 8.52863e-06, 1.55183e-05), -1,
                        wheel_rot, btVector3(0, 0, 1), base_com_to_axle + btVector3(0, y, 0),
                        btVector3(0, 0, 0), true);
    }
    mb->setupFixed(2, 0.005, btVector3(1.62e-07, 1.62e-07, 1.62e-07), -1,
                   btQuaternion::getIdentity(), base_com_to_axle + btVector3(-0.081, 0, -0.024),
                   btVector3(0, 0, 0));
    mb->finalizeMultiDof();
    mb->setHasSelfCollision(false);
    const double x = spacing_m * (i % columns), y = spacing_m * (i / columns);
    mb->setBaseWorldTransform(
        btTransform(btQuaternion::getIdentity(), btVector3(x, y, 0.033 + 0.062)));
    world.addMultiBody(mb.get());
    const btCollisionShape* shapes[4] = {&box, &wheel, &wheel, &caster};
    for (int k = -1; k < 3; ++k) {
      auto col = std::make_unique<btMultiBodyLinkCollider>(mb.get(), k);
      col->setCollisionShape(const_cast<btCollisionShape*>(shapes[k + 1]));
      world.addCollisionObject(col.get(), btBroadphaseProxy::DefaultFilter,
                               btBroadphaseProxy::AllFilter);
      if (k < 0) {
        mb->setBaseCollider(col.get());
      } else {
        mb->getLink(k).m_collider = col.get();
      }
      colliders.push_back(std::move(col));
    }
    // the colliders' world transforms before the first step (else they all start at the origin)
    btAlignedObjectArray<btQuaternion> world_to_local;
    btAlignedObjectArray<btVector3> local_origin;
    mb->forwardKinematics(world_to_local, local_origin);
    mb->updateCollisionObjectWorldTransforms(world_to_local, local_origin);
    bodies.push_back(std::move(mb));
  }
  const auto t1 = Clock::now();
  for (int k = 0; k < ticks; ++k) {
    for (auto& mb : bodies) {
      mb->addJointTorque(0, 0.01);
      mb->addJointTorque(1, -0.01);
    }
    world.stepSimulation(0.001, 0, 0.001);
  }
  const auto t2 = Clock::now();
  for (auto& c : colliders) world.removeCollisionObject(c.get());
  for (auto& b : bodies) world.removeMultiBody(b.get());
  world.removeCollisionObject(&ground);
  RawBulletResult r;
  r.build_s = std::chrono::duration<double>(t1 - t0).count();
  r.step_s = std::chrono::duration<double>(t2 - t1).count();
  return r;
}

}  // namespace tocsim::bench
