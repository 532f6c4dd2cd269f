#pragma once
/// \file Which robots may touch each other soon (private to the Bullet engine, but free of Bullet):
/// each robot is a sphere that holds every point it can reach before the next check, and robots
/// whose spheres overlap, directly or through others, form one group.

#include <span>
#include <vector>

#include <Eigen/Core>

namespace tocsim::engine {

/// A sphere in the world frame W that holds a robot now and until the next check.
struct ReachSphere {
  Eigen::Vector3d p_WC = Eigen::Vector3d::Zero();  ///< centre (m)
  double radius_m = 0.0;
};

/// For every sphere, the lowest index in its group (a sphere alone is its own group). Groups are
/// the connected components of "overlaps" (centre distance below the sum of the radii). O(n log n)
/// for spread-out teams: a sort-and-sweep along the wider axis.
std::vector<int> GroupOverlapping(std::span<const ReachSphere> spheres);

}  // namespace tocsim::engine
