#include "agents/agent_session.h"

#include <limits>
#include <map>

#include "proto/scenario_loader.h"

namespace roverloop::agents {
namespace {

proto::Envelope Goodbye(const std::string& reason) {
  proto::Envelope envelope;
  envelope.mutable_goodbye()->set_reason(reason);
  return envelope;
}

}  // namespace

core::StatusOr<std::unique_ptr<AgentSession>> AgentSession::Create(const proto::Welcome& welcome) {
  core::StatusOr<core::RobotProblem> problem = proto::MakeRobotProblem(welcome.scenario());
  if (!problem.ok()) return core::Status::Error("the welcome's scenario: " + problem.status().message());
  int index = -1;
  std::string names;
  for (size_t r = 0; r < problem->rovers.size(); ++r) {
    if (problem->rovers[r].name == welcome.rover()) index = static_cast<int>(r);
    names += (names.empty() ? "" : ", ") + problem->rovers[r].name;
  }
  if (index < 0) {
    return core::Status::Error("welcome.rover = '" + welcome.rover() + "': not a rover of the scenario (" +
                               names + ")");
  }
  if (welcome.rover_index() != index) {
    return core::Status::Error("welcome.rover_index = " + std::to_string(welcome.rover_index()) + ": rover '" +
                               welcome.rover() + "' is rover " + std::to_string(index) + " of the scenario");
  }
  std::unique_ptr<AgentSession> session(new AgentSession());
  session->rover_ = welcome.rover();
  session->rover_index_ = index;
  session->problem_ = std::move(problem).value();
  const proto::AgentSetup& setup = welcome.setup();
  session->options_.seed = setup.seed();
  session->options_.strategy =
      setup.strategy() == proto::RepairRecord::GLOBAL ? RepairStrategy::kGlobal : RepairStrategy::kLocal;
  session->options_.iflat_after_repair = setup.iflat_after_repair();
  return session;
}

proto::Envelope AgentSession::Handle(const proto::Envelope& request) {
  switch (request.body_case()) {
    case proto::Envelope::kPlanRequest:
      return Plan(request.plan_request());
    case proto::Envelope::kObservation:
      return Cycle(request.observation());
    case proto::Envelope::kReportRequest:
      return Report();
    case proto::Envelope::kHeartbeat: {
      proto::Envelope beat;
      beat.mutable_heartbeat();
      return beat;
    }
    case proto::Envelope::BODY_NOT_SET:
      return Goodbye("an envelope with no body: expected a PlanRequest, an Observation or a ReportRequest");
    default:
      break;
  }
  return Goodbye("envelope field " + std::to_string(static_cast<int>(request.body_case())) +
                 " is not a request: expected a PlanRequest, an Observation or a ReportRequest");
}

proto::Envelope AgentSession::Plan(const proto::PlanRequest& request) {
  proto::Envelope answer;
  proto::PlanReply* reply = answer.mutable_plan_reply();
  auto refuse = [&](const std::string& why) {
    reply->set_ok(false);
    reply->set_error(why);
    return answer;
  };
  if (agent_ != nullptr) return refuse("rover '" + rover_ + "' already has a plan: it plans once per session");
  if (request.time() != 0 || request.history_size() > 0 || request.has_state()) {
    return refuse("plan_request.time = " + std::to_string(request.time()) +
                  ": this agent plans a mission from its start only (time 0, no history)");
  }
  std::map<std::string, int> index;
  for (size_t j = 0; j < problem_.jobs.size(); ++j) index[problem_.jobs[j].name] = static_cast<int>(j);
  std::vector<int> jobs;
  for (int k = 0; k < request.jobs_size(); ++k) {
    auto it = index.find(request.jobs(k));
    if (it == index.end()) {
      return refuse("plan_request.jobs[" + std::to_string(k) + "] = '" + request.jobs(k) +
                    "': not a job of the scenario");
    }
    jobs.push_back(it->second);
  }
  if (jobs.empty()) return refuse("plan_request.jobs is empty: give the agent at least one job");
  agent_ = std::make_unique<RoverAgent>(problem_, rover_index_, options_, std::move(jobs));
  if (core::Status planned = agent_->Plan(); !planned.ok()) {
    agent_.reset();
    return refuse(planned.message());
  }
  reply->set_ok(true);
  reply->set_makespan(agent_->planned_makespan());
  for (const ActivityExecution& a : agent_->report().activities) {
    proto::PlannedActivity* planned = reply->add_activities();
    *planned->mutable_activity() = a.ref;
    planned->set_start(a.planned_start);
    planned->set_end(a.planned_end);
  }
  return answer;
}

proto::Envelope AgentSession::Cycle(const proto::Observation& observation) {
  if (agent_ == nullptr) return Goodbye("an observation before a plan: send a PlanRequest first");
  if (observation.rover() != rover_) {
    return Goodbye("observation.rover = '" + observation.rover() + "': this agent drives rover '" + rover_ + "'");
  }
  proto::Envelope answer;
  proto::AgentReply* reply = answer.mutable_reply();
  for (proto::Command& command : agent_->Cycle(observation)) *reply->add_commands() = std::move(command);
  const auto& repairs = agent_->report().repairs;
  for (; repairs_sent_ < repairs.size(); ++repairs_sent_) *reply->add_repairs() = repairs[repairs_sent_];
  reply->set_done(agent_->done());
  reply->set_failed(agent_->failed());
  reply->set_failure(agent_->failure());
  if (const core::Time wake = agent_->CalcNextWake(observation.time()); wake >= 0) reply->set_next_start(wake);
  return answer;
}

proto::Envelope AgentSession::Report() const {
  proto::Envelope answer;
  proto::AgentReport* report = answer.mutable_report();
  report->set_rover(rover_);
  if (agent_ == nullptr) return answer;
  const ExecutionReport& r = agent_->report();
  for (int j : agent_->jobs()) report->add_jobs(problem_.jobs[static_cast<size_t>(j)].name);
  const core::Schedule& schedule = agent_->schedule();
  for (size_t a = 0; a < r.activities.size(); ++a) {
    const ActivityExecution& e = r.activities[a];
    proto::ActivityReport* out = report->add_activities();
    *out->mutable_activity() = e.ref;
    out->set_name(e.name);
    out->set_planned_start(e.planned_start);
    out->set_planned_end(e.planned_end);
    out->set_actual_start(e.actual_start);
    out->set_actual_end(e.actual_end);
    out->set_scheduled_start(e.actual_start >= 0 ? e.actual_start
                             : a < schedule.start.size() ? schedule.start[a]
                                                         : e.planned_start);
  }
  for (const proto::Event& e : r.events) *report->add_events() = e;
  for (const proto::RepairRecord& repair : r.repairs) *report->add_repairs() = repair;
  for (double s : r.repair_wall_seconds) report->add_repair_wall_seconds(s);
  report->set_propagations(r.propagations);
  report->set_planned_makespan(r.planned_makespan);
  report->set_actual_makespan(r.actual_makespan);
  report->set_done(r.done);
  report->set_failed(r.failed);
  report->set_failure(r.failure);
  return answer;
}

}  // namespace roverloop::agents
