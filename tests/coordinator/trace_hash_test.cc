// Whole-run trace hashes, pinned (STYLE.md, "Determinism": Box2D's own tests assert one
// fixed state hash). A change that moves one of these must say why in its commit.

#include <gtest/gtest.h>

#include <string>

#include "coordinator/in_process_agents.h"
#include "coordinator/simulation.h"
#include "proto/scenario_generator.h"
#include "tests/coordinator/test_scenarios.h"
#include "proto/scenario_loader.h"

namespace roverloop::coordinator {
namespace {

proto::Scenario Load(const std::string& name) {
  core::StatusOr<proto::Scenario> scenario =
      proto::LoadScenarioFile(std::string(ROVERLOOP_SCENARIOS_DIR) + "/" + name + ".textproto");
  EXPECT_TRUE(scenario.ok()) << scenario.status().message();
  return scenario.ok() ? *scenario : proto::Scenario();
}

// The run's hash with its agents on `threads` threads (0: on the host's thread).
std::string HashOf(const proto::Scenario& scenario, const proto::EventScript* script = nullptr, int threads = 0) {
  RunOptions options;
  options.seed = scenario.seed();
  GatherEvents(scenario, script, options);
  core::StatusOr<std::unique_ptr<Simulation>> sim = Simulation::Create(scenario, options);
  EXPECT_TRUE(sim.ok()) << sim.status().message();
  if (!sim.ok()) return "";
  InProcessAgents agents(threads);
  const RunResult result = (*sim)->Run(nullptr, agents);
  EXPECT_TRUE(result.completed) << result.failure;
  return result.trace_hash;
}

TEST(TraceHash, LabSingle) { EXPECT_EQ(HashOf(Load("lab-single")), "170f73ec45f4ed4a"); }

TEST(TraceHash, LabSingleWithItsEventsFile) {
  core::StatusOr<proto::EventScript> script =
      proto::LoadEventScriptFile(std::string(ROVERLOOP_SCENARIOS_DIR) + "/lab-single-events.textproto");
  ASSERT_TRUE(script.ok()) << script.status().message();
  EXPECT_EQ(HashOf(Load("lab-single"), &*script), "6486aef956b9dc4c");
}

TEST(TraceHash, LunarOxygen) { EXPECT_EQ(HashOf(Load("lunar-oxygen")), "d94c5dcdd1b851ea"); }

TEST(TraceHash, LunarOxygenFleet) { EXPECT_EQ(HashOf(Load("lunar-oxygen-fleet")), "10636e57d281e07a"); }

TEST(TraceHash, ThreeRoverGenerated) { EXPECT_EQ(HashOf(ThreeRovers()), "5d3f80ae296d70d0"); }

// Lockstep: agents working in parallel change nothing, whatever the thread count.
TEST(TraceHash, SameOnAThreadPoolOfAnySize) {
  core::StatusOr<proto::EventScript> script =
      proto::LoadEventScriptFile(std::string(ROVERLOOP_SCENARIOS_DIR) + "/lab-single-events.textproto");
  ASSERT_TRUE(script.ok()) << script.status().message();
  for (int threads : {1, 2, 4}) {
    EXPECT_EQ(HashOf(Load("lab-single"), &*script, threads), "6486aef956b9dc4c") << threads << " threads";
    EXPECT_EQ(HashOf(ThreeRovers(), nullptr, threads), "5d3f80ae296d70d0") << threads << " threads";
  }
}

}  // namespace
}  // namespace roverloop::coordinator
