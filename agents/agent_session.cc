#include "agents/agent_session.h"

#include <algorithm>
#include <limits>
#include <map>

#include "agents/mission_resume.h"
#include "proto/scenario_loader.h"

namespace roverloop::agents {
namespace {

proto::Envelope Goodbye(const std::string& reason) {
  proto::Envelope envelope;
  envelope.mutable_goodbye()->set_reason(reason);
  return envelope;
}

}  // namespace

core::StatusOr<std::unique_ptr<AgentSession>> AgentSession::Create(const proto::Welcome& welcome,
                                                                   std::shared_ptr<const core::RobotProblem> problem) {
  if (problem == nullptr) {
    core::StatusOr<core::RobotProblem> made = proto::MakeRobotProblem(welcome.scenario());
    if (!made.ok()) return core::Status::Error("the welcome's scenario: " + made.status().message());
    problem = std::make_shared<const core::RobotProblem>(std::move(made).value());
  }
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
  session->problem_ = std::move(problem);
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
    case proto::Envelope::kBidRequest:
      return Bid(request.bid_request());
    case proto::Envelope::kAward:
      return Award(request.award());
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
                 " is not a request: expected a PlanRequest, an Observation, a ReportRequest, a BidRequest or "
                 "an Award");
}

proto::Envelope AgentSession::Plan(const proto::PlanRequest& request) {
  proto::Envelope answer;
  proto::PlanReply* reply = answer.mutable_plan_reply();
  auto refuse = [&](const std::string& why) {
    reply->set_ok(false);
    reply->set_error(why);
    return answer;
  };
  if (request.time() < 0) return refuse("plan_request.time = " + std::to_string(request.time()) + ": must be >= 0");
  if (request.time() != 0 || request.history_size() > 0 || request.has_state()) return Resume(request);
  if (request.again() && (agent_ == nullptr || observed_)) {
    return refuse(std::string("plan_request.again: rover '") + rover_ + "' " +
                  (agent_ == nullptr ? "has no plan to make again: send its first plan without again"
                                     : "has been observed: a plan during the run needs a time and a state"));
  }
  if (agent_ != nullptr && !request.again()) {
    return refuse("rover '" + rover_ + "' already has a plan: a later plan needs a time and a state (or again, before the run)");
  }
  std::map<std::string, int> index;
  for (size_t j = 0; j < problem_->jobs.size(); ++j) index[problem_->jobs[j].name] = static_cast<int>(j);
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
  core::StatusOr<std::unique_ptr<RoverAgent>> created = RoverAgent::Create(*problem_, rover_index_, options_, std::move(jobs));
  if (!created.ok()) return refuse(created.status().message());
  // A plan made again replaces the agent's only once it is made.
  std::unique_ptr<RoverAgent> agent = std::move(created).value();
  agent->HoldReservations({request.reservations().begin(), request.reservations().end()});
  if (core::Status planned = agent->Plan({request.hint().begin(), request.hint().end()}); !planned.ok()) {
    return refuse(planned.message());
  }
  agent_ = std::move(agent);
  return PlanReplyOf();
}

int AgentSession::JobIndex(const std::string& name) const {
  for (size_t j = 0; j < problem_->jobs.size(); ++j) {
    if (problem_->jobs[j].name == name) return static_cast<int>(j);
  }
  return -1;
}

