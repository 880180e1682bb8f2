// The distributed case end to end: the scenario's rovers as `roverloop agent`
// processes joined over loopback TCP, the same trace as in one process, and agent
// processes killed for real (SIGKILL) mid-run, restarted or not; reservations published
// again after a breakdown's repair, the same in every layout.

#include <gtest/gtest.h>

#include <algorithm>
#include <csignal>
#include <memory>
#include <string>
#include <vector>

#include "coordinator/agent_processes.h"
#include "coordinator/in_process_agents.h"
#include "coordinator/link_server.h"
#include "coordinator/simulation.h"
#include "proto/scenario_generator.h"
#include "tests/coordinator/test_scenarios.h"
#include "proto/scenario_loader.h"

namespace roverloop::coordinator {
namespace {

// A coordinator and one agent process per rover of `scenario`.
struct Distributed {
  std::unique_ptr<Simulation> sim;
  std::unique_ptr<LinkServer> server;
  std::unique_ptr<AgentProcesses> processes;
};

Distributed Start(const proto::Scenario& scenario, const RunOptions& options) {
  Distributed d;
  core::StatusOr<std::unique_ptr<Simulation>> sim = Simulation::Create(scenario, options);
  EXPECT_TRUE(sim.ok()) << sim.status().message();
  if (!sim.ok()) return d;
  d.sim = std::move(sim).value();
  std::vector<std::string> names;
  for (const proto::Rover& rover : scenario.rovers()) names.push_back(rover.name());
  LinkServerOptions server_options;  // loopback, any free port, default deadlines
  core::StatusOr<std::unique_ptr<LinkServer>> server = LinkServer::Create(
      names, [scenario, options](int rover) { return MakeWelcome(scenario, options, rover); }, server_options);
  EXPECT_TRUE(server.ok()) << server.status().message();
  if (!server.ok()) return d;
  d.server = std::move(server).value();
  AgentProcessOptions process_options;
  process_options.exe = ROVERLOOP_EXE;
  process_options.port = d.server->port();
  core::StatusOr<std::unique_ptr<AgentProcesses>> processes = AgentProcesses::Start(process_options, names);
  EXPECT_TRUE(processes.ok()) << processes.status().message();
  if (processes.ok()) d.processes = std::move(processes).value();
  return d;
}

TEST(Distributed, AgentProcessesGiveTheInProcessTraceHash) {
  const proto::Scenario scenario = ThreeRovers();
  RunOptions options;
  options.seed = scenario.seed();
  Distributed d = Start(scenario, options);
  ASSERT_TRUE(d.processes);
  const RunResult result = d.sim->Run(nullptr, *d.server);
  EXPECT_TRUE(result.completed) << result.failure;
  EXPECT_EQ(result.trace_hash, "5d3f80ae296d70d0");  // tests/coordinator/trace_hash_test.cc
  for (const AgentExit& exit : d.processes->WaitAll(std::chrono::seconds(20))) {
    EXPECT_TRUE(exit.exited && exit.exit_code == 0) << exit.Describe();
  }
}

// The single-rover reduction: one rover through the coordinator over TCP gives the
// standalone run's hash.
TEST(Distributed, OneRoverOverTcpGivesTheStandaloneHash) {
  core::StatusOr<proto::Scenario> scenario =
      proto::LoadScenarioFile(std::string(ROVERLOOP_SCENARIOS_DIR) + "/lab-single.textproto");
  ASSERT_TRUE(scenario.ok()) << scenario.status().message();
  RunOptions options;
  options.seed = scenario->seed();
  Distributed d = Start(*scenario, options);
  ASSERT_TRUE(d.processes);
  const RunResult result = d.sim->Run(nullptr, *d.server);
  EXPECT_TRUE(result.completed) << result.failure;
  EXPECT_EQ(result.trace_hash, "170f73ec45f4ed4a");  // tests/coordinator/trace_hash_test.cc
}

// Kills rover r2's agent process once its rover has been observed past t = 600; the
// kill is seen at the next answer it owes.
RecordSink KillAt(AgentProcesses& processes, bool restart, bool& killed, bool& restarted) {
  return [&processes, restart, &killed, &restarted](const proto::TraceRecord& record) {
    if (!killed && record.has_observation() && record.observation().rover() == "r2" &&
        record.observation().time() > 600) {
      EXPECT_TRUE(processes.Kill(1, SIGKILL).ok());
      killed = true;
    }
    if (restart && killed && !restarted && record.has_link() && record.link().kind() == proto::LinkEvent::LOST) {
      EXPECT_TRUE(processes.Restart(1).ok());
      restarted = true;
    }
    return true;
  };
}

TEST(Distributed, AKilledAgentProcessRestartedRejoinsAndTheMissionCompletes) {
  const proto::Scenario scenario = ThreeRovers();
  RunOptions options;
  options.seed = scenario.seed();
  options.rejoin_wait_ms = 30000;  // if the others finish first, wait for it
  Distributed d = Start(scenario, options);
  ASSERT_TRUE(d.processes);
  bool killed = false, restarted = false;
  const RunResult result = d.sim->Run(KillAt(*d.processes, true, killed, restarted), *d.server);
  EXPECT_TRUE(killed);
  EXPECT_TRUE(restarted);
  EXPECT_EQ(result.agents_lost, 1);
  EXPECT_EQ(result.agents_rejoined, 1);
  EXPECT_TRUE(result.completed) << result.failure;
  EXPECT_EQ(result.completed_jobs, 9);
  for (const JobOutcome& job : result.jobs) EXPECT_TRUE(job.delivered) << job.job << ": " << job.why;
}

TEST(Distributed, AnAgentProcessKilledForGoodLeavesEveryJobDeliveredOrExplained) {
  const proto::Scenario scenario = ThreeRovers();
  RunOptions options;
  options.seed = scenario.seed();
  Distributed d = Start(scenario, options);
  ASSERT_TRUE(d.processes);
  bool killed = false, restarted = false;
  const RunResult result = d.sim->Run(KillAt(*d.processes, false, killed, restarted), *d.server);
  EXPECT_TRUE(killed);
  EXPECT_EQ(result.agents_lost, 1);
  EXPECT_EQ(result.agents_rejoined, 0);
  ASSERT_EQ(result.jobs.size(), 9u);
  for (const JobOutcome& job : result.jobs) {
    if (job.delivered) continue;
    EXPECT_EQ(job.rover, "r2") << job.job;
    EXPECT_NE(job.why.find("on board 'r2'"), std::string::npos) << job.job << ": " << job.why;
  }
  EXPECT_EQ(result.completed, result.completed_jobs == 9);
}

// Two rovers sharing one laboratory (four jobs, one operation each), and a breakdown
// from the middle of the first reservation of the fault-free plans to past the start of
// the second: both rovers repair, and republish their reservations
// (coordinator/reservation_table.h). The trace, republications and their collisions
// included, is the same in process, on threads and in agent processes.
TEST(Distributed, RepublishedReservationsGiveTheSameTraceInEveryLayout) {
  proto::GeneratorOptions generator;
  generator.family = proto::ScenarioFamily::kShared;
  generator.rovers = 2;
  generator.jobs = 4;
  generator.facilities = 1;
  generator.min_operations = 1;
  generator.max_operations = 1;
  generator.seed = 2;
  const proto::Scenario scenario = proto::MakeGeneratedScenario(generator);
  RunOptions options;
  options.seed = 2;
  struct Traced {
    RunResult result;
    std::vector<proto::FacilityReservation> planned;
    int republished = 0;
  };
  auto run_in_process = [&](const RunOptions& given, int threads) {
    Traced traced;
    core::StatusOr<std::unique_ptr<Simulation>> sim = Simulation::Create(scenario, given);
    EXPECT_TRUE(sim.ok()) << sim.status().message();
    if (!sim.ok()) return traced;
    InProcessAgents agents(threads);
    traced.result = (*sim)->Run(
        [&traced](const proto::TraceRecord& record) {
          if (record.has_plan()) {
            traced.planned.insert(traced.planned.end(), record.plan().reservations().begin(),
                                  record.plan().reservations().end());
          }
          traced.republished += record.has_reservations();
          return true;
        },
        agents);
    return traced;
  };
  Traced plain = run_in_process(options, 0);
  ASSERT_TRUE(plain.result.completed) << plain.result.failure;
  EXPECT_EQ(plain.republished, 0) << "a fault-free run publishes its plans only";
  std::sort(plain.planned.begin(), plain.planned.end(), [](const auto& a, const auto& b) { return a.from() < b.from(); });
  ASSERT_GE(plain.planned.size(), 2u);
  ASSERT_NE(plain.planned[0].rover(), plain.planned[1].rover()) << "the rovers must interleave on the laboratory";

  proto::Event& breakdown = options.events.emplace_back();
  breakdown.set_time((plain.planned[0].from() + plain.planned[0].to()) / 2);
  breakdown.mutable_facility_breakdown()->set_facility(plain.planned[0].facility());
  breakdown.mutable_facility_breakdown()->set_from(breakdown.time());
  breakdown.mutable_facility_breakdown()->set_to(plain.planned[1].from() + 1);
  const Traced inproc = run_in_process(options, 0);
  ASSERT_TRUE(inproc.result.completed) << inproc.result.failure;
  EXPECT_GT(inproc.republished, 0) << "no repair republished: the test proves nothing";
  EXPECT_EQ(run_in_process(options, 2).result.trace_hash, inproc.result.trace_hash) << "threads";

  Distributed d = Start(scenario, options);
  ASSERT_TRUE(d.processes);
  int republished = 0;
  const RunResult result = d.sim->Run(
      [&republished](const proto::TraceRecord& record) {
        republished += record.has_reservations();
        return true;
      },
      *d.server);
  EXPECT_TRUE(result.completed) << result.failure;
  EXPECT_EQ(republished, inproc.republished);
  EXPECT_EQ(result.trace_hash, inproc.result.trace_hash) << "processes";
  for (const AgentExit& exit : d.processes->WaitAll(std::chrono::seconds(20))) {
    EXPECT_TRUE(exit.exited && exit.exit_code == 0) << exit.Describe();
  }
}

}  // namespace
}  // namespace roverloop::coordinator
