#pragma once
/// \file The communication graph, stored sparsely (CSR of in-neighbours), with the pinned set.

#include <span>
#include <utility>
#include <vector>

namespace tocsim::model {

/// A directed edge {i, j}: robot j receives robot i's wheel speeds (ALGORITHM.md section 2).
using Edge = std::pair<int, int>;

class Graph {
 public:
  Graph() = default;
  /// Builds from directed edges (duplicates and self-loops dropped) and the pinned robots.
  /// Preconditions: every index in [0, n).
  static Graph FromEdges(int n, std::vector<Edge> edges, std::vector<int> pinned);

  int size() const { return n_; }
  /// Robots that robot j receives from (N_j), ascending.
  std::span<const int> in_neighbors(int j) const {
    return {in_idx_.data() + in_ptr_[j], in_idx_.data() + in_ptr_[j + 1]};
  }
  bool pinned(int i) const { return pinned_flag_[i] != 0; }
  const std::vector<int>& pinned_list() const { return pinned_; }
  /// H_ii = p_i + in-degree (H = L + diag(p)).
  double H_diag(int i) const { return (pinned(i) ? 1.0 : 0.0) + (in_ptr_[i + 1] - in_ptr_[i]); }
  double max_H_diag() const;
  /// All directed edges {i, j}, sorted by j then i.
  std::vector<Edge> edges() const;
  int edge_count() const { return static_cast<int>(in_idx_.size()); }
  /// Robots not reachable from any pinned robot (consensus is then impossible), ascending.
  std::vector<int> UnreachableFromPinned() const;
  /// Hop distance of every robot from the nearest pinned robot along directed edges (0 for a
  /// pinned robot, -1 when unreachable): how many ticks a relayed message needs to reach it.
  std::vector<int> HopsFromPinned() const;
  /// d_max = the largest finite entry of HopsFromPinned() (0 for an empty or all-pinned team).
  int max_hops() const;

  /// CSR arrays, for plugins: in_ptr has n+1 entries.
  const std::vector<int>& in_ptr() const { return in_ptr_; }
  const std::vector<int>& in_idx() const { return in_idx_; }
  const std::vector<unsigned char>& pinned_flags() const { return pinned_flag_; }

 private:
  int n_ = 0;
  std::vector<int> in_ptr_{0};
  std::vector<int> in_idx_;
  std::vector<int> pinned_;
  std::vector<unsigned char> pinned_flag_;
};

}  // namespace tocsim::model