proto::Envelope AgentSession::Bid(const proto::BidRequest& request) {
  proto::Envelope answer;
  proto::BidReply* reply = answer.mutable_bid_reply();
  if (!request.has_resume() && auction_ == nullptr) {
    auction_ = std::make_unique<AuctionPlan>(*problem_, rover_index_, options_.seed);
  }
  for (int k = 0; k < request.jobs_size(); ++k) {
    proto::Bid* bid = reply->add_bids();
    bid->set_rover(rover_);
    bid->set_job(request.jobs(k));
    auto refuse = [&](const std::string& why) {
      bid->set_ok(false);
      bid->set_error(why);
    };
    const int job = JobIndex(request.jobs(k));
    if (job < 0) {
      refuse("bid_request.jobs[" + std::to_string(k) + "] = '" + request.jobs(k) + "': not a job of the scenario");
      continue;
    }
    core::StatusOr<Insertion> inserted = core::Status::Error("");
    core::Time offset = 0;
    if (request.has_resume()) {
      // Mid-run: the mission as a resume would plan it, with this job added.
      proto::PlanRequest grown = request.resume();
      grown.add_jobs(request.jobs(k));
      if (grown.time() < 0) {
        refuse("bid_request.resume.time = " + std::to_string(grown.time()) + ": must be >= 0");
        continue;
      }
      core::StatusOr<ResumedProblem> resumed = MakeResumedProblem(*problem_, rover_index_, grown);
      if (!resumed.ok()) {
        refuse(resumed.status().message());
        continue;
      }
      offset = grown.time();
      inserted = PlanJobs(resumed->problem, rover_index_, resumed->jobs, {}, options_.seed);
    } else {
      if (agent_ != nullptr) {
        refuse("rover '" + rover_ + "' has planned already: a later call for bids needs a resume");
        continue;
      }
      inserted = auction_->CalcInsertion(job);
    }
    if (!inserted.ok()) {
      refuse(inserted.status().message());
      continue;
    }
    bid->set_ok(true);
    bid->set_makespan(offset + inserted->cost.makespan);
    bid->set_total_completion(inserted->cost.total_completion);
    if (!request.has_resume()) insertions_[job] = std::move(inserted).value();
  }
  return answer;
}

proto::Envelope AgentSession::Award(const proto::Award& award) {
  proto::Envelope answer;
  proto::Bid* committed = answer.mutable_award_reply()->mutable_committed();
  committed->set_rover(rover_);
  committed->set_job(award.job());
  auto refuse = [&](const std::string& why) {
    committed->set_ok(false);
    committed->set_error(why);
    return answer;
  };
  const int job = JobIndex(award.job());
  if (job < 0) return refuse("award.job = '" + award.job() + "': not a job of the scenario");
  if (agent_ != nullptr) return refuse("rover '" + rover_ + "' has planned already: awards come before the plan");
  if (auction_ == nullptr) auction_ = std::make_unique<AuctionPlan>(*problem_, rover_index_, options_.seed);
  auto cached = insertions_.find(job);
  Insertion insertion;
  if (cached != insertions_.end()) {
    insertion = std::move(cached->second);
  } else {
    core::StatusOr<Insertion> inserted = auction_->CalcInsertion(job);
    if (!inserted.ok()) return refuse(inserted.status().message());
    insertion = std::move(inserted).value();
  }
  // The plan changes: every other insertion computed on it is stale.
  insertions_.clear();
  auction_->Commit(std::move(insertion));
  committed->set_ok(true);
  committed->set_makespan(auction_->cost().makespan);
  committed->set_total_completion(auction_->cost().total_completion);
  return answer;
}

std::vector<proto::FacilityReservation> AgentSession::CalcReservations() const {
  std::vector<proto::FacilityReservation> out;
  if (agent_ == nullptr) return out;
  out = agent_->CalcReservations();
  for (proto::FacilityReservation& r : out) {
    r.set_from(offset_ + r.from());
    r.set_to(offset_ + r.to());
  }
  return out;
}

proto::Envelope AgentSession::PlanReplyOf() {
  proto::Envelope answer;
  proto::PlanReply* reply = answer.mutable_plan_reply();
  reply->set_ok(true);
  published_ = CalcReservations();
  if (agent_ == nullptr) return answer;
  if (problem_->rovers.size() > 1) agent_->MarkPublished();
  reply->set_makespan(offset_ + agent_->planned_makespan());
  for (const ActivityExecution& a : agent_->report().activities) {
    proto::PlannedActivity* planned = reply->add_activities();
    *planned->mutable_activity() = a.ref;
    planned->set_start(offset_ + a.planned_start);
    planned->set_end(offset_ + a.planned_end);
  }
  for (const proto::FacilityReservation& r : published_) *reply->add_reservations() = r;
  return answer;
}

