// Agents in the host's process (coordinator/in_process_agents.h): a link answers each
// request through serialized bytes, the same on the host's thread and on a pool; a
// wrong answer closes the link; a bad welcome makes no agent.

#include "coordinator/in_process_agents.h"

#include <gtest/gtest.h>

#include <memory>
#include <string>

#include "coordinator/simulation.h"
#include "proto/scenario_loader.h"

namespace roverloop::coordinator {
namespace {

proto::Scenario LabSingle() {
  core::StatusOr<proto::Scenario> scenario =
      proto::LoadScenarioFile(std::string(ROVERLOOP_SCENARIOS_DIR) + "/lab-single.textproto");
  EXPECT_TRUE(scenario.ok()) << scenario.status().message();
  return scenario.ok() ? *scenario : proto::Scenario();
}

proto::Envelope PlanRequest(const proto::Scenario& scenario) {
  proto::Envelope request;
  for (const proto::Job& job : scenario.jobs()) request.mutable_plan_request()->add_jobs(job.name());
  request.mutable_plan_request()->set_time(0);
  return request;
}

// The plan rover 0 answers with, over `threads` (0: the host's thread).
std::string PlanBytes(int threads) {
  const proto::Scenario scenario = LabSingle();
  InProcessAgents agents(threads);
  core::StatusOr<std::unique_ptr<AgentLink>> link = agents.Connect(0, MakeWelcome(scenario, RunOptions(), 0));
  EXPECT_TRUE(link.ok()) << link.status().message();
  if (!link.ok()) return "";
  (*link)->Send(PlanRequest(scenario));
  core::StatusOr<proto::Envelope> answer = (*link)->Receive();
  EXPECT_TRUE(answer.ok()) << answer.status().message();
  if (!answer.ok()) return "";
  EXPECT_TRUE(answer->has_plan_reply());
  EXPECT_TRUE(answer->plan_reply().ok()) << answer->plan_reply().error();
  // A job of n operations has 3n + 2 activities: L0, then U, P and L per operation, U_end.
  int activities = 0;
  for (const proto::Job& job : scenario.jobs()) activities += 3 * job.operations_size() + 2;
  EXPECT_EQ(answer->plan_reply().activities_size(), activities);
  (*link)->Close("");
  return answer->SerializeAsString();
}

TEST(InProcessAgentsTest, APlanRequestGetsItsPlanTheSameOnAnyThreads) {
  const std::string here = PlanBytes(0);
  ASSERT_FALSE(here.empty());
  EXPECT_EQ(PlanBytes(1), here);
  EXPECT_EQ(PlanBytes(2), here);
}

TEST(InProcessAgentsTest, SessionsAreKeptPerRover) {
  const proto::Scenario scenario = LabSingle();
  InProcessAgents agents;
  EXPECT_EQ(agents.session(0), nullptr);
  ASSERT_TRUE(agents.Connect(0, MakeWelcome(scenario, RunOptions(), 0)).ok());
  const agents::AgentSession* first = agents.session(0);
  ASSERT_NE(first, nullptr);
  EXPECT_EQ(first->rover(), "robot");
  EXPECT_EQ(agents.session(1), nullptr);
}

TEST(InProcessAgentsTest, AWelcomeThatMakesNoSessionIsAnError) {
  InProcessAgents agents;
  EXPECT_FALSE(agents.Connect(0, proto::Welcome()).ok());
  EXPECT_EQ(agents.session(0), nullptr);
}

// Not a request: the agent says goodbye, the host sees the wrong answer and the link
// stays closed.
TEST(InProcessAgentsTest, AWrongAnswerClosesTheLink) {
  const proto::Scenario scenario = LabSingle();
  for (int threads : {0, 1}) {
    InProcessAgents agents(threads);
    core::StatusOr<std::unique_ptr<AgentLink>> link = agents.Connect(0, MakeWelcome(scenario, RunOptions(), 0));
    ASSERT_TRUE(link.ok());
    proto::Envelope hello;
    hello.mutable_hello();
    (*link)->Send(hello);
    const core::StatusOr<proto::Envelope> answer = (*link)->Receive();
    ASSERT_FALSE(answer.ok());
    EXPECT_EQ(answer.status().message().rfind("rover 'robot': answered hello with goodbye ('envelope field 1 is not a "
                                              "request",
                                              0),
              0u)
        << answer.status().message();
    (*link)->Send(PlanRequest(scenario));
    EXPECT_EQ((*link)->Receive().status().message(), "rover 'robot': the link is closed");
  }
}

TEST(InProcessAgentsTest, OnAPoolNothingSentIsAnError) {
  const proto::Scenario scenario = LabSingle();
  InProcessAgents agents(1);
  core::StatusOr<std::unique_ptr<AgentLink>> link = agents.Connect(0, MakeWelcome(scenario, RunOptions(), 0));
  ASSERT_TRUE(link.ok());
  EXPECT_EQ((*link)->Receive().status().message(), "rover 'robot': nothing was sent");
}

}  // namespace
}  // namespace roverloop::coordinator
