#pragma once
/// The coordinator's TCP end of the agent link (DESIGN.md, "Many rovers", "Wire",
/// "Faults"): a server that agents in other processes (or on other hosts) join with a
/// Hello, and that hands the host one AgentLink per rover.
///
/// One io_context on one background thread owns the acceptor, every socket and every
/// timer; the public methods are thread-safe and are meant for the simulation's
/// thread. A connection that sends bad input (bytes that do not parse, a frame over the
/// limit, a frame it does not finish, a wrong Hello) is told why in a Goodbye and
/// closed; the others, and the server, go on. Only deadlines and timers read the
/// (steady) clock.

#include <chrono>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include "coordinator/agent_link.h"
#include "core/status.h"
#include "proto/link.pb.h"

namespace roverloop::coordinator {

/// How the server listens and how long it waits. Every duration must be > 0.
struct LinkServerOptions {
  /// The address to listen on (an IP address, not a name).
  std::string host = "127.0.0.1";
  /// 0: an ephemeral port (LinkServer::port() tells which).
  uint16_t port = 0;
  /// When set, a Hello must carry it.
  std::string token;
  /// From accept to a valid Hello.
  std::chrono::milliseconds handshake_deadline{5000};
  /// Once a frame has started, to its end.
  std::chrono::milliseconds frame_deadline{5000};
  /// From a request sent to its answer.
  std::chrono::milliseconds reply_deadline{60000};
  /// Nothing at all received (not even a heartbeat) for this long: the agent is lost.
  std::chrono::milliseconds idle_timeout{10000};
  /// A Heartbeat is sent after this long without sending anything.
  std::chrono::milliseconds heartbeat_interval{1000};
  /// How long Connect() waits for a rover's agent to join.
  std::chrono::milliseconds join_deadline{30000};
  /// Frames queued to one peer and not yet written; over it the peer is dropped.
  size_t max_send_queue = 64;
};

struct LinkServerCore;

/// A TCP AgentConnector. Handshake: the agent's Hello must carry kLinkProtocolVersion,
/// the token (when one is set) and one of the scenario's rovers that has no live
/// connection (an empty Hello.rover takes the first rover that never joined); the
/// server answers with the rover's Welcome, else with a Goodbye saying why, and closes.
/// A rover whose link was lost (an error from Receive, or Close) may join again: its
/// new link is returned by Rejoined().
class LinkServer : public AgentConnector {
 public:
  /// Listens on options.host:options.port. `rover_names`: the scenario's rovers in
  /// order; `welcome(r)` builds rover r's Welcome (called on the server's thread when
  /// rover r joins; the server sets its protocol_version, rover and rover_index).
  /// Errors: no rovers, a duration <= 0, max_send_queue = 0, a host that is not an IP
  /// address, a port that cannot be bound.
  static core::StatusOr<std::unique_ptr<LinkServer>> Create(
      std::vector<std::string> rover_names, std::function<proto::Welcome(int rover)> welcome,
      LinkServerOptions options);

  /// Shuts down (see Shutdown) and stops the server's thread.
  ~LinkServer() override;
  LinkServer(const LinkServer&) = delete;
  LinkServer& operator=(const LinkServer&) = delete;

  /// The port it listens on.
  uint16_t port() const { return port_; }

  /// Waits up to options.join_deadline for rover `rover`'s agent to have joined (it was
  /// welcomed with welcome(rover) from Create; `welcome` is not sent again) and returns
  /// its link. Errors: no such rover index; it did not join in time; the server was
  /// shut down.
  core::StatusOr<std::unique_ptr<AgentLink>> Connect(int rover,
                                                     const proto::Welcome& welcome) override;

  /// The link of rover `rover`'s agent when one joined (again) and was not handed out
  /// yet; null otherwise. Never waits.
  std::unique_ptr<AgentLink> Rejoined(int rover, const proto::Welcome& welcome) override;

  /// Connections refused at the handshake so far, "peer: reason" (peer is
  /// "address:port"), in order.
  std::vector<std::string> refusals() const;

  /// Links lost after the handshake so far, "rover 'name' lost: reason", in order.
  std::vector<std::string> losses() const;

  /// Stops accepting and closes every connection with a Goodbye carrying `reason`;
  /// every link's later Receive fails. Safe to call more than once.
  void Shutdown(const std::string& reason);

 private:
  LinkServer(std::shared_ptr<LinkServerCore> core, uint16_t port);

  std::shared_ptr<LinkServerCore> core_;
  uint16_t port_;
  std::thread io_thread_;
};

}  // namespace roverloop::coordinator
