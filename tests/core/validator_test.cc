#include "core/validator.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <limits>
#include <string>
#include <vector>

#include "core/benchmark_readers.h"

namespace roverloop::core {
namespace {

// The messages of `report`, to compare as a whole.
std::vector<std::string> Messages(const ValidationReport& report) {
  std::vector<std::string> messages;
  for (const Violation& v : report.violations) messages.push_back(v.message);
  return messages;
}

Schedule MakeSchedule(const Model& model, std::vector<Time> start) {
  Schedule schedule;
  schedule.start = std::move(start);
  schedule.makespan = CalcMakespan(model, schedule.start);
  return schedule;
}

// Every job after the previous one, each operation right after the previous one,
// from `first` on, leaving `gap` between consecutive operations.
Schedule JobsOneAfterAnother(const Model& model, Time first, Time gap) {
  std::vector<Time> start;
  Time t = first;
  for (const Activity& a : model.activities) {
    start.push_back(t);
    t += a.duration + gap;
  }
  return MakeSchedule(model, std::move(start));
}

std::string BenchmarksDir() {
  const std::string dir = ROVERLOOP_BENCHMARKS_DIR;
  std::error_code error;
  return std::filesystem::is_directory(dir, error) ? dir : "";
}

// ---------------------------------------------------------------------------------
// Valid schedules are accepted.

TEST(ValidatorValid, EmptyModel) {
  const ValidationReport report = ValidateSchedule(Model(), Schedule());
  EXPECT_TRUE(report.valid);
  EXPECT_EQ(report.makespan, 0);
  EXPECT_TRUE(report.violations.empty());
}

TEST(ValidatorValid, Ft06JobsOneAfterAnother) {
  const std::string dir = BenchmarksDir();
  if (dir.empty()) GTEST_SKIP() << "benchmark folder " << ROVERLOOP_BENCHMARKS_DIR << " is missing";
  StatusOr<JobShopInstance> ft06 = ReadJobShop(dir + "/jsp/instances/ft06");
  ASSERT_TRUE(ft06.ok()) << ft06.status().message();
  const Model model = MakeJobShopModel(*ft06);
  const ValidationReport report = ValidateSchedule(model, JobsOneAfterAnother(model, 0, 0));
  EXPECT_TRUE(report.valid) << ::testing::PrintToString(Messages(report));
  EXPECT_EQ(report.makespan, 197);
}

TEST(ValidatorValid, SetupJobShopNeedsTheSetupGaps) {
  const std::string dir = BenchmarksDir();
  if (dir.empty()) GTEST_SKIP() << "benchmark folder " << ROVERLOOP_BENCHMARKS_DIR << " is missing";
  StatusOr<JobShopInstance> t2 = ReadSetupJobShop(dir + "/jsp_sdst/t2-ps05.dat");
  ASSERT_TRUE(t2.ok()) << t2.status().message();
  const Model model = MakeJobShopModel(*t2);
  // The largest initial setup is 50 and the largest setup 40.
  const ValidationReport with_gaps = ValidateSchedule(model, JobsOneAfterAnother(model, 50, 40));
  EXPECT_TRUE(with_gaps.valid) << ::testing::PrintToString(Messages(with_gaps));
  const ValidationReport without = ValidateSchedule(model, JobsOneAfterAnother(model, 50, 0));
  EXPECT_FALSE(without.valid);
  const ValidationReport too_early = ValidateSchedule(model, JobsOneAfterAnother(model, 0, 40));
  EXPECT_FALSE(too_early.valid);
}

TEST(ValidatorValid, TouchingIntervalsDoNotOverlap) {
  Model model;
  const ActivityId a = model.AddActivity("a", 3);
  const ActivityId b = model.AddActivity("b", 2);
  const ActivityId z = model.AddActivity("z", 0);
  model.unary_resources.push_back({"m", {a, b, z}, {}, {}, {}});
  model.cumulative_resources.push_back(
      {"r", 1, {{StartOf(a), EndOf(a), 1, ""}, {StartOf(b), EndOf(b), 1, ""}}});
  // a [0, 3), b [3, 5), z [3, 3): z sits between them.
  EXPECT_TRUE(ValidateSchedule(model, MakeSchedule(model, {0, 3, 3})).valid);
  // z at 1 is strictly inside a.
  EXPECT_EQ(Messages(ValidateSchedule(model, MakeSchedule(model, {0, 3, 1}))),
            std::vector<std::string>{"unary 'm': a [0, 3) overlaps z [1, 1)"});
}

TEST(ValidatorValid, PointName) {
  Model model;
  model.AddActivity("a1", 2);
  model.AddActivity("", 2);
  EXPECT_EQ(PointName(model, kOrigin), "origin");
  EXPECT_EQ(PointName(model, StartOf(0)), "a1.start");
  EXPECT_EQ(PointName(model, EndOf(0)), "a1.end");
  EXPECT_EQ(PointName(model, EndOf(1)), "activity 1.end");
  EXPECT_EQ(PointName(model, 99), "point 99");
}

// ---------------------------------------------------------------------------------
// One test per kind of violation.

TEST(ValidatorTemporal, LowerBound) {
  Model model;
  const ActivityId a1 = model.AddActivity("a1", 2);
  const ActivityId a2 = model.AddActivity("a2", 3);
  model.AddConstraint(StartOf(a1), StartOf(a2), 5, 10);
  EXPECT_TRUE(ValidateSchedule(model, MakeSchedule(model, {1, 6})).valid);
  const ValidationReport report = ValidateSchedule(model, MakeSchedule(model, {1, 4}));
  EXPECT_FALSE(report.valid);
  ASSERT_EQ(report.violations.size(), 1u);
  EXPECT_EQ(report.violations[0].constraint, "temporal[0]");
  EXPECT_EQ(report.violations[0].message,
            "temporal: 5 <= t(a2.start) - t(a1.start) <= 10 violated: 3");
}

TEST(ValidatorTemporal, UpperBound) {
  Model model;
  const ActivityId a1 = model.AddActivity("a1", 2);
  const ActivityId a2 = model.AddActivity("a2", 3);
  model.AddConstraint(StartOf(a1), StartOf(a2), 5, 10);
  model.AddConstraint(kOrigin, EndOf(a2), -kNoBound, 20);  // a2 ends by 20 at the latest
  const ValidationReport report = ValidateSchedule(model, MakeSchedule(model, {1, 19}));
  EXPECT_FALSE(report.valid);
  EXPECT_EQ(Messages(report),
            (std::vector<std::string>{"temporal: 5 <= t(a2.start) - t(a1.start) <= 10 violated: 18",
                                      "temporal: t(a2.end) - t(origin) <= 20 violated: 22"}));
}

TEST(ValidatorTemporal, PrecedenceUsesEndTimes) {
  Model model;
  const ActivityId a1 = model.AddActivity("a1", 4);
  const ActivityId a2 = model.AddActivity("a2", 3);
  model.AddPrecedence(EndOf(a1), StartOf(a2), 1);
  EXPECT_TRUE(ValidateSchedule(model, MakeSchedule(model, {0, 5})).valid);
  const ValidationReport report = ValidateSchedule(model, MakeSchedule(model, {0, 4}));
  EXPECT_FALSE(report.valid);
  EXPECT_EQ(Messages(report),
            std::vector<std::string>{"temporal: 1 <= t(a2.start) - t(a1.end) violated: 0"});
}

TEST(ValidatorUnary, Overlap) {
  Model model;
  const ActivityId x = model.AddActivity("j4.o2", 6);
  const ActivityId y = model.AddActivity("j0.o1", 6);
  model.unary_resources.push_back({"m2", {x, y}, {}, {}, {}});
  EXPECT_TRUE(ValidateSchedule(model, MakeSchedule(model, {9, 3})).valid);
  const ValidationReport report = ValidateSchedule(model, MakeSchedule(model, {5, 3}));
  EXPECT_FALSE(report.valid);
  ASSERT_EQ(report.violations.size(), 1u);
  EXPECT_EQ(report.violations[0].constraint, "unary 'm2'");
  EXPECT_EQ(report.violations[0].message, "unary 'm2': j0.o1 [3, 9) overlaps j4.o2 [5, 11)");
}

// m1 with class 0 (j1.o0) and class 1 (j2.o3); setup 0 -> 1 is 10, 1 -> 0 is 0.
Model SetupModel(std::vector<Time> initial_setup) {
  Model model;
  const ActivityId x = model.AddActivity("j1.o0", 8);
  const ActivityId y = model.AddActivity("j2.o3", 2);
  model.unary_resources.push_back({"m1", {x, y}, {0, 1}, {{0, 10}, {0, 0}}, initial_setup});
  return model;
}

TEST(ValidatorUnary, Setup) {
  const Model model = SetupModel({});
  EXPECT_TRUE(ValidateSchedule(model, MakeSchedule(model, {0, 18})).valid);
  // The other order needs no setup: the matrix is asymmetric.
  EXPECT_TRUE(ValidateSchedule(model, MakeSchedule(model, {2, 0})).valid);
  const ValidationReport report = ValidateSchedule(model, MakeSchedule(model, {0, 15}));
  EXPECT_FALSE(report.valid);
  ASSERT_EQ(report.violations.size(), 1u);
  EXPECT_EQ(report.violations[0].constraint, "unary 'm1'");
  EXPECT_EQ(report.violations[0].message,
            "setup on 'm1': j1.o0 ends 8, setup 10, but j2.o3 starts 15");
}

TEST(ValidatorUnary, InitialSetup) {
  const Model model = SetupModel({5, 30});
  EXPECT_TRUE(ValidateSchedule(model, MakeSchedule(model, {5, 30})).valid);
  // j2.o3 is not first on m1, yet it still needs its initial setup (the setup from
  // the resource's initial state bounds every activity of the class).
  const ValidationReport report = ValidateSchedule(model, MakeSchedule(model, {5, 23}));
  EXPECT_FALSE(report.valid);
  EXPECT_EQ(Messages(report),
            (std::vector<std::string>{
                "initial setup on 'm1': j2.o3 starts 23, but its class 1 needs an initial "
                "setup of 30"}));
  EXPECT_EQ(Messages(ValidateSchedule(model, MakeSchedule(model, {4, 30}))),
            (std::vector<std::string>{
                "initial setup on 'm1': j1.o0 starts 4, but its class 0 needs an initial "
                "setup of 5"}));
}

TEST(ValidatorCumulative, OverCapacityWithAUseSpanningTwoActivities) {
  Model model;
  const ActivityId load = model.AddActivity("L0", 2);
  const ActivityId unload = model.AddActivity("U1", 2);
  const ActivityId other = model.AddActivity("X", 1);
  // The leg holds a unit from the start of L0 to the end of U1, X holds one of its own.
  model.cumulative_resources.push_back(
      {"carry", 1, {{StartOf(load), EndOf(unload), 1, ""}, {StartOf(other), EndOf(other), 1, ""}}});
  // L0 [0, 2), U1 [5, 7), X [3, 4): X overlaps neither activity, but it overlaps the leg.
  const ValidationReport report = ValidateSchedule(model, MakeSchedule(model, {0, 5, 3}));
  EXPECT_FALSE(report.valid);
  ASSERT_EQ(report.violations.size(), 1u);
  EXPECT_EQ(report.violations[0].constraint, "cumulative 'carry'");
  EXPECT_EQ(report.violations[0].message,
            "cumulative 'carry' at t=3: demand 2 > capacity 1 (L0.start..U1.end, X)");
  // X right when the leg ends is fine: uses are half-open.
  EXPECT_TRUE(ValidateSchedule(model, MakeSchedule(model, {0, 5, 7})).valid);
}

TEST(ValidatorCumulative, OverCapacityNamesTheHolders) {
  Model model;
  for (int i = 0; i < 9; ++i) model.AddActivity("a" + std::to_string(i), 4);
  CumulativeResource r0{"r0", 5, {}};
  for (ActivityId a : {3, 5, 8}) r0.uses.push_back({StartOf(a), EndOf(a), a == 3 ? 3 : 2, ""});
  r0.uses.push_back({StartOf(1), EndOf(1), 5, "the big one"});
  model.cumulative_resources.push_back(r0);
  std::vector<Time> start(9, 0);
  start[1] = 16;  // alone
  start[3] = 12;
  start[5] = 10;
  start[8] = 12;
  const ValidationReport report = ValidateSchedule(model, MakeSchedule(model, start));
  EXPECT_EQ(Messages(report), std::vector<std::string>{
                                  "cumulative 'r0' at t=12: demand 7 > capacity 5 (a3, a5, a8)"});
  start[1] = 15;
  EXPECT_EQ(ValidateSchedule(model, MakeSchedule(model, start)).violations.back().message,
            "cumulative 'r0' at t=15: demand 10 > capacity 5 (a3, a8, the big one)");
}

// A battery: initial 30, floor 20, no charging.
Model BatteryModel(int64_t ceiling, int64_t rate) {
  Model model;
  const ActivityId l1 = model.AddActivity("L1", 5);
  const ActivityId l2 = model.AddActivity("L2", 5);
  model.reservoirs.push_back({"battery", 30, 20, ceiling, rate, {}, -1, {}, {}});
  model.reservoirs[0].consumptions = {{StartOf(l1), 5, "L1"}, {StartOf(l2), 13, "L2"}};
  return model;
}

TEST(ValidatorReservoir, BelowFloor) {
  const Model model = BatteryModel(100, 0);
  const ValidationReport report = ValidateSchedule(model, MakeSchedule(model, {10, 40}));
  EXPECT_FALSE(report.valid);
  ASSERT_EQ(report.violations.size(), 1u);
  EXPECT_EQ(report.violations[0].constraint, "reservoir 'battery'");
  EXPECT_EQ(report.violations[0].message,
            "reservoir 'battery' at t=40 after 'L2': level 12 < floor 20");
  // Charging at 1 per unit: 30 + 10 - 5 = 35, then 35 + 30 - 13 = 52.
  EXPECT_TRUE(ValidateSchedule(BatteryModel(100, 1), MakeSchedule(model, {10, 40})).valid);
}

TEST(ValidatorReservoir, SaturationAtTheCeilingMakesAPlanInvalid) {
  // L1 takes 5 at t=0, leaving 25; charging at 1 per unit gives 25 + 40 = 65 at t=40
  // without a ceiling, and L2 (40) leaves 25 >= 20. With a ceiling of 30 the battery
  // is full from t=5 on, and L2 leaves 30 - 40 = -10 < 20.
  Model model = BatteryModel(1000, 1);
  model.reservoirs[0].consumptions[1].amount = 40;
  const Schedule schedule = MakeSchedule(model, {0, 40});
  EXPECT_TRUE(ValidateSchedule(model, schedule).valid);
  model.reservoirs[0].ceiling = 30;
  EXPECT_EQ(
      Messages(ValidateSchedule(model, schedule)),
      std::vector<std::string>{"reservoir 'battery' at t=40 after 'L2': level -10 < floor 20"});
  // Consuming later does not help once the battery is full.
  EXPECT_FALSE(ValidateSchedule(model, MakeSchedule(model, {0, 400})).valid);
}

TEST(ValidatorReservoir, SameTimeConsumptionsOneAfterTheOther) {
  Model model = BatteryModel(100, 0);
  // 13 then a recharge of -10 at the same time: below the floor in between.
  model.reservoirs[0].consumptions[0] = {StartOf(1), 13, "L2 load"};
  model.reservoirs[0].consumptions[1] = {StartOf(1), -10, "L2 charge"};
  EXPECT_EQ(
      Messages(ValidateSchedule(model, MakeSchedule(model, {0, 7}))),
      std::vector<std::string>{"reservoir 'battery' at t=7 after 'L2 load': level 17 < floor 20"});
  std::swap(model.reservoirs[0].consumptions[0], model.reservoirs[0].consumptions[1]);
  EXPECT_TRUE(ValidateSchedule(model, MakeSchedule(model, {0, 7})).valid);
}

TEST(ValidatorHorizon, OutOfHorizon) {
  Model model;
  model.AddActivity("a", 5);
  model.AddActivity("b", 1);
  model.horizon = 10;
  EXPECT_TRUE(ValidateSchedule(model, MakeSchedule(model, {5, 0})).valid);
  const ValidationReport report = ValidateSchedule(model, MakeSchedule(model, {8, -1}));
  EXPECT_FALSE(report.valid);
  EXPECT_EQ(Messages(report),
            (std::vector<std::string>{"horizon: a [8, 13) ends after the horizon 10",
                                      "horizon: b starts at -1 < 0"}));
  EXPECT_EQ(report.violations[0].constraint, "horizon");
  // Without a horizon only negative times are out.
  model.horizon = 0;
  EXPECT_TRUE(ValidateSchedule(model, MakeSchedule(model, {800, 0})).valid);
}

TEST(ValidatorMakespan, WrongMakespan) {
  Model model;
  model.AddActivity("a", 5);
  model.AddActivity("b", 30);
  Schedule schedule = MakeSchedule(model, {0, 25});
  EXPECT_EQ(schedule.makespan, 55);
  schedule.makespan = 50;
  const ValidationReport report = ValidateSchedule(model, schedule);
  EXPECT_FALSE(report.valid);
  EXPECT_EQ(report.makespan, 55);
  ASSERT_EQ(report.violations.size(), 1u);
  EXPECT_EQ(report.violations[0].constraint, "makespan");
  EXPECT_EQ(report.violations[0].message,
            "makespan: the schedule says 50, but the latest end is 55 (b)");
}

TEST(ValidatorSchedule, WrongNumberOfStarts) {
  Model model;
  model.AddActivity("a", 5);
  model.AddActivity("b", 3);
  const ValidationReport report = ValidateSchedule(model, MakeSchedule(model, {0}));
  EXPECT_FALSE(report.valid);
  EXPECT_EQ(Messages(report), std::vector<std::string>{"schedule: 1 start times for 2 activities"});
}

TEST(ValidatorSchedule, HugeStartIsAViolationNotAnOverflow) {
  Model model;
  model.AddActivity("a", 5);
  Schedule schedule;
  schedule.start = {std::numeric_limits<Time>::max()};
  const ValidationReport report = ValidateSchedule(model, schedule);
  EXPECT_FALSE(report.valid);
  EXPECT_EQ(Messages(report),
            std::vector<std::string>{"schedule: a starts at 9223372036854775807, outside "
                                     "[-1125899906842624, 1125899906842624]"});
}

TEST(ValidatorModel, BrokenReferencesAreViolations) {
  Model model;
  model.AddActivity("a", 5);
  model.AddConstraint(StartOf(0), 99, 0, 1);
  model.unary_resources.push_back({"m", {0, 7}, {}, {}, {}});
  model.unary_resources.push_back({"s", {0}, {3}, {{0}}, {}});
  const ValidationReport report = ValidateSchedule(model, MakeSchedule(model, {0}));
  EXPECT_FALSE(report.valid);
  EXPECT_EQ(Messages(report),
            (std::vector<std::string>{"model: temporal[0] refers to point 99, which does not exist",
                                      "model: unary 'm' lists activity 7, which does not exist",
                                      "model: unary 's': a has setup class 3, outside [0, 1)"}));
}

}  // namespace
}  // namespace roverloop::core
