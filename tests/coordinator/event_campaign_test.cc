#include "coordinator/event_campaign.h"

#include <gtest/gtest.h>

#include <map>
#include <string>
#include <vector>

#include "proto/event_validator.h"
#include "proto/scenario_loader.h"
#include "tests/coordinator/test_scenarios.h"

namespace roverloop::coordinator {
namespace {

proto::RandomCampaign EveryKind() {
  proto::RandomCampaign campaign;
  campaign.set_activity_delay_rate(0.002);
  campaign.set_duration_change_rate(0.002);
  campaign.set_facility_breakdown_rate(0.001);
  campaign.set_capacity_loss_rate(0.001);
  campaign.set_energy_loss_rate(0.001);
  campaign.set_max_delay(30);
  campaign.set_max_extra(20);
  campaign.set_max_outage(50);
  campaign.set_max_energy_loss(15);
  return campaign;
}

std::string Serialized(const std::vector<proto::Event>& events) {
  std::string bytes;
  for (const proto::Event& e : events) bytes += e.SerializeAsString() + "|";
  return bytes;
}

std::map<proto::Event::KindCase, int> CountKinds(const std::vector<proto::Event>& events) {
  std::map<proto::Event::KindCase, int> counts;
  for (const proto::Event& e : events) ++counts[e.kind_case()];
  return counts;
}

TEST(DrawCampaignTest, SameArgumentsSameEventsAnotherSeedOthers) {
  const proto::Scenario scenario = ThreeRovers();
  const std::vector<proto::Event> a = DrawCampaign(scenario, EveryKind(), 7, 5000);
  ASSERT_FALSE(a.empty());
  EXPECT_EQ(Serialized(a), Serialized(DrawCampaign(scenario, EveryKind(), 7, 5000)));
  EXPECT_NE(Serialized(a), Serialized(DrawCampaign(scenario, EveryKind(), 8, 5000)));
}

// seed_offset moves the stream as a seed would: SeedFor(seed + seed_offset, ...).
TEST(DrawCampaignTest, SeedOffsetAddsToTheSeed) {
  const proto::Scenario scenario = ThreeRovers();
  proto::RandomCampaign offset = EveryKind();
  offset.set_seed_offset(3);
  EXPECT_EQ(Serialized(DrawCampaign(scenario, offset, 4, 5000)),
            Serialized(DrawCampaign(scenario, EveryKind(), 7, 5000)));
}

// Every draw is an event the validator accepts for the scenario, in [0, horizon), in
// time order: a campaign never injects what a script could not.
TEST(DrawCampaignTest, EventsAreValidInTheHorizonAndInTimeOrder) {
  const proto::Scenario scenario = ThreeRovers();
  for (uint64_t seed = 1; seed <= 5; ++seed) {
    const std::vector<proto::Event> events = DrawCampaign(scenario, EveryKind(), seed, 20000);
    proto::EventScript script;
    for (const proto::Event& e : events) *script.add_events() = e;
    const core::Status valid = proto::ValidateEventScript(scenario, script);
    EXPECT_TRUE(valid.ok()) << "seed " << seed << ": " << valid.message();
    for (size_t i = 0; i < events.size(); ++i) {
      EXPECT_GE(events[i].time(), 0);
      EXPECT_LT(events[i].time(), 20000);
      if (i > 0) {
        EXPECT_LE(events[i - 1].time(), events[i].time());
      }
    }
    const std::map<proto::Event::KindCase, int> kinds = CountKinds(events);
    EXPECT_EQ(kinds.size(), 5u) << "seed " << seed << ": every kind with a positive rate is drawn";
  }
}

TEST(DrawCampaignTest, MagnitudesWithinTheirMaxima) {
  const proto::Scenario scenario = ThreeRovers();
  for (const proto::Event& e : DrawCampaign(scenario, EveryKind(), 2, 20000)) {
    switch (e.kind_case()) {
      case proto::Event::kActivityDelay:
        EXPECT_GE(e.activity_delay().amount(), 1);
        EXPECT_LE(e.activity_delay().amount(), 30);
        break;
      case proto::Event::kDurationChange:
        EXPECT_GE(e.duration_change().extra(), 1);
        EXPECT_LE(e.duration_change().extra(), 20);
        break;
      case proto::Event::kFacilityBreakdown:
        EXPECT_EQ(e.facility_breakdown().from(), e.time());
        EXPECT_GE(e.facility_breakdown().to() - e.facility_breakdown().from(), 1);
        EXPECT_LE(e.facility_breakdown().to() - e.facility_breakdown().from(), 50);
        break;
      case proto::Event::kCapacityLoss:
        EXPECT_EQ(e.capacity_loss().from(), e.time());
        EXPECT_LE(e.capacity_loss().to() - e.capacity_loss().from(), 50);
        break;
      case proto::Event::kEnergyLoss:
        EXPECT_GE(e.energy_loss().amount(), 1);
        EXPECT_LE(e.energy_loss().amount(), 15);
        break;
      default:
        ADD_FAILURE() << "an event without a kind";
    }
  }
}

TEST(DrawCampaignTest, OnlyKindsWithAPositiveRate) {
  const proto::Scenario scenario = ThreeRovers();
  EXPECT_TRUE(DrawCampaign(scenario, proto::RandomCampaign(), 1, 100000).empty());
  proto::RandomCampaign breakdowns;
  breakdowns.set_facility_breakdown_rate(0.01);
  breakdowns.set_max_outage(10);
  const std::vector<proto::Event> events = DrawCampaign(scenario, breakdowns, 1, 10000);
  ASSERT_FALSE(events.empty());
  EXPECT_EQ(CountKinds(events).size(), 1u);
  EXPECT_EQ(events.front().kind_case(), proto::Event::kFacilityBreakdown);
  // A zero horizon draws nothing.
  EXPECT_TRUE(DrawCampaign(scenario, EveryKind(), 1, 0).empty());
}

// Rovers disabled for good: each at most once, never the last one working, and drawn after
// every other kind, so that turning them on leaves the other draws as they were.
TEST(DrawCampaignTest, RoversDisabledAtMostAllButOneEachOnceOthersUnchanged) {
  const proto::Scenario scenario = ThreeRovers();
  proto::RandomCampaign campaign = EveryKind();
  campaign.set_rover_disabled_rate(0.01);  // far more than there are rovers
  for (uint64_t seed = 1; seed <= 5; ++seed) {
    const std::vector<proto::Event> events = DrawCampaign(scenario, campaign, seed, 20000);
    std::vector<proto::Event> others;
    std::map<std::string, int> disabled;
    for (const proto::Event& e : events) {
      if (e.has_rover_disabled()) {
        ++disabled[e.rover_disabled().rover()];
      } else {
        others.push_back(e);
      }
    }
    EXPECT_EQ(disabled.size(), 2u) << "seed " << seed << ": all but one of 3 rovers";
    for (const auto& [rover, times] : disabled) EXPECT_EQ(times, 1) << rover;
    EXPECT_EQ(Serialized(others), Serialized(DrawCampaign(scenario, EveryKind(), seed, 20000))) << "seed " << seed;
    proto::EventScript script;
    for (const proto::Event& e : events) *script.add_events() = e;
    EXPECT_TRUE(proto::ValidateEventScript(scenario, script).ok()) << "seed " << seed;
  }
  // One rover is never disabled.
  proto::Scenario one = scenario;
  one.mutable_rovers()->DeleteSubrange(1, one.rovers_size() - 1);
  proto::RandomCampaign only;
  only.set_rover_disabled_rate(0.01);
  EXPECT_TRUE(DrawCampaign(one, only, 1, 20000).empty());
}

// A huge rate does not run away: a kind draws a bounded number of events.
TEST(DrawCampaignTest, HugeRateIsBounded) {
  proto::RandomCampaign campaign;
  campaign.set_energy_loss_rate(1e9);
  campaign.set_max_energy_loss(1);
  const std::vector<proto::Event> events = DrawCampaign(ThreeRovers(), campaign, 1, 1'000'000);
  EXPECT_EQ(events.size(), 10000u) << "at most 10000 events of a kind";
}

}  // namespace
}  // namespace roverloop::coordinator
