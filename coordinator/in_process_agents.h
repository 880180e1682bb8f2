#pragma once
/// Agents in the host's process (the `inproc` and `threads` layouts): one
/// agents::AgentSession per rover, reached through serialized bytes both ways, exactly
/// what would cross a socket. With threads > 0 the sessions work on a pool of that many
/// threads (an Asio thread_pool, one strand per agent), so the agents of one cycle work
/// in parallel; the host still takes their answers in rover order, so the trace is the
/// same with any number of threads. The sessions share one robot problem of the
/// scenario (AgentSession::Create), made at the first connection.

#include <map>
#include <memory>
#include <string>

#include "agents/agent_session.h"
#include "coordinator/agent_link.h"

namespace boost::asio {
class thread_pool;
}

namespace roverloop::coordinator {

class InProcessAgents : public AgentConnector {
 public:
  /// `threads` = 0: each agent works on the host's thread when its answer is taken.
  explicit InProcessAgents(int threads = 0);
  ~InProcessAgents() override;
  InProcessAgents(const InProcessAgents&) = delete;
  InProcessAgents& operator=(const InProcessAgents&) = delete;

  /// Makes rover `rover`'s agent from `welcome` (a new one on every call: a rejoin
  /// starts afresh). Error: the welcome does not make a session.
  core::StatusOr<std::unique_ptr<AgentLink>> Connect(int rover, const proto::Welcome& welcome) override;

  /// Rover `rover`'s latest session (null when none): for tests and reports made in
  /// this process, never for the host's loop.
  const agents::AgentSession* session(int rover) const;

 private:
  std::unique_ptr<boost::asio::thread_pool> pool_;
  std::map<int, std::shared_ptr<agents::AgentSession>> sessions_;
  // The robot problem the sessions share, and the serialized scenario it was made of.
  std::shared_ptr<const core::RobotProblem> problem_;
  std::string scenario_;
};

}  // namespace roverloop::coordinator
