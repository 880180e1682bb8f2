#include "world/facility.h"

#include <gtest/gtest.h>

#include <optional>

namespace roverloop::world {
namespace {

QueuedItem Item(int job, core::Time ready) { return {job, {job, 3, 1}, ready}; }

// Work of 5 for every item.
core::Time FiveUnits(const QueuedItem&) { return 5; }

TEST(FacilityTest, ABreakdownMakesItUnavailableOverItsHalfOpenInterval) {
  Facility f({"furnace", 2});
  f.AddBreakdown(10, 20);
  EXPECT_TRUE(f.Available(9));
  EXPECT_FALSE(f.Available(10));
  EXPECT_FALSE(f.Available(19));
  EXPECT_TRUE(f.Available(20));
}

TEST(FacilityTest, ProcessesOneItemAtATimeInArrivalOrderOnceReady) {
  Facility f({"furnace", 2});
  EXPECT_FALSE(f.Busy());
  f.Enqueue(Item(4, 3));
  f.Enqueue(Item(7, 0));
  EXPECT_TRUE(f.Busy());
  // The first item is not ready before 3, and the second waits behind it.
  EXPECT_FALSE(f.StartNextIfReady(2, FiveUnits).has_value());
  EXPECT_EQ(f.NextChange(2), 3);
  const std::optional<QueuedItem> started = f.StartNextIfReady(3, FiveUnits);
  ASSERT_TRUE(started.has_value());
  EXPECT_EQ(started->job, 4);
  EXPECT_EQ(f.processing_job(), 4);
  EXPECT_EQ(f.remaining(), 5);
  EXPECT_FALSE(f.StartNextIfReady(3, FiveUnits).has_value());  // busy
  EXPECT_EQ(f.NextChange(3), 8);
  f.Work(3, 4);
  EXPECT_EQ(f.FinishIfDone(), -1);
  f.Work(7, 1);
  EXPECT_EQ(f.FinishIfDone(), 4);
  EXPECT_FALSE(f.processing());
  EXPECT_EQ(f.StartNextIfReady(8, FiveUnits)->job, 7);
}

TEST(FacilityTest, DoesNoWorkAndStartsNothingWhileBrokenDown) {
  Facility f({"furnace", 2});
  f.AddBreakdown(0, 4);
  f.Enqueue(Item(1, 0));
  EXPECT_FALSE(f.StartNextIfReady(0, FiveUnits).has_value());
  EXPECT_EQ(f.NextChange(0), 4);
  ASSERT_TRUE(f.StartNextIfReady(4, FiveUnits).has_value());
  f.AddBreakdown(6, 8);
  f.Work(4, 2);
  f.Work(6, 2);  // broken down: no work
  EXPECT_EQ(f.remaining(), 3);
  EXPECT_EQ(f.NextChange(8), 11);
}

TEST(FacilityTest, DelaysAndDurationChangesFindTheirActivity) {
  Facility f({"furnace", 2});
  f.Enqueue(Item(1, 0));
  f.Enqueue(Item(2, 0));
  EXPECT_TRUE(f.DelayQueued({2, 3, 1}, 6));
  EXPECT_FALSE(f.DelayQueued({9, 3, 1}, 6));
  EXPECT_EQ(f.queue()[1].ready, 6);
  ASSERT_TRUE(f.StartNextIfReady(0, FiveUnits).has_value());
  EXPECT_FALSE(f.ExtendProcess({2, 3, 1}, 4));  // queued, not in process
  EXPECT_TRUE(f.ExtendProcess({1, 3, 1}, 4));
  EXPECT_EQ(f.remaining(), 9);
}

}  // namespace
}  // namespace roverloop::world
