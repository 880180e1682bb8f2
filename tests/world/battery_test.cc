// The true battery (world/battery.h): integer energy, a continuous drive drain whose
// fractions accumulate, charging that saturates at the capacity, and a level kept in
// [0, capacity].

#include "world/battery.h"

#include <gtest/gtest.h>

#include <cstdint>
#include <limits>

namespace roverloop::world {
namespace {

TEST(BatteryTest, StartsClampedIntoZeroToCapacity) {
  EXPECT_EQ(Battery(100, 40, 0, 0.0).level(), 40);
  EXPECT_EQ(Battery(100, 140, 0, 0.0).level(), 100);
  EXPECT_EQ(Battery(100, -5, 0, 0.0).level(), 0);
  EXPECT_EQ(Battery(100, 40, 0, 0.0).capacity(), 100);
}

TEST(BatteryTest, ChargesAtItsRateAndTheExcessIsLost) {
  Battery b(100, 10, 7, 0.0);
  b.Charge(3);
  EXPECT_EQ(b.level(), 31);
  b.Charge(0);
  b.Charge(-4);
  EXPECT_EQ(b.level(), 31);
  b.Charge(10);  // 31 + 70 = 101: one unit lost
  EXPECT_EQ(b.level(), 100);
  b.Charge(1);
  EXPECT_EQ(b.level(), 100);
}

// A long jump never forms rate * dt, which would overflow int64.
TEST(BatteryTest, ALongChargeSaturatesWithoutOverflow) {
  Battery b(int64_t{1} << 50, 0, int64_t{1} << 40, 0.0);
  b.Charge(std::numeric_limits<int64_t>::max());
  EXPECT_EQ(b.level(), int64_t{1} << 50);
  // One unit short of full: the smallest dt that fills it.
  Battery c(1000, 0, 3, 0.0);
  c.Charge(333);
  EXPECT_EQ(c.level(), 999);
  c.Charge(1);
  EXPECT_EQ(c.level(), 1000);
}

TEST(BatteryTest, SpendsOnlyWhatItHolds) {
  Battery b(100, 30, 0, 0.0);
  EXPECT_TRUE(b.TrySpend(30));
  EXPECT_EQ(b.level(), 0);
  EXPECT_TRUE(b.TrySpend(0));
  EXPECT_FALSE(b.TrySpend(1));
  EXPECT_EQ(b.level(), 0) << "a refused spend changes nothing";
}

// floor(energy_per_metre * metres) in all, however the metres are sliced.
TEST(BatteryTest, DriveDrainsTheFloorOfTheTotalHoweverSliced) {
  Battery whole(1000, 1000, 0, 0.3);
  whole.Drive(10.0);
  EXPECT_EQ(whole.level(), 997);
  Battery sliced(1000, 1000, 0, 0.3);
  for (int i = 0; i < 100; ++i) sliced.Drive(0.1);
  EXPECT_EQ(sliced.level(), 997);
  EXPECT_NEAR(sliced.pending_fraction(), 0.0, 1e-9);
  Battery part(1000, 1000, 0, 0.3);
  part.Drive(2.0);  // 0.6: nothing whole yet
  EXPECT_EQ(part.level(), 1000);
  EXPECT_NEAR(part.pending_fraction(), 0.6, 1e-12);
  part.Drive(2.0);  // 1.2
  EXPECT_EQ(part.level(), 999);
  EXPECT_NEAR(part.pending_fraction(), 0.2, 1e-12);
}

TEST(BatteryTest, CanDriveCountsThePendingFraction) {
  Battery b(10, 2, 0, 1.0);
  EXPECT_TRUE(b.CanDrive(2.5));   // floor(2.5) = 2 <= 2
  EXPECT_FALSE(b.CanDrive(3.0));  // 3 > 2
  b.Drive(0.75);                  // level 2, pending 0.75
  EXPECT_TRUE(b.CanDrive(2.0));   // floor(2.75) = 2
  EXPECT_FALSE(b.CanDrive(2.25)); // floor(3.0) = 3
}

TEST(BatteryTest, DrivingPastEmptyStopsAtZero) {
  Battery b(10, 2, 0, 1.0);
  b.Drive(5.0);
  EXPECT_EQ(b.level(), 0);
  EXPECT_EQ(b.pending_fraction(), 0.0);
}

TEST(BatteryTest, ALossStopsAtZero) {
  Battery b(100, 30, 0, 0.0);
  b.Lose(12);
  EXPECT_EQ(b.level(), 18);
  b.Lose(50);
  EXPECT_EQ(b.level(), 0);
}

}  // namespace
}  // namespace roverloop::world
