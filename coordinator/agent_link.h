#pragma once
/// The coordinator's end of the link to one rover's agent (DESIGN.md, "Many rovers"):
/// requests go out as proto::Envelope (PlanRequest, Observation, ReportRequest) and
/// each gets exactly one answer (PlanReply, AgentReply, AgentReport). The same
/// messages cross an in-process link, a thread pool or a TCP socket; this header
/// knows nothing of agents/, so a link may lead anywhere.
///
/// Lockstep (DESIGN.md, "Synchronisation"): the host first Send()s to every agent that
/// has news, then Receive()s from each in rover order, so agents may work in parallel
/// while nothing depends on which answers first.

#include <memory>
#include <string>

#include "core/status.h"
#include "proto/link.pb.h"

namespace roverloop::coordinator {

/// One agent, reached through messages only.
class AgentLink {
 public:
  virtual ~AgentLink() = default;

  /// Sends one request. It does not wait for the answer; at most one request is
  /// outstanding at a time.
  virtual void Send(const proto::Envelope& request) = 0;

  /// Waits for the answer to the request last sent. An error means the agent is lost
  /// (it disconnected, missed its deadline, or sent bytes that do not parse or an
  /// answer of the wrong kind); its message says which, naming the rover. After an
  /// error the link is closed and every later call fails.
  virtual core::StatusOr<proto::Envelope> Receive() = 0;

  /// Ends the session with a Goodbye carrying `reason` (empty: a normal end). Safe to
  /// call more than once and on a lost link.
  virtual void Close(const std::string& reason) = 0;
};

/// Gives the host its links: one per rover at the start of a run, and a new one when
/// a lost rover's agent joins again (DESIGN.md, "Faults").
class AgentConnector {
 public:
  virtual ~AgentConnector() = default;

  /// The link to rover `rover`'s agent, welcomed with `welcome` (an in-process
  /// connector makes the agent from it; a TCP one has sent it in the handshake and
  /// waits here for the rover's agent to have joined). Error: it never joined.
  virtual core::StatusOr<std::unique_ptr<AgentLink>> Connect(int rover,
                                                             const proto::Welcome& welcome) = 0;

  /// A new link to rover `rover` when its agent has joined again since the host last
  /// asked; null otherwise. Never waits. Connectors whose agents cannot come back
  /// return null.
  virtual std::unique_ptr<AgentLink> Rejoined(int rover, const proto::Welcome& welcome) {
    (void)rover;
    (void)welcome;
    return nullptr;
  }
};

/// The answer kind a request expects, e.g. kReply for an Observation; BODY_NOT_SET for
/// what is not a request.
proto::Envelope::BodyCase ExpectedAnswer(proto::Envelope::BodyCase request);

/// Checks that `answer` is the kind that `request` expects; the error names both.
core::Status CheckAnswer(proto::Envelope::BodyCase request, const proto::Envelope& answer);

}  // namespace roverloop::coordinator
