#pragma once
/// The agent process's end of the TCP link (DESIGN.md, "Many rovers", "Wire"): connects
/// to the coordinator, says Hello, receives its Welcome (the scenario and the options),
/// then answers each request through a handler built from that Welcome. It knows the
/// wire only; what answers requests is given by the caller (e.g. an AgentSession).

#include <chrono>
#include <cstdint>
#include <functional>
#include <string>

#include "core/status.h"
#include "proto/link.pb.h"

namespace roverloop::agents {

/// Where the coordinator is and how long to wait. Every duration must be > 0.
struct AgentClientOptions {
  /// The coordinator's host (a name or an address) and port.
  std::string host = "127.0.0.1";
  uint16_t port = 0;
  /// The rover to drive; empty: the first rover that has not joined yet.
  std::string rover;
  /// The coordinator's shared token, when it has one.
  std::string token;
  /// The connect is retried until this long has passed (the coordinator may start a
  /// moment later).
  std::chrono::milliseconds connect_timeout{10000};
  /// A Heartbeat is sent after this long without sending anything.
  std::chrono::milliseconds heartbeat_interval{1000};
  /// Nothing received from the coordinator (not even a heartbeat) for this long: the
  /// link is dead.
  std::chrono::milliseconds idle_timeout{30000};
};

/// Answers one request of the coordinator with one envelope (see proto/link.proto).
using EnvelopeHandler = std::function<proto::Envelope(const proto::Envelope& request)>;

/// Builds the handler from the Welcome, on the client's worker thread (the handler
/// runs there too). Error: the agent cannot serve it (the client says Goodbye with the
/// error's message).
using SessionFactory = std::function<core::StatusOr<EnvelopeHandler>(const proto::Welcome&)>;

/// Connects, says Hello, receives the Welcome, builds the handler with `make_session`,
/// then answers each request through it, in order, until the coordinator says Goodbye.
/// Requests run on a worker thread, so heartbeats go on while the handler works.
/// Returns ok when the coordinator says Goodbye with an empty reason; otherwise an
/// error naming why: it could not connect; it was refused (with the coordinator's
/// reason); the coordinator said Goodbye with a reason; make_session failed; the
/// coordinator disconnected, went silent past idle_timeout or sent a bad frame; the
/// handler threw.
core::Status RunAgentClient(const AgentClientOptions& options, const SessionFactory& make_session);

}  // namespace roverloop::agents
