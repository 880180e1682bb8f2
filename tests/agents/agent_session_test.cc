// The agent's end of the link: each request gets one answer, bad requests a Goodbye
// with the reason (never a crash), and a plan request with a history resumes the
// mission from where its items are.

#include "agents/agent_session.h"

#include <gtest/gtest.h>

#include <string>

#include "proto/scenario_generator.h"

namespace roverloop::agents {
namespace {

proto::Welcome WelcomeOf(const proto::Scenario& scenario, int rover) {
  proto::Welcome welcome;
  welcome.set_rover(scenario.rovers(rover).name());
  welcome.set_rover_index(rover);
  *welcome.mutable_scenario() = scenario;
  welcome.mutable_setup()->set_seed(1);
  return welcome;
}

proto::Scenario TwoRovers() {
  proto::GeneratorOptions options;
  options.rovers = 2;
  options.jobs = 4;
  options.facilities = 4;
  options.seed = 3;
  return proto::MakeGeneratedScenario(options);
}

proto::Envelope PlanFor(std::initializer_list<const char*> jobs, int64_t time = 0) {
  proto::Envelope request;
  request.mutable_plan_request()->set_time(time);
  for (const char* job : jobs) request.mutable_plan_request()->add_jobs(job);
  return request;
}

proto::Envelope Observe(const std::string& rover, int64_t time) {
  proto::Envelope request;
  request.mutable_observation()->set_rover(rover);
  request.mutable_observation()->set_time(time);
  return request;
}

std::unique_ptr<AgentSession> Make(const proto::Scenario& scenario, int rover) {
  core::StatusOr<std::unique_ptr<AgentSession>> session = AgentSession::Create(WelcomeOf(scenario, rover));
  EXPECT_TRUE(session.ok()) << session.status().message();
  return session.ok() ? std::move(session).value() : nullptr;
}

TEST(AgentSession, AWelcomeForAnUnknownRoverIsRefused) {
  proto::Welcome welcome = WelcomeOf(TwoRovers(), 0);
  welcome.set_rover("r9");
  core::StatusOr<std::unique_ptr<AgentSession>> session = AgentSession::Create(welcome);
  ASSERT_FALSE(session.ok());
  EXPECT_EQ(session.status().message(), "welcome.rover = 'r9': not a rover of the scenario (r1, r2)");
  welcome = WelcomeOf(TwoRovers(), 0);
  welcome.set_rover_index(1);
  session = AgentSession::Create(welcome);
  ASSERT_FALSE(session.ok());
  EXPECT_EQ(session.status().message(), "welcome.rover_index = 1: rover 'r1' is rover 0 of the scenario");
}

TEST(AgentSession, BadRequestsGetAGoodbyeWithTheReason) {
  std::unique_ptr<AgentSession> session = Make(TwoRovers(), 0);
  ASSERT_TRUE(session);
  EXPECT_EQ(session->Handle(proto::Envelope()).goodbye().reason(),
            "an envelope with no body: expected a PlanRequest, an Observation or a ReportRequest");
  EXPECT_EQ(session->Handle(Observe("r1", 0)).goodbye().reason(),
            "an observation before a plan: send a PlanRequest first");
  proto::Envelope hello;
  hello.mutable_hello()->set_rover("r1");
  EXPECT_NE(session->Handle(hello).goodbye().reason().find("is not a request"), std::string::npos);
  const proto::Envelope unknown = session->Handle(PlanFor({"j1", "nope"}));
  ASSERT_TRUE(unknown.has_plan_reply());
  EXPECT_FALSE(unknown.plan_reply().ok());
  EXPECT_EQ(unknown.plan_reply().error(), "plan_request.jobs[1] = 'nope': not a job of the scenario");

  ASSERT_TRUE(session->Handle(PlanFor({"j1", "j3"})).plan_reply().ok());
  EXPECT_EQ(session->Handle(Observe("r2", 0)).goodbye().reason(),
            "observation.rover = 'r2': this agent drives rover 'r1'");
  ASSERT_TRUE(session->Handle(Observe("r1", 50)).has_reply());
  EXPECT_EQ(session->Handle(Observe("r1", 40)).goodbye().reason(),
            "observation.time = 40: before the previous observation's time 50: observations come in time order");
  EXPECT_FALSE(session->Handle(PlanFor({"j1"})).plan_reply().ok());  // plans once from the start
}

TEST(AgentSession, ThePlanAndTheReportArriveAsMessages) {
  std::unique_ptr<AgentSession> session = Make(TwoRovers(), 1);
  ASSERT_TRUE(session);
  const proto::Envelope plan = session->Handle(PlanFor({"j2", "j4"}));
  ASSERT_TRUE(plan.plan_reply().ok()) << plan.plan_reply().error();
  EXPECT_GT(plan.plan_reply().makespan(), 0);
  int64_t latest = 0;
  for (const proto::PlannedActivity& a : plan.plan_reply().activities()) {
    EXPECT_TRUE(a.activity().job() == "j2" || a.activity().job() == "j4") << a.activity().job();
    latest = std::max(latest, a.end());
  }
  EXPECT_EQ(latest, plan.plan_reply().makespan());
  proto::Envelope request;
  request.mutable_report_request();
  const proto::AgentReport report = session->Handle(request).report();
  EXPECT_EQ(report.rover(), "r2");
  ASSERT_EQ(report.jobs_size(), 2);
  EXPECT_EQ(report.planned_makespan(), plan.plan_reply().makespan());
  EXPECT_EQ(report.activities_size(), plan.plan_reply().activities_size());
  for (const proto::ActivityReport& a : report.activities()) EXPECT_EQ(a.actual_start(), -1);
}

TEST(AgentSession, AResumedPlanStartsFromWhereTheItemsAre) {
  const proto::Scenario scenario = TwoRovers();
  std::unique_ptr<AgentSession> session = Make(scenario, 0);
  ASSERT_TRUE(session);
  // At t = 500, j1's item is on board r1 (loaded at 100-110), j3's lies untouched.
  proto::Envelope request = PlanFor({"j1", "j3"}, 500);
  proto::ExecutedActivity* load = request.mutable_plan_request()->add_history();
  load->mutable_activity()->set_job("j1");
  load->mutable_activity()->set_kind(proto::ActivityRef::LOAD);
  load->mutable_activity()->set_index(0);
  load->set_start(100);
  load->set_end(110);
  load->set_rover("r1");
  proto::Observation* state = request.mutable_plan_request()->mutable_state();
  state->set_rover("r1");
  state->set_time(500);
  state->set_x(scenario.sites(0).x() + 3.0);  // between sites
  state->set_y(scenario.sites(0).y());
  state->set_battery_level(scenario.rovers(0).battery_capacity());
  const proto::Envelope plan = session->Handle(request);
  ASSERT_TRUE(plan.plan_reply().ok()) << plan.plan_reply().error();
  bool j1_load = false, j1_unload = false;
  for (const proto::PlannedActivity& a : plan.plan_reply().activities()) {
    EXPECT_GE(a.start(), 500) << a.activity().ShortDebugString();
    if (a.activity().job() != "j1") continue;
    j1_load = j1_load || (a.activity().kind() == proto::ActivityRef::LOAD && a.activity().index() == 0);
    j1_unload = j1_unload || (a.activity().kind() == proto::ActivityRef::UNLOAD && a.activity().index() == 1);
  }
  EXPECT_FALSE(j1_load) << "the item is on board: no load";
  EXPECT_TRUE(j1_unload);
  // Observations before the plan's time are refused, the next one is answered.
  EXPECT_NE(session->Handle(Observe("r1", 400)).goodbye().reason().find("before the plan's time 500"),
            std::string::npos);
  EXPECT_TRUE(session->Handle(Observe("r1", 500)).has_reply());
}

}  // namespace
}  // namespace roverloop::agents
