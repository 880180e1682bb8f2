#pragma once
/// The agent's end of the link (proto/link.proto): one rover's agent driven by
/// envelopes. Whatever carries the bytes (a function call, a thread pool, a TCP
/// socket), the session answers each request with exactly one envelope:
///   PlanRequest -> PlanReply, Observation -> AgentReply, ReportRequest -> AgentReport.
/// Anything else, or a request that does not fit (an observation for another rover,
/// an observation before a plan, a job that does not exist), is answered with a
/// Goodbye whose reason says what was wrong; it never crashes the agent.

#include <memory>
#include <string>

#include "agents/rover_agent.h"
#include "core/status.h"
#include "proto/link.pb.h"

namespace roverloop::agents {

class AgentSession {
 public:
  /// The session of the rover named in `welcome`, for its scenario and setup. Errors:
  /// the scenario does not make a robot problem; the rover is not one of its rovers
  /// (or its index does not match).
  static core::StatusOr<std::unique_ptr<AgentSession>> Create(const proto::Welcome& welcome);

  /// Answers one request (see the file comment).
  proto::Envelope Handle(const proto::Envelope& request);

  const std::string& rover() const { return rover_; }
  int rover_index() const { return rover_index_; }
  /// The agent once planned, else null: for tests and tools that inspect an agent in
  /// their own process, never for the coordinator's loop.
  const RoverAgent* agent() const { return agent_.get(); }

 private:
  AgentSession() = default;
  proto::Envelope Plan(const proto::PlanRequest& request);
  proto::Envelope Cycle(const proto::Observation& observation);
  proto::Envelope Report() const;

  std::string rover_;
  int rover_index_ = -1;
  core::RobotProblem problem_;
  AgentOptions options_;
  std::unique_ptr<RoverAgent> agent_;
  size_t repairs_sent_ = 0;
};

}  // namespace roverloop::agents
