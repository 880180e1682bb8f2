// The first schedule that scales (core/chaining.h): the serial schedule satisfies the
// whole model (the independent validator says so), and the partial order chained from
// it has an earliest-start schedule that is valid too and starts nothing later.

#include "core/chaining.h"

#include <gtest/gtest.h>

#include <sstream>
#include <string>
#include <vector>

#include "core/job_shop_reader.h"
#include "core/random.h"
#include "core/robot_model.h"
#include "core/setup_job_shop_reader.h"
#include "core/solver.h"
#include "core/validator.h"
#include "tests/core/benchmark_files.h"
#include "tests/core/random_fleet.h"

namespace roverloop::core {
namespace {

std::string Violations(const ValidationReport& report) {
  std::string text;
  for (size_t i = 0; i < report.violations.size() && i < 5; ++i) text += report.violations[i].message + "\n";
  return text;
}

// The serial schedule and its chained partial order, both checked; returns the
// earliest-start makespan of the partial order.
Time ExpectChainsValid(const Model& model, const std::string& what) {
  StatusOr<Schedule> serial = MakeSerialSchedule(model);
  EXPECT_TRUE(serial.ok()) << what << ": " << serial.status().message();
  if (!serial.ok()) return -1;
  const ValidationReport checked = ValidateSchedule(model, *serial);
  EXPECT_TRUE(checked.valid) << what << ": the serial schedule\n" << Violations(checked);
  StatusOr<PartialOrderSchedule> pos = PartialOrderSchedule::Make(model);
  EXPECT_TRUE(pos.ok());
  if (!pos.ok()) return -1;
  const Status chained = ChainSchedule(*serial, *pos, 0.1);
  EXPECT_TRUE(chained.ok()) << what << ": " << chained.message();
  const Schedule earliest = pos->EarliestSchedule();
  const ValidationReport report = ValidateSchedule(model, earliest);
  EXPECT_TRUE(report.valid) << what << ": the chained earliest starts\n" << Violations(report);
  for (size_t a = 0; a < earliest.start.size(); ++a) {
    EXPECT_LE(earliest.start[a], serial->start[a]) << what << ": activity " << a;
  }
  EXPECT_LE(earliest.makespan, serial->makespan) << what;
  EXPECT_LE(pos->network().horizon(), serial->makespan + serial->makespan / 10) << what << ": the horizon is lowered";
  return earliest.makespan;
}

// A random n x m job shop in OR-Library form.
JobShopInstance RandomJobShop(uint64_t seed, int jobs, int machines) {
  Prng prng(seed);
  std::ostringstream text;
  text << jobs << " " << machines << "\n";
  for (int j = 0; j < jobs; ++j) {
    std::vector<int> order(static_cast<size_t>(machines));
    for (int m = 0; m < machines; ++m) order[static_cast<size_t>(m)] = m;
    for (int m = machines - 1; m > 0; --m) std::swap(order[static_cast<size_t>(m)], order[static_cast<size_t>(prng.UniformInt(0, m))]);
    for (int m : order) text << m << " " << prng.UniformInt(1, 99) << " ";
    text << "\n";
  }
  std::istringstream in(text.str());
  return ReadJobShop(in, "random").value();
}

TEST(ChainingTest, JobShops) {
  for (uint64_t seed = 1; seed <= 5; ++seed) {
    ExpectChainsValid(MakeJobShopModel(RandomJobShop(seed, 15, 8)), "15x8 seed " + std::to_string(seed));
  }
  ExpectChainsValid(MakeJobShopModel(RandomJobShop(9, 50, 20)), "50x20");
}

TEST(ChainingTest, Ft10AndAJobShopWithSetups) {
  const std::string dir = benchmark_files::BenchmarksDir();
  SKIP_WITHOUT_BENCHMARKS(dir);
  ExpectChainsValid(MakeJobShopModel(ReadJobShop(dir + "/jsp/instances/ft10").value()), "ft10");
  ExpectChainsValid(MakeJobShopModel(ReadSetupJobShop(dir + "/jsp_sdst/t2-ps05.dat").value()), "t2-ps05");
}

// RCPSP without maximum lags: precedences with lags >= 0 and three cumulative resources.
TEST(ChainingTest, RcpspWithoutMaximumLags) {
  for (uint64_t seed = 1; seed <= 10; ++seed) {
    Prng prng(seed);
    Model model;
    model.name = "rcpsp";
    const int n = 30;
    for (int a = 0; a < n; ++a) model.AddActivity("a" + std::to_string(a), prng.UniformInt(0, 10));
    for (int a = 1; a < n; ++a) {
      for (int k = 0; k < 2; ++k) {
        const ActivityId before = static_cast<ActivityId>(prng.UniformInt(0, a - 1));
        if (prng.Bernoulli(0.5)) model.AddPrecedence(EndOf(before), StartOf(a), prng.UniformInt(0, 3));
      }
    }
    for (int r = 0; r < 3; ++r) {
      CumulativeResource resource{"r" + std::to_string(r), prng.UniformInt(2, 6), {}};
      for (int a = 0; a < n; ++a) {
        const int64_t amount = prng.UniformInt(0, resource.capacity);
        if (amount > 0) resource.uses.push_back({StartOf(a), EndOf(a), amount, ""});
      }
      model.cumulative_resources.push_back(resource);
    }
    ExpectChainsValid(model, "rcpsp seed " + std::to_string(seed));
  }
}

// The robot: battery that binds or not, capacity 1 to 3, releases, several seeds.
TEST(ChainingTest, RobotModelsWithEveryBatteryAndCapacity) {
  for (uint64_t seed = 1; seed <= 6; ++seed) {
    for (bool energy : {false, true}) {
      for (int capacity = 1; capacity <= 3; ++capacity) {
        fleet_test::RandomFleetOptions options;
        options.energy = energy;
        options.releases = seed % 2 == 0;
        RobotProblem problem = fleet_test::MakeRandomProblem(seed, 1, 12, 3, options);
        problem.rovers[0].capacity = capacity;
        if (energy && seed % 3 == 0) problem.rovers[0].initial_level = 30;  // starts low
        const RobotModel robot = CompileRobotProblem(problem).value();
        ExpectChainsValid(robot.model, "robot seed " + std::to_string(seed) + (energy ? " energy" : "") +
                                           " capacity " + std::to_string(capacity));
      }
    }
  }
}

TEST(ChainingTest, TwoRoversShareTheFacilities) {
  for (uint64_t seed = 1; seed <= 4; ++seed) {
    fleet_test::RandomFleetOptions options;
    options.energy = true;
    const RobotProblem problem = fleet_test::MakeRandomProblem(seed, 2, 16, 3, options);
    std::vector<int> job_rover(problem.jobs.size());
    for (size_t j = 0; j < job_rover.size(); ++j) job_rover[j] = static_cast<int>(j % 2);
    ExpectChainsValid(CompileRobotProblem(problem, job_rover).value().model, "two rovers seed " + std::to_string(seed));
  }
}

// A big instance: 2000 jobs on one arm, a few seconds at most (no quadratic step).
TEST(ChainingTest, TwoThousandJobsOnOneArm) {
  fleet_test::RandomFleetOptions options;
  options.energy = true;
  RobotProblem problem = fleet_test::MakeRandomProblem(3, 1, 2000, 4, options);
  problem.rovers[0].capacity = 2;
  const RobotModel robot = CompileRobotProblem(problem).value();
  EXPECT_GT(CalcLargestResource(robot.model), 8000);
  ExpectChainsValid(robot.model, "2000 jobs");
}

// The hand-checked case: two activities on one machine with setups, the second
// released late enough that the gap before it holds the third.
TEST(ChainingTest, AGapIsFilledWithItsSetupsOnBothSides) {
  Model model;
  const ActivityId a = model.AddActivity("a", 2);
  const ActivityId b = model.AddActivity("b", 3);
  const ActivityId c = model.AddActivity("c", 1);
  model.AddPrecedence(kOrigin, StartOf(b), 10);
  model.AddPrecedence(kOrigin, StartOf(c), 1);
  model.unary_resources.push_back({"m", {a, b, c}, {0, 0, 1}, {{0, 2}, {2, 0}}, {}});
  const Schedule serial = MakeSerialSchedule(model).value();
  // a [0, 2); c after a's setup 2 at 4, ends 5, setup 2 to b at 10: it fits before b.
  EXPECT_EQ(serial.start[static_cast<size_t>(a)], 0);
  EXPECT_EQ(serial.start[static_cast<size_t>(c)], 4);
  EXPECT_EQ(serial.start[static_cast<size_t>(b)], 10);
  EXPECT_TRUE(ValidateSchedule(model, serial).valid);
}

// The battery: a load that the level cannot pay waits to recharge, and the chained
// partial order keeps that wait.
TEST(ChainingTest, ALoadWaitsForTheBatteryAndTheChainsKeepTheWait) {
  fleet_test::RandomFleetOptions options;
  options.energy = true;
  RobotProblem problem = fleet_test::MakeRandomProblem(2, 1, 6, 2, options);
  problem.rovers[0].initial_level = 15;
  const RobotModel robot = CompileRobotProblem(problem).value();
  const Schedule serial = MakeSerialSchedule(robot.model).value();
  const Reservoir& battery = robot.model.reservoirs[0];
  Time first_arm = kNoBound;
  for (ActivityId x : robot.model.unary_resources[static_cast<size_t>(robot.arm[0])].activities) {
    first_arm = std::min(first_arm, serial.start[static_cast<size_t>(x)]);
  }
  // 15 - 6 (floor) leaves 9 < a load's 10 (plus the trip): it waits to charge at rate 1.
  EXPECT_GE(first_arm, 1);
  EXPECT_TRUE(ValidateSchedule(robot.model, serial).valid) << Violations(ValidateSchedule(robot.model, serial));
  EXPECT_EQ(battery.floor, 6);
  ExpectChainsValid(robot.model, "low battery");
}

// Maximum lags may defeat the serial schedule; it says why instead of a bad schedule.
TEST(ChainingTest, AMaximumLagItCannotMeetIsAnError) {
  Model model;
  const ActivityId a = model.AddActivity("a", 5);
  const ActivityId b = model.AddActivity("b", 5);
  const ActivityId c = model.AddActivity("c", 1);
  model.unary_resources.push_back({"m", {a, b}, {}, {}, {}});
  // c must start at most 2 after a starts, but only after b ends (b follows a on m).
  model.AddPrecedence(EndOf(b), StartOf(c));
  model.AddConstraint(StartOf(a), StartOf(c), -kNoBound, 2);
  const StatusOr<Schedule> serial = MakeSerialSchedule(model);
  ASSERT_FALSE(serial.ok());
  EXPECT_NE(serial.status().message().find("cannot place 'c'"), std::string::npos) << serial.status().message();
  // The solver then finds what ESTA finds: b before a, c right after b.
  SolverOptions solver;
  solver.chaining_above = 1;
  const SolveResult solved = Solve(model, solver);
  ASSERT_TRUE(solved.found) << solved.message;
  EXPECT_FALSE(solved.first_chained);
  EXPECT_TRUE(ValidateSchedule(model, solved.schedule).valid);
}

// The solver's choice by size is deterministic: above the threshold the first schedule
// is chained, below it ESTA's; both valid, and the chained one is then improved.
TEST(ChainingTest, TheSolverChainsAboveItsSizeThreshold) {
  const Model model = MakeJobShopModel(RandomJobShop(4, 12, 6));
  SolverOptions options;
  options.iflat.max_fail = 50;
  options.local_search = false;
  options.chaining_above = 11;  // every machine has 12 operations
  const SolveResult chained = Solve(model, options);
  ASSERT_TRUE(chained.found);
  EXPECT_TRUE(chained.first_chained);
  EXPECT_TRUE(ValidateSchedule(model, chained.schedule).valid);
  EXPECT_LE(chained.schedule.makespan, chained.first_makespan);
  EXPECT_GT(chained.iterations, 0);
  options.chaining_above = 12;
  const SolveResult esta = Solve(model, options);
  ASSERT_TRUE(esta.found);
  EXPECT_FALSE(esta.first_chained);
  EXPECT_TRUE(ValidateSchedule(model, esta.schedule).valid);
}

// ESTA's first pass capped by work: past the cap, chaining takes over (deterministic).
TEST(ChainingTest, AFirstPassPastItsStepCapFallsBackToChaining) {
  fleet_test::RandomFleetOptions energy;
  energy.energy = true;
  const RobotModel robot = CompileRobotProblem(fleet_test::MakeRandomProblem(5, 1, 20, 3, energy)).value();
  SolverOptions options;
  options.iflat.max_fail = 5;
  options.first_pass_max_steps = 3;
  const SolveResult capped = Solve(robot.model, options);
  ASSERT_TRUE(capped.found) << capped.message;
  EXPECT_TRUE(capped.first_chained);
  EXPECT_TRUE(ValidateSchedule(robot.model, capped.schedule).valid);
  const SolveResult again = Solve(robot.model, options);
  EXPECT_EQ(again.schedule.start, capped.schedule.start) << "the same work gives the same plan";
}

}  // namespace
}  // namespace roverloop::core
