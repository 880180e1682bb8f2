// Tests of one rover's SPA loop against the fake functional layer of
// tests/agents/fake_functional_layer.h (a test double of world/ without physics).
#include "agents/rover_agent.h"

#include <algorithm>
#include <cmath>
#include <optional>
#include <ostream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "core/validator.h"
#include "tests/agents/fake_functional_layer.h"

namespace roverloop::agents {
namespace {

using core::Time;

// Sites: depot (0, 0), mine (12, 0), lab (12, 9), store (0, 9). Jobs: "rock" from the
// mine through the lab to the store, "dust" from the store through the lab to the mine.
core::RobotProblem MakeProblem() {
  core::RobotProblem p;
  p.name = "two-jobs";
  p.sites = {{"depot", 0, 0}, {"mine", 12, 0}, {"lab", 12, 9}, {"store", 0, 9}};
  p.facilities = {{"lab", 2}};
  p.jobs = {{"rock", 1, {{0, 6}}, 3}, {"dust", 3, {{0, 4}}, 1}};
  core::RoverSpec rover;
  rover.name = "r1";
  rover.depot = 0;
  rover.speed = 1.0;
  rover.load_duration = 2;
  rover.unload_duration = 2;
  rover.capacity = 2;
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
  p.transport_energy = p.travel;
  for (size_t i = 0; i < n; ++i) {
    for (size_t j = 0; j < n; ++j) {
      const double d = std::hypot(p.sites[i].x - p.sites[j].x, p.sites[i].y - p.sites[j].y);
      p.travel[0][i][j] = static_cast<Time>(std::ceil(d / rover.speed));
      p.transport_energy[0][i][j] = static_cast<int64_t>(std::ceil(d * rover.energy_per_metre));
    }
  }
  return p;
}

void ExpectValidExecution(const RoverAgent& agent) {
  const core::Model model = agent.MakeExecutedModel();
  const core::ValidationReport report = core::ValidateSchedule(model, agent.MakeExecutedSchedule());
  for (const core::Violation& v : report.violations) ADD_FAILURE() << v.message;
  EXPECT_TRUE(report.valid);
  for (const ActivityExecution& a : agent.report().activities) {
    EXPECT_GE(a.actual_start, 0) << a.name;
    EXPECT_GE(a.actual_end, a.actual_start) << a.name;
  }
}

bool HasGhost(const RoverAgent& agent, const std::string& text) {
  for (const core::Activity& a : agent.model().activities) {
    if (a.name.rfind(kGhostPrefix, 0) == 0 && a.name.find(text) != std::string::npos) return true;
  }
  return false;
}

AgentOptions Options(RepairStrategy strategy, bool iflat = false) {
  AgentOptions options;
  options.strategy = strategy;
  options.iflat_after_repair = iflat;
  options.plan_max_fail = 50;
  options.repair_max_fail = 20;
  options.repair_max_iterations = 100;
  return options;
}

TEST(RoverAgentTest, BadArgumentsAreErrorsNotCrashes) {
  const core::RobotProblem problem = MakeProblem();
  EXPECT_EQ(RoverAgent::Create(problem, 3, AgentOptions{}).status().message(),
            "rover = 3: must be in [0, 1) with a travel and energy matrix per rover");
  EXPECT_EQ(RoverAgent::Create(problem, 0, AgentOptions{}, {0, 0}).status().message(),
            "jobs[1] = 0: must be a distinct job index in [0, 2)");
  // A good agent plans once.
  const std::unique_ptr<RoverAgent> agent = MakeAgent(problem, 0, AgentOptions{});
  EXPECT_TRUE(agent->Cycle(proto::Observation{}).empty());  // nothing before a plan
  ASSERT_TRUE(agent->Plan().ok());
  EXPECT_EQ(agent->Plan().message(), "Plan() was already called: the agent plans once");
}

TEST(RoverAgentTest, WithoutEventsExecutionFollowsThePlan) {
  const core::RobotProblem problem = MakeProblem();
  const std::unique_ptr<RoverAgent> agent_owner = MakeAgent(problem, 0, Options(RepairStrategy::kLocal));
  RoverAgent& agent = *agent_owner;
  ASSERT_TRUE(agent.Plan().ok());
  FakeRover world(problem, {});
  const std::vector<proto::Command> commands = RunMission(agent, world);
  ASSERT_TRUE(agent.done()) << agent.failure();
  EXPECT_FALSE(agent.failed());
  EXPECT_TRUE(agent.report().repairs.empty());
  EXPECT_EQ(agent.report().propagations, 0);
  for (const ActivityExecution& a : agent.report().activities) {
    EXPECT_EQ(a.actual_start, a.planned_start) << a.name;
    EXPECT_EQ(a.actual_end, a.planned_end) << a.name;
  }
  EXPECT_EQ(agent.actual_makespan(), agent.planned_makespan());
  EXPECT_GT(agent.planned_makespan(), 0);
  ExpectValidExecution(agent);
  // Six arm activities: a start and an end each, and loads and unloads name their job.
  int loads = 0, unloads = 0;
  for (const proto::Command& c : commands) {
    EXPECT_EQ(c.rover(), "r1");
    if (c.kind() == proto::Command::START_LOAD) ++loads;
    if (c.kind() == proto::Command::START_UNLOAD) ++unloads;
    if (c.kind() == proto::Command::START_LOAD || c.kind() == proto::Command::START_UNLOAD) {
      EXPECT_FALSE(c.job().empty());
      EXPECT_EQ(c.activity().job(), c.job());
    }
  }
  EXPECT_EQ(loads, 4);
  EXPECT_EQ(unloads, 4);
}

// A repair strategy, with or without IFLAT after the repair.
struct StrategyCase {
  RepairStrategy strategy;
  bool iflat;
};

// The case's name in ctest: "local", "globalWithIflat", ...
std::string CaseName(const StrategyCase& c) {
  return std::string(RepairStrategyName(c.strategy)) + (c.iflat ? "WithIflat" : "");
}

// ctest shows the case by name, not by its bytes.
void PrintTo(const StrategyCase& c, std::ostream* out) { *out << CaseName(c); }

class StrategyTest : public ::testing::TestWithParam<StrategyCase> {
 protected:
  AgentOptions options() const { return Options(GetParam().strategy, GetParam().iflat); }
};

TEST_P(StrategyTest, DurationChangeIsRepairedAndEveryJobCompletes) {
  const core::RobotProblem problem = MakeProblem();
  const std::unique_ptr<RoverAgent> agent_owner = MakeAgent(problem, 0, options());
  RoverAgent& agent = *agent_owner;
  ASSERT_TRUE(agent.Plan().ok());
  FakeRover world(problem, {DurationChange(1, Ref("rock", proto::ActivityRef::PROCESS, 1), 9)});
  RunMission(agent, world);
  ASSERT_TRUE(agent.done()) << agent.failure();
  ASSERT_FALSE(agent.report().repairs.empty());
  const proto::RepairRecord& repair = agent.report().repairs.front();
  EXPECT_EQ(repair.time(), 1);
  EXPECT_EQ(repair.cause(), "duration change of rock.P1 (+9)");
  EXPECT_TRUE(repair.succeeded());
  EXPECT_EQ(repair.strategy(), GetParam().strategy == RepairStrategy::kGlobal ? proto::RepairRecord::GLOBAL
                                                                                 : proto::RepairRecord::LOCAL);
  EXPECT_EQ(repair.rover(), "r1");
  EXPECT_EQ(agent.report().repairs.size(), agent.report().repair_wall_seconds.size());
  EXPECT_EQ(agent.report().events.size(), 1u);
  ExpectValidExecution(agent);
  // The process really took 6 + 9.
  const ActivityExecution& p1 = agent.report().activities[2];
  EXPECT_EQ(p1.name, "rock.P1");
  EXPECT_EQ(p1.actual_end - p1.actual_start, 15);
}

TEST_P(StrategyTest, FacilityBreakdownBecomesAGhostAndEveryJobCompletes) {
  const core::RobotProblem problem = MakeProblem();
  const std::unique_ptr<RoverAgent> planned_owner = MakeAgent(problem, 0, options());
  RoverAgent& planned = *planned_owner;
  ASSERT_TRUE(planned.Plan().ok());
  // Break the lab down over the first planned process.
  Time first = planned.report().activities[2].planned_start;
  for (const ActivityExecution& a : planned.report().activities) {
    if (a.ref.kind() == proto::ActivityRef::PROCESS) first = std::min(first, a.planned_start);
  }
  const Time from = first, to = first + 12;
  const std::unique_ptr<RoverAgent> agent_owner = MakeAgent(problem, 0, options());
  RoverAgent& agent = *agent_owner;
  ASSERT_TRUE(agent.Plan().ok());
  FakeRover world(problem, {Breakdown(0, "lab", from, to)});
  RunMission(agent, world);
  ASSERT_TRUE(agent.done()) << agent.failure();
  EXPECT_TRUE(HasGhost(agent, "breakdown of facility 'lab'"));
  ASSERT_FALSE(agent.report().repairs.empty());
  EXPECT_EQ(agent.report().repairs.front().cause(),
            "breakdown of facility 'lab' over [" + std::to_string(from) + ", " + std::to_string(to) + ")");
  ExpectValidExecution(agent);
  for (const auto& [start, end] : world.processes()) EXPECT_TRUE(end <= from || start >= to) << start << ".." << end;
  EXPECT_GT(agent.actual_makespan(), agent.planned_makespan());
}

TEST_P(StrategyTest, CapacityLossIsAGhostUse) {
  core::RobotProblem problem = MakeProblem();
  const std::unique_ptr<RoverAgent> planned_owner = MakeAgent(problem, 0, options());
  RoverAgent& planned = *planned_owner;
  ASSERT_TRUE(planned.Plan().ok());
  const Time makespan = planned.planned_makespan();
  // Capacity 2 -> 1 over the whole mission: never two items on board.
  proto::Event loss;
  loss.set_time(0);
  loss.mutable_capacity_loss()->set_rover("r1");
  loss.mutable_capacity_loss()->set_amount(1);
  loss.mutable_capacity_loss()->set_from(0);
  loss.mutable_capacity_loss()->set_to(10 * makespan);
  const std::unique_ptr<RoverAgent> agent_owner = MakeAgent(problem, 0, options());
  RoverAgent& agent = *agent_owner;
  ASSERT_TRUE(agent.Plan().ok());
  FakeRover world(problem, {loss});
  RunMission(agent, world);
  ASSERT_TRUE(agent.done()) << agent.failure();
  EXPECT_TRUE(HasGhost(agent, "capacity loss of 1"));
  EXPECT_EQ(world.max_carried(), 1);
  ExpectValidExecution(agent);
}

TEST_P(StrategyTest, EnergyLossIsAGhostConsumptionAndTheRoverWaitsToRecharge) {
  const core::RobotProblem problem = MakeProblem();
  // The floor is 10; at time 1 the rover has 100 - 12 (the trip to the mine) + 1 = 89.
  // Losing 78 leaves 11: it must recharge before going on.
  proto::Event loss;
  loss.set_time(1);
  loss.mutable_energy_loss()->set_rover("r1");
  loss.mutable_energy_loss()->set_amount(78);
  const std::unique_ptr<RoverAgent> agent_owner = MakeAgent(problem, 0, options());
  RoverAgent& agent = *agent_owner;
  ASSERT_TRUE(agent.Plan().ok());
  FakeRover world(problem, {loss});
  RunMission(agent, world);
  ASSERT_TRUE(agent.done()) << agent.failure();
  EXPECT_TRUE(HasGhost(agent, "energy loss of 78 at 1"));
  // The world and the model agree on the level, so no resynchronisation was needed.
  EXPECT_FALSE(HasGhost(agent, "battery resynchronisation"));
  EXPECT_GT(agent.actual_makespan(), agent.planned_makespan());
  ExpectValidExecution(agent);
}

TEST_P(StrategyTest, HiddenOverrunIsSensedAndAbsorbed) {
  const core::RobotProblem problem = MakeProblem();
  const std::unique_ptr<RoverAgent> agent_owner = MakeAgent(problem, 0, options());
  RoverAgent& agent = *agent_owner;
  ASSERT_TRUE(agent.Plan().ok());
  FakeRover world(problem, {});
  world.AddHiddenExtra(Ref("rock", proto::ActivityRef::LOAD, 0), 5);
  RunMission(agent, world);
  ASSERT_TRUE(agent.done()) << agent.failure();
  EXPECT_GT(agent.report().propagations + static_cast<int64_t>(agent.report().repairs.size()), 0);
  const ActivityExecution& l0 = agent.report().activities[0];
  EXPECT_EQ(l0.name, "rock.L0");
  EXPECT_EQ(l0.actual_end - l0.actual_start, 7);
  ExpectValidExecution(agent);
}

TEST_P(StrategyTest, ActivityDelayPostponesTheStart) {
  const core::RobotProblem problem = MakeProblem();
  const std::unique_ptr<RoverAgent> agent_owner = MakeAgent(problem, 0, options());
  RoverAgent& agent = *agent_owner;
  ASSERT_TRUE(agent.Plan().ok());
  const ActivityExecution planned_l0 = agent.report().activities[0];
  proto::Event delay;
  delay.set_time(0);
  *delay.mutable_activity_delay()->mutable_activity() = planned_l0.ref;
  delay.mutable_activity_delay()->set_amount(8);
  FakeRover world(problem, {delay});
  RunMission(agent, world);
  ASSERT_TRUE(agent.done()) << agent.failure();
  // The load waits 8 after its command (the world's meaning): the agent commands it at
  // its planned start, counts the wait in it, and the arm works from planned start + 8.
  const ActivityExecution& l0 = agent.report().activities[0];
  EXPECT_EQ(l0.actual_start, planned_l0.planned_start);
  EXPECT_EQ(l0.actual_end, planned_l0.planned_end + 8);
  ExpectValidExecution(agent);
}

TEST_P(StrategyTest, BreakdownPastTheHorizonFailsTheMissionWithAReason) {
  const core::RobotProblem problem = MakeProblem();
  const std::unique_ptr<RoverAgent> agent_owner = MakeAgent(problem, 0, options());
  RoverAgent& agent = *agent_owner;
  ASSERT_TRUE(agent.Plan().ok());
  const Time horizon = agent.model().horizon;
  FakeRover world(problem, {Breakdown(0, "lab", 0, horizon + 1000)});
  RunMission(agent, world, horizon + 10);
  EXPECT_FALSE(agent.done());
  ASSERT_TRUE(agent.failed());
  EXPECT_LT(world.time(), 5) << "the failure must be found at once, not at the horizon";
  EXPECT_NE(agent.failure().find("mission failed at time 0: no schedule repairs breakdown of facility 'lab' over [0, " +
                                 std::to_string(horizon + 1000) + ")"),
            std::string::npos)
      << agent.failure();
  EXPECT_FALSE(agent.report().repairs.empty());
  EXPECT_FALSE(agent.report().repairs.back().succeeded());
  EXPECT_FALSE(agent.report().repairs.back().failure().empty());
  // Once failed, the agent commands nothing.
  EXPECT_TRUE(agent.Cycle(world.Observe()).empty());
}

INSTANTIATE_TEST_SUITE_P(Strategies, StrategyTest,
                         ::testing::Values(StrategyCase{RepairStrategy::kLocal, false},
                                           StrategyCase{RepairStrategy::kGlobal, false},
                                           StrategyCase{RepairStrategy::kLocal, true},
                                           StrategyCase{RepairStrategy::kGlobal, true}),
                         [](const auto& param_info) { return CaseName(param_info.param); });

TEST(RoverAgentTest, SameInputsGiveTheSameCommands) {
  const core::RobotProblem problem = MakeProblem();
  auto run = [&](RepairStrategy strategy) {
    const std::unique_ptr<RoverAgent> agent_owner = MakeAgent(problem, 0, Options(strategy, true));
    RoverAgent& agent = *agent_owner;
    EXPECT_TRUE(agent.Plan().ok());
    FakeRover world(problem, {DurationChange(1, Ref("dust", proto::ActivityRef::LOAD, 0), 4),
                              Breakdown(2, "lab", 20, 30)});
    std::string trace;
    for (const proto::Command& c : RunMission(agent, world)) trace += c.SerializeAsString();
    for (const proto::RepairRecord& r : agent.report().repairs) trace += r.SerializeAsString();
    EXPECT_TRUE(agent.done()) << agent.failure();
    return trace;
  };
  for (RepairStrategy strategy : {RepairStrategy::kLocal, RepairStrategy::kGlobal}) {
    const std::string first = run(strategy);
    EXPECT_FALSE(first.empty());
    EXPECT_EQ(first, run(strategy));
  }
}

TEST(RoverAgentTest, ServesOnlyItsJobs) {
  const core::RobotProblem problem = MakeProblem();
  const std::unique_ptr<RoverAgent> agent_owner = MakeAgent(problem, 0, Options(RepairStrategy::kLocal), {1});
  RoverAgent& agent = *agent_owner;
  ASSERT_TRUE(agent.Plan().ok());
  EXPECT_EQ(agent.robot_model().job_activities.size(), 1u);
  EXPECT_EQ(agent.report().activities.front().ref.job(), "dust");
  FakeRover world(problem, {});
  for (const proto::Command& c : RunMission(agent, world)) EXPECT_NE(c.job(), "rock");
  EXPECT_TRUE(agent.done()) << agent.failure();
}

}  // namespace
}  // namespace roverloop::agents
