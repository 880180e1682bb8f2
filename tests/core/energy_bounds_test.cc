#include "core/energy_bounds.h"

#include <gtest/gtest.h>

#include <cstdint>
#include <cstdlib>
#include <vector>

#include "core/robot_problem.h"

namespace roverloop::core {
namespace {

// Sites on a line: depot x = 0, store x = 3, lab x = 7 (travel and trip energy are the
// distance). One job from the store through the lab (processing 5) back to the store.
// One rover: loads and unloads of 2 time units and 1 energy unit each; battery 100,
// floor 10, starting full and charging 1 unit per time unit.
RobotProblem MakeLineProblem() {
  RobotProblem p;
  p.name = "line";
  p.sites = {{"depot", 0, 0}, {"store", 3, 0}, {"lab", 7, 0}};
  p.facilities = {{"lab", 2}};
  RobotJob job;
  job.name = "rock";
  job.origin = 1;
  job.operations = {{0, 5}};
  job.destination = 1;
  p.jobs = {job};
  RoverSpec rover;
  rover.name = "r1";
  rover.depot = 0;
  rover.load_duration = 2;
  rover.unload_duration = 2;
  rover.energy_per_load = 1;
  rover.energy_per_unload = 1;
  rover.energy_per_metre = 1.0;
  rover.battery_capacity = 100;
  rover.usage_threshold = 0.9;
  rover.initial_level = 100;
  rover.charge_rate = 1;
  p.rovers = {rover};
  const size_t n = p.sites.size();
  p.travel.assign(1, std::vector<std::vector<Time>>(n, std::vector<Time>(n, 0)));
  p.transport_energy.assign(1, std::vector<std::vector<int64_t>>(n, std::vector<int64_t>(n, 0)));
  for (size_t i = 0; i < n; ++i) {
    for (size_t j = 0; j < n; ++j) {
      const auto d = static_cast<int64_t>(std::abs(p.sites[i].x - p.sites[j].x));
      p.travel[0][i][j] = d;
      p.transport_energy[0][i][j] = d;
    }
  }
  return p;
}

TEST(EnergyBoundsTest, BoundsOfOneJobOnALine) {
  const RobotProblem problem = MakeLineProblem();
  ASSERT_EQ(problem.rovers[0].floor(), 10);
  const MissionEnergyBounds bounds = CalcMissionEnergyBounds(problem);
  // Serial: 3 to the store + load 2, 4 to the lab + unload 2 + process 5 + load 2,
  // 4 back + unload 2.
  EXPECT_EQ(bounds.serial_makespan, 24);
  // Two loads and two unloads at 1, plus the tree depot -3- store -4- lab.
  EXPECT_EQ(bounds.min_fleet_energy, 4 + 7);
  // Four arm activities, each after at most the dearest trip (7) and costing at most 1.
  EXPECT_EQ(bounds.max_rover_energy, std::vector<int64_t>{4 * (7 + 1)});
  EXPECT_EQ(bounds.rover_initial_usable, std::vector<int64_t>{90});
  EXPECT_EQ(bounds.fleet_initial_usable, 90);
  EXPECT_EQ(bounds.fleet_charge_rate, 1);
  EXPECT_FALSE(bounds.must_wait_to_recharge());
  EXPECT_TRUE(bounds.never_waits_to_recharge());
}

TEST(EnergyBoundsTest, AnEmptyBatteryWithoutChargeMustWaitToRecharge) {
  RobotProblem problem = MakeLineProblem();
  problem.rovers[0].initial_level = 10;  // at the floor
  problem.rovers[0].charge_rate = 0;
  const MissionEnergyBounds bounds = CalcMissionEnergyBounds(problem);
  EXPECT_EQ(bounds.fleet_initial_usable, 0);
  EXPECT_TRUE(bounds.must_wait_to_recharge());
  EXPECT_FALSE(bounds.never_waits_to_recharge());
}

TEST(EnergyBoundsTest, ThePriceOfLoadsIsTheCheapestRoversAndTheTreeStartsAtAnyDepot) {
  RobotProblem problem = MakeLineProblem();
  RoverSpec dear = problem.rovers[0];
  dear.name = "r2";
  dear.depot = 1;  // at the store
  dear.energy_per_load = 5;
  dear.energy_per_unload = 5;
  problem.rovers.push_back(dear);
  problem.travel.push_back(problem.travel[0]);
  problem.transport_energy.push_back(problem.transport_energy[0]);
  const MissionEnergyBounds bounds = CalcMissionEnergyBounds(problem);
  // Arm 4 x 1; the tree from r2's depot: store -4- lab.
  EXPECT_EQ(bounds.min_fleet_energy, 4 + 4);
  EXPECT_EQ(bounds.max_rover_energy, (std::vector<int64_t>{4 * (7 + 1), 4 * (7 + 5)}));
  EXPECT_EQ(bounds.fleet_initial_usable, 180);
  EXPECT_EQ(bounds.fleet_charge_rate, 2);
}

}  // namespace
}  // namespace roverloop::core
