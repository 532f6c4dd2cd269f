#pragma once
/// \file What touched what (private to the Bullet engine): after each step, an island's manifolds
/// give each robot's ground load per link, where its casters touch, and the robot pairs in
/// contact with their impulses; after each tick, the run's record of robot-robot contacts
/// (summary.json robot_contacts, and the warning at the first touch).

#include <cstddef>
#include <span>
#include <utility>
#include <vector>

#include <Eigen/Geometry>

#include "engine/bullet/island.h"
#include "model/rigid_report.h"

class btDispatcher;

namespace tocsim::engine {

/// A manifold point counts as a contact when it pushes with more than this impulse (N s).
inline constexpr double kContactImpulse_Ns = 1.0e-12;

/// What touched what in the last step, per robot (each island writes its own robots' entries).
struct ContactState {
  std::vector<unsigned char> touches;            ///< any contact at all
  std::vector<std::vector<double>> ground_N;     ///< ground normal force per URDF link
  std::vector<std::vector<double>> support_x_B;  ///< ground contact x in B, non-wheel links

  /// `robots` robots of `links` URDF links each, touching nothing.
  void Reset(std::size_t robots, std::size_t links);
};

/// One island's robot pairs in contact over a tick. Written only by the thread running the
/// island.
struct PairContacts {
  std::vector<std::pair<int, int>> pairs;  ///< robot pairs touching, {i < j}
  std::vector<double> impulse_Ns;          ///< their normal impulse over the tick
  std::vector<double> first;               ///< the fraction of the tick when each first touched

  void Clear();
};

/// The contacts of one island's last step (of h, ending at fraction `at` of the tick): its
/// robots' touches and ground loads (impulse over h) and caster points into `state` (only the
/// entries of `robots`), robot pairs with impulses summed since `pairs` was cleared. `X_PB` is the
/// base link frame in Bullet's base frame (RobotBuilder::X_BP's inverse).
void ScanContacts(const btDispatcher& dispatcher, std::span<const int> robots,
                  std::span<const RobotHandles> handles, const Eigen::Isometry3d& X_PB,
                  std::size_t links, double h, double at, ContactState* state, PairContacts* pairs);

/// Robot-robot contacts over the run: which pairs touch now, and the report's counts.
class ContactRecord {
 public:
  /// The tick's pairs of every island into `report`, in the order they first touched within the
  /// tick, then by island (the order one scan over all islands after each step would find them
  /// in): the largest impulse over a tick and its mean force, a new touch for a pair that was
  /// apart after the last tick, and a warning at the run's first. `t_s` is the tick's end.
  void Record(std::span<const PairContacts> islands, double t_s, double dt_s,
              model::RigidReport* report);
  /// The pairs touching after the last tick.
  const std::vector<std::pair<int, int>>& touching() const { return touching_; }

 private:
  std::vector<std::pair<int, int>> touching_;
};

}  // namespace tocsim::engine