namespace {

core::Time Shift(core::Time t, core::Time by) { return t < 0 ? t : std::max<core::Time>(0, t + by); }

void ShiftEvent(proto::Event& e, core::Time by) {
  e.set_time(Shift(e.time(), by));
  if (e.has_facility_breakdown()) {
    e.mutable_facility_breakdown()->set_from(Shift(e.facility_breakdown().from(), by));
    e.mutable_facility_breakdown()->set_to(Shift(e.facility_breakdown().to(), by));
  }
  if (e.has_capacity_loss()) {
    e.mutable_capacity_loss()->set_from(Shift(e.capacity_loss().from(), by));
    e.mutable_capacity_loss()->set_to(Shift(e.capacity_loss().to(), by));
  }
}

}  // namespace

proto::Envelope AgentSession::Resume(const proto::PlanRequest& request) {
  proto::Envelope answer;
  proto::PlanReply* reply = answer.mutable_plan_reply();
  core::StatusOr<ResumedProblem> resumed = MakeResumedProblem(*problem_, rover_index_, request);
  if (!resumed.ok()) {
    reply->set_ok(false);
    reply->set_error(resumed.status().message());
    return answer;
  }
  if (agent_ != nullptr) earlier_ = Report().report();
  agent_.reset();
  repairs_sent_ = 0;
  offset_ = request.time();
  idle_ = resumed->jobs.empty();
  pending_events_.assign(request.events().begin(), request.events().end());
  for (proto::Event& e : pending_events_) ShiftEvent(e, -offset_);
  if (idle_) return PlanReplyOf();
  core::StatusOr<std::unique_ptr<RoverAgent>> created = RoverAgent::Create(resumed->problem, rover_index_, options_, resumed->jobs);
  if (created.ok()) (*created)->HoldReservations({request.reservations().begin(), request.reservations().end()}, -offset_);
  core::Status planned = created.ok() ? (*created)->Plan() : created.status();
  if (!planned.ok()) {
    reply->set_ok(false);
    reply->set_error("resuming at t=" + std::to_string(offset_) + ": " + planned.message());
    return answer;
  }
  agent_ = std::move(created).value();
  return PlanReplyOf();
}

proto::Envelope AgentSession::Cycle(const proto::Observation& observation) {
  if (observation.rover() != rover_) {
    return Goodbye("observation.rover = '" + observation.rover() + "': this agent drives rover '" + rover_ + "'");
  }
  proto::Envelope answer;
  proto::AgentReply* reply = answer.mutable_reply();
  if (idle_) {
    reply->set_done(true);
    return answer;
  }
  if (agent_ == nullptr) return Goodbye("an observation before a plan: send a PlanRequest first");
  if (observation.time() < std::max(offset_, last_time_)) {
    return Goodbye("observation.time = " + std::to_string(observation.time()) + ": before " +
                   (observation.time() < offset_ ? "the plan's time " + std::to_string(offset_)
                                                 : "the previous observation's time " + std::to_string(last_time_)) +
                   ": observations come in time order");
  }
  last_time_ = observation.time();
  observed_ = true;
  // In the agent's own time (mission_resume.h).
  proto::Observation seen = observation;
  seen.set_time(observation.time() - offset_);
  for (proto::ActionReport& report : *seen.mutable_reports()) report.set_time(Shift(report.time(), -offset_));
  for (proto::Event& e : *seen.mutable_events()) ShiftEvent(e, -offset_);
  for (proto::FacilityReservation& r : *seen.mutable_reservations()->mutable_reservations()) {
    r.set_from(r.from() - offset_);
    r.set_to(r.to() - offset_);
  }
  if (!observation.has_reservations()) seen.clear_reservations();
  if (!pending_events_.empty()) {
    google::protobuf::RepeatedPtrField<proto::Event> events;
    for (proto::Event& e : pending_events_) *events.Add() = std::move(e);
    for (const proto::Event& e : seen.events()) *events.Add() = e;
    *seen.mutable_events() = std::move(events);
    pending_events_.clear();
  }
  for (proto::Command& command : agent_->Cycle(seen)) {
    command.set_time(command.time() + offset_);
    *reply->add_commands() = std::move(command);
  }
  const auto& repairs = agent_->report().repairs;
  const bool repaired = repairs_sent_ < repairs.size();
  for (; repairs_sent_ < repairs.size(); ++repairs_sent_) {
    proto::RepairRecord* repair = reply->add_repairs();
    *repair = repairs[repairs_sent_];
    repair->set_time(repair->time() + offset_);
    repair->set_makespan_before(repair->makespan_before() + offset_);
    repair->set_makespan_after(repair->makespan_after() + offset_);
  }
  reply->set_done(agent_->done());
  reply->set_failed(agent_->failed());
  reply->set_failure(agent_->failure());
  if (const core::Time wake = agent_->CalcNextWake(seen.time()); wake >= 0) reply->set_next_start(wake + offset_);
  // A repair after an event (not after the others' reservations it was just told, nor
  // after a small deviation of its own) changed the plan's reservations: published
  // again (a lone rover has nobody to tell). A rover that yielded holds the others'
  // already. Publishing every change, also what propagation or a deviation's repair
  // moved, fed repairs back and forth between rovers: a fault-free 4-rover fleet ran
  // 54% over its plan (13251 planned, 20452 run), and merged with later plans one stalled.
  if (problem_->rovers.size() > 1 && repaired && seen.events_size() > 0 && !observation.has_reservations()) {
    std::vector<proto::FacilityReservation> now = CalcReservations();
    auto same = [](const proto::FacilityReservation& a, const proto::FacilityReservation& b) {
      return a.SerializeAsString() == b.SerializeAsString();
    };
    if (!std::equal(now.begin(), now.end(), published_.begin(), published_.end(), same)) {
      published_ = std::move(now);
      agent_->MarkPublished();
      proto::ReservationUpdate* update = reply->mutable_reservations();
      for (const proto::FacilityReservation& r : published_) *update->add_reservations() = r;
    }
  }
  return answer;
}

