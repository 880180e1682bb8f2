#include "core/fleet_bound.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "core/esta.h"
#include "core/fleet_solve.h"
#include "core/fms_reader.h"
#include "core/partial_order_schedule.h"
#include "core/random.h"
#include "core/robot_model.h"
#include "core/validator.h"
#include "tests/core/exact_robot_search.h"
#include "tests/core/random_fleet.h"

namespace roverloop::core {
namespace {

using exact::FillTravel;
using fleet_test::MakeRandomProblem;
using fleet_test::MakeRover;

// The bound never exceeds a schedule that satisfies every constraint: the joint plan
// of SolveFleet (checked by the validator) and the ESTA plan of every assignment
// (brute force over assignments), with and without the final delivery, batteries that
// must or need not recharge, capacities 1 and 2. So it never exceeds the optimum.
TEST(FleetLowerBound, NeverExceedsAFeasiblePlanOnTinyFleets) {
  int cases = 0;
  for (uint64_t seed = 1; seed <= 24; ++seed) {
    for (bool final_delivery : {true, false}) {
      const bool energy = seed % 2 == 0;
      const int rovers = seed % 3 == 0 ? 1 : 2;
      const RobotProblem problem = MakeRandomProblem(seed, rovers, 3, 2, {.releases = true, .energy = energy});
      const FleetLowerBound bound = CalcFleetLowerBound(problem, final_delivery);
      EXPECT_EQ(bound.makespan, std::max({bound.job_chain, bound.facility, bound.arm_work, bound.energy,
                                          bound.makespan}));
      FleetSolveOptions options;
      options.seed = seed;
      options.final_delivery = final_delivery;
      options.max_evaluations = 50;
      options.iflat_max_iterations = 300;
      StatusOr<FleetPlan> plan = SolveFleet(problem, options);
      ASSERT_TRUE(plan.ok()) << plan.status().message();
      ASSERT_TRUE(ValidateSchedule(plan->robot.model, plan->schedule).valid) << "seed " << seed;
      EXPECT_LE(bound.makespan, plan->makespan) << "seed " << seed << ", final delivery " << final_delivery;
      std::vector<int> job_rover(problem.jobs.size());
      for (int mask = 0; mask < (1 << (rovers == 1 ? 0 : 3)); ++mask) {
        for (size_t j = 0; j < job_rover.size(); ++j) job_rover[j] = (mask >> j) & 1;
        StatusOr<RobotModel> robot = CompileFleetModel(problem, job_rover, final_delivery);
        ASSERT_TRUE(robot.ok());
        StatusOr<PartialOrderSchedule> pos = PartialOrderSchedule::Make(robot->model);
        ASSERT_TRUE(pos.ok());
        if (!RunEsta(*pos, EstaOptions{}, nullptr).solved) continue;
        ASSERT_TRUE(ValidateSchedule(robot->model, pos->EarliestSchedule()).valid);
        EXPECT_LE(bound.makespan, pos->CalcMakespan()) << "seed " << seed << ", mask " << mask;
        ++cases;
      }
    }
  }
  EXPECT_GT(cases, 100);
}

TEST(FleetLowerBound, MeetsTheOptimumOfTwoRoversOnParallelWork) {
  // Each rover next to its own job: 2 + 2 + 10 + 2 + 2 = 18, which the plan reaches.
  RobotProblem problem;
  problem.sites = {{"west", 0, 0}, {"east", 100, 0}};
  problem.facilities = {{"fw", 0}, {"fe", 1}};
  problem.jobs.push_back({"jw", 0, {{0, 10}}, 0});
  problem.jobs.push_back({"je", 1, {{1, 10}}, 1});
  problem.rovers = {MakeRover("rw", 0), MakeRover("re", 1)};
  FillTravel(problem);
  const FleetLowerBound bound = CalcFleetLowerBound(problem);
  EXPECT_EQ(bound.job_chain, 18);
  EXPECT_EQ(bound.makespan, 18);
}

// Crafted cases where each part beats the trivial bound, the longest job chain.
TEST(FleetLowerBound, ArmWorkDividedAmongRovers) {
  // Ten jobs at one hub, each through its own laboratory there: a chain is 2 + 2 + 1 +
  // 2 + 2 = 9, but the arms have 10 x 8 = 80 of loads and unloads for two rovers: 40.
  RobotProblem problem;
  problem.sites = {{"hub", 0, 0}};
  for (int j = 0; j < 10; ++j) {
    problem.facilities.push_back({"f" + std::to_string(j), 0});
    problem.jobs.push_back({"j" + std::to_string(j), 0, {{j, 1}}, 0});
  }
  problem.rovers = {MakeRover("a", 0), MakeRover("b", 0)};
  FillTravel(problem);
  const FleetLowerBound bound = CalcFleetLowerBound(problem);
  EXPECT_EQ(bound.job_chain, 9);
  EXPECT_EQ(bound.arm_work, 40);
  EXPECT_EQ(bound.makespan, 40);
  // Without the final load and unload: 10 x 4 / 2 = 20.
  EXPECT_EQ(CalcFleetLowerBound(problem, false).arm_work, 20);
}

TEST(FleetLowerBound, LoadedLegsCountOnTheArmsWithCapacityOne) {
  // Four jobs from A to B, 30 m apart, no operation: each leg is driven loaded, 4 x (2 +
  // 30 + 2) = 136 over two rovers = 68; a chain is 34.
  RobotProblem problem;
  problem.sites = {{"A", 0, 0}, {"B", 30, 0}};
  for (int j = 0; j < 4; ++j) problem.jobs.push_back({"j" + std::to_string(j), 0, {}, 1});
  problem.rovers = {MakeRover("a", 0), MakeRover("b", 0)};
  FillTravel(problem);
  EXPECT_EQ(CalcFleetLowerBound(problem).arm_work, 68);
  EXPECT_EQ(CalcFleetLowerBound(problem).job_chain, 34);
  // With capacity 2 a rover may carry two at once: only the loads and unloads count.
  for (RoverSpec& rover : problem.rovers) rover.capacity = 2;
  EXPECT_EQ(CalcFleetLowerBound(problem).arm_work, 8);
}

TEST(FleetLowerBound, FacilityLoad) {
  // Four jobs through one laboratory 10 m away, 20 each: head 2 + 10 + 2 = 14, work 80,
  // tail 2 + 10 + 2 = 14: 108; a chain is 48, the arms 4 x (8 + 20) / 4 rovers = 28.
  RobotProblem problem;
  problem.sites = {{"store", 0, 0}, {"lab", 10, 0}};
  problem.facilities = {{"f", 1}};
  for (int j = 0; j < 4; ++j) problem.jobs.push_back({"j" + std::to_string(j), 0, {{0, 20}}, 0});
  for (int r = 0; r < 4; ++r) problem.rovers.push_back(MakeRover("r" + std::to_string(r), 0));
  FillTravel(problem);
  const FleetLowerBound bound = CalcFleetLowerBound(problem);
  EXPECT_EQ(bound.facility, 108);
  EXPECT_EQ(bound.job_chain, 48);
  EXPECT_EQ(bound.makespan, 108);
  // Ending at the last operation: no tail.
  EXPECT_EQ(CalcFleetLowerBound(problem, false).facility, 94);
}

TEST(FleetLowerBound, EnergyToRecharge) {
  // Two rovers with 10 usable units each (capacity 100, floor 90), loads and unloads of
  // 15, charge 1 per time unit: 6 jobs (a load and an unload each, at one hub) x 30 = 180
  // to consume, 20 in reserve, 160 to charge at 2 per time unit: 80. A chain is 4, the
  // arms 6 x 4 / 2 = 12.
  RobotProblem problem;
  problem.sites = {{"hub", 0, 0}};
  for (int j = 0; j < 6; ++j) problem.jobs.push_back({"j" + std::to_string(j), 0, {}, 0});
  for (const char* name : {"a", "b"}) {
    RoverSpec rover = MakeRover(name, 0);
    rover.energy_per_load = rover.energy_per_unload = 15;
    rover.usage_threshold = 0.1;
    rover.charge_rate = 1;
    problem.rovers.push_back(rover);
  }
  FillTravel(problem);
  const FleetLowerBound bound = CalcFleetLowerBound(problem);
  EXPECT_EQ(bound.energy, 80);
  EXPECT_EQ(bound.job_chain, 4);
  EXPECT_EQ(bound.arm_work, 12);
  EXPECT_EQ(bound.makespan, 80);
}

TEST(FleetLowerBound, BilgeUlusoyEx81IsTheMachineBound) {
  const std::filesystem::path dir = std::filesystem::path(ROVERLOOP_BENCHMARKS_DIR) / "fjspt_bilge_ulusoy";
  if (!std::filesystem::exists(dir)) GTEST_SKIP() << dir << " is not there";
  StatusOr<RobotProblem> problem =
      ReadBilgeUlusoy((dir / "Jobset08.txt").string(), (dir / "Layout1.txt").string(), 2);
  ASSERT_TRUE(problem.ok()) << problem.status().message();
  // 26 + 120 + 15 (fms_reader_test, TwoVehiclesEx81MeetsTheMachineBound).
  EXPECT_EQ(CalcFleetLowerBound(*problem, false).facility, 161);
}

TEST(FleetLowerBound, NothingToBound) {
  RobotProblem problem;
  problem.rovers = {MakeRover("a", 0)};
  EXPECT_EQ(CalcFleetLowerBound(problem).makespan, 0);
}

}  // namespace
}  // namespace roverloop::core
