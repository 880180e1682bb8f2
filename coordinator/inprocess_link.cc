#include "coordinator/inprocess_link.h"

#include <limits>

#include "core/check.h"

namespace roverloop::coordinator {

proto::AgentReply MakeAgentReply(agents::RoverAgent& agent, const proto::Observation& observation,
                                 size_t* repairs_sent) {
  proto::AgentReply reply;
  for (proto::Command& command : agent.Cycle(observation)) *reply.add_commands() = std::move(command);
  const auto& repairs = agent.report().repairs;
  for (; *repairs_sent < repairs.size(); ++*repairs_sent) *reply.add_repairs() = repairs[*repairs_sent];
  reply.set_done(agent.done());
  reply.set_failed(agent.failed());
  reply.set_failure(agent.failure());
  if (!agent.done() && !agent.failed()) {
    const auto& activities = agent.report().activities;
    const core::Schedule& schedule = agent.schedule();
    core::Time next = std::numeric_limits<core::Time>::max();
    for (size_t a = 0; a < activities.size() && a < schedule.start.size(); ++a) {
      if (activities[a].actual_start < 0 && schedule.start[a] > observation.time()) {
        next = std::min(next, schedule.start[a]);
      }
    }
    if (next != std::numeric_limits<core::Time>::max()) reply.set_next_start(next);
  }
  return reply;
}

proto::AgentReply InProcessLink::Exchange(const proto::Observation& observation) {
  // Through bytes both ways, as on a socket.
  proto::Observation received;
  ROVERLOOP_CHECK(received.ParseFromString(observation.SerializeAsString()));
  const proto::AgentReply reply = MakeAgentReply(*agent_, received, &repairs_sent_);
  proto::AgentReply delivered;
  ROVERLOOP_CHECK(delivered.ParseFromString(reply.SerializeAsString()));
  return delivered;
}

}  // namespace roverloop::coordinator
