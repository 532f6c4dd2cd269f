#include "model/graph.h"

#include <algorithm>
#include <deque>

#include "core/check.h"

namespace tocsim::model {

Graph Graph::FromEdges(int n, std::vector<Edge> edges, std::vector<int> pinned) {
  Graph g;
  g.n_ = n;
  // sort by receiver j, then sender i, and drop duplicates and self-loops
  std::erase_if(edges, [](const Edge& e) { return e.first == e.second; });
  std::sort(edges.begin(), edges.end(), [](const Edge& a, const Edge& b) {
    return a.second != b.second ? a.second < b.second : a.first < b.first;
  });
  edges.erase(std::unique(edges.begin(), edges.end()), edges.end());
  g.in_ptr_.assign(n + 1, 0);
  g.in_idx_.reserve(edges.size());
  for (const auto& [i, j] : edges) {
    TOCSIM_CHECK(i >= 0 && i < n && j >= 0 && j < n);
    ++g.in_ptr_[j + 1];
    g.in_idx_.push_back(i);
  }
  for (int j = 0; j < n; ++j) g.in_ptr_[j + 1] += g.in_ptr_[j];
  std::sort(pinned.begin(), pinned.end());
  pinned.erase(std::unique(pinned.begin(), pinned.end()), pinned.end());
  g.pinned_flag_.assign(n, 0);
  for (int p : pinned) {
    TOCSIM_CHECK(p >= 0 && p < n);
    g.pinned_flag_[p] = 1;
  }
  g.pinned_ = std::move(pinned);
  return g;
}

double Graph::max_H_diag() const {
  double h = 0.0;
  for (int i = 0; i < n_; ++i) h = std::max(h, H_diag(i));
  return h;
}

std::vector<Edge> Graph::edges() const {
  std::vector<Edge> out;
  out.reserve(in_idx_.size());
  for (int j = 0; j < n_; ++j) {
    for (int i : in_neighbors(j)) out.emplace_back(i, j);
  }
  return out;
}

std::vector<int> Graph::HopsFromPinned() const {
  // out-adjacency from the in-neighbour lists, then a breadth-first search from the pinned set
  std::vector<int> out_ptr(n_ + 1, 0), out_idx(in_idx_.size());
  for (int i : in_idx_) ++out_ptr[i + 1];
  for (int i = 0; i < n_; ++i) out_ptr[i + 1] += out_ptr[i];
  std::vector<int> fill(out_ptr.begin(), out_ptr.end() - 1);
  for (int j = 0; j < n_; ++j) {
    for (int i : in_neighbors(j)) out_idx[fill[i]++] = j;
  }
  std::vector<int> hops(n_, -1);
  std::deque<int> queue;
  for (int p : pinned_) {
    hops[p] = 0;
    queue.push_back(p);
  }
  while (!queue.empty()) {
    const int i = queue.front();
    queue.pop_front();
    for (int k = out_ptr[i]; k < out_ptr[i + 1]; ++k) {
      const int j = out_idx[k];
      if (hops[j] < 0) {
        hops[j] = hops[i] + 1;
        queue.push_back(j);
      }
    }
  }
  return hops;
}

int Graph::max_hops() const {
  int worst = 0;
  for (int h : HopsFromPinned()) worst = std::max(worst, h);
  return worst;
}

std::vector<int> Graph::UnreachableFromPinned() const {
  const std::vector<int> hops = HopsFromPinned();
  std::vector<int> unreachable;
  for (int i = 0; i < n_; ++i) {
    if (hops[i] < 0) unreachable.push_back(i);
  }
  return unreachable;
}

}  // namespace tocsim::model
