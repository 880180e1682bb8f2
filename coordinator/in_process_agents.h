#pragma once
/// Agents in the host's process (the `inproc` and `threads` layouts): one
/// agents::AgentSession per rover, reached through serialized bytes both ways, exactly
/// what would cross a socket. With threads > 0 the sessions work on a pool of that many
/// threads (an Asio thread_pool, one strand per agent), so the agents of one cycle work
/// in parallel; the host still takes their answers in rover order, so the trace is the
/// same with any number of threads.

#include <map>
#include <memory>
#include <optional>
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
  // The robot problem of the last welcome's scenario (its bytes), made once for all the
  // agents of a run: validating it and closing R travel matrices under shortest paths
  // for each of R agents took 9% of planning a 64-rover fleet.
  std::string problem_scenario_;
  std::optional<core::RobotProblem> problem_;
};

}  // namespace roverloop::coordinator
