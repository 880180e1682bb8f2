// Lost agents (DESIGN.md, "Faults"): a link that fails loses that rover, never the run;
// its rover stops, its jobs not on board go to the other rovers, a rejoined agent
// replans from the current state, every job is delivered or said why not, and the
// trace replays the losses and rejoins. The links here fail on cue in this process;
// tests/cli runs the same with agent processes killed for real.

#include <gtest/gtest.h>

#include <memory>
#include <string>
#include <vector>

#include "coordinator/in_process_agents.h"
#include "coordinator/simulation.h"
#include "proto/scenario_generator.h"
#include "tests/coordinator/test_scenarios.h"

namespace roverloop::coordinator {
namespace {

// A link that answers like `inner` until its `fail_at`-th answer, which is lost.
class FailingLink : public AgentLink {
 public:
  FailingLink(std::unique_ptr<AgentLink> inner, int fail_at) : inner_(std::move(inner)), fail_at_(fail_at) {}
  void Send(const proto::Envelope& request) override { inner_->Send(request); }
  core::StatusOr<proto::Envelope> Receive() override {
    core::StatusOr<proto::Envelope> answer = inner_->Receive();
    if (++answers_ == fail_at_) return core::Status::Error("disconnected (the test cut the link)");
    return answer;
  }
  void Close(const std::string& reason) override { inner_->Close(reason); }

 private:
  std::unique_ptr<AgentLink> inner_;
  int fail_at_;
  int answers_ = 0;
};

// Agents in this process; rover `rover`'s first link fails at its `fail_at`-th answer,
// and its agent comes back after `rejoin_after` calls to Rejoined (-1: never).
class FlakyAgents : public AgentConnector {
 public:
  FlakyAgents(int rover, int fail_at, int rejoin_after)
      : rover_(rover), fail_at_(fail_at), rejoin_after_(rejoin_after) {}

  core::StatusOr<std::unique_ptr<AgentLink>> Connect(int rover, const proto::Welcome& welcome) override {
    core::StatusOr<std::unique_ptr<AgentLink>> link = inner_.Connect(rover, welcome);
    if (!link.ok() || rover != rover_ || failed_once_) return link;
    failed_once_ = true;
    return std::unique_ptr<AgentLink>(std::make_unique<FailingLink>(std::move(link).value(), fail_at_));
  }

  std::unique_ptr<AgentLink> Rejoined(int rover, const proto::Welcome& welcome) override {
    if (rover != rover_ || rejoin_after_ < 0 || polls_++ < rejoin_after_) return nullptr;
    rejoin_after_ = -1;
    core::StatusOr<std::unique_ptr<AgentLink>> link = inner_.Connect(rover, welcome);
    return link.ok() ? std::move(link).value() : nullptr;
  }

