// The world's drive (world/world_drive.cc): straight drives and turns in their time,
// routes through waypoints, refused routes, terrain that slows, the battery drained by
// the metres driven and a rover stopped when it is empty.
#include "world/world.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <string>
#include <utility>
#include <vector>

#include "proto/scenario_loader.h"
#include "tests/world/world_fixture.h"

namespace roverloop::world {
namespace {

using namespace world_test;  // NOLINT(build/namespaces): the shared fixture
using proto::ActionReport;
using proto::Command;

TEST(WorldDriveTest, DrivesStraightInDistanceOverSpeed) {
  World world(Flat(), 1);
  Driver d(world);
  d.Do(MakeCommand(Command::START_MOVING, "b"));
  world.Advance(1);
  EXPECT_TRUE(world.Busy());
  EXPECT_EQ(world.Observe(0).at_site(), "");
  const ActionReport arrived = d.Until(ActionReport::ARRIVED);
  EXPECT_EQ(arrived.site(), "b");
  // 20 m at 1 m per time unit, heading already east: no turn.
  EXPECT_GE(arrived.time(), 20);
  EXPECT_LE(arrived.time(), 21);
  EXPECT_NEAR(arrived.distance_m(), 20.0, 0.05);
  EXPECT_NEAR(arrived.rotation_rad(), 0.0, 1e-6);
  const proto::Observation o = world.Observe(0);
  EXPECT_LE(std::hypot(o.x() - 20.0, o.y()), 0.5);
  EXPECT_EQ(o.at_site(), "b");
  EXPECT_FALSE(world.Busy());
  // The path: from the start, once per time unit, to the arrival.
  const std::vector<PathPoint>& path = world.path(0);
  ASSERT_GE(path.size(), 21u);
  EXPECT_EQ(path.front().time, 0);
  EXPECT_NEAR(path.back().x, 20.0, 0.5);
  for (size_t i = 1; i < path.size(); ++i) EXPECT_EQ(path[i].time, path[i - 1].time + 1);
}

TEST(WorldDriveTest, TurnsThenDrivesAndTheTurnTakesTime) {
  World world(Flat(), 1);
  Driver d(world);
  d.Do(MakeCommand(Command::START_MOVING, "c"));  // 10 m due north: a quarter turn first
  const ActionReport arrived = d.Until(ActionReport::ARRIVED);
  const double turn = std::numbers::pi / 2;  // at 1 rad per time unit
  EXPECT_GE(arrived.time(), static_cast<core::Time>(std::floor(10.0 + turn)));
  EXPECT_LE(arrived.time(), static_cast<core::Time>(std::ceil(10.0 + turn)) + 1);
  EXPECT_NEAR(arrived.rotation_rad(), turn, 0.02);
  EXPECT_NEAR(arrived.distance_m(), 10.0, 0.05);
  EXPECT_NEAR(world.rover_pose(0).heading, turn, 0.02);
}

TEST(WorldDriveTest, FollowsTheWaypointsOfARoute) {
  World world(Flat(), 1);
  Driver d(world);
  // To b (20, 0) by way of (10, 10): two legs of sqrt(200) m, a turn of pi/4 to start
  // and a right angle at the waypoint.
  Command move = MakeCommand(Command::START_MOVING, "b");
  proto::Point* via = move.add_waypoints();
  via->set_x(10);
  via->set_y(10);
  d.Do(move);
  const ActionReport arrived = d.Until(ActionReport::ARRIVED);
  EXPECT_EQ(arrived.site(), "b");
  const double legs = 2 * std::sqrt(200.0);
  EXPECT_NEAR(arrived.distance_m(), legs, 0.05);
  EXPECT_NEAR(arrived.rotation_rad(), std::numbers::pi / 4 + std::numbers::pi / 2, 0.03);
  EXPECT_LE(arrived.time(), static_cast<core::Time>(std::ceil(legs + 3 * std::numbers::pi / 4)) + 1);
  // The path passes the waypoint.
  double closest = 1e9;
  for (const PathPoint& p : world.path(0)) closest = std::min(closest, std::hypot(p.x - 10, p.y - 10));
  EXPECT_LT(closest, 0.6);
  // Energy follows the metres driven: 2 per metre.
  EXPECT_NEAR(static_cast<double>(1000 - world.battery_level(0)), 2 * legs, 2.0);
}

TEST(WorldDriveTest, RefusesARouteAcrossImpassableGroundOrOutOfRange) {
  proto::Scenario cliffs = Flat();
  proto::TerrainZone* zone = cliffs.add_terrain();
  zone->set_name("cliff");
  zone->mutable_rectangle()->set_x_min(14);
  zone->mutable_rectangle()->set_x_max(16);
  zone->mutable_rectangle()->set_y_min(-5);
  zone->mutable_rectangle()->set_y_max(5);
  zone->set_speed_factor(0);
  World world(cliffs, 1);
  Driver d(world);
  d.Do(MakeCommand(Command::START_MOVING, "b"));
  ActionReport refused = d.Until(ActionReport::REFUSED);
  EXPECT_EQ(refused.reason(),
            "r: START_MOVING to 'b': the leg (0.000000, 0.000000) -> (20.000000, 0.000000) crosses "
            "impassable terrain zone 'cliff': route around it");
  EXPECT_FALSE(world.driving(0));
  Command far = MakeCommand(Command::START_MOVING, "b");
  far.add_waypoints()->set_x(2e9);
  d.Do(far);
  refused = d.Until(ActionReport::REFUSED);
  EXPECT_NE(refused.reason().find("waypoints[0] = (2000000000.000000, 0.000000): coordinates must be finite"),
            std::string::npos)
      << refused.reason();
  // Round the cliff it goes.
  Command around = MakeCommand(Command::START_MOVING, "b");
  for (const auto& [x, y] : std::vector<std::pair<double, double>>{{13, 6}, {17, 6}}) {
    proto::Point* p = around.add_waypoints();
    p->set_x(x);
    p->set_y(y);
  }
  d.Do(around);
  EXPECT_EQ(d.Until(ActionReport::ARRIVED).site(), "b");
}

TEST(WorldDriveTest, RuggedTerrainIsSlower) {
  proto::Scenario rugged = Flat();
  proto::TerrainZone* zone = rugged.add_terrain();
  zone->set_name("sand");
  zone->mutable_rectangle()->set_x_min(5);
  zone->mutable_rectangle()->set_x_max(15);
  zone->mutable_rectangle()->set_y_min(-5);
  zone->mutable_rectangle()->set_y_max(5);
  zone->set_speed_factor(0.5);
  World world(rugged, 1);
  ASSERT_EQ(world.terrain().size(), 1u);
  Driver d(world);
  d.Do(MakeCommand(Command::START_MOVING, "b"));
  const ActionReport arrived = d.Until(ActionReport::ARRIVED);
  // 10 m at full speed and 10 m at half speed: 30 time units instead of 20.
  EXPECT_GE(arrived.time(), 30);
  EXPECT_LE(arrived.time(), 31);
  EXPECT_NEAR(arrived.distance_m(), 20.0, 0.05);
}

TEST(WorldDriveTest, BatteryDrainsByDistanceDriven) {
  World world(Flat(), 1);
  Driver d(world);
  d.Do(MakeCommand(Command::START_MOVING, "b"));
  const ActionReport arrived = d.Until(ActionReport::ARRIVED);
  // 2 energy units per metre, whole units only: 1000 - floor(2 * 20) give or take
  // the fraction of a unit still accumulating.
  const int64_t expected = 1000 - static_cast<int64_t>(std::floor(2.0 * arrived.distance_m()));
  EXPECT_NEAR(static_cast<double>(world.battery_level(0)), static_cast<double>(expected), 1.0);
  EXPECT_LE(world.battery_level(0), 961);
  EXPECT_GE(world.battery_level(0), 960);
}

TEST(WorldDriveTest, EmptyBatteryStopsTheRover) {
  proto::Scenario s = Flat();
  s.mutable_rovers(0)->set_energy_per_metre(10);
  s.mutable_rovers(0)->set_initial_level(100);
  s.mutable_rovers(0)->set_energy_per_load(0);
  s.mutable_rovers(0)->set_energy_per_unload(0);
  World world(s, 1);
  Driver d(world);
  d.Do(MakeCommand(Command::START_MOVING, "b"));
  const ActionReport refused = d.Until(ActionReport::REFUSED, 40);
  EXPECT_NE(refused.reason().find("battery empty"), std::string::npos) << refused.reason();
  EXPECT_FALSE(world.driving(0));
  EXPECT_GE(world.battery_level(0), 0);
  EXPECT_NEAR(world.rover_pose(0).x, 10.0, 0.2);  // 100 units buy 10 m
}

TEST(WorldDriveTest, LunarOxygenBoulderFieldSlowsTheHauler) {
  auto scenario = proto::LoadScenarioFile(std::string(ROVERLOOP_SCENARIOS_DIR) +
                                          "/lunar-oxygen.textproto");
  ASSERT_TRUE(scenario.ok()) << scenario.status().message();
  World world(*scenario, scenario->seed());
  Driver d(world);
  Command go = MakeCommand(Command::START_MOVING, "mine_crater");
  go.set_rover("hauler");
  d.Do(go);
  const ActionReport arrived = d.Until(ActionReport::ARRIVED, 20000);
  const double straight = std::hypot(-340.0, 360.0);
  const double speed = scenario->rovers(0).speed();
  // The last stretch crosses the crater rim (speed factor 0.4, slips).
  EXPECT_GT(static_cast<double>(arrived.time()), straight / speed + 100);
  EXPECT_GE(arrived.distance_m(), straight - 0.5);
  const Pose p = world.rover_pose(0);
  EXPECT_LE(std::hypot(p.x + 340.0, p.y - 360.0), 0.5);
  EXPECT_EQ(world.Observe(0).at_site(), "mine_crater");
}

}  // namespace
}  // namespace roverloop::world
