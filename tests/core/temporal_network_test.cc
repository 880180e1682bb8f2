#include "core/temporal_network.h"

#include <gtest/gtest.h>

namespace roverloop::core {
namespace {

TEST(TemporalNetworkTest, PostsAndDetectsCycle) {
  TemporalNetwork net(100);
  const PointId a = net.AddPoint();
  const PointId b = net.AddPoint();
  ASSERT_TRUE(net.PostInterval(a, b, 10, 20));
  EXPECT_EQ(net.lb(b), 10);
  EXPECT_EQ(net.ub(a), 90);
  EXPECT_EQ(net.Post(b, a, -25), kNoEdge);
  EXPECT_EQ(net.lb(b), 10);
  EXPECT_EQ(net.ub(a), 90);
}

}  // namespace
}  // namespace roverloop::core
