#pragma once
/// An agent in the host's process, reached through serialized bytes.

#include <memory>

#include "agents/rover_agent.h"
#include "proto/spa.pb.h"

namespace roverloop::coordinator {

/// An agent in the host's process. It owns the agent; agent() is for reports after
/// the run, never for the loop itself.
class InProcessLink {
 public:
  explicit InProcessLink(std::unique_ptr<agents::RoverAgent> agent) : agent_(std::move(agent)) {}
  proto::AgentReply Exchange(const proto::Observation& observation);
  const agents::RoverAgent& agent() const { return *agent_; }
  agents::RoverAgent& agent() { return *agent_; }

 private:
  std::unique_ptr<agents::RoverAgent> agent_;
  size_t repairs_sent_ = 0;
};

/// The agent's side of a cycle: runs it on `observation` and builds the reply, with the
/// repairs made since `*repairs_sent` (which it advances).
proto::AgentReply MakeAgentReply(agents::RoverAgent& agent, const proto::Observation& observation,
                                 size_t* repairs_sent);

}  // namespace roverloop::coordinator
