// The names an agent shares with the world (agents/activity_catalog.h): every
// activity's ActivityRef finds it again, and what names nothing of this agent is
// nullopt or -1.

#include "agents/activity_catalog.h"

#include <gtest/gtest.h>

#include "tests/agents/fake_functional_layer.h"
#include "tests/agents/mission_fixture.h"

namespace roverloop::agents {
namespace {

TEST(ActivityCatalogTest, RefsRoundTripThroughTheChain) {
  const RockMission m;
  for (core::ActivityId a = 0; a < m.catalog.num_activities(); ++a) {
    const auto found = m.catalog.Find(m.catalog.RefOf(a));
    ASSERT_TRUE(found.has_value());
    EXPECT_EQ(*found, a);
  }
  EXPECT_EQ(m.catalog.Find(Ref("rock", proto::ActivityRef::UNLOAD, 2)), m.Uend()) << "U_end is UNLOAD n+1";
  EXPECT_EQ(m.catalog.Find(Ref("rock", proto::ActivityRef::PROCESS, 1)), m.P1());
  EXPECT_EQ(m.catalog.Find(Ref("rock", proto::ActivityRef::LOAD, 1)), m.L1());
  EXPECT_EQ(m.robot.model.activities[static_cast<size_t>(m.Uend())].name, "rock.Uend");
  EXPECT_FALSE(m.catalog.Find(Ref("rock", proto::ActivityRef::PROCESS, 2)).has_value());
  EXPECT_FALSE(m.catalog.Find(Ref("rock", proto::ActivityRef::PROCESS, 0)).has_value());
  EXPECT_FALSE(m.catalog.Find(Ref("rock", proto::ActivityRef::LOAD, -1)).has_value());
  EXPECT_FALSE(m.catalog.Find(Ref("nope", proto::ActivityRef::LOAD, 0)).has_value());
  EXPECT_FALSE(m.catalog.Find(Ref("rock", proto::ActivityRef::ACTIVITY_KIND_UNSPECIFIED, 0)).has_value());
}

TEST(ActivityCatalogTest, NamesToIndices) {
  const RockMission m;
  EXPECT_EQ(m.catalog.FindJob("rock"), 0);
  EXPECT_EQ(m.catalog.FindJob("dust"), -1);
  EXPECT_EQ(m.catalog.FindSite("store"), 3);
  EXPECT_EQ(m.catalog.FindSite(""), -1);
  EXPECT_EQ(m.catalog.FindFacility("lab"), 0);
  EXPECT_EQ(m.catalog.FindFacility("mine"), -1) << "a site, not a facility";
  EXPECT_EQ(m.catalog.num_activities(), 5);
}

}  // namespace
}  // namespace roverloop::agents
