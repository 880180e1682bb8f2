#include <gtest/gtest.h>

#include <cstdlib>
#include <string>
#include <vector>

#include "core/random.h"
#include "core/robot_model.h"
#include "core/solver.h"
#include "core/validator.h"

namespace roverloop::core {
namespace {

// Sites on a line at `xs` (metres), one rover at site 0 driving 1 m per time unit:
// travel |x_i - x_j|, transport energy `energy_per_metre` x |x_i - x_j|. Loads and
// unloads take 5; the battery is ample unless a test changes it.
RobotProblem MakeLineProblem(const std::vector<int>& xs, int64_t energy_per_metre = 0) {
  RobotProblem problem;
  problem.name = "line";
  const size_t n = xs.size();
  problem.travel.assign(1, std::vector<std::vector<Time>>(n, std::vector<Time>(n)));
  problem.transport_energy.assign(1, std::vector<std::vector<int64_t>>(n, std::vector<int64_t>(n)));
  for (size_t i = 0; i < n; ++i) {
    problem.sites.push_back({"s" + std::to_string(i), static_cast<double>(xs[i]), 0.0});
    for (size_t j = 0; j < n; ++j) {
      problem.travel[0][i][j] = std::abs(xs[i] - xs[j]);
      problem.transport_energy[0][i][j] = energy_per_metre * std::abs(xs[i] - xs[j]);
    }
  }
  RoverSpec& rover = problem.rovers.emplace_back();
  rover.name = "r";
  rover.load_duration = 5;
  rover.unload_duration = 5;
  rover.capacity = 1;
  rover.battery_capacity = 1000000;
  rover.initial_level = 1000000;
  rover.charge_rate = 1;
  return problem;
}

void AddJob(RobotProblem& problem, int origin, std::vector<RobotOperation> operations, int destination) {
  problem.jobs.push_back({"j" + std::to_string(problem.jobs.size()), origin, std::move(operations), destination});
}

Time LowerBound(const RobotProblem& problem) {
  StatusOr<RobotModel> robot = CompileRobotProblem(problem);
  EXPECT_TRUE(robot.ok()) << robot.status().message();
  return CalcRobotLowerBound(problem, *robot);
}

// The best makespan Solve finds within a small budget, or -1 without a valid schedule.
Time SolvedMakespan(const RobotProblem& problem, uint64_t seed = 1) {
  StatusOr<RobotModel> robot = CompileRobotProblem(problem);
  EXPECT_TRUE(robot.ok()) << robot.status().message();
  SolverOptions options;
  options.seed = seed;
  options.time_limit_s = 2.0;
  options.iflat.max_fail = 300;
  const SolveResult result = Solve(robot->model, options);
  if (!result.found || !ValidateSchedule(robot->model, result.schedule).valid) return -1;
  return result.schedule.makespan;
}

// Depot at 0, a store at 10, facilities at 30 and -20.
RobotProblem MakeStoreAndTwoFacilities() {
  RobotProblem problem = MakeLineProblem({0, 10, 30, -20});
  problem.facilities = {{"f30", 2}, {"f-20", 3}};
  return problem;
}

TEST(RobotLowerBoundChain, OneJobIsItsChainAndOptimal) {
  RobotProblem problem = MakeStoreAndTwoFacilities();
  AddJob(problem, 1, {{0, 100}}, 1);
  // depot->store 10, L 5, ->f30 20, U 5, P 100, L 5, ->store 20, U 5.
  EXPECT_EQ(LowerBound(problem), 170);
  EXPECT_EQ(SolvedMakespan(problem), 170);
}

TEST(RobotLowerBoundArm, VisitsOfASiteGrowAsTheCapacityShrinks) {
  // Six jobs from the store at 10 to the facility at 30 and back: 24 arm activities of
  // 5, and 12 legs of 20 carried at most C at a time. C = 2: the legs give 240 / 2 =
  // 120 (the visits only 110: 3 to the store, 3 to the facility, entered from the depot
  // or 20 away). C = 3: 240 / 3 = 80 (visits 70). C = 6: the legs give 40, but the
  // store needs two visits (each item is loaded there and comes back to be unloaded)
  // and every visit is left: depot -> store -> f30 -> store, 50, which is optimal.
  const std::vector<std::pair<int, Time>> expected = {{2, 120 + 120}, {3, 120 + 80}, {6, 120 + 50}};
  for (const auto& [capacity, bound] : expected) {
    RobotProblem problem = MakeStoreAndTwoFacilities();
    for (int k = 0; k < 6; ++k) AddJob(problem, 1, {{0, 1}}, 1);
    problem.rovers[0].capacity = capacity;
    EXPECT_EQ(LowerBound(problem), bound) << capacity;
    const Time makespan = SolvedMakespan(problem);
    ASSERT_GT(makespan, 0) << capacity;
    EXPECT_GE(makespan, LowerBound(problem)) << capacity;
    if (capacity == 6) {
      EXPECT_EQ(makespan, 170);
    }
  }
}

TEST(RobotLowerBoundArm, ArmWorkPlusLeastWalk) {
  RobotProblem problem = MakeStoreAndTwoFacilities();
  for (int k = 0; k < 2; ++k) AddJob(problem, 1, {{0, 1}}, 1);
  for (int k = 0; k < 2; ++k) AddJob(problem, 1, {{1, 1}}, 1);
  problem.rovers[0].capacity = 2;
  // 16 arm activities of 5, and a walk that carries 4 legs of 20 and 4 of 30, at most
  // 2 items a trip: 200 / 2 = 100. The visits give 80 (the store twice, from the depot
  // and from f30; each facility once, from the store; the last visit left by no trip),
  // the spanning tree of the line only 50, and the longest chain is 10+5+30+5+1+5+30+5
  // = 91.
  EXPECT_EQ(LowerBound(problem), 16 * 5 + 100);
  Time makespan = SolvedMakespan(problem);
  ASSERT_GT(makespan, 0);
  EXPECT_GE(makespan, 180);
  // With capacity 1 every leg is driven loaded: 2 x (20 + 20) + 2 x (30 + 30).
  problem.rovers[0].capacity = 1;
  EXPECT_EQ(LowerBound(problem), 16 * 5 + 200);
  makespan = SolvedMakespan(problem);
  ASSERT_GT(makespan, 0);
  EXPECT_GE(makespan, 280);
}

TEST(RobotLowerBoundArm, CapacityOneDrivesEveryLegLoaded) {
  RobotProblem problem = MakeStoreAndTwoFacilities();
  for (int k = 0; k < 2; ++k) AddJob(problem, 1, {{0, 1}}, 1);
  // 8 arm activities of 5, and 4 legs of 20 each driven alone; the spanning tree
  // alone would give 40 + 30.
  EXPECT_EQ(LowerBound(problem), 8 * 5 + 4 * 20);
  // With capacity 2 the store needs two visits (load, then unload when the items come
  // back), each left for f30: depot -> store -> f30 -> store, 50.
  problem.rovers[0].capacity = 2;
  EXPECT_EQ(LowerBound(problem), 8 * 5 + 50);
  problem.rovers[0].capacity = 1;
  const Time makespan = SolvedMakespan(problem);
  ASSERT_GT(makespan, 0);
  EXPECT_GE(makespan, 120);
}

TEST(RobotLowerBoundFacility, HeadPlusWorkPlusTail) {
  RobotProblem problem = MakeStoreAndTwoFacilities();
  for (int k = 0; k < 3; ++k) AddJob(problem, 1, {{0, 100}}, 1);
  // Least head 10+5+20+5 = 40, work 300, least tail 5+20+5 = 30.
  EXPECT_EQ(LowerBound(problem), 370);
  const Time makespan = SolvedMakespan(problem);
  ASSERT_GT(makespan, 0);
  EXPECT_GE(makespan, 370);
}

TEST(RobotLowerBoundEnergy, RechargeDominates) {
  RobotProblem problem = MakeStoreAndTwoFacilities();
  AddJob(problem, 1, {{0, 100}}, 1);
  RoverSpec& rover = problem.rovers[0];
  rover.energy_per_load = 100;
  rover.energy_per_unload = 100;
  problem.transport_energy[0] = MakeLineProblem({0, 10, 30, -20}, 1).transport_energy[0];
  rover.capacity = 2;  // the walk bound is then the visits', as counted below
  rover.battery_capacity = 200;
  rover.initial_level = 200;
  rover.charge_rate = 1;
  // Consumed at least 4 x 100 + the walk depot -> store -> f30 -> store of 50 energy
  // (the store is visited twice: the load, then the unload); 200 is there at the start,
  // the other 250 take 250 time units to charge, then the last unload (5). The chain
  // alone gives only 170.
  EXPECT_EQ(LowerBound(problem), 255);
  const Time makespan = SolvedMakespan(problem);
  ASSERT_GT(makespan, 0);
  EXPECT_GE(makespan, 255);
}

TEST(RobotLowerBoundEnergy, AsymmetricTravelUsesTheCheaperDirection) {
  // Two sites: 0 -> 1 takes 3, 1 -> 0 takes 50. A job at site 1 only (origin,
  // destination) with no operation: the arm drives 0 -> 1 once.
  RobotProblem problem = MakeLineProblem({0, 0});
  problem.travel[0] = {{0, 3}, {50, 0}};
  AddJob(problem, 1, {}, 1);
  EXPECT_EQ(LowerBound(problem), 3 + 5 + 5);
  EXPECT_EQ(SolvedMakespan(problem), 13);
}

TEST(RobotLowerBoundProperty, NeverAboveAValidMakespan) {
  int solved = 0;
  for (uint64_t seed = 1; seed <= 24; ++seed) {
    Prng prng(Prng::DeriveSeed(seed, 7));
    std::vector<int> xs;
    const int num_facilities = static_cast<int>(prng.UniformInt(1, 3));
    for (int s = 0; s < 2 + num_facilities; ++s) xs.push_back(static_cast<int>(prng.UniformInt(-50, 50)));
    RobotProblem problem = MakeLineProblem(xs, 1);
    for (int f = 0; f < num_facilities; ++f) problem.facilities.push_back({"f" + std::to_string(f), 2 + f});
    RoverSpec& rover = problem.rovers[0];
    rover.capacity = static_cast<int>(prng.UniformInt(1, 2));
    if (seed % 4 == 0) {
      // As in the FMS data: instantaneous loads and unloads, one item at a time.
      rover.load_duration = 0;
      rover.unload_duration = 0;
      rover.capacity = 1;
    }
    rover.energy_per_load = prng.UniformInt(5, 40);
    rover.energy_per_unload = prng.UniformInt(5, 40);
    rover.battery_capacity = 300;
    rover.initial_level = prng.UniformInt(150, 300);
    rover.charge_rate = prng.UniformInt(1, 3);
    const int num_jobs = static_cast<int>(prng.UniformInt(2, 4));
    for (int j = 0; j < num_jobs; ++j) {
      std::vector<RobotOperation> operations;
      for (int f = 0; f < num_facilities; ++f) {
        if (prng.Bernoulli(0.6)) operations.push_back({f, prng.UniformInt(10, 60)});
      }
      AddJob(problem, 1, operations, static_cast<int>(prng.UniformInt(0, 1)));
    }
    const Time bound = LowerBound(problem);
    const Time makespan = SolvedMakespan(problem, seed);
    if (makespan < 0) continue;
    ++solved;
    EXPECT_GT(bound, 0) << "seed " << seed;
    EXPECT_LE(bound, makespan) << "seed " << seed;
  }
  EXPECT_GE(solved, 18);
}

}  // namespace
}  // namespace roverloop::core