 private:
  InProcessAgents inner_;
  int rover_;
  int fail_at_;
  int rejoin_after_;
  int polls_ = 0;
  bool failed_once_ = false;
};

struct TracedRun {
  RunResult result;
  std::vector<proto::TraceRecord> records;
};

TracedRun RunWith(const proto::Scenario& scenario, AgentConnector& agents, RunOptions options = {}) {
  TracedRun run;
  options.seed = scenario.seed();
  core::StatusOr<std::unique_ptr<Simulation>> sim = Simulation::Create(scenario, options);
  EXPECT_TRUE(sim.ok()) << sim.status().message();
  if (!sim.ok()) return run;
  run.result = (*sim)->Run(
      [&run](const proto::TraceRecord& record) {
        run.records.push_back(record);
        return true;
      },
      agents);
  return run;
}

std::vector<proto::LinkEvent> LinkEvents(const TracedRun& run) {
  std::vector<proto::LinkEvent> events;
  for (const proto::TraceRecord& record : run.records) {
    if (record.has_link()) events.push_back(record.link());
  }
  return events;
}

TEST(LostAgent, ItsJobsGoToTheOthersAndEveryJobIsAccountedFor) {
  FlakyAgents agents(/*rover=*/1, /*fail_at=*/40, /*rejoin_after=*/-1);
  const TracedRun run = RunWith(ThreeRovers(), agents);
  const std::vector<proto::LinkEvent> events = LinkEvents(run);
  ASSERT_EQ(events.size(), 1u);
  EXPECT_EQ(events[0].kind(), proto::LinkEvent::LOST);
  EXPECT_EQ(events[0].rover(), "r2");
  EXPECT_NE(events[0].reason().find("disconnected"), std::string::npos) << events[0].reason();
  EXPECT_GT(events[0].transfers_size(), 0);
  for (const proto::JobTransfer& t : events[0].transfers()) EXPECT_NE(t.to_rover(), "r2");
  EXPECT_EQ(run.result.agents_lost, 1);
  ASSERT_EQ(run.result.jobs.size(), 9u);
  int delivered = 0;
  for (const JobOutcome& job : run.result.jobs) {
    if (job.delivered) {
      ++delivered;
      EXPECT_TRUE(job.why.empty()) << job.job;
    } else {
      // Only what the lost rover holds can wait for it, and the report says so.
      EXPECT_EQ(job.rover, "r2") << job.job;
      EXPECT_NE(job.why.find("on board 'r2'"), std::string::npos) << job.job << ": " << job.why;
      EXPECT_NE(job.why.find("lost"), std::string::npos) << job.why;
    }
  }
  EXPECT_EQ(delivered, run.result.completed_jobs);
  EXPECT_GE(delivered, 9 - 2);  // r2 carries at most its capacity (2)
  EXPECT_EQ(run.result.reports[1].failure().rfind("agent lost at t=", 0), 0u) << run.result.reports[1].failure();
}

TEST(LostAgent, ARejoinedAgentReplansAndTheMissionCompletes) {
  FlakyAgents agents(/*rover=*/1, /*fail_at=*/40, /*rejoin_after=*/3);
  const TracedRun run = RunWith(ThreeRovers(), agents);
  const std::vector<proto::LinkEvent> events = LinkEvents(run);
  ASSERT_EQ(events.size(), 2u);
  EXPECT_EQ(events[0].kind(), proto::LinkEvent::LOST);
  EXPECT_EQ(events[1].kind(), proto::LinkEvent::JOINED);
  EXPECT_GT(events[1].cycle(), events[0].cycle());
  EXPECT_TRUE(run.result.completed) << run.result.failure;
  EXPECT_EQ(run.result.completed_jobs, 9);
  EXPECT_EQ(run.result.agents_rejoined, 1);
  // The rejoined agent planned from the state it was given (once, after the first
  // plans' rounds at time 0).
  int plans_of_r2 = 0;
  for (const proto::TraceRecord& record : run.records) {
    if (record.has_plan() && record.plan().rover() == "r2" && record.plan().time() > 0) {
      ++plans_of_r2;
      EXPECT_TRUE(record.plan().ok()) << record.plan().error();
    }
  }
  EXPECT_EQ(plans_of_r2, 1);
}

TEST(LostAgent, TheOnlyRoverLostForGoodLeavesEveryJobExplained) {
  FlakyAgents agents(/*rover=*/0, /*fail_at=*/20, /*rejoin_after=*/-1);
  proto::GeneratorOptions options;
  options.jobs = 4;
  options.seed = 2;
  const TracedRun run = RunWith(proto::MakeGeneratedScenario(options), agents);
  EXPECT_FALSE(run.result.completed);
  EXPECT_TRUE(run.result.failed);
  EXPECT_NE(run.result.failure.find("lost agents"), std::string::npos) << run.result.failure;
  for (const JobOutcome& job : run.result.jobs) {
    if (!job.delivered) {
      EXPECT_NE(job.why.find("was lost at t="), std::string::npos) << job.why;
    }
  }
}

TEST(LostAgent, AReplayReproducesTheLossAndTheRejoin) {
  FlakyAgents agents(/*rover=*/2, /*fail_at=*/25, /*rejoin_after=*/2);
  const proto::Scenario scenario = ThreeRovers();
  const TracedRun run = RunWith(scenario, agents);
  ASSERT_EQ(LinkEvents(run).size(), 2u);
  // The replay's agents never fail: the trace says when the link did.
  core::StatusOr<std::unique_ptr<Simulation>> replay = Simulation::Create(scenario, OptionsOfTrace(run.records));
  ASSERT_TRUE(replay.ok()) << replay.status().message();
  InProcessAgents fresh;
  size_t index = 0;
  int64_t difference = -1;
  const RunResult replayed = (*replay)->Run(
      [&](const proto::TraceRecord& record) {
        if (index >= run.records.size() || record.SerializeAsString() != run.records[index].SerializeAsString()) {
          difference = static_cast<int64_t>(index);
          return false;
        }
        ++index;
        return true;
      },
      fresh);
  EXPECT_EQ(difference, -1) << (difference >= 0 && static_cast<size_t>(difference) < run.records.size()
                                    ? run.records[static_cast<size_t>(difference)].ShortDebugString()
                                    : "");
  EXPECT_EQ(index, run.records.size());
  EXPECT_EQ(replayed.trace_hash, run.result.trace_hash);
}

}  // namespace
}  // namespace roverloop::coordinator
