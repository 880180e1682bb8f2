// The exact reference (exact::ExhaustiveRobotSearch) on generated families of tiny robot
// problems: 2-3 jobs of 1-2 operations, 2 facilities, capacity 1-3, and a battery that
// is ample (nothing consumes energy), loose (energy is consumed but never binds) or
// tight (the rover must wait to recharge). Three families of fifty, each from its own
// seed. Every optimum's schedule passes the validator on the compiled model; all 150
// optima are pinned; Solve and the robot lower bound are checked against each of them
// and the gaps and ratios printed.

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

// Instance `index` of the family drawn from `family_seed`: battery kind index % 3, capacity 1 + (index / 3) % 3;
// 5 sites at integer positions in [0, 8]^2 (s0 the depot, f0 at s1, f1 at s2); 2 jobs
// of 1-2 operations or 3 jobs of 1 (at most 12 arm activities, so that the exhaustive
// search stays well under a second); processing 1-8; loads and unloads of 1.
TinyInstance MakeTinyInstance(uint64_t family_seed, int index) {
  Prng prng(Prng::DeriveSeed(family_seed, static_cast<uint64_t>(index)));
  TinyInstance tiny;
  tiny.battery = static_cast<BatteryKind>(index % 3);
  tiny.capacity = 1 + (index / 3) % 3;
  RobotProblem& problem = tiny.problem;
  problem.name = "tiny" + std::to_string(family_seed) + "-" + std::to_string(index);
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

// The three families of fifty: the first is the one the figures of issue 9 started
// from; the other two check that what holds there is not the luck of one draw.
constexpr uint64_t kFamilySeeds[3] = {2026, 2027, 2028};

// Optima of all fifty instances of each family (seventeen ample, seventeen loose,
// sixteen tight), produced by the exact reference and checked by the validator.
TEST(RobotExact, PinnedOptimaOfTinyInstances) {
  const Time pinned[3][50] = {
      {62, 58, 60, 56, 42, 54, 48, 39, 32, 46, 61, 79, 41, 40, 69, 49, 40, 42, 66, 53, 49, 47, 39, 42, 39,
       33, 51, 67, 27, 58, 35, 31, 61, 47, 48, 24, 39, 85, 60, 39, 34, 43, 33, 50, 32, 44, 71, 55, 52, 35},
      {34, 67, 62, 39, 44, 42, 47, 44, 36, 55, 37, 44, 30, 49, 34, 27, 43, 68, 58, 46, 65, 43, 45, 36, 39,
       44, 62, 58, 51, 70, 42, 45, 47, 45, 53, 47, 38, 34, 57, 45, 46, 46, 30, 44, 40, 46, 82, 81, 30, 39},
      {65, 29, 86, 46, 37, 37, 38, 42, 44, 77, 44, 56, 39, 42, 32, 48, 32, 37, 80, 49, 67, 48, 31, 35, 40,
       39, 38, 58, 48, 61, 57, 34, 47, 49, 41, 44, 58, 55, 67, 48, 47, 48, 39, 41, 39, 40, 42, 102, 52, 24}};
  for (int family = 0; family < 3; ++family) {
    for (int index = 0; index < 50; ++index) {
      const TinyInstance tiny = MakeTinyInstance(kFamilySeeds[family], index);
      SCOPED_TRACE(tiny.problem.name + " " + BatteryKindName(tiny.battery) + " C=" + std::to_string(tiny.capacity));
      const RobotModel robot = Compile(tiny.problem);
      const std::optional<Time> optimum = CalcCheckedOptimum(tiny, robot);
      ASSERT_TRUE(optimum.has_value());
      EXPECT_EQ(*optimum, pinned[family][index]);
    }
  }
}

// A tight battery is never better than an ample one on the same jobs and layout.
TEST(RobotExact, TightBatteryIsNeverBetterThanAmple) {
  for (int index = 2; index < 50; index += 3) {
    TinyInstance tiny = MakeTinyInstance(kFamilySeeds[0], index);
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

// Solve on the fifty instances of each family: every schedule valid and at or above
// the exact optimum and the robot lower bound, the bound never above the optimum, and
// the mean gap within issue 9's target (at most 2%) and no gap above its 10%, on each
// family. The gap (mean and worst, by battery kind) and the bound's ratio to the
// optimum (by battery kind and capacity) are printed for the figures.
void CheckSolveAgainstTheExactOptimum(uint64_t family_seed) {
  double sum[3] = {0, 0, 0}, worst[3] = {0, 0, 0};
  int count[3] = {0, 0, 0};
  double bound_sum[3][3] = {}, bound_all = 0;
  int bound_count[3][3] = {};
  for (int index = 0; index < 50; ++index) {
    const TinyInstance tiny = MakeTinyInstance(family_seed, index);
    SCOPED_TRACE(tiny.problem.name);
    const RobotModel robot = Compile(tiny.problem);
    const std::optional<Time> optimum = CalcCheckedOptimum(tiny, robot);
    ASSERT_TRUE(optimum.has_value());
    const Time bound = CalcRobotLowerBound(tiny.problem, robot);
    EXPECT_LE(bound, *optimum);
    const int k = static_cast<int>(tiny.battery);
    const double ratio = static_cast<double>(bound) / static_cast<double>(*optimum);
    bound_sum[k][tiny.capacity - 1] += ratio;
    ++bound_count[k][tiny.capacity - 1];
    bound_all += ratio;
    SolverOptions options;
    options.seed = 7;
    options.iflat.max_fail = 300;
    const SolveResult result = Solve(robot.model, options);
    ASSERT_TRUE(result.found) << result.message;
    const ValidationReport report = ValidateSchedule(robot.model, result.schedule);
    EXPECT_TRUE(report.valid) << Describe(report);
    EXPECT_GE(result.schedule.makespan, *optimum);
    EXPECT_GE(result.schedule.makespan, bound);
    const double gap = 100.0 * static_cast<double>(result.schedule.makespan - *optimum) / static_cast<double>(*optimum);
    sum[k] += gap;
    worst[k] = std::max(worst[k], gap);
    ++count[k];
  }
  double all_sum = 0, all_worst = 0;
  for (int k = 0; k < 3; ++k) {
    std::printf("family %llu: gap to the exact optimum, %s battery: mean %.2f%%, worst %.2f%% (%d instances)\n",
                static_cast<unsigned long long>(family_seed), BatteryKindName(static_cast<BatteryKind>(k)),
                sum[k] / count[k], worst[k], count[k]);
    all_sum += sum[k];
    all_worst = std::max(all_worst, worst[k]);
  }
  std::printf("family %llu: gap to the exact optimum, all 50: mean %.2f%%, worst %.2f%%\n",
              static_cast<unsigned long long>(family_seed), all_sum / 50, all_worst);
  EXPECT_LE(all_sum / 50, 2.0);
  EXPECT_LE(all_worst, 10.0);
  for (int k = 0; k < 3; ++k) {
    for (int c = 0; c < 3; ++c) {
      std::printf("family %llu: robot lower bound / exact optimum, %s C=%d: mean %.3f (%d instances)\n",
                  static_cast<unsigned long long>(family_seed), BatteryKindName(static_cast<BatteryKind>(k)), c + 1,
                  bound_sum[k][c] / bound_count[k][c], bound_count[k][c]);
    }
  }
  std::printf("family %llu: robot lower bound / exact optimum, mean over 50: %.3f\n",
              static_cast<unsigned long long>(family_seed), bound_all / 50);
}

TEST(RobotExact, SolveAgainstTheExactOptimumFamily2026) { CheckSolveAgainstTheExactOptimum(kFamilySeeds[0]); }
TEST(RobotExact, SolveAgainstTheExactOptimumFamily2027) { CheckSolveAgainstTheExactOptimum(kFamilySeeds[1]); }
TEST(RobotExact, SolveAgainstTheExactOptimumFamily2028) { CheckSolveAgainstTheExactOptimum(kFamilySeeds[2]); }

// IFLAT alone (no restarts), with and without arm moves (IflatOptions::
// arm_move_probability) on the 150 instances: relaxations re-flatten into orders ESTA
// ranked by slack, blind to the battery, and on a third of them never reach the
// optimum (101 of 150 at seed 7); arm moves, each scheduled by ESTA from a whole arm
// order, reach it on 141. Every schedule is valid.
TEST(RobotExact, ArmMovesReachTheOptimumWhereRelaxationsStall) {
  int at_optimum[2] = {0, 0};
  for (int family = 0; family < 3; ++family) {
    for (int index = 0; index < 50; ++index) {
      const TinyInstance tiny = MakeTinyInstance(kFamilySeeds[family], index);
      SCOPED_TRACE(tiny.problem.name);
      const RobotModel robot = Compile(tiny.problem);
      const std::optional<Time> optimum = exact::ExhaustiveRobotSearch(tiny.problem).CalcOptimum();
      ASSERT_TRUE(optimum.has_value());
      for (int moves = 0; moves < 2; ++moves) {
        IflatOptions options;
        options.seed = 7;
        options.max_fail = 300;
        options.arm_move_probability = moves ? 0.3 : 0.0;
        options.energy_bound_arm_move_probability = moves ? 0.5 : 0.0;
        const SolveResult result = SolveIflat(robot.model, options);
        ASSERT_TRUE(result.found) << result.message;
        EXPECT_TRUE(ValidateSchedule(robot.model, result.schedule).valid);
        EXPECT_GE(result.schedule.makespan, *optimum);
        if (result.schedule.makespan == *optimum) ++at_optimum[moves];
      }
    }
  }
  std::printf("IFLAT without restarts, at the exact optimum: %d of 150 without arm moves, %d with\n",
              at_optimum[0], at_optimum[1]);
  EXPECT_GE(at_optimum[1], 135);
  EXPECT_GT(at_optimum[1], at_optimum[0] + 20);
}

}  // namespace
}  // namespace roverloop::core
