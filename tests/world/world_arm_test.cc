// The world's arm and facilities (world/world_arm.cc): loads and unloads in their
// time with their energy, processing for its true time, delays and duration changes
// of exactly their amount, and a capacity loss that refuses a load with a reason.
#include "world/world.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <string>
#include <utility>
#include <vector>

#include "tests/world/world_fixture.h"

namespace roverloop::world {
namespace {

using namespace world_test;  // NOLINT(build/namespaces): the shared fixture
using proto::ActionReport;
using proto::Command;

TEST(WorldArmTest, LoadUnloadCycleAndTheFacilityProcessesForItsTime) {
  World world(Flat(), 1);
  Driver d(world);
  d.Do(MakeCommand(Command::START_LOAD, "a", "j"));
  const ActionReport load_started = d.Until(ActionReport::LOAD_STARTED);
  EXPECT_EQ(load_started.time(), 0);
  EXPECT_EQ(load_started.activity().kind(), proto::ActivityRef::LOAD);
  EXPECT_EQ(load_started.activity().index(), 0);
  EXPECT_EQ(world.battery_level(0), 990);  // energy_per_load, at the start
  EXPECT_TRUE(world.Busy());
  EXPECT_EQ(world.NextChange(), 5);
  EXPECT_EQ(d.Until(ActionReport::LOAD_DONE).time(), 5);
  EXPECT_EQ(d.last().carried(), 1);

  d.Do(MakeCommand(Command::START_MOVING, "lab"));
  d.Until(ActionReport::ARRIVED);
  d.Do(MakeCommand(Command::START_UNLOAD, "lab", "j"));
  const ActionReport unload_done = d.Until(ActionReport::UNLOAD_DONE);
  const ActionReport process_started = d.Until(ActionReport::PROCESS_STARTED);
  EXPECT_EQ(process_started.time(), unload_done.time());
  EXPECT_EQ(process_started.facility(), "f");
  EXPECT_EQ(world.Observe(0).facilities(0).processing_job(), "j");

  // The item cannot be loaded back while it is processed.
  d.Do(MakeCommand(Command::START_LOAD, "lab", "j"));
  const ActionReport refused = d.Until(ActionReport::REFUSED);
  EXPECT_EQ(refused.reason(),
            "r: START_LOAD 'j' at 'lab': its item is still being processed by 'f' (30 time "
            "units of work left)");

  const ActionReport process_done = d.Until(ActionReport::PROCESS_DONE);
  EXPECT_EQ(process_done.time() - process_started.time(), 30);
  EXPECT_EQ(process_done.activity().kind(), proto::ActivityRef::PROCESS);
  EXPECT_EQ(process_done.activity().index(), 1);

  d.Do(MakeCommand(Command::START_LOAD, "lab", "j"));
  EXPECT_EQ(d.Until(ActionReport::LOAD_DONE).activity().index(), 1);
  d.Do(MakeCommand(Command::START_MOVING, "b"));
  d.Until(ActionReport::ARRIVED);
  d.Do(MakeCommand(Command::START_UNLOAD, "b", "j"));
  const ActionReport delivered = d.Until(ActionReport::UNLOAD_DONE);
  EXPECT_EQ(delivered.activity().index(), 2);
  EXPECT_EQ(world.completed_jobs(), 1);
  EXPECT_EQ(world.Observe(0).carried(), 0);
  EXPECT_FALSE(world.Busy());
}

TEST(WorldArmTest, DurationChangesAndDelaysTakeExactlyTheirAmount) {
  World world(Flat(), 1);
  proto::Event longer_load;
  longer_load.mutable_duration_change()->mutable_activity()->set_job("j");
  longer_load.mutable_duration_change()->mutable_activity()->set_kind(proto::ActivityRef::LOAD);
  longer_load.mutable_duration_change()->set_extra(3);
  ASSERT_TRUE(world.Inject(longer_load).ok());
  proto::Event later_load;
  later_load.mutable_activity_delay()->mutable_activity()->set_job("j");
  later_load.mutable_activity_delay()->mutable_activity()->set_kind(proto::ActivityRef::LOAD);
  later_load.mutable_activity_delay()->set_amount(6);
  ASSERT_TRUE(world.Inject(later_load).ok());
  proto::Event longer_process;
  longer_process.set_time(40);  // known while the item is processed
  longer_process.mutable_duration_change()->mutable_activity()->set_job("j");
  longer_process.mutable_duration_change()->mutable_activity()->set_kind(
      proto::ActivityRef::PROCESS);
  longer_process.mutable_duration_change()->mutable_activity()->set_index(1);
  longer_process.mutable_duration_change()->set_extra(7);
  ASSERT_TRUE(world.Inject(longer_process).ok());

  Driver d(world);
  d.Do(MakeCommand(Command::START_LOAD, "a", "j"));
  EXPECT_EQ(d.Until(ActionReport::LOAD_STARTED).time(), 6);
  EXPECT_EQ(d.Until(ActionReport::LOAD_DONE).time(), 6 + 5 + 3);
  d.Do(MakeCommand(Command::START_MOVING, "lab"));
  d.Until(ActionReport::ARRIVED);
  d.Do(MakeCommand(Command::START_UNLOAD, "lab", "j"));
  const core::Time start = d.Until(ActionReport::PROCESS_STARTED).time();
  ASSERT_LT(start, 40);
  EXPECT_EQ(d.Until(ActionReport::PROCESS_DONE).time() - start, 30 + 7);
  for (const ActionReport& r : d.log()) EXPECT_NE(r.kind(), ActionReport::REFUSED) << r.reason();
}

TEST(WorldArmTest, CapacityLossRefusesALoadWithAReason) {
  World world(Flat(), 1);
  proto::Event loss;
  loss.mutable_capacity_loss()->set_rover("r");
  loss.mutable_capacity_loss()->set_amount(1);
  loss.mutable_capacity_loss()->set_from(0);
  loss.mutable_capacity_loss()->set_to(100);
  ASSERT_TRUE(world.Inject(loss).ok());
  EXPECT_EQ(world.Observe(0).capacity_now(), 0);
  Driver d(world);
  d.Do(MakeCommand(Command::START_LOAD, "a", "j"));
  const ActionReport refused = d.Until(ActionReport::REFUSED);
  EXPECT_EQ(refused.reason(),
            "r: START_LOAD 'j' at 'a': capacity now 0 (1 less 1 lost over [0, 100)), already "
            "carrying 0");
  EXPECT_EQ(refused.job(), "j");
  EXPECT_EQ(world.battery_level(0), 1000);  // nothing consumed
  EXPECT_EQ(world.NextChange(), 100);
  world.Advance(100);
  EXPECT_EQ(world.Observe(0).capacity_now(), 1);
  d.Do(MakeCommand(Command::START_LOAD, "a", "j"));
  EXPECT_EQ(d.Until(ActionReport::LOAD_DONE).time(), 105);
  // Now full: a second item does not fit.
  d.Do(MakeCommand(Command::START_LOAD, "a", "k"));
  EXPECT_NE(d.Until(ActionReport::REFUSED).reason().find("capacity now 1, already carrying 1"),
            std::string::npos);
}

}  // namespace
}  // namespace roverloop::world