proto::Envelope AgentSession::Report() const {
  proto::Envelope answer;
  proto::AgentReport* report = answer.mutable_report();
  if (earlier_) *report = *earlier_;
  report->set_rover(rover_);
  if (idle_) report->set_done(true);
  if (agent_ == nullptr) return answer;
  const ExecutionReport& r = agent_->report();
  // A resumed agent's activities replace those of the same name; its times are shifted.
  report->clear_jobs();
  if (earlier_) {
    google::protobuf::RepeatedPtrField<proto::ActivityReport> kept;
    for (const proto::ActivityReport& a : earlier_->activities()) {
      bool replaced = false;
      for (const ActivityExecution& e : r.activities) replaced = replaced || e.name == a.name();
      if (!replaced) *kept.Add() = a;
    }
    *report->mutable_activities() = std::move(kept);
  }
  for (int j : agent_->jobs()) report->add_jobs(problem_->jobs[static_cast<size_t>(j)].name);
  const core::Schedule& schedule = agent_->schedule();
  for (size_t a = 0; a < r.activities.size(); ++a) {
    const ActivityExecution& e = r.activities[a];
    proto::ActivityReport* out = report->add_activities();
    *out->mutable_activity() = e.ref;
    out->set_name(e.name);
    out->set_planned_start(offset_ + e.planned_start);
    out->set_planned_end(offset_ + e.planned_end);
    out->set_actual_start(Shift(e.actual_start, offset_));
    out->set_actual_end(Shift(e.actual_end, offset_));
    out->set_scheduled_start(offset_ + (e.actual_start >= 0 ? e.actual_start
                                        : a < schedule.start.size() ? schedule.start[a]
                                                                    : e.planned_start));
  }
  for (proto::Event e : r.events) {
    ShiftEvent(e, offset_);
    *report->add_events() = std::move(e);
  }
  for (proto::RepairRecord repair : r.repairs) {
    repair.set_time(repair.time() + offset_);
    repair.set_makespan_before(repair.makespan_before() + offset_);
    repair.set_makespan_after(repair.makespan_after() + offset_);
    *report->add_repairs() = std::move(repair);
  }
  for (double s : r.repair_wall_seconds) report->add_repair_wall_seconds(s);
  report->set_propagations(report->propagations() + r.propagations);
  if (!earlier_) report->set_planned_makespan(r.planned_makespan);
  report->set_actual_makespan(std::max<core::Time>(report->actual_makespan(),
                                                   r.actual_makespan > 0 ? offset_ + r.actual_makespan : 0));
  report->set_done(r.done);
  report->set_failed(r.failed);
  report->set_failure(r.failure);
  return answer;
}

}  // namespace roverloop::agents
