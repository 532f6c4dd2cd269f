#include "core/diagnostic.h"

#include <gtest/gtest.h>

namespace tocsim::core {
namespace {

TEST(Diagnostic, ReadsLikeCompilerOutput) {
  const Diagnostic d = BadInput("worlds/six.yaml", 14, "graph.edges[2]", "robot 7 does not exist");
  EXPECT_EQ(d.ToString(), "worlds/six.yaml:14: error: graph.edges[2]: robot 7 does not exist");
  EXPECT_EQ(d.exit_code(), 2);
  EXPECT_EQ(Internal("boom").exit_code(), 1);
  EXPECT_EQ(Internal("boom").ToString(), "error: boom");
}

}  // namespace
}  // namespace tocsim::core
