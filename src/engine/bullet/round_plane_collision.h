#pragma once
/// \file Exact contact between Bullet's z-axis cylinders or spheres and a static plane (private to
/// the Bullet engine).
///
/// Bullet's generic convex-plane algorithm finds one support point per step and perturbs the shape
/// to find more. For a wheel, a cylinder lying on its side, the support point of the flat contact
/// line is ambiguous (either rim edge), so the two wheels of one robot can touch at different ends
/// of their contact lines and the robot yaws under equal torques; and the cached points turn with
/// the wheel between steps, lag behind the true contact and roll a resting robot slowly away. This
/// algorithm computes the contact afresh every step, in closed form: one point for a lying
/// cylinder, the middle of its contact line (a thin wheel, the paper's model, no scrubbing torque
/// when the robot turns; it slides to the lower end as the wheel tilts), four rim points for a
/// standing one, and a sphere's lowest point.

#include <BulletCollision/BroadphaseCollision/btCollisionAlgorithm.h>
#include <BulletCollision/CollisionDispatch/btCollisionCreateFunc.h>

class btPersistentManifold;

namespace tocsim::engine {

class RoundPlaneCollision final : public btCollisionAlgorithm {
 public:
  /// `swapped`: the plane is body0 and the round shape body1.
  RoundPlaneCollision(const btCollisionAlgorithmConstructionInfo& ci,
                      const btCollisionObjectWrapper* body0, const btCollisionObjectWrapper* body1,
                      bool swapped);
  ~RoundPlaneCollision() override;

  void processCollision(const btCollisionObjectWrapper* body0,
                        const btCollisionObjectWrapper* body1, const btDispatcherInfo& info,
                        btManifoldResult* result) override;
  btScalar calculateTimeOfImpact(btCollisionObject*, btCollisionObject*, const btDispatcherInfo&,
                                 btManifoldResult*) override {
    return btScalar(1.0);  // no continuous collision detection
  }
  void getAllContactManifolds(btManifoldArray& manifolds) override;

  /// Registers with btCollisionDispatcher::registerCollisionCreateFunc for (round, plane) pairs;
  /// set m_swapped for (plane, round).
  struct CreateFunc : public btCollisionAlgorithmCreateFunc {
    btCollisionAlgorithm* CreateCollisionAlgorithm(btCollisionAlgorithmConstructionInfo& ci,
                                                   const btCollisionObjectWrapper* body0,
                                                   const btCollisionObjectWrapper* body1) override;
  };

 private:
  btPersistentManifold* manifold_ = nullptr;
  bool swapped_ = false;
};

}  // namespace tocsim::engine
