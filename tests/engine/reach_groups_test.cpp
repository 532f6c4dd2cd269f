// Grouping robots that may touch: overlap of reach spheres, transitively.
#include "engine/bullet/reach_groups.h"

#include <vector>

#include <gtest/gtest.h>

namespace tocsim::engine {
namespace {

ReachSphere At(double x, double y, double r) { return {Eigen::Vector3d(x, y, 0.0), r}; }

TEST(ReachGroups, SpheresApartAreAlone) {
  const std::vector<ReachSphere> s = {At(0, 0, 0.1), At(1, 0, 0.1), At(0, 1, 0.1)};
  EXPECT_EQ(GroupOverlapping(s), (std::vector<int>{0, 1, 2}));
}

TEST(ReachGroups, OverlapIsTransitiveAndLabelledByTheLowestIndex) {
  // 3 touches 1, 1 touches 0 (a chain along x); 2 is far away; 4 touches 2 diagonally
  const std::vector<ReachSphere> s = {At(0.0, 0, 0.1), At(0.15, 0, 0.1), At(5, 5, 0.1),
                                      At(0.3, 0, 0.1), At(5.1, 5.1, 0.1)};
  EXPECT_EQ(GroupOverlapping(s), (std::vector<int>{0, 0, 2, 0, 2}));
}

TEST(ReachGroups, OverlapAcrossTheSweepAxisIsFound) {
  // spread along y: the sweep runs along y, and x separates nothing
  const std::vector<ReachSphere> s = {At(0, 0, 0.1), At(0, 3, 0.1), At(0.05, 0.15, 0.1),
                                      At(0, 6, 0.1)};
  EXPECT_EQ(GroupOverlapping(s), (std::vector<int>{0, 1, 0, 3}));
}

TEST(ReachGroups, TouchingIsNotOverlapping) {
  // centre distance exactly the sum of the radii
  const std::vector<ReachSphere> s = {At(0, 0, 0.5), At(1, 0, 0.5)};
  EXPECT_EQ(GroupOverlapping(s), (std::vector<int>{0, 1}));
}

}  // namespace
}  // namespace tocsim::engine
