#include "engine/bullet/reach_groups.h"

#include <algorithm>
#include <numeric>

namespace tocsim::engine {
namespace {

// union-find whose root is always the lowest index of its set
int Find(std::vector<int>& parent, int i) {
  while (parent[i] != i) {
    parent[i] = parent[parent[i]];
    i = parent[i];
  }
  return i;
}

void Unite(std::vector<int>& parent, int a, int b) {
  a = Find(parent, a);
  b = Find(parent, b);
  if (a == b) return;
  if (a < b) {
    parent[b] = a;
  } else {
    parent[a] = b;
  }
}

}  // namespace

std::vector<int> GroupOverlapping(std::span<const ReachSphere> spheres) {
  const int n = static_cast<int>(spheres.size());
  std::vector<int> parent(n);
  std::iota(parent.begin(), parent.end(), 0);
  if (n < 2) return parent;

  // sweep along the axis on which the centres spread most
  Eigen::Vector2d lo = spheres[0].p_WC.head<2>(), hi = lo;
  for (const ReachSphere& s : spheres) {
    lo = lo.cwiseMin(s.p_WC.head<2>());
    hi = hi.cwiseMax(s.p_WC.head<2>());
  }
  const int axis = (hi - lo).x() >= (hi - lo).y() ? 0 : 1;
  std::vector<int> order(n);
  std::iota(order.begin(), order.end(), 0);
  const auto low_end = [&](int i) { return spheres[i].p_WC[axis] - spheres[i].radius_m; };
  std::sort(order.begin(), order.end(), [&](int a, int b) {
    return low_end(a) < low_end(b) || (low_end(a) == low_end(b) && a < b);
  });

  // each sphere against those whose interval along the axis starts before its own ends
  for (int u = 0; u < n; ++u) {
    const int i = order[u];
    const double high_end = spheres[i].p_WC[axis] + spheres[i].radius_m;
    for (int w = u + 1; w < n && low_end(order[w]) <= high_end; ++w) {
      const int j = order[w];
      const double reach = spheres[i].radius_m + spheres[j].radius_m;
      if ((spheres[i].p_WC - spheres[j].p_WC).squaredNorm() < reach * reach) Unite(parent, i, j);
    }
  }
  for (int i = 0; i < n; ++i) parent[i] = Find(parent, i);
  return parent;
}

}  // namespace tocsim::engine
