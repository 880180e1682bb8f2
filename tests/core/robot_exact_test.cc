// The exact reference (exact::ExhaustiveRobotSearch) on a generated family of tiny robot
// problems: 2-3 jobs of 1-2 operations, 2 facilities, capacity 1-3, and a battery that
// is ample (nothing consumes energy), loose (energy is consumed but never binds) or
// tight (the rover must wait to recharge). Every optimum's schedule passes the
// validator on the compiled model; all fifty optima are pinned; Solve and the robot lower
// bound are checked against all fifty and the gap printed.

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <optional>
#include <string>
#include <vector>

#include "core/random.h"
#include "core/robot_model.h"
#include "core/solver.h"
#include "core/validator.h"
#include "tests/core/exact_robot_search.h"

namespace roverloop::core {
namespace {

enum class BatteryKind { kAmple, kLoose, kTight };
const char* BatteryKindName(BatteryKind kind) {
  return kind == BatteryKind::kAmple ? "ample" : kind == BatteryKind::kLoose ? "loose" : "tight";
}

struct TinyInstance {
  RobotProblem problem;
  BatteryKind battery = BatteryKind::kAmple;
  int capacity = 1;
};

// Instance `index` of the family: battery kind index % 3, capacity 1 + (index / 3) % 3;
// 5 sites at integer positions in [0, 8]^2 (s0 the depot, f0 at s1, f1 at s2); 2 jobs
// of 1-2 operations or 3 jobs of 1 (at most 12 arm activities, so that the exhaustive
// search stays well under a second); processing 1-8; loads and unloads of 1.
TinyInstance MakeTinyInstance(int index) {
  Prng prng(Prng::DeriveSeed(2026, static_cast<uint64_t>(index)));
  TinyInstance tiny;
  tiny.battery = static_cast<BatteryKind>(index % 3);
  tiny.capacity = 1 + (index / 3) % 3;
  RobotProblem& problem = tiny.problem;
  problem.name = "tiny" + std::to_string(index);
  for (int s = 0; s < 5; ++s) {
    problem.sites.push_back({"s" + std::to_string(s), static_cast<double>(prng.UniformInt(0, 8)),
                             static_cast<double>(prng.UniformInt(0, 8))});
  }
  problem.facilities = {{"f0", 1}, {"f1", 2}};
  const int jobs = static_cast<int>(prng.UniformInt(2, 3));
  for (int j = 0; j < jobs; ++j) {
    RobotJob job;
    job.name = std::string(1, static_cast<char>('A' + j));
    const int ends[] = {0, 3, 4};
    job.origin = ends[prng.UniformInt(0, 2)];
    job.destination = ends[prng.UniformInt(0, 2)];
    const int ops = jobs == 3 ? 1 : static_cast<int>(prng.UniformInt(1, 2));
    const int first = static_cast<int>(prng.UniformInt(0, 1));
    for (int o = 0; o < ops; ++o) job.operations.push_back({(first + o) % 2, prng.UniformInt(1, 8)});
    problem.jobs.push_back(job);
  }
  RoverSpec rover;
  rover.name = "r0";
  rover.load_duration = 1;
  rover.unload_duration = 1;
  rover.capacity = tiny.capacity;
  rover.battery_capacity = 100;
  rover.usage_threshold = 1.0;
  rover.initial_level = 100;
  if (tiny.battery != BatteryKind::kAmple) {
    rover.energy_per_load = 1;
    rover.energy_per_unload = 1;
    rover.charge_rate = 1;
  }
  if (tiny.battery == BatteryKind::kLoose) {
    // At most 13 trips of at most 12 m and 12 loads and unloads: 168 of 500 usable.
    rover.energy_per_metre = 1.0;
    rover.battery_capacity = 1000;
    rover.usage_threshold = 0.5;
    rover.initial_level = 1000;
  } else if (tiny.battery == BatteryKind::kTight) {
    // Floor 10, 30 usable: a trip costs 2 a metre (at most 23), so the rover recharges.
    rover.energy_per_metre = 2.0;
    rover.battery_capacity = 40;
    rover.usage_threshold = 0.75;
    rover.initial_level = 40;
  }
  problem.rovers.push_back(rover);
  exact::FillTravel(problem);
  return tiny;
}

std::string Describe(const ValidationReport& report) {
  std::string text;
  for (const Violation& v : report.violations) text += v.constraint + ": " + v.message + "\n";
  return text;
}

// The exact optimum of `tiny`, after checking that its schedule passes the validator.
std::optional<Time> CalcCheckedOptimum(const TinyInstance& tiny, const RobotModel& robot) {
  exact::ExhaustiveRobotSearch search(tiny.problem);
  const std::optional<Time> optimum = search.CalcOptimum();
  if (optimum) {
    const Schedule best = search.MakeBestSchedule(robot);
    const ValidationReport report = ValidateSchedule(robot.model, best);
    EXPECT_TRUE(report.valid) << "the exact optimum is not valid:\n" << Describe(report);
    EXPECT_EQ(best.makespan, *optimum);
  }
  return optimum;
}

RobotModel Compile(const RobotProblem& problem) {
  StatusOr<RobotModel> compiled = CompileRobotProblem(problem);
  EXPECT_TRUE(compiled.ok()) << compiled.status().message();
  return std::move(compiled).value();
}

// Optima of all fifty instances (seventeen ample, seventeen loose, sixteen tight),
// produced by the exact reference and checked by the validator.
TEST(RobotExact, PinnedOptimaOfTinyInstances) {
  const Time pinned[50] = {62, 58, 60, 56, 42, 54, 48, 39, 32, 46, 61, 79, 41, 40, 69, 49, 40,
                           42, 66, 53, 49, 47, 39, 42, 39, 33, 51, 67, 27, 58, 35, 31, 61, 47,
                           48, 24, 39, 85, 60, 39, 34, 43, 33, 50, 32, 44, 71, 55, 52, 35};
  for (int index = 0; index < 50; ++index) {
    const TinyInstance tiny = MakeTinyInstance(index);
    SCOPED_TRACE(tiny.problem.name + " " + BatteryKindName(tiny.battery) + " C=" + std::to_string(tiny.capacity));
    const RobotModel robot = Compile(tiny.problem);
    const std::optional<Time> optimum = CalcCheckedOptimum(tiny, robot);
    ASSERT_TRUE(optimum.has_value());
    EXPECT_EQ(*optimum, pinned[index]);
  }
}

// A tight battery is never better than an ample one on the same jobs and layout.
TEST(RobotExact, TightBatteryIsNeverBetterThanAmple) {
  for (int index = 2; index < 50; index += 3) {
    TinyInstance tiny = MakeTinyInstance(index);
    ASSERT_EQ(tiny.battery, BatteryKind::kTight);
    const std::optional<Time> tight = exact::ExhaustiveRobotSearch(tiny.problem).CalcOptimum();
    RoverSpec& rover = tiny.problem.rovers[0];
    rover.energy_per_load = rover.energy_per_unload = 0;
    rover.energy_per_metre = 0.0;
    exact::FillTravel(tiny.problem);
    const std::optional<Time> ample = exact::ExhaustiveRobotSearch(tiny.problem).CalcOptimum();
    ASSERT_TRUE(tight && ample) << tiny.problem.name;
    EXPECT_GE(*tight, *ample) << tiny.problem.name;
  }
}

// Solve on the fifty instances: every schedule valid and at or above the exact optimum,
// within issue 9's target (mean gap at most 2%, none above 10%); the gap (mean and
// worst, by battery kind) is printed for the figures.
TEST(RobotExact, SolveAgainstTheExactOptimumOnFiftyTinyInstances) {
  double sum[3] = {0, 0, 0}, worst[3] = {0, 0, 0};
  int count[3] = {0, 0, 0};
  double bound_sum = 0;
  for (int index = 0; index < 50; ++index) {
    const TinyInstance tiny = MakeTinyInstance(index);
    SCOPED_TRACE(tiny.problem.name);
    const RobotModel robot = Compile(tiny.problem);
    const std::optional<Time> optimum = CalcCheckedOptimum(tiny, robot);
    ASSERT_TRUE(optimum.has_value());
    // The robot lower bound holds against the exact optimum.
    EXPECT_LE(CalcRobotLowerBound(tiny.problem, robot), *optimum);
    bound_sum += static_cast<double>(CalcRobotLowerBound(tiny.problem, robot)) / static_cast<double>(*optimum);
    SolverOptions options;
    options.seed = 7;
    options.iflat.max_fail = 300;
    const SolveResult result = Solve(robot.model, options);
    ASSERT_TRUE(result.found) << result.message;
    const ValidationReport report = ValidateSchedule(robot.model, result.schedule);
    EXPECT_TRUE(report.valid) << Describe(report);
    EXPECT_GE(result.schedule.makespan, *optimum);
    const double gap = 100.0 * static_cast<double>(result.schedule.makespan - *optimum) / static_cast<double>(*optimum);
    const int k = static_cast<int>(tiny.battery);
    sum[k] += gap;
    worst[k] = std::max(worst[k], gap);
    ++count[k];
  }
  double all_sum = 0, all_worst = 0;
  for (int k = 0; k < 3; ++k) {
    std::printf("gap to the exact optimum, %s battery: mean %.2f%%, worst %.2f%% (%d instances)\n",
                BatteryKindName(static_cast<BatteryKind>(k)), sum[k] / count[k], worst[k], count[k]);
    all_sum += sum[k];
    all_worst = std::max(all_worst, worst[k]);
  }
  std::printf("gap to the exact optimum, all 50: mean %.2f%%, worst %.2f%%\n", all_sum / 50, all_worst);
  // Issue 9's target: a mean gap of at most 2%, none above 10%.
  EXPECT_LE(all_sum / 50, 2.0);
  EXPECT_LE(all_worst, 10.0);
  std::printf("robot lower bound / exact optimum, mean over 50: %.3f\n", bound_sum / 50);
}

}  // namespace
}  // namespace roverloop::core
