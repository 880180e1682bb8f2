#include "core/fleet_solve.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <set>
#include <string>
#include <vector>

#include "core/esta.h"
#include "core/partial_order_schedule.h"
#include "core/random.h"
#include "core/robot_model.h"
#include "core/robot_problem.h"
#include "core/validator.h"
#include "tests/core/exact_robot_search.h"
#include "tests/core/random_fleet.h"

namespace roverloop::core {
namespace {

using exact::FillTravel;
using fleet_test::MakeRandomProblem;
using fleet_test::MakeRover;

std::string Describe(const ValidationReport& report) {
  std::string text;
  for (const Violation& v : report.violations) text += v.constraint + ": " + v.message + "\n";
  return text;
}

// The deterministic ESTA makespan of one assignment, written against the public API
// only (CompileRobotProblem and RunEsta); kNoBound when ESTA dead-ends.
Time EstaMakespan(const RobotProblem& problem, const std::vector<int>& job_rover) {
  StatusOr<RobotModel> robot = CompileRobotProblem(problem, job_rover);
  EXPECT_TRUE(robot.ok()) << robot.status().message();
  StatusOr<PartialOrderSchedule> pos = PartialOrderSchedule::Make(robot->model);
  EXPECT_TRUE(pos.ok()) << pos.status().message();
  const EstaResult pass = RunEsta(*pos, EstaOptions{}, nullptr);
  return pass.solved ? pos->CalcMakespan() : kNoBound;
}

FleetSolveOptions SmallOptions(uint64_t seed) {
  FleetSolveOptions options;
  options.seed = seed;
  options.max_evaluations = 200;
  options.iflat_max_iterations = 200;
  options.iflat_max_fail = 50;
  return options;
}

TEST(FleetSolve, JointPlanPassesTheValidatorAndSharesFacilitiesAcrossRovers) {
  int shared = 0;
  for (uint64_t seed = 1; seed <= 8; ++seed) {
    const RobotProblem problem = MakeRandomProblem(seed, 3, 7, 2);
    StatusOr<FleetPlan> plan = SolveFleet(problem, SmallOptions(seed));
    ASSERT_TRUE(plan.ok()) << plan.status().message();
    ASSERT_EQ(plan->job_rover.size(), problem.jobs.size());
    const ValidationReport report = ValidateSchedule(plan->robot.model, plan->schedule);
    EXPECT_TRUE(report.valid) << "seed " << seed << "\n" << Describe(report);
    EXPECT_EQ(report.makespan, plan->makespan);
    EXPECT_LE(plan->makespan, plan->esta_makespan);
    EXPECT_LE(plan->esta_makespan, plan->greedy_makespan);
    EXPECT_EQ(plan->total_completion, CalcTotalCompletion(plan->robot, plan->schedule));
    // The compiled model is the one of the assignment.
    for (size_t a = 0; a < plan->robot.activities.size(); ++a) {
      const RobotActivity& activity = plan->robot.activities[a];
      if (activity.rover >= 0) {
        EXPECT_EQ(activity.rover, plan->job_rover[static_cast<size_t>(activity.job)]);
      }
    }
    // No facility processes two items at once, whichever rovers brought them: checked
    // here directly on the P intervals, besides the validator.
    for (size_t f = 0; f < problem.facilities.size(); ++f) {
      std::vector<std::pair<Time, Time>> intervals;
      std::set<int> rovers;
      for (size_t a = 0; a < plan->robot.activities.size(); ++a) {
        const RobotActivity& activity = plan->robot.activities[a];
        if (activity.kind != RobotActivityKind::kProcess || activity.facility != static_cast<int>(f)) continue;
        const Time start = plan->schedule.start[a];
        intervals.push_back({start, start + plan->robot.model.activities[a].duration});
        rovers.insert(plan->job_rover[static_cast<size_t>(activity.job)]);
      }
      std::sort(intervals.begin(), intervals.end());
      for (size_t i = 1; i < intervals.size(); ++i) {
        EXPECT_LE(intervals[i - 1].second, intervals[i].first) << "seed " << seed << ", facility " << f;
      }
      shared += rovers.size() > 1;
    }
  }
  // The property is exercised: items of several rovers meet at some facility.
  EXPECT_GT(shared, 4);
}

TEST(FleetSolve, FindsTheBruteForceBestAssignmentOnTinyFleets) {
  int improved_on_greedy = 0;
  for (uint64_t seed = 1; seed <= 12; ++seed) {
    const int jobs = seed % 2 == 0 ? 4 : 3;
    RobotProblem problem = MakeRandomProblem(100 + seed, 2, jobs, 2);
    // Half of them with interchangeable rovers (one depot), whose symmetry the search
    // prunes.
    if (seed > 6) problem.rovers[1].depot = 0;
    Time best = kNoBound;
    std::vector<int> job_rover(static_cast<size_t>(jobs));
    for (int mask = 0; mask < (1 << jobs); ++mask) {
      for (int j = 0; j < jobs; ++j) job_rover[static_cast<size_t>(j)] = (mask >> j) & 1;
      best = std::min(best, EstaMakespan(problem, job_rover));
    }
    ASSERT_LT(best, kNoBound);
    FleetSolveOptions options = SmallOptions(seed);
    options.iflat_max_iterations = 0;
    StatusOr<FleetPlan> plan = SolveFleet(problem, options);
    ASSERT_TRUE(plan.ok()) << plan.status().message();
    EXPECT_EQ(plan->esta_makespan, best) << "seed " << seed;
    EXPECT_EQ(plan->makespan, best) << "seed " << seed;
    EXPECT_EQ(EstaMakespan(problem, plan->job_rover), best) << "seed " << seed;
    improved_on_greedy += plan->greedy_makespan > best;
  }
  // The local search, not the greedy insertion alone, finds these.
  EXPECT_GE(improved_on_greedy, 5);
}

TEST(FleetSolve, TheSameSeedGivesTheSamePlan) {
  const RobotProblem problem = MakeRandomProblem(42, 3, 8, 3);
  StatusOr<FleetPlan> a = SolveFleet(problem, SmallOptions(5));
  StatusOr<FleetPlan> b = SolveFleet(problem, SmallOptions(5));
  ASSERT_TRUE(a.ok() && b.ok());
  EXPECT_EQ(a->job_rover, b->job_rover);
  EXPECT_EQ(a->schedule.start, b->schedule.start);
  EXPECT_EQ(a->makespan, b->makespan);
  EXPECT_EQ(a->evaluations, b->evaluations);
}

TEST(FleetSolve, TwoRoversBeatOneOnParallelWork) {
  // Two jobs at opposite ends of the map, each rover next to one of them.
  RobotProblem problem;
  problem.sites = {{"west", 0, 0}, {"east", 100, 0}};
  problem.facilities = {{"fw", 0}, {"fe", 1}};
  problem.jobs.push_back({"jw", 0, {{0, 10}}, 0});
  problem.jobs.push_back({"je", 1, {{1, 10}}, 1});
  problem.rovers = {MakeRover("rw", 0), MakeRover("re", 1)};
  FillTravel(problem);
  StatusOr<FleetPlan> plan = SolveFleet(problem, SmallOptions(1));
  ASSERT_TRUE(plan.ok()) << plan.status().message();
  // Each rover serves the job at its own site: load 2, unload 2, process 10, load 2, unload 2.
  EXPECT_EQ(plan->job_rover, (std::vector<int>{0, 1}));
  EXPECT_EQ(plan->makespan, 18);
  EXPECT_EQ(plan->total_completion, 36);
  EXPECT_EQ(plan->rover_makespan, (std::vector<Time>{18, 18}));
}

TEST(FleetSolve, WithoutFinalDeliveryTheMakespanIsTheLastOperation) {
  // One job from the station through a machine 3 away and back: with the delivery,
  // 3 + 5 + 3 = 11; without it, the last operation ends at 8.
  RobotProblem problem;
  problem.sites = {{"LU", 0, 0}, {"M1", 3, 0}};
  problem.facilities = {{"M1", 1}};
  problem.jobs.push_back({"J1", 0, {{0, 5}}, 0});
  RoverSpec agv = MakeRover("agv", 0);
  agv.load_duration = 0;
  agv.unload_duration = 0;
  problem.rovers = {agv};
  FillTravel(problem);
  FleetSolveOptions options = SmallOptions(1);
  StatusOr<FleetPlan> carried = SolveFleet(problem, options);
  ASSERT_TRUE(carried.ok()) << carried.status().message();
  EXPECT_EQ(carried->makespan, 11);
  options.final_delivery = false;
  StatusOr<FleetPlan> last = SolveFleet(problem, options);
  ASSERT_TRUE(last.ok()) << last.status().message();
  EXPECT_EQ(last->makespan, 8);
  EXPECT_TRUE(ValidateSchedule(last->robot.model, last->schedule).valid);
  // The final load and unload are off the arm and the capacity.
  const Model& model = last->robot.model;
  EXPECT_EQ(model.unary_resources[static_cast<size_t>(last->robot.arm[0])].activities.size(), 2u);
  EXPECT_EQ(model.cumulative_resources[static_cast<size_t>(last->robot.capacity[0])].uses.size(), 1u);
}

TEST(FleetSolve, WithoutFinalDeliveryTheArmIsFreeForTheNextJob) {
  // Two jobs through M1 (3 away, 5 each) and one vehicle: the vehicle carries J1 there
  // (3), comes back for J2 (6), takes it (9); M1 runs J1 over [3, 8) and J2 over [9, 14).
  // With deliveries, J1 must also be brought back: at least 9 + 5 + 3 = 17 and more.
  RobotProblem problem;
  problem.sites = {{"LU", 0, 0}, {"M1", 3, 0}};
  problem.facilities = {{"M1", 1}};
  problem.jobs.push_back({"J1", 0, {{0, 5}}, 0});
  problem.jobs.push_back({"J2", 0, {{0, 5}}, 0});
  RoverSpec agv = MakeRover("agv", 0);
  agv.load_duration = 0;
  agv.unload_duration = 0;
  problem.rovers = {agv};
  FillTravel(problem);
  FleetSolveOptions options = SmallOptions(1);
  options.final_delivery = false;
  StatusOr<FleetPlan> plan = SolveFleet(problem, options);
  ASSERT_TRUE(plan.ok()) << plan.status().message();
  EXPECT_EQ(plan->makespan, 14);
}

TEST(FleetSolve, AProblemWithoutJobsHasAnEmptyPlan) {
  RobotProblem problem = MakeRandomProblem(3, 2, 1, 1);
  problem.jobs.clear();
  StatusOr<FleetPlan> plan = SolveFleet(problem, SmallOptions(1));
  ASSERT_TRUE(plan.ok()) << plan.status().message();
  EXPECT_EQ(plan->makespan, 0);
  EXPECT_TRUE(plan->job_rover.empty());
  EXPECT_EQ(plan->rover_makespan, (std::vector<Time>{0, 0}));
}

TEST(FleetSolve, BadOptionsAndProblemsAreErrors) {
  const RobotProblem problem = MakeRandomProblem(3, 2, 2, 1);
  FleetSolveOptions options;
  options.max_evaluations = -1;
  options.iflat_candidates = 0;
  StatusOr<FleetPlan> plan = SolveFleet(problem, options);
  ASSERT_FALSE(plan.ok());
  EXPECT_EQ(plan.status().message(),
            "fleet solve options: max_evaluations = -1: must be >= 0; iflat_candidates = 0: must be >= 1");
  RobotProblem no_rover = problem;
  no_rover.rovers.clear();
  plan = SolveFleet(no_rover, FleetSolveOptions{});
  ASSERT_FALSE(plan.ok());
  EXPECT_EQ(plan.status().message(), "the problem has no rover: add one");
}

}  // namespace
}  // namespace roverloop::core
