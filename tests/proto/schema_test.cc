#include <gtest/gtest.h>

#include "proto/scenario.pb.h"

namespace roverloop::proto {
namespace {

TEST(ScenarioSchemaTest, UnsetOptionalFieldsAreReportedAsUnset) {
  Rover rover;
  EXPECT_FALSE(rover.has_initial_level());
  EXPECT_FALSE(rover.has_usage_threshold());
  rover.set_initial_level(0);
  EXPECT_TRUE(rover.has_initial_level());
}

}  // namespace
}  // namespace roverloop::proto
