// Whole runs of one rover's SPA loop (DESIGN.md, "The SPA loop", "Determinism"): the
// plan is executed as planned without events, every kind of event is absorbed or
// stops the mission with a reason, runs are reproducible and a trace replays.

#include "coordinator/simulation.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <string>
#include <utility>
#include <vector>

#include "coordinator/in_process_agents.h"
#include "core/check.h"
#include "core/validator.h"
#include "proto/scenario_loader.h"

namespace roverloop::coordinator {
namespace {

using Strategy = proto::RepairRecord::Strategy;
constexpr Strategy kLocal = proto::RepairRecord::LOCAL;
constexpr Strategy kGlobal = proto::RepairRecord::GLOBAL;

std::string StrategyName(Strategy strategy) { return strategy == kGlobal ? "global" : "local"; }

proto::Scenario Load(const std::string& name) {
  core::StatusOr<proto::Scenario> scenario =
      proto::LoadScenarioFile(std::string(ROVERLOOP_SCENARIOS_DIR) + "/" + name + ".textproto");
  EXPECT_TRUE(scenario.ok()) << scenario.status().message();
  return scenario.ok() ? *scenario : proto::Scenario();
}

struct RecordedRun {
  std::unique_ptr<Simulation> sim;
  // The agents ran in this process: the tests look into them after the run.
  std::unique_ptr<InProcessAgents> agents = std::make_unique<InProcessAgents>();
  RunResult result;
  std::vector<proto::TraceRecord> records;
};

RecordedRun RunScenario(const proto::Scenario& scenario, RunOptions options) {
  RecordedRun run;
  core::StatusOr<std::unique_ptr<Simulation>> made = Simulation::Create(scenario, std::move(options));
  EXPECT_TRUE(made.ok()) << made.status().message();
  if (!made.ok()) return run;
  run.sim = std::move(made).value();
  run.result = run.sim->Run(
      [&run](const proto::TraceRecord& record) {
        run.records.push_back(record);
        return true;
      },
      *run.agents);
  return run;
}

RunOptions Options(Strategy strategy, std::vector<proto::Event> events = {}, uint64_t seed = 1) {
  RunOptions options;
  options.strategy = strategy;
  options.seed = seed;
  options.events = std::move(events);
  return options;
}

proto::ActivityRef Ref(const std::string& job, proto::ActivityRef::Kind kind, int index) {
  proto::ActivityRef ref;
  ref.set_job(job);
  ref.set_kind(kind);
  ref.set_index(index);
  return ref;
}

proto::Event Delay(core::Time time, const proto::ActivityRef& activity, int64_t amount) {
  proto::Event e;
  e.set_time(time);
  *e.mutable_activity_delay()->mutable_activity() = activity;
  e.mutable_activity_delay()->set_amount(amount);
  return e;
}

proto::Event DurationChange(core::Time time, const proto::ActivityRef& activity, int64_t extra) {
  proto::Event e;
  e.set_time(time);
  *e.mutable_duration_change()->mutable_activity() = activity;
  e.mutable_duration_change()->set_extra(extra);
  return e;
}

proto::Event Breakdown(core::Time time, const std::string& facility, core::Time from, core::Time to) {
  proto::Event e;
  e.set_time(time);
  e.mutable_facility_breakdown()->set_facility(facility);
  e.mutable_facility_breakdown()->set_from(from);
  e.mutable_facility_breakdown()->set_to(to);
  return e;
}

proto::Event CapacityLoss(core::Time time, int amount, core::Time from, core::Time to) {
  proto::Event e;
  e.set_time(time);
  e.mutable_capacity_loss()->set_rover("robot");
  e.mutable_capacity_loss()->set_amount(amount);
  e.mutable_capacity_loss()->set_from(from);
  e.mutable_capacity_loss()->set_to(to);
  return e;
}

proto::Event EnergyLoss(core::Time time, int64_t amount) {
  proto::Event e;
  e.set_time(time);
  e.mutable_energy_loss()->set_rover("robot");
  e.mutable_energy_loss()->set_amount(amount);
  return e;
}

// The executed schedule satisfies every constraint of the executed model: facilities,
// the arm, the carrying capacity, and the battery never under its floor.
const agents::RoverAgent& AgentOf(const RecordedRun& run, int rover) {
  const agents::AgentSession* session = run.agents->session(rover);
  ROVERLOOP_CHECK(session != nullptr && session->agent() != nullptr);
  return *session->agent();
}

void ExpectExecutionValid(const RecordedRun& run) {
  for (int r = 0; r < static_cast<int>(run.sim->problem().rovers.size()); ++r) {
    const agents::RoverAgent& agent = AgentOf(run, r);
    const core::ValidationReport report =
        core::ValidateSchedule(agent.MakeExecutedModel(), agent.MakeExecutedSchedule());
    std::string violations;
    for (const core::Violation& v : report.violations) violations += v.message + "\n";
    EXPECT_TRUE(report.valid) << agent.rover_name() << ":\n" << violations;
  }
}

TEST(SimulationTest, LabSingleWithoutEventsExecutesThePlan) {
  const RecordedRun run = RunScenario(Load("lab-single"), Options(kLocal));
  ASSERT_TRUE(run.result.completed) << run.result.failure;
  EXPECT_EQ(run.result.completed_jobs, 6);
  EXPECT_EQ(run.result.actual_makespan, run.result.planned_makespan);
  const agents::RoverAgent& agent = AgentOf(run, 0);
  ASSERT_FALSE(agent.report().activities.empty());
  // Every activity ran for its planned duration, in the planned order, never early.
  // (Exact start times drift by the seconds the rover turns in place before a drive,
  // which the straight-line travel times of the model leave out.)
  std::vector<std::pair<core::Time, std::string>> planned, actual;
  for (const agents::ActivityExecution& a : agent.report().activities) {
    EXPECT_GE(a.actual_start, a.planned_start) << a.name;
    EXPECT_EQ(a.actual_end - a.actual_start, a.planned_end - a.planned_start) << a.name;
    if (a.ref.kind() != proto::ActivityRef::PROCESS) {
      planned.emplace_back(a.planned_start, a.name);
      actual.emplace_back(a.actual_start, a.name);
    }
  }
  std::sort(planned.begin(), planned.end());
  std::sort(actual.begin(), actual.end());
  for (size_t i = 0; i < planned.size(); ++i) EXPECT_EQ(planned[i].second, actual[i].second) << i;
  ExpectExecutionValid(run);
}

struct EventCase {
  std::string name;
  std::vector<proto::Event> events;
};

// One event case under one repair strategy.
struct EventRun {
  EventCase event_case;
  Strategy strategy;
};

// ctest names show the case and the strategy by name ("Delay, local"), not the
// strategy's number.
void PrintTo(const EventRun& run, std::ostream* out) {
  *out << run.event_case.name << ", " << StrategyName(run.strategy);
}

class EventTest : public ::testing::TestWithParam<EventRun> {};

TEST_P(EventTest, CompletesWithAValidExecution) {
  const auto& [event_case, strategy] = GetParam();
  const RecordedRun run = RunScenario(Load("lab-single"), Options(strategy, event_case.events));
  ASSERT_TRUE(run.result.completed) << run.result.failure;
  EXPECT_EQ(run.result.completed_jobs, 6);
  EXPECT_FALSE(AgentOf(run, 0).report().events.empty());
  ExpectExecutionValid(run);
}

std::vector<EventCase> EventCases() {
  using K = proto::ActivityRef;
  return {
      {"Delay", {Delay(0, Ref("sample1", K::LOAD, 0), 30), Delay(50, Ref("sample3", K::UNLOAD, 1), 40)}},
      {"DurationChange", {DurationChange(100, Ref("sample2", K::PROCESS, 1), 25),
                          DurationChange(0, Ref("sample3", K::LOAD, 0), 20)}},
      {"FacilityBreakdown", {Breakdown(200, "furnace", 250, 850), Breakdown(0, "centrifuge", 0, 400)}},
      // Announced at 0: a loss announced at its start finds the rover carrying what the
      // plan has on board then, which no repair can put down (the plan decides).
      {"CapacityLoss", {CapacityLoss(0, 1, 400, 700), CapacityLoss(0, 2, 100, 200)}},
      {"EnergyLoss", {EnergyLoss(600, 150), EnergyLoss(2500, 100)}},
      {"AllFiveScripted",
       {Delay(0, Ref("sample1", K::LOAD, 0), 30), DurationChange(100, Ref("sample2", K::PROCESS, 1), 25),
        Breakdown(200, "furnace", 250, 850), CapacityLoss(400, 1, 400, 700), EnergyLoss(600, 150)}},
  };
}

std::vector<EventRun> EventRuns() {
  std::vector<EventRun> runs;
  for (const EventCase& event_case : EventCases()) {
    for (Strategy strategy : {kLocal, kGlobal}) runs.push_back({event_case, strategy});
  }
  return runs;
}

INSTANTIATE_TEST_SUITE_P(LabSingle, EventTest, ::testing::ValuesIn(EventRuns()), [](const auto& test) {
  return test.param.event_case.name + "_" + StrategyName(test.param.strategy);
});

TEST(SimulationTest, ScriptedEventFileCompletesWithBothStrategies) {
  core::StatusOr<proto::EventScript> script =
      proto::LoadEventScriptFile(std::string(ROVERLOOP_SCENARIOS_DIR) + "/lab-single-events.textproto");
  ASSERT_TRUE(script.ok()) << script.status().message();
  const proto::Scenario scenario = Load("lab-single");
  for (Strategy strategy : {kLocal, kGlobal}) {
    RunOptions options = Options(strategy);
    GatherEvents(scenario, &*script, options);
    const RecordedRun run = RunScenario(scenario, options);
    EXPECT_TRUE(run.result.completed) << StrategyName(strategy) << ": " << run.result.failure;
    EXPECT_EQ(run.result.completed_jobs, 6);
    ExpectExecutionValid(run);
  }
}

TEST(SimulationTest, LargeLateEnergyLossIsRecoveredByWaitingToRecharge) {
  // 500 units lost mid-mission take the battery far below its floor: the rover waits
  // where it stands until it has recharged, with either strategy.
  for (Strategy strategy : {kLocal, kGlobal}) {
    const RecordedRun run = RunScenario(Load("lab-single"), Options(strategy, {EnergyLoss(1500, 500)}));
    ASSERT_TRUE(run.result.completed) << StrategyName(strategy) << ": " << run.result.failure;
    EXPECT_EQ(run.result.completed_jobs, 6);
    EXPECT_FALSE(AgentOf(run, 0).report().events.empty());
    ExpectExecutionValid(run);
  }
}

TEST(SimulationTest, OverlappingBreakdownsOfOneFacilityAreOneOutage) {
  // A second breakdown of the spectrometer inside the first (the case a random
  // campaign drew for seed 1): the facility is down over the union, and the mission
  // waits it out with either strategy.
  for (Strategy strategy : {kLocal, kGlobal}) {
    const RecordedRun run = RunScenario(
        Load("lab-single"),
        Options(strategy, {Breakdown(1418, "spectrometer", 1418, 1997), Breakdown(1468, "spectrometer", 1468, 1560)}));
    ASSERT_TRUE(run.result.completed) << StrategyName(strategy) << ": " << run.result.failure;
    EXPECT_EQ(run.result.completed_jobs, 6);
    ExpectExecutionValid(run);
  }
}

TEST(SimulationTest, EndlessBreakdownStopsWithAReason) {
  // The furnace never comes back: samples 2, 3, 4 and 6 can never be processed.
  for (Strategy strategy : {kLocal, kGlobal}) {
    const RecordedRun run = RunScenario(Load("lab-single"),
                                Options(strategy, {Breakdown(10, "furnace", 10, int64_t{1} << 40)}));
    EXPECT_FALSE(run.result.completed);
    ASSERT_TRUE(run.result.failed);
    EXPECT_EQ(run.result.failure.rfind("rover robot: mission failed at time 10: ", 0), 0u)
        << run.result.failure;
    EXPECT_NE(run.result.failure.find("breakdown of facility 'furnace'"), std::string::npos)
        << run.result.failure;
    EXPECT_EQ(run.result.end_time, 10);
  }
}

TEST(SimulationTest, SameSeedSameTraceHash) {
  const proto::Scenario scenario = Load("lunar-oxygen");
  const RecordedRun first = RunScenario(scenario, Options(kLocal));
  const RecordedRun second = RunScenario(scenario, Options(kLocal));
  ASSERT_TRUE(first.result.completed) << first.result.failure;
  EXPECT_EQ(first.result.trace_hash, second.result.trace_hash);
  EXPECT_EQ(first.result.num_records, second.result.num_records);
  EXPECT_EQ(first.result.trace_hash.size(), 16u);
  // The crater rim slips draw from the seed: another seed drives differently.
  const RecordedRun reseeded = RunScenario(scenario, Options(kLocal, {}, 2));
  EXPECT_TRUE(reseeded.result.completed) << reseeded.result.failure;
  EXPECT_NE(first.result.trace_hash, reseeded.result.trace_hash);
}

TEST(SimulationTest, StrategyIsPartOfTheTrace) {
  const proto::Scenario scenario = Load("lab-single");
  const std::vector<proto::Event> events = {EnergyLoss(600, 150)};
  const RecordedRun local = RunScenario(scenario, Options(kLocal, events));
  const RecordedRun global = RunScenario(scenario, Options(kGlobal, events));
  EXPECT_NE(local.result.trace_hash, global.result.trace_hash);
}

// Replays `records` as `roverloop replay` does; returns the index of the first record
// that differs, or -1 when every record is identical.
int64_t FirstDifference(const proto::Scenario& scenario, const std::vector<proto::TraceRecord>& records) {
  core::StatusOr<std::unique_ptr<Simulation>> sim = Simulation::Create(scenario, OptionsOfTrace(records));
  EXPECT_TRUE(sim.ok()) << sim.status().message();
  if (!sim.ok()) return -2;
  size_t index = 0;
  int64_t difference = -1;
  (*sim)->Run([&](const proto::TraceRecord& record) {
    if (index >= records.size() || record.SerializeAsString() != records[index].SerializeAsString()) {
      difference = static_cast<int64_t>(index);
      return false;
    }
    ++index;
    return true;
  });
  if (difference < 0 && index != records.size()) difference = static_cast<int64_t>(index);
  return difference;
}

TEST(SimulationTest, ReplayReproducesATraceAndFindsATamperedOne) {
  const proto::Scenario scenario = Load("lab-single");
  proto::RandomCampaign campaign;
  campaign.set_duration_change_rate(0.002);
  campaign.set_max_extra(60);
  RunOptions options = Options(kLocal, {EnergyLoss(600, 150)});
  options.campaigns.push_back(campaign);
  RecordedRun run = RunScenario(scenario, options);
  ASSERT_TRUE(run.result.completed) << run.result.failure;
  ASSERT_GT(run.records.size(), 10u);
  ASSERT_TRUE(run.records.front().has_header());
  EXPECT_EQ(FirstDifference(scenario, run.records), -1);

  // One observation's battery level changed: the replay stops at that record.
  size_t tampered = 0;
  int observations = 0;
  for (size_t i = 0; i < run.records.size() && tampered == 0; ++i) {
    if (run.records[i].has_observation() && ++observations == 50) tampered = i;
  }
  ASSERT_GT(tampered, 0u);
  proto::Observation* observation = run.records[tampered].mutable_observation();
  observation->set_battery_level(observation->battery_level() - 1);
  EXPECT_EQ(FirstDifference(scenario, run.records), static_cast<int64_t>(tampered));
}

}  // namespace
}  // namespace roverloop::coordinator
