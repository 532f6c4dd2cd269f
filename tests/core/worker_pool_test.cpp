// The worker pool runs every iteration exactly once, however many threads it has.
#include "core/worker_pool.h"

#include <atomic>
#include <vector>

#include <gtest/gtest.h>

namespace tocsim::core {
namespace {

TEST(WorkerPool, EveryIterationRunsExactlyOnce) {
  for (const int threads : {1, 2, 8}) {
    WorkerPool pool(threads);
    EXPECT_EQ(pool.threads(), threads);
    for (const int n : {0, 1, 7, 1000}) {
      std::vector<std::atomic<int>> hits(n);
      pool.ParallelFor(n, [&](int i) { hits[i].fetch_add(1); });
      for (int i = 0; i < n; ++i) EXPECT_EQ(hits[i].load(), 1) << threads << " threads, n " << n;
    }
  }
}

TEST(WorkerPool, ManyLoopsInARowSeeEachOthersResults) {
  WorkerPool pool(4);
  std::vector<long> v(64, 0);
  for (int round = 0; round < 500; ++round) {
    pool.ParallelFor(64, [&](int i) { v[i] += i; });
  }
  for (int i = 0; i < 64; ++i) EXPECT_EQ(v[i], 500L * i);
}

TEST(WorkerPool, ZeroMeansAllHardwareThreads) {
  EXPECT_EQ(ResolveThreads(0), HardwareThreads());
  EXPECT_EQ(ResolveThreads(3), 3);
  EXPECT_GE(HardwareThreads(), 1);
}

}  // namespace
}  // namespace tocsim::core
