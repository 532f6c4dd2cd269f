#include "engine/bullet/round_plane_collision.h"

#include <algorithm>
#include <initializer_list>

#include <BulletCollision/CollisionDispatch/btCollisionDispatcher.h>
#include <BulletCollision/CollisionDispatch/btCollisionObjectWrapper.h>
#include <BulletCollision/CollisionDispatch/btManifoldResult.h>
#include <BulletCollision/CollisionShapes/btCylinderShape.h>
#include <BulletCollision/CollisionShapes/btSphereShape.h>
#include <BulletCollision/CollisionShapes/btStaticPlaneShape.h>
#include <BulletCollision/NarrowPhaseCollision/btPersistentManifold.h>

namespace tocsim::engine {
namespace {

/// Tilt (rad) of a lying cylinder's axis across which its contact point moves from the middle of
/// the contact line to the lower end: small enough that a wheel rocking on its flat tread does not
/// shift its contact, large enough to keep the contact point continuous.
constexpr btScalar kFlatTilt = 0.01;

}  // namespace

RoundPlaneCollision::RoundPlaneCollision(const btCollisionAlgorithmConstructionInfo& ci,
                                         const btCollisionObjectWrapper* body0,
                                         const btCollisionObjectWrapper* body1, bool swapped)
    : btCollisionAlgorithm(ci), swapped_(swapped) {
  const btCollisionObjectWrapper* round = swapped ? body1 : body0;
  const btCollisionObjectWrapper* plane = swapped ? body0 : body1;
  manifold_ =
      m_dispatcher->getNewManifold(round->getCollisionObject(), plane->getCollisionObject());
}

RoundPlaneCollision::~RoundPlaneCollision() {
  if (manifold_) m_dispatcher->releaseManifold(manifold_);
}

void RoundPlaneCollision::getAllContactManifolds(btManifoldArray& manifolds) {
  if (manifold_) manifolds.push_back(manifold_);
}

void RoundPlaneCollision::processCollision(const btCollisionObjectWrapper* body0,
                                           const btCollisionObjectWrapper* body1,
                                           const btDispatcherInfo&, btManifoldResult* result) {
  const btCollisionObjectWrapper* round = swapped_ ? body1 : body0;
  const btCollisionObjectWrapper* plane = swapped_ ? body0 : body1;
  const auto* plane_shape = static_cast<const btStaticPlaneShape*>(plane->getCollisionShape());
  const btTransform& X_WP = plane->getWorldTransform();
  const btTransform& X_WS = round->getWorldTransform();
  // the plane in the world: unit normal n and one point on it
  const btVector3 n_W = X_WP.getBasis() * plane_shape->getPlaneNormal();
  const btVector3 p_W0 = X_WP * (plane_shape->getPlaneNormal() * plane_shape->getPlaneConstant());

  // every step from scratch: a cached point turns with the wheel and would lag behind the contact
  manifold_->clearManifold();
  result->setPersistentManifold(manifold_);
  const btScalar threshold = manifold_->getContactBreakingThreshold();
  const auto add = [&](const btVector3& p_W) {
    const btScalar distance = n_W.dot(p_W - p_W0);
    // Bullet's convention: the normal on body B (the plane) and the point on B's surface
    if (distance < threshold) result->addContactPoint(n_W, p_W - distance * n_W, distance);
  };

  const int type = round->getCollisionShape()->getShapeType();
  if (type == SPHERE_SHAPE_PROXYTYPE) {
    const auto* sphere = static_cast<const btSphereShape*>(round->getCollisionShape());
    add(X_WS.getOrigin() - sphere->getRadius() * n_W);
  } else {
    const auto* cyl = static_cast<const btCylinderShape*>(round->getCollisionShape());
    const int up = cyl->getUpAxis();
    const btVector3 half = cyl->getHalfExtentsWithMargin();
    const btScalar radius = half[(up + 1) % 3];
    const btVector3 a_W = X_WS.getBasis().getColumn(up);
    const btVector3 c_W = X_WS.getOrigin();
    // from the axis toward the plane, within an end cap's plane
    btVector3 down = -(n_W - n_W.dot(a_W) * a_W);
    const btScalar len = down.length();
    if (len > btScalar(1e-6)) {
      // lying: the contact is the line between the lowest rim points of the two end caps. One
      // point stands for it: its middle while the wheel sits flat (a thin wheel, as the paper's
      // model has it, with no scrubbing torque when the robot turns), sliding to the lower end as
      // the wheel tilts by more than kFlatTilt across its width
      down /= len;
      const btVector3 p1 = c_W - half[up] * a_W + radius * down;
      const btVector3 p2 = c_W + half[up] * a_W + radius * down;
      const btScalar d1 = n_W.dot(p1 - p_W0), d2 = n_W.dot(p2 - p_W0);
      const btScalar tol = kFlatTilt * btScalar(2) * half[up];
      const btScalar t =
          std::clamp(btScalar(0.5) + (d1 - d2) / (btScalar(2) * tol), btScalar(0), btScalar(1));
      add(p1 + t * (p2 - p1));
    } else {
      // standing on an end cap: four points on that cap's rim
      const btScalar s = n_W.dot(a_W) > 0 ? btScalar(-1) : btScalar(1);
      const btVector3 e1 = X_WS.getBasis().getColumn((up + 1) % 3);
      const btVector3 e2 = X_WS.getBasis().getColumn((up + 2) % 3);
      for (const btVector3& e : {e1, -e1, e2, -e2}) add(c_W + s * half[up] * a_W + radius * e);
    }
  }
  result->refreshContactPoints();
}

btCollisionAlgorithm* RoundPlaneCollision::CreateFunc::CreateCollisionAlgorithm(
    btCollisionAlgorithmConstructionInfo& ci, const btCollisionObjectWrapper* body0,
    const btCollisionObjectWrapper* body1) {
  void* mem = ci.m_dispatcher1->allocateCollisionAlgorithm(sizeof(RoundPlaneCollision));
  return new (mem) RoundPlaneCollision(ci, body0, body1, m_swapped);
}

}  // namespace tocsim::engine
