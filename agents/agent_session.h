#pragma once
/// The agent's end of the link (proto/link.proto): one rover's agent driven by
/// envelopes. Whatever carries the bytes (a function call, a thread pool, a TCP
/// socket), the session answers each request with exactly one envelope:
///   PlanRequest -> PlanReply, Observation -> AgentReply, ReportRequest -> AgentReport,
///   BidRequest -> BidReply, Award -> AwardReply (the goal auction, auction_plan.h).
/// After a cycle that changed the plan's facility reservations, the AgentReply carries
/// them all, published again (fleets only); an Observation may carry the others'
/// reservations to hold from now on (RoverAgent::HoldReservations).
/// A PlanRequest with `again`, before the first observation, makes the first plan
/// again (a round of the coordinator's first plans), replacing it when it finds one.
/// A PlanRequest with a time or a history resumes the mission from the state it gives
/// (mission_resume.h), replacing any agent the session had.
/// Anything else, or a request that does not fit (an observation for another rover,
/// an observation before a plan, a job that does not exist), is answered with a
/// Goodbye whose reason says what was wrong; it never crashes the agent.

#include <map>
#include <memory>
#include <optional>
#include <vector>
#include <string>

#include "agents/auction_plan.h"
#include "agents/rover_agent.h"
#include "core/status.h"
#include "proto/link.pb.h"

namespace roverloop::agents {

class AgentSession {
 public:
  /// The session of the rover named in `welcome`, for its scenario and setup. Errors:
  /// the scenario does not make a robot problem; the rover is not one of its rovers
  /// (or its index does not match). `problem`, when given, is the robot problem of the
  /// welcome's scenario (proto::MakeRobotProblem), made already: the sessions of one
  /// host share it instead of each making its own (a large fleet's travel matrices are
  /// most of a session's start).
  static core::StatusOr<std::unique_ptr<AgentSession>> Create(
      const proto::Welcome& welcome, std::shared_ptr<const core::RobotProblem> problem = nullptr);

  /// Answers one request (see the file comment).
  proto::Envelope Handle(const proto::Envelope& request);

  const std::string& rover() const { return rover_; }
  int rover_index() const { return rover_index_; }
  /// The robot problem of the scenario, to share with the host's other sessions.
  const std::shared_ptr<const core::RobotProblem>& problem() const { return problem_; }
  /// The agent once planned, else null: for tests and tools that inspect an agent in
  /// their own process, never for the coordinator's loop.
  const RoverAgent* agent() const { return agent_.get(); }

 private:
  AgentSession() = default;
  proto::Envelope Plan(const proto::PlanRequest& request);
  proto::Envelope Cycle(const proto::Observation& observation);
  proto::Envelope Report() const;
  proto::Envelope Resume(const proto::PlanRequest& request);
  proto::Envelope PlanReplyOf();
  /// The agent's reservations in the link's time.
  std::vector<proto::FacilityReservation> CalcReservations() const;
  proto::Envelope Bid(const proto::BidRequest& request);
  proto::Envelope Award(const proto::Award& award);
  /// The job named `name`, or -1.
  int JobIndex(const std::string& name) const;

  std::string rover_;
  int rover_index_ = -1;
  std::shared_ptr<const core::RobotProblem> problem_;
  AgentOptions options_;
  std::unique_ptr<RoverAgent> agent_;
  // The auction plan (made at the first call for bids), and the insertions computed
  // for the last call, by job, while the plan has not changed since.
  std::unique_ptr<AuctionPlan> auction_;
  std::map<int, Insertion> insertions_;
  size_t repairs_sent_ = 0;
  // A resumed agent counts time from `offset_` (mission_resume.h): messages are
  // shifted by it on the way in and out.
  core::Time offset_ = 0;
  // The time of the last observation answered, and whether there was one (a plan is
  // made again only before).
  core::Time last_time_ = 0;
  bool observed_ = false;
  // Events to hand the resumed agent with its first observation.
  std::vector<proto::Event> pending_events_;
  // The reservations last published (PlanReply or AgentReply), in the link's time;
  // with more than one rover a cycle that changes them publishes them again.
  std::vector<proto::FacilityReservation> published_;
  // No job left to do (a resume found every job delivered).
  bool idle_ = false;
  // What earlier agents of this session did (before a resume), for the final report.
  std::optional<proto::AgentReport> earlier_;
};

}  // namespace roverloop::agents
