#include "core/robot_model.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "core/esta.h"
#include "core/model.h"
#include "core/partial_order_schedule.h"
#include "core/random.h"
#include "core/robot_problem.h"
#include "core/solver.h"
#include "core/validator.h"
#include "tests/core/exact_robot_search.h"

namespace roverloop::core {
namespace {

// ---------------------------------------------------------------------------------
// Building robot problems by hand.

struct Position {
  double x = 0.0;
  double y = 0.0;
};

using exact::FillTravel;

// A problem with one site per position ("s0", "s1", ...), facility f ("f0", ...) at
// site facility_sites[f], the given jobs and one rover, travel filled in.
RobotProblem MakeProblem(const std::vector<Position>& positions, const std::vector<int>& facility_sites,
                         std::vector<RobotJob> jobs, const RoverSpec& rover) {
  RobotProblem problem;
  problem.name = "hand-made";
  for (size_t i = 0; i < positions.size(); ++i) {
    problem.sites.push_back({"s" + std::to_string(i), positions[i].x, positions[i].y});
  }
  for (size_t f = 0; f < facility_sites.size(); ++f) {
    problem.facilities.push_back({"f" + std::to_string(f), facility_sites[f]});
  }
  problem.jobs = std::move(jobs);
  problem.rovers.push_back(rover);
  FillTravel(problem);
  return problem;
}

// A rover at site `depot` with unit speed, loads and unloads of 1, capacity
// `capacity`, and a battery that nothing drains (no energy is ever consumed).
RoverSpec MakeAmpleRover(int depot, int capacity) {
  RoverSpec rover;
  rover.name = "r0";
  rover.depot = depot;
  rover.speed = 1.0;
  rover.load_duration = 1;
  rover.unload_duration = 1;
  rover.capacity = capacity;
  rover.battery_capacity = 100;
  rover.usage_threshold = 1.0;
  rover.initial_level = 100;
  rover.charge_rate = 0;
  return rover;
}

RobotModel Compile(const RobotProblem& problem) {
  StatusOr<RobotModel> compiled = CompileRobotProblem(problem);
  EXPECT_TRUE(compiled.ok()) << compiled.status().message();
  return std::move(compiled).value();
}

std::string Describe(const ValidationReport& report) {
  std::string text;
  for (const Violation& v : report.violations) text += v.constraint + ": " + v.message + "\n";
  return text;
}

bool HasPrecedence(const Model& model, PointId from, PointId to, Time lag) {
  return std::any_of(model.constraints.begin(), model.constraints.end(), [&](const TemporalConstraint& c) {
    return c.from == from && c.to == to && c.lo == lag && c.hi == kNoBound;
  });
}

SolveResult SolveDeterministic(const Model& model, int64_t max_fail) {
  SolverOptions options;
  options.seed = 7;
  options.time_limit_s = 0.0;
  options.iflat.max_fail = max_fail;
  options.local_search_max_stall = 2000;
  return Solve(model, options);
}

using exact::ExhaustiveRobotSearch;

std::optional<Time> CalcOptimalMakespan(const RobotProblem& problem) {
  return ExhaustiveRobotSearch(problem).CalcOptimum();
}

// The exhaustive optimum, after checking that the schedule achieving it passes the
// validator on the compiled model: the reference and the model agree on semantics.
std::optional<Time> CalcValidatedOptimum(const RobotProblem& problem, const RobotModel& robot) {
  ExhaustiveRobotSearch search(problem);
  const std::optional<Time> optimum = search.CalcOptimum();
  if (optimum) {
    const Schedule best = search.MakeBestSchedule(robot);
    const ValidationReport report = ValidateSchedule(robot.model, best);
    EXPECT_TRUE(report.valid) << "the exhaustive optimum is not valid:\n" << Describe(report);
    EXPECT_EQ(best.makespan, *optimum);
  }
  return optimum;
}

// The optimal makespan of a job shop (jobs as chains of (facility, processing)), by
// enumerating every order on every machine and taking the longest path.
Time CalcOptimalJobShopMakespan(const std::vector<RobotJob>& jobs, size_t num_facilities) {
  using OpRef = std::pair<size_t, size_t>;
  std::vector<std::vector<OpRef>> on_machine(num_facilities);
  for (size_t j = 0; j < jobs.size(); ++j) {
    for (size_t i = 0; i < jobs[j].operations.size(); ++i) {
      on_machine[static_cast<size_t>(jobs[j].operations[i].facility)].push_back({j, i});
    }
  }
  Time best = -1;
  // Longest path by repeated relaxation; still changing after as many rounds as
  // operations means a cycle (an impossible combination of machine orders).
  auto evaluate = [&]() -> std::optional<Time> {
    std::vector<std::vector<Time>> start(jobs.size());
    size_t num_ops = 0;
    for (size_t j = 0; j < jobs.size(); ++j) {
      start[j].assign(jobs[j].operations.size(), 0);
      num_ops += jobs[j].operations.size();
    }
    auto end = [&](OpRef o) { return start[o.first][o.second] + jobs[o.first].operations[o.second].processing; };
    for (size_t round = 0; round <= num_ops + 1; ++round) {
      bool changed = false;
      auto raise = [&](OpRef o, Time t) {
        if (t > start[o.first][o.second]) {
          start[o.first][o.second] = t;
          changed = true;
        }
      };
      for (size_t j = 0; j < jobs.size(); ++j) {
        for (size_t i = 1; i < jobs[j].operations.size(); ++i) raise({j, i}, end({j, i - 1}));
      }
      for (const auto& order : on_machine) {
        for (size_t k = 1; k < order.size(); ++k) raise(order[k], end(order[k - 1]));
      }
      if (!changed) {
        Time makespan = 0;
        for (size_t j = 0; j < jobs.size(); ++j) {
          for (size_t i = 0; i < jobs[j].operations.size(); ++i) makespan = std::max(makespan, end({j, i}));
        }
        return makespan;
      }
    }
    return std::nullopt;
  };
  auto enumerate = [&](auto&& self, size_t m) -> void {
    if (m == on_machine.size()) {
      const std::optional<Time> makespan = evaluate();
      if (makespan && (best < 0 || *makespan < best)) best = *makespan;
      return;
    }
    std::sort(on_machine[m].begin(), on_machine[m].end());
    do {
      self(self, m + 1);
    } while (std::next_permutation(on_machine[m].begin(), on_machine[m].end()));
  };
  enumerate(enumerate, 0);
  return best;
}

// The job shop of the same jobs: one unary resource per facility over its operations,
// each job a chain of precedences.
Model MakeJobShopModel(const std::vector<RobotJob>& jobs, size_t num_facilities) {
  Model model;
  model.name = "job shop";
  for (size_t f = 0; f < num_facilities; ++f) {
    model.unary_resources.push_back({"m" + std::to_string(f), {}, {}, {}, {}});
  }
  for (const RobotJob& job : jobs) {
    ActivityId previous = -1;
    for (size_t i = 0; i < job.operations.size(); ++i) {
      const ActivityId a = model.AddActivity(job.name + ".o" + std::to_string(i), job.operations[i].processing);
      model.unary_resources[static_cast<size_t>(job.operations[i].facility)].activities.push_back(a);
      if (previous >= 0) model.AddPrecedence(EndOf(previous), StartOf(a));
      previous = a;
    }
  }
  return model;
}

RobotJob MakeJob(std::string name, int origin, std::vector<RobotOperation> operations, int destination) {
  RobotJob job;
  job.name = std::move(name);
  job.origin = origin;
  job.operations = std::move(operations);
  job.destination = destination;
  return job;
}

// ---------------------------------------------------------------------------------
// Compilation.

// Sites: s0 (0, 0) depot and storage, s1 (3, 4) facility f0, s2 (0, 4) facility f1,
// s3 (3, 0) destination. Distances: s0-s1 5, s0-s2 4, s0-s3 3, s1-s2 3, s1-s3 4,
// s2-s3 5. J0: s0 -> f0 (5) -> s3; J1: s0 -> f1 (3) -> f0 (2) -> s3.
RobotProblem MakeTwoJobProblem() {
  RoverSpec rover = MakeAmpleRover(0, 2);
  rover.load_duration = 2;
  rover.unload_duration = 1;
  rover.energy_per_load = 4;
  rover.energy_per_unload = 3;
  rover.energy_per_metre = 2.0;
  rover.battery_capacity = 200;
  rover.usage_threshold = 0.75;  // floor 50
  rover.initial_level = 180;
  rover.charge_rate = 5;
  return MakeProblem({{0, 0}, {3, 4}, {0, 4}, {3, 0}}, {1, 2},
                     {MakeJob("J0", 0, {{0, 5}}, 3), MakeJob("J1", 0, {{1, 3}, {0, 2}}, 3)}, rover);
}

// The activities, their kinds and sites, the chain precedences with their travel
// lags, the facilities, the arm with travel setups from the depot, the capacity legs
// and the battery, on a 2-job problem checked by hand.
TEST(RobotModel, CompilesTwoJobsIntoChainsResourcesAndBattery) {
  const RobotProblem problem = MakeTwoJobProblem();
  EXPECT_EQ(problem.travel[0][0][1], 5);
  EXPECT_EQ(problem.transport_energy[0][1][3], 8);
  const RobotModel robot = Compile(problem);
  const Model& model = robot.model;

  // J0: L0 U1 P1 L1 Uend (5); J1: L0 U1 P1 L1 U2 P2 L2 Uend (8).
  ASSERT_EQ(model.activities.size(), 13u);
  ASSERT_EQ(robot.activities.size(), 13u);
  ASSERT_EQ(robot.job_activities.size(), 2u);
  ASSERT_EQ(robot.job_activities[0].size(), 5u);
  ASSERT_EQ(robot.job_activities[1].size(), 8u);
  using K = RobotActivityKind;
  const std::vector<K> kinds0 = {K::kLoad, K::kUnload, K::kProcess, K::kLoad, K::kUnload};
  const std::vector<K> kinds1 = {K::kLoad, K::kUnload, K::kProcess, K::kLoad,
                                 K::kUnload, K::kProcess, K::kLoad, K::kUnload};
  const std::vector<std::string> names0 = {"J0.L0", "J0.U1", "J0.P1", "J0.L1", "J0.Uend"};
  const std::vector<int> sites0 = {0, 1, 1, 1, 3};
  const std::vector<int> sites1 = {0, 2, 2, 2, 1, 1, 1, 3};
  const std::vector<int> operations1 = {-1, 0, 0, 0, 1, 1, 1, 2};
  for (size_t k = 0; k < 5; ++k) {
    const ActivityId a = robot.job_activities[0][k];
    const RobotActivity& info = robot.activities[static_cast<size_t>(a)];
    EXPECT_EQ(info.kind, kinds0[k]) << k;
    EXPECT_EQ(info.job, 0);
    EXPECT_EQ(info.site, sites0[k]) << k;
    EXPECT_EQ(model.activities[static_cast<size_t>(a)].name, names0[k]);
  }
  for (size_t k = 0; k < 8; ++k) {
    const ActivityId a = robot.job_activities[1][k];
    const RobotActivity& info = robot.activities[static_cast<size_t>(a)];
    EXPECT_EQ(info.kind, kinds1[k]) << k;
    EXPECT_EQ(info.job, 1);
    EXPECT_EQ(info.site, sites1[k]) << k;
    EXPECT_EQ(info.operation, operations1[k]) << k;
    EXPECT_EQ(info.rover, info.kind == K::kProcess ? -1 : 0) << k;
    const Time duration = info.kind == K::kLoad ? 2 : info.kind == K::kUnload ? 1 : (k == 2 ? 3 : 2);
    EXPECT_EQ(model.activities[static_cast<size_t>(a)].duration, duration) << k;
  }
  EXPECT_EQ(robot.activities[static_cast<size_t>(robot.job_activities[1][2])].facility, 1);
  EXPECT_EQ(robot.activities[static_cast<size_t>(robot.job_activities[1][5])].facility, 0);
  EXPECT_EQ(robot.activities[static_cast<size_t>(robot.job_activities[1][0])].facility, -1);

  // Chains: load -> unload with the travel between their sites, unload -> process ->
  // load without lag. 4 + 7 precedences, nothing else.
  const auto& c0 = robot.job_activities[0];
  const auto& c1 = robot.job_activities[1];
  EXPECT_EQ(model.constraints.size(), 11u);
  EXPECT_TRUE(HasPrecedence(model, EndOf(c0[0]), StartOf(c0[1]), 5));  // s0 -> s1
  EXPECT_TRUE(HasPrecedence(model, EndOf(c0[1]), StartOf(c0[2]), 0));
  EXPECT_TRUE(HasPrecedence(model, EndOf(c0[2]), StartOf(c0[3]), 0));
  EXPECT_TRUE(HasPrecedence(model, EndOf(c0[3]), StartOf(c0[4]), 4));  // s1 -> s3
  EXPECT_TRUE(HasPrecedence(model, EndOf(c1[0]), StartOf(c1[1]), 4));  // s0 -> s2
  EXPECT_TRUE(HasPrecedence(model, EndOf(c1[3]), StartOf(c1[4]), 3));  // s2 -> s1
  EXPECT_TRUE(HasPrecedence(model, EndOf(c1[4]), StartOf(c1[5]), 0));
  EXPECT_TRUE(HasPrecedence(model, EndOf(c1[5]), StartOf(c1[6]), 0));
  EXPECT_TRUE(HasPrecedence(model, EndOf(c1[6]), StartOf(c1[7]), 4));  // s1 -> s3

  // Facilities: unary over their P activities, without setups.
  ASSERT_GE(model.unary_resources.size(), 3u);
  EXPECT_EQ(model.unary_resources[0].activities, (std::vector<ActivityId>{c0[2], c1[5]}));
  EXPECT_EQ(model.unary_resources[1].activities, (std::vector<ActivityId>{c1[2]}));
  EXPECT_FALSE(model.unary_resources[0].has_setups());

  // The arm: every L and U, setup class = site, setups = travel, initial setups =
  // travel from the depot.
  ASSERT_EQ(robot.arm.size(), 1u);
  const UnaryResource& arm = model.unary_resources[static_cast<size_t>(robot.arm[0])];
  EXPECT_EQ(arm.activities, (std::vector<ActivityId>{c0[0], c0[1], c0[3], c0[4], c1[0], c1[1], c1[3], c1[4],
                                                      c1[6], c1[7]}));
  EXPECT_EQ(arm.setup_class, (std::vector<int>{0, 1, 1, 3, 0, 2, 2, 1, 1, 3}));
  EXPECT_EQ(arm.setup_matrix, problem.travel[0]);
  EXPECT_EQ(arm.initial_setup, (std::vector<Time>{0, 5, 4, 3}));

  // Capacity: one unit from each load's start to the next unload's end.
  ASSERT_EQ(robot.capacity.size(), 1u);
  const CumulativeResource& capacity = model.cumulative_resources[static_cast<size_t>(robot.capacity[0])];
  EXPECT_EQ(capacity.capacity, 2);
  ASSERT_EQ(capacity.uses.size(), 5u);
  const std::vector<std::pair<ActivityId, ActivityId>> legs = {
      {c0[0], c0[1]}, {c0[3], c0[4]}, {c1[0], c1[1]}, {c1[3], c1[4]}, {c1[6], c1[7]}};
  for (size_t l = 0; l < legs.size(); ++l) {
    EXPECT_EQ(capacity.uses[l].from, StartOf(legs[l].first)) << l;
    EXPECT_EQ(capacity.uses[l].to, EndOf(legs[l].second)) << l;
    EXPECT_EQ(capacity.uses[l].amount, 1) << l;
  }

  // Battery: floor 200 * (1 - 0.75) = 50, ceiling 200, loads 4 and unloads 3 at their
  // starts, transports paid by the arm's transitions, from the depot at time 0.
  ASSERT_EQ(robot.battery.size(), 1u);
  const Reservoir& battery = model.reservoirs[static_cast<size_t>(robot.battery[0])];
  EXPECT_EQ(battery.floor, 50);
  EXPECT_EQ(battery.ceiling, 200);
  EXPECT_EQ(battery.initial, 180);
  EXPECT_EQ(battery.production_per_unit, 5);
  ASSERT_EQ(battery.consumptions.size(), 10u);
  for (size_t k = 0; k < arm.activities.size(); ++k) {
    const ActivityId a = arm.activities[k];
    const bool load = robot.activities[static_cast<size_t>(a)].kind == K::kLoad;
    const auto it = std::find_if(battery.consumptions.begin(), battery.consumptions.end(),
                                 [&](const ReservoirConsumption& c) { return c.at == StartOf(a); });
    ASSERT_NE(it, battery.consumptions.end()) << k;
    EXPECT_EQ(it->amount, load ? 4 : 3) << k;
  }
  EXPECT_EQ(battery.transition_resource, robot.arm[0]);
  EXPECT_EQ(battery.transition_energy, problem.transport_energy[0]);
  EXPECT_EQ(battery.initial_transition, (std::vector<int64_t>{0, 10, 8, 6}));
  EXPECT_GT(model.horizon, 0);
}

// Each rover gets its own arm, capacity and battery; a job follows its rover.
TEST(RobotModel, SecondRoverGetsItsOwnArmCapacityAndBattery) {
  RobotProblem problem = MakeTwoJobProblem();
  RoverSpec second = problem.rovers[0];
  second.name = "r1";
  second.capacity = 1;
  problem.rovers.push_back(second);
  FillTravel(problem);
  StatusOr<RobotModel> compiled = CompileRobotProblem(problem, {1, 0});
  ASSERT_TRUE(compiled.ok()) << compiled.status().message();
  const RobotModel& robot = *compiled;
  ASSERT_EQ(robot.arm.size(), 2u);
  EXPECT_NE(robot.arm[0], robot.arm[1]);
  EXPECT_EQ(robot.model.cumulative_resources[static_cast<size_t>(robot.capacity[1])].capacity, 1);
  // J0 (5 activities, 4 on the arm) is served by rover 1, J1 (6 arm activities) by rover 0.
  EXPECT_EQ(robot.model.unary_resources[static_cast<size_t>(robot.arm[1])].activities.size(), 4u);
  EXPECT_EQ(robot.model.unary_resources[static_cast<size_t>(robot.arm[0])].activities.size(), 6u);
  EXPECT_EQ(robot.activities[static_cast<size_t>(robot.job_activities[0][0])].rover, 1);
}

// Bad input is a status with a message, never a crash.
TEST(RobotModelErrors, NoRoverOrUnknownRoverIsAnError) {
  RobotProblem problem = MakeTwoJobProblem();
  StatusOr<RobotModel> wrong_rover = CompileRobotProblem(problem, {0, 3});
  ASSERT_FALSE(wrong_rover.ok());
  EXPECT_EQ(wrong_rover.status().message(), "job 'J1' is assigned to rover 3, which does not exist");
  StatusOr<RobotModel> wrong_size = CompileRobotProblem(problem, {0});
  ASSERT_FALSE(wrong_size.ok());
  EXPECT_EQ(wrong_size.status().message(), "job_rover has 1 entries for 2 jobs");
  problem.rovers.clear();
  StatusOr<RobotModel> no_rover = CompileRobotProblem(problem);
  ASSERT_FALSE(no_rover.ok());
  EXPECT_EQ(no_rover.status().message(), "the problem has no rover: add one");
}

// ---------------------------------------------------------------------------------
// Solving tiny instances to the optimum found by exhaustive search.

struct TinyCase {
  std::string name;
  RobotProblem problem;
};

// Sites: s0 (0, 0) depot and storage, s1 (4, 0) facility f0, s2 (0, 3) facility f1,
// s3 (4, 3) destination.
RobotProblem MakeTinyProblem(std::vector<RobotJob> jobs, int capacity, bool tight_battery) {
  RoverSpec rover = MakeAmpleRover(0, capacity);
  if (tight_battery) {
    // Floor 4; the longest trip (5 m) costs 10 of the 16 usable units, loads and
    // unloads 1 each, and the charge comes back at 2 a time unit.
    rover.energy_per_load = 1;
    rover.energy_per_unload = 1;
    rover.energy_per_metre = 2.0;
    rover.battery_capacity = 20;
    rover.usage_threshold = 0.8;
    rover.initial_level = 20;
    rover.charge_rate = 2;
  }
  return MakeProblem({{0, 0}, {4, 0}, {0, 3}, {4, 3}}, {1, 2}, std::move(jobs), rover);
}

std::vector<TinyCase> MakeTinyCases() {
  const std::vector<RobotJob> one_op = {MakeJob("A", 0, {{0, 3}}, 3), MakeJob("B", 0, {{1, 2}}, 3)};
  const std::vector<RobotJob> same_facility = {MakeJob("A", 0, {{0, 4}}, 3), MakeJob("B", 3, {{0, 2}}, 0)};
  const std::vector<RobotJob> two_ops = {MakeJob("A", 0, {{0, 3}, {1, 2}}, 3),
                                         MakeJob("B", 3, {{1, 4}, {0, 1}}, 0)};
  std::vector<TinyCase> cases;
  for (const bool tight : {false, true}) {
    const std::string battery = tight ? "tight" : "ample";
    for (const int capacity : {1, 2}) {
      const std::string suffix = "cap" + std::to_string(capacity) + "_" + battery;
      cases.push_back({"one_op_" + suffix, MakeTinyProblem(one_op, capacity, tight)});
      cases.push_back({"same_facility_" + suffix, MakeTinyProblem(same_facility, capacity, tight)});
      cases.push_back({"two_ops_" + suffix, MakeTinyProblem(two_ops, capacity, tight)});
    }
  }
  return cases;
}

// On twelve tiny instances (2 jobs x 1-2 operations, 2 facilities, capacity 1 and 2,
// ample and tight battery) Solve returns a valid schedule with the optimal makespan.
TEST(RobotSolve, ReachesTheExhaustiveOptimumOnTinyInstances) {
  for (const TinyCase& tiny : MakeTinyCases()) {
    SCOPED_TRACE(tiny.name);
    const RobotModel robot = Compile(tiny.problem);
    const std::optional<Time> optimum = CalcValidatedOptimum(tiny.problem, robot);
    ASSERT_TRUE(optimum.has_value());
    const SolveResult result = SolveDeterministic(robot.model, 300);
    ASSERT_TRUE(result.found) << result.message;
    const ValidationReport report = ValidateSchedule(robot.model, result.schedule);
    EXPECT_TRUE(report.valid) << Describe(report);
    EXPECT_EQ(result.schedule.makespan, *optimum);
  }
}

// A: s0 -> f0 (3) -> s3, B: s0 -> f1 (2) -> s3, capacity 1, ample battery. The optimum
// (31) interleaves the jobs: A.L0 [0, 1), A.U1 [5, 6), back to s0 for B.L0 [10, 11),
// B.U1 [14, 15), B.P1 [15, 17), B.L1 [17, 18), B.Uend [22, 23), to f0 for A.L1
// [26, 27), A.Uend [30, 31). These arm precedences posted by hand give a conflict-free
// partial order of makespan 31. ESTA's first schedule is serial, 32 (all of B, then all
// of A), and relaxations alone never left it (IFLAT stayed at 32 for every seed and
// max_fail tried, up to 30000): each re-flattening kept enough of the serial order to
// rebuild it. IFLAT's randomized restarts on robot models (SolverOptions::
// robot_restart_after) reach the interleaving.

TEST(RobotSolve, InterleavesTwoJobsWithCapacityOne) {
  const RobotProblem problem = MakeTinyProblem({MakeJob("A", 0, {{0, 3}}, 3), MakeJob("B", 0, {{1, 2}}, 3)}, 1, false);
  const RobotModel robot = Compile(problem);
  ASSERT_EQ(CalcValidatedOptimum(problem, robot), Time{31});
  // The optimal arm sequence, posted with its travel setups, leaves no conflict.
  StatusOr<PartialOrderSchedule> made = PartialOrderSchedule::Make(robot.model);
  ASSERT_TRUE(made.ok()) << made.status().message();
  PartialOrderSchedule optimal = std::move(made).value();
  const auto& a = robot.job_activities[0];
  const auto& b = robot.job_activities[1];
  const std::vector<std::pair<ActivityId, Time>> sequence = {{a[0], 4}, {a[1], 4}, {b[0], 3}, {b[1], 0},
                                                             {b[3], 4}, {b[4], 3}, {a[3], 3}, {a[4], 0}};
  for (size_t k = 0; k + 1 < sequence.size(); ++k) {
    ASSERT_TRUE(optimal.Post({EndOf(sequence[k].first), StartOf(sequence[k + 1].first), sequence[k].second}));
  }
  EXPECT_TRUE(CalcResourceConflicts(optimal, McsSampling::kLinear).empty());
  EXPECT_EQ(optimal.CalcMakespan(), 31);

  const SolveResult result = SolveDeterministic(robot.model, 300);
  ASSERT_TRUE(result.found) << result.message;
  const ValidationReport report = ValidateSchedule(robot.model, result.schedule);
  EXPECT_TRUE(report.valid) << Describe(report);
  EXPECT_EQ(result.schedule.makespan, 31);
}

// Three jobs through one facility with capacity 1 (sites s0 (10, 4) with f0, s1 (6, 2),
// s2 (10, 1), s3 (9, 3) the depot, s4 (3, 5); speed 2, loads 1, unloads 2; J0 s2 -> f0
// (5) -> s2, J1 s2 -> f0 (4) -> s3, J2 s4 -> f0 (6) -> s0; optimum 36, random seed
// DeriveSeed(2024, 510)). Serial service is always feasible, and the deterministic ESTA
// pass must find it: an arm ordering between two activities that anchor carried legs
// which cannot overlap orders the legs at once (the crossed-ordering check), so the
// pass never walks into a capacity dead end here.
TEST(RobotSolve, DeterministicEstaServesThreeJobsThroughOneFacilityWithCapacityOne) {
  RoverSpec rover = MakeAmpleRover(3, 1);
  rover.speed = 2.0;
  rover.unload_duration = 2;
  const RobotProblem problem =
      MakeProblem({{10, 4}, {6, 2}, {10, 1}, {9, 3}, {3, 5}}, {0},
                  {MakeJob("J0", 2, {{0, 5}}, 2), MakeJob("J1", 2, {{0, 4}}, 3), MakeJob("J2", 4, {{0, 6}}, 0)}, rover);
  const RobotModel robot = Compile(problem);
  ASSERT_EQ(CalcValidatedOptimum(problem, robot), Time{36});

  SolverOptions options;
  options.iflat.max_fail = 50;
  const SolveResult restarted = Solve(robot.model, options);
  ASSERT_TRUE(restarted.found) << restarted.message;
  EXPECT_TRUE(ValidateSchedule(robot.model, restarted.schedule).valid);
  EXPECT_GE(restarted.schedule.makespan, 36);

  options.iflat.initial_attempts = 0;
  const SolveResult deterministic = Solve(robot.model, options);
  ASSERT_TRUE(deterministic.found) << deterministic.message;
  EXPECT_TRUE(ValidateSchedule(robot.model, deterministic.schedule).valid);
}

// The exhaustive search is itself checked on a case small enough to see: one job
// s0 -> f0 (3) -> s3, capacity 1, ample battery. The arm goes s0 -> s1 (4) -> s1 -> s3
// (3): L0 [0, 1), U1 [5, 6), P1 [6, 9), L1 [9, 10), Uend [13, 14).
TEST(RobotSolve, ExhaustiveSearchAgreesWithAHandComputedSchedule) {
  const RobotProblem problem = MakeTinyProblem({MakeJob("A", 0, {{0, 3}}, 3)}, 1, false);
  EXPECT_EQ(CalcOptimalMakespan(problem), Time{14});
  const RobotModel robot = Compile(problem);
  const SolveResult result = SolveDeterministic(robot.model, 50);
  ASSERT_TRUE(result.found) << result.message;
  EXPECT_EQ(result.schedule.makespan, 14);
  const std::vector<Time> expected = {0, 5, 6, 9, 13};
  for (size_t k = 0; k < expected.size(); ++k) {
    EXPECT_EQ(result.schedule.start[static_cast<size_t>(robot.job_activities[0][k])], expected[k]) << k;
  }
}

// ---------------------------------------------------------------------------------
// Reductions.

// With all sites at one point, loads and unloads of duration 0, capacity for every job
// and no energy spent, the arm, the capacity and the battery constrain nothing: the
// robot problem is the job shop of its operations over the facilities. Solve on both
// models and the exhaustive job-shop optimum agree.
TEST(RobotSolveReduction, ZeroTravelZeroDurationsIsTheJobShop) {
  const std::vector<std::vector<RobotJob>> instances = {
      {MakeJob("A", 0, {{0, 3}, {1, 2}}, 0), MakeJob("B", 0, {{1, 4}, {0, 1}}, 0)},
      {MakeJob("A", 0, {{0, 3}, {1, 2}, {2, 2}}, 0), MakeJob("B", 0, {{1, 2}, {0, 4}, {2, 3}}, 0),
       MakeJob("C", 0, {{2, 3}, {0, 2}, {1, 3}}, 0)},
      {MakeJob("A", 0, {{0, 5}, {1, 1}}, 0), MakeJob("B", 0, {{0, 2}, {1, 6}}, 0),
       MakeJob("C", 0, {{1, 3}, {0, 3}}, 0)},
  };
  for (size_t n = 0; n < instances.size(); ++n) {
    SCOPED_TRACE("instance " + std::to_string(n));
    const std::vector<RobotJob>& jobs = instances[n];
    RoverSpec rover = MakeAmpleRover(0, static_cast<int>(jobs.size()));
    rover.load_duration = 0;
    rover.unload_duration = 0;
    RobotProblem problem = MakeProblem({{1, 1}, {1, 1}, {1, 1}}, {0, 1, 2}, jobs, rover);
    const size_t num_facilities = problem.facilities.size();
    const Time optimum = CalcOptimalJobShopMakespan(jobs, num_facilities);
    ASSERT_GT(optimum, 0);

    const RobotModel robot = Compile(problem);
    const SolveResult robot_result = SolveDeterministic(robot.model, 300);
    ASSERT_TRUE(robot_result.found) << robot_result.message;
    const ValidationReport report = ValidateSchedule(robot.model, robot_result.schedule);
    EXPECT_TRUE(report.valid) << Describe(report);

    const Model job_shop = MakeJobShopModel(jobs, num_facilities);
    const SolveResult shop_result = SolveDeterministic(job_shop, 300);
    ASSERT_TRUE(shop_result.found) << shop_result.message;
    EXPECT_TRUE(ValidateSchedule(job_shop, shop_result.schedule).valid);

    EXPECT_EQ(shop_result.schedule.makespan, optimum);
    EXPECT_EQ(robot_result.schedule.makespan, optimum);
    // When the exhaustive robot search is small enough, it agrees too.
    if (jobs.size() == 2) {
      EXPECT_EQ(CalcOptimalMakespan(problem), optimum);
    }
  }
}

// Capacity 1 is never better than capacity 3, and on this instance (two jobs from the
// same storage to the same facility area, where carrying both saves a round trip) it
// is strictly worse; Solve reaches both optima.
TEST(RobotSolveReduction, CapacityOneIsNeverBetterThanCapacityThree) {
  // s0 (0, 0) depot and storage, s1 (6, 0) facility f0, s2 (6, 1) facility f1,
  // s3 (0, 1) destination.
  const std::vector<RobotJob> jobs = {MakeJob("A", 0, {{0, 2}}, 3), MakeJob("B", 0, {{1, 2}}, 3)};
  std::optional<Time> optimum[2];
  Time found[2] = {0, 0};
  const int capacities[2] = {1, 3};
  for (size_t k = 0; k < 2; ++k) {
    SCOPED_TRACE("capacity " + std::to_string(capacities[k]));
    const RobotProblem problem =
        MakeProblem({{0, 0}, {6, 0}, {6, 1}, {0, 1}}, {1, 2}, jobs, MakeAmpleRover(0, capacities[k]));
    optimum[k] = CalcOptimalMakespan(problem);
    ASSERT_TRUE(optimum[k].has_value());
    const RobotModel robot = Compile(problem);
    const SolveResult result = SolveDeterministic(robot.model, 300);
    ASSERT_TRUE(result.found) << result.message;
    EXPECT_TRUE(ValidateSchedule(robot.model, result.schedule).valid);
    found[k] = result.schedule.makespan;
    EXPECT_EQ(found[k], *optimum[k]);
  }
  EXPECT_GT(*optimum[0], *optimum[1]);
  EXPECT_GE(found[0], found[1]);
}

// ---------------------------------------------------------------------------------
// Battery edges, on one job whose arm sequence is forced: L0, U1, L1, Uend, so that
// every level can be computed by hand.

struct BatteryCase {
  RobotProblem problem;
  RobotModel robot;
  SolveResult result;
};

BatteryCase SolveBatteryCase(RobotProblem problem) {
  BatteryCase out{problem, Compile(problem), {}};
  out.result = SolveDeterministic(out.robot.model, 50);
  return out;
}

// The makespan of the same problem with a battery that costs nothing.
Time SolveWithoutEnergy(RobotProblem problem) {
  problem.rovers[0].energy_per_metre = 0.0;
  problem.rovers[0].energy_per_load = 0;
  problem.rovers[0].energy_per_unload = 0;
  FillTravel(problem);
  const RobotModel robot = Compile(problem);
  const SolveResult result = SolveDeterministic(robot.model, 50);
  EXPECT_TRUE(result.found) << result.message;
  EXPECT_EQ(CalcOptimalMakespan(problem), result.schedule.makespan);
  return result.schedule.makespan;
}

Schedule ShiftStarts(const RobotModel& robot, const Schedule& schedule, const std::vector<ActivityId>& moved,
                     Time delta) {
  Schedule shifted = schedule;
  for (ActivityId a : moved) shifted.start[static_cast<size_t>(a)] += delta;
  shifted.makespan = CalcMakespan(robot.model, shifted.start);
  return shifted;
}

bool HasReservoirViolation(const ValidationReport& report) {
  return std::any_of(report.violations.begin(), report.violations.end(),
                     [](const Violation& v) { return v.constraint.rfind("reservoir", 0) == 0; });
}

// s0 (0, 0) depot, origin and destination; f0 at s1 (5, 0). Unit speed, loads and
// unloads of 1 costing nothing, 3 energy a metre (the trip costs 15), battery 20 with
// threshold 0.9 (floor 2), full at start, charging 1 a time unit; P1 takes 1.
// Without energy: L0 [0, 1), U1 [6, 7), P1 [7, 8), L1 [8, 9), Uend [14, 15): 15.
// With it: the trip out leaves at 1 (20 -> 5); the trip back leaves at end(L1) and
// needs 17 there, 5 + (end - 1) >= 17, end >= 13: L1 waits (17 - 13) / 1 = 4 time
// units, L1 [12, 13), Uend [18, 19): 19, and the level after the trip back is the
// floor, 2, exactly.
TEST(RobotBattery, ForcedWaitToRechargeIsExactlyTheComputedTime) {
  RoverSpec rover = MakeAmpleRover(0, 1);
  rover.energy_per_metre = 3.0;
  rover.battery_capacity = 20;
  rover.usage_threshold = 0.9;
  rover.initial_level = 20;
  rover.charge_rate = 1;
  const RobotProblem problem = MakeProblem({{0, 0}, {5, 0}}, {1}, {MakeJob("J", 0, {{0, 1}}, 0)}, rover);
  ASSERT_EQ(problem.rovers[0].floor(), 2);
  EXPECT_EQ(SolveWithoutEnergy(problem), 15);
  EXPECT_EQ(CalcOptimalMakespan(problem), Time{19});

  const BatteryCase solved = SolveBatteryCase(problem);
  ASSERT_TRUE(solved.result.found) << solved.result.message;
  const ValidationReport report = ValidateSchedule(solved.robot.model, solved.result.schedule);
  EXPECT_TRUE(report.valid) << Describe(report);
  EXPECT_EQ(solved.result.schedule.makespan, 19);
  const auto& chain = solved.robot.job_activities[0];
  EXPECT_EQ(solved.result.schedule.start[static_cast<size_t>(chain[3])], 12);  // L1

  // The floor is reached exactly, and allowed: the trip back leaves with 2.
  const Reservoir& battery = solved.robot.model.reservoirs[0];
  const std::vector<ReservoirLevel> levels = CalcReservoirLevels(solved.robot.model, battery, solved.result.schedule);
  int64_t lowest = battery.ceiling;
  for (const ReservoirLevel& level : levels) lowest = std::min(lowest, level.level);
  EXPECT_EQ(lowest, 2);
  const auto back = std::find_if(levels.begin(), levels.end(),
                                 [](const ReservoirLevel& l) { return l.after == "transport J.L1 -> J.Uend"; });
  ASSERT_NE(back, levels.end());
  EXPECT_EQ(back->time, 13);
  EXPECT_EQ(back->level, 2);

  // One time unit less of waiting takes the battery to 1, below the floor.
  const Schedule early = ShiftStarts(solved.robot, solved.result.schedule, {chain[3], chain[4]}, -1);
  const ValidationReport early_report = ValidateSchedule(solved.robot.model, early);
  EXPECT_FALSE(early_report.valid);
  EXPECT_TRUE(HasReservoirViolation(early_report)) << Describe(early_report);
}

// Saturation: s0 (0, 0) depot, origin and destination; f0 at s1 (5, 0), f1 at s2
// (10, 0); 2 energy a metre (trips s0-s1 and s1-s2 cost 10, s2-s0 costs 20), battery
// 20 with floor 0, full at start, charging 1 a time unit. P1 takes 30, P2 1.
// L0 [0, 1), out at 1 (20 -> 10); U1 [6, 7); P1 [7, 37): the battery is full again at
// 11 and the 26 units it would gain after are lost. L1 [37, 38), out at 38 (20 -> 10);
// U2 [43, 44), P2 [44, 45); the trip back (20) leaves at end(L2) and needs 20 there:
// 10 + (end - 38) >= 20, end >= 48, so L2 [47, 48) waits 2 (it could start at 45),
// Uend [58, 59): 59, against 57 without energy. Without the ceiling, the level at 38
// would be 10 + 37 - 10 = 37 and no wait would be needed: the ceiling forces it.
TEST(RobotBattery, SaturationLosesTheSurplusAndForcesALaterWait) {
  RoverSpec rover = MakeAmpleRover(0, 1);
  rover.energy_per_metre = 2.0;
  rover.battery_capacity = 20;
  rover.usage_threshold = 1.0;
  rover.initial_level = 20;
  rover.charge_rate = 1;
  const RobotProblem problem =
      MakeProblem({{0, 0}, {5, 0}, {10, 0}}, {1, 2}, {MakeJob("J", 0, {{0, 30}, {1, 1}}, 0)}, rover);
  ASSERT_EQ(problem.transport_energy[0][2][0], 20);
  EXPECT_EQ(SolveWithoutEnergy(problem), 57);
  EXPECT_EQ(CalcOptimalMakespan(problem), Time{59});

  const BatteryCase solved = SolveBatteryCase(problem);
  ASSERT_TRUE(solved.result.found) << solved.result.message;
  const ValidationReport report = ValidateSchedule(solved.robot.model, solved.result.schedule);
  EXPECT_TRUE(report.valid) << Describe(report);
  EXPECT_EQ(solved.result.schedule.makespan, 59);
  const auto& chain = solved.robot.job_activities[0];  // L0 U1 P1 L1 U2 P2 L2 Uend
  EXPECT_EQ(solved.result.schedule.start[static_cast<size_t>(chain[6])], 47);

  // The level after the trip out of f0 shows the ceiling: 20 - 10, not 47 - 10.
  const Reservoir& battery = solved.robot.model.reservoirs[0];
  const std::vector<ReservoirLevel> levels = CalcReservoirLevels(solved.robot.model, battery, solved.result.schedule);
  const auto out = std::find_if(levels.begin(), levels.end(),
                                [](const ReservoirLevel& l) { return l.after == "transport J.L1 -> J.U2"; });
  ASSERT_NE(out, levels.end());
  EXPECT_EQ(out->time, 38);
  EXPECT_EQ(out->level, 10);
  const auto back = std::find_if(levels.begin(), levels.end(),
                                 [](const ReservoirLevel& l) { return l.after == "transport J.L2 -> J.Uend"; });
  ASSERT_NE(back, levels.end());
  EXPECT_EQ(back->level, 0);  // the floor, exactly

  // The schedule a non-saturating battery would allow (L2 at 45) is rejected.
  const Schedule eager = ShiftStarts(solved.robot, solved.result.schedule, {chain[6], chain[7]}, -2);
  const ValidationReport eager_report = ValidateSchedule(solved.robot.model, eager);
  EXPECT_FALSE(eager_report.valid);
  EXPECT_TRUE(HasReservoirViolation(eager_report)) << Describe(eager_report);
}

// A trip that costs more than the usable battery cannot be made by waiting: Solve
// finds nothing and says why; the exhaustive search agrees.
TEST(RobotBattery, TripBeyondTheUsableBatteryIsReportedInfeasible) {
  RoverSpec rover = MakeAmpleRover(0, 1);
  rover.energy_per_metre = 3.0;  // the trip costs 15
  rover.battery_capacity = 20;
  rover.usage_threshold = 0.5;  // 10 usable
  rover.initial_level = 20;
  rover.charge_rate = 1;
  const RobotProblem problem = MakeProblem({{0, 0}, {5, 0}}, {1}, {MakeJob("J", 0, {{0, 1}}, 0)}, rover);
  EXPECT_FALSE(CalcOptimalMakespan(problem).has_value());
  const RobotModel robot = Compile(problem);
  SolverOptions options;
  options.iflat.max_fail = 10;
  options.iflat.initial_attempts = 5;
  const SolveResult result = Solve(robot.model, options);
  EXPECT_FALSE(result.found);
  EXPECT_FALSE(result.message.empty());
}

// ---------------------------------------------------------------------------------
// Seeded random small problems.

struct RandomInstance {
  RobotProblem problem;
  bool feasible_by_construction = false;
};

// Sites on a 10 x 10 grid, 1-3 facilities, 1-4 jobs of 1-3 operations on distinct
// facilities, capacity 1-3, and either an ample battery (nothing consumes) or a tight
// one. A tight battery is feasible by construction when it charges and every load or
// unload plus the longest trip fits in what is usable (a serial schedule that waits
// for a full battery before each arm activity then works), and the first trip from
// the depot fits in the initial level.
RandomInstance MakeRandomInstance(uint64_t seed) {
  Prng prng(seed);
  RandomInstance out;
  RobotProblem& problem = out.problem;
  problem.name = "random " + std::to_string(seed);
  const int64_t num_sites = prng.UniformInt(2, 5);
  for (int64_t s = 0; s < num_sites; ++s) {
    problem.sites.push_back({"s" + std::to_string(s), static_cast<double>(prng.UniformInt(0, 10)),
                             static_cast<double>(prng.UniformInt(0, 10))});
  }
  const int64_t num_facilities = prng.UniformInt(1, 3);
  for (int64_t f = 0; f < num_facilities; ++f) {
    problem.facilities.push_back({"f" + std::to_string(f), static_cast<int>(prng.UniformInt(0, num_sites - 1))});
  }
  const int64_t num_jobs = prng.UniformInt(1, 4);
  for (int64_t j = 0; j < num_jobs; ++j) {
    std::vector<int> facilities(static_cast<size_t>(num_facilities));
    for (size_t f = 0; f < facilities.size(); ++f) facilities[f] = static_cast<int>(f);
    // A partial Fisher-Yates shuffle picks distinct facilities.
    const int64_t num_ops = prng.UniformInt(1, std::min<int64_t>(3, num_facilities));
    std::vector<RobotOperation> ops;
    for (int64_t i = 0; i < num_ops; ++i) {
      const size_t pick = static_cast<size_t>(prng.UniformInt(i, num_facilities - 1));
      std::swap(facilities[static_cast<size_t>(i)], facilities[pick]);
      ops.push_back({facilities[static_cast<size_t>(i)], prng.UniformInt(1, 6)});
    }
    problem.jobs.push_back(MakeJob("J" + std::to_string(j), static_cast<int>(prng.UniformInt(0, num_sites - 1)),
                                   std::move(ops), static_cast<int>(prng.UniformInt(0, num_sites - 1))));
  }
  RoverSpec rover;
  rover.name = "r0";
  rover.depot = static_cast<int>(prng.UniformInt(0, num_sites - 1));
  rover.speed = static_cast<double>(prng.UniformInt(1, 2));
  rover.load_duration = prng.UniformInt(0, 2);
  rover.unload_duration = prng.UniformInt(0, 2);
  rover.capacity = static_cast<int>(prng.UniformInt(1, 3));
  const bool tight = prng.Bernoulli(0.6);
  if (tight) {
    rover.energy_per_load = prng.UniformInt(0, 3);
    rover.energy_per_unload = prng.UniformInt(0, 3);
    rover.energy_per_metre = 0.5 * static_cast<double>(prng.UniformInt(1, 4));
    rover.battery_capacity = prng.UniformInt(10, 40);
    rover.usage_threshold = 0.1 * static_cast<double>(prng.UniformInt(5, 10));
    rover.initial_level = prng.UniformInt(rover.battery_capacity / 2, rover.battery_capacity);
    rover.charge_rate = prng.UniformInt(0, 4);
  } else {
    rover.battery_capacity = 10;
    rover.initial_level = 10;
  }
  problem.rovers.push_back(rover);
  FillTravel(problem);

  int64_t longest_trip = 0;
  for (const auto& row : problem.transport_energy[0]) {
    for (int64_t e : row) longest_trip = std::max(longest_trip, e);
  }
  const int64_t usable = rover.battery_capacity - rover.floor();
  const int64_t largest_step = std::max(rover.energy_per_load, rover.energy_per_unload);
  out.feasible_by_construction =
      !tight || (rover.charge_rate > 0 && largest_step + longest_trip <= usable &&
                 rover.initial_level - longest_trip >= rover.floor());
  return out;
}

size_t CountArmActivities(const RobotProblem& problem) {
  size_t count = 0;
  for (const RobotJob& job : problem.jobs) count += 2 * (job.operations.size() + 1);
  return count;
}

// 1,000 seeded random problems: every schedule Solve returns passes the validator and
// is never shorter than the exhaustive optimum (where that is cheap: at most 8 arm
// activities); a problem feasible by construction always gets a schedule; when
// nothing is found the result says why, and the exhaustive search (where cheap) finds
// nothing either or the miss is counted and reported.
TEST(RobotSolveRandom, EverySolutionIsValidOnAThousandSeededProblems) {
  int found = 0;
  int missed_feasible = 0;
  int compared = 0;
  int matched_optimum = 0;
  std::string misses;
  for (uint64_t n = 0; n < 1000; ++n) {
    const uint64_t seed = Prng::DeriveSeed(2024, n);
    const RandomInstance instance = MakeRandomInstance(seed);
    SCOPED_TRACE("instance " + std::to_string(n) + " (seed " + std::to_string(seed) + ")");
    const RobotModel robot = Compile(instance.problem);
    SolverOptions options;
    options.seed = n + 1;
    options.iflat.max_fail = 15;
    options.iflat.initial_attempts = 200;
    const SolveResult result = Solve(robot.model, options);
    std::optional<Time> optimum;
    const bool small = CountArmActivities(instance.problem) <= 8;
    if (small) optimum = CalcValidatedOptimum(instance.problem, robot);
    if (result.found) {
      ++found;
      const ValidationReport report = ValidateSchedule(robot.model, result.schedule);
      ASSERT_TRUE(report.valid) << Describe(report);
      EXPECT_EQ(report.makespan, result.schedule.makespan);
      if (small) {
        ASSERT_TRUE(optimum.has_value()) << "Solve found a schedule the exhaustive search calls impossible";
        EXPECT_GE(result.schedule.makespan, *optimum);
        ++compared;
        if (result.schedule.makespan == *optimum) ++matched_optimum;
      }
    } else {
      EXPECT_FALSE(result.message.empty());
      EXPECT_FALSE(instance.feasible_by_construction) << result.message;
      if (small && optimum.has_value()) {
        ++missed_feasible;
        misses += " " + std::to_string(n);
      }
    }
  }
  // Most instances are solvable; the counts are printed for the record.
  EXPECT_GT(found, 500);
  std::printf("random robot problems: %d solved, %d compared with the optimum (%d matched it), "
              "%d feasible ones missed:%s\n",
              found, compared, matched_optimum, missed_feasible, misses.c_str());
}

}  // namespace
}  // namespace roverloop::core
