#include "model/graph.h"

#include <gtest/gtest.h>

namespace tocsim::model {
namespace {

TEST(Graph, StoresInNeighboursSparselyAndDropsDuplicates) {
  // 0 -> 1, 0 -> 2, 1 -> 2 (twice), and a self-loop that must vanish
  const Graph g = Graph::FromEdges(3, {{0, 1}, {0, 2}, {1, 2}, {1, 2}, {2, 2}}, {0});
  EXPECT_EQ(g.edge_count(), 3);
  EXPECT_TRUE(g.in_neighbors(0).empty());
  ASSERT_EQ(g.in_neighbors(2).size(), 2u);
  EXPECT_EQ(g.in_neighbors(2)[0], 0);
  EXPECT_EQ(g.in_neighbors(2)[1], 1);
  EXPECT_EQ(g.H_diag(0), 1.0);  // pinned, no in-edges
  EXPECT_EQ(g.H_diag(2), 2.0);
  EXPECT_EQ(g.max_H_diag(), 2.0);
}

TEST(Graph, FindsRobotsUnreachableFromThePinnedSet) {
  // 0 -> 1 -> 2, and 3 <-> 4 on their own
  const Graph g = Graph::FromEdges(5, {{0, 1}, {1, 2}, {3, 4}, {4, 3}}, {0});
  EXPECT_EQ(g.UnreachableFromPinned(), (std::vector<int>{3, 4}));
  const Graph pinned_both = Graph::FromEdges(5, {{0, 1}, {1, 2}, {3, 4}, {4, 3}}, {0, 4});
  EXPECT_TRUE(pinned_both.UnreachableFromPinned().empty());
}

TEST(Graph, RingOfTenThousandIsCheap) {
  constexpr int kN = 10000;
  std::vector<Edge> edges;
  for (int i = 0; i < kN; ++i) edges.emplace_back(i, (i + 1) % kN);
  const Graph g = Graph::FromEdges(kN, edges, {0});
  EXPECT_EQ(g.edge_count(), kN);
  EXPECT_EQ(g.in_idx().size(), static_cast<std::size_t>(kN));  // O(n) storage, not n^2
  EXPECT_TRUE(g.UnreachableFromPinned().empty());
}

}  // namespace
}  // namespace tocsim::model
