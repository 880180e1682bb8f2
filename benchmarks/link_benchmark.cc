/// The TCP agent link's round trip on loopback: one realistic Observation (3 action
/// reports, 5 facility states) from a LinkServer to a RunAgentClient whose handler
/// answers at once with an AgentReply of 2 commands, ~20000 times. Prints p50, p99 and
/// max in microseconds (Send to Receive on the host's thread, wall time) and the frame
/// size of each message. A plain main(): `link_benchmark [round_trips]`.

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <thread>
#include <vector>

#include "agents/agent_client.h"
#include "coordinator/link_server.h"
#include "proto/link_frame.h"

namespace roverloop {
namespace {

using Clock = std::chrono::steady_clock;

proto::Envelope MakeObservation(int64_t time) {
  proto::Envelope envelope;
  proto::Observation* observation = envelope.mutable_observation();
  observation->set_time(time);
  observation->set_rover("rover1");
  observation->set_x(12.75);
  observation->set_y(-3.5);
  observation->set_heading(1.5707963);
  observation->set_battery_level(1840);
  observation->set_carried(1);
  observation->set_capacity_now(2);
  observation->set_at_site("lab2");
  proto::ActionReport* arrived = observation->add_reports();
  arrived->set_kind(proto::ActionReport::ARRIVED);
  arrived->set_time(time - 3);
  arrived->set_site("lab2");
  arrived->set_distance_m(14.2);
  arrived->set_rotation_rad(0.8);
  arrived->mutable_activity()->set_job("sample3");
  arrived->mutable_activity()->set_kind(proto::ActivityRef::UNLOAD);
  arrived->mutable_activity()->set_index(1);
  proto::ActionReport* unload = observation->add_reports();
  unload->set_kind(proto::ActionReport::UNLOAD_DONE);
  unload->set_time(time - 1);
  unload->set_job("sample3");
  unload->set_site("lab2");
  unload->set_facility("spectrometer");
  *unload->mutable_activity() = arrived->activity();
  proto::ActionReport* process = observation->add_reports();
  process->set_kind(proto::ActionReport::PROCESS_STARTED);
  process->set_time(time);
  process->set_job("sample3");
  process->set_facility("spectrometer");
  process->mutable_activity()->set_job("sample3");
  process->mutable_activity()->set_kind(proto::ActivityRef::PROCESS);
  process->mutable_activity()->set_index(1);
  const char* facilities[] = {"drill", "oven", "spectrometer", "microscope", "freezer"};
  for (const char* name : facilities) {
    proto::FacilityState* facility = observation->add_facilities();
    facility->set_facility(name);
    facility->set_available(true);
    if (std::string(name) == "spectrometer") facility->set_processing_job("sample3");
  }
  return envelope;
}

proto::Envelope MakeReply(const proto::Observation& observation) {
  proto::Envelope envelope;
  proto::AgentReply* reply = envelope.mutable_reply();
  proto::Command* move = reply->add_commands();
  move->set_kind(proto::Command::START_MOVING);
  move->set_rover(observation.rover());
  move->set_location("depot");
  move->set_time(observation.time());
  move->mutable_activity()->set_job("sample4");
  move->mutable_activity()->set_kind(proto::ActivityRef::LOAD);
  move->mutable_activity()->set_index(0);
  proto::Command* load = reply->add_commands();
  load->set_kind(proto::Command::START_LOAD);
  load->set_rover(observation.rover());
  load->set_location("depot");
  load->set_job("sample4");
  load->set_time(observation.time());
  *load->mutable_activity() = move->activity();
  reply->set_next_start(observation.time() + 40);
  return envelope;
}

double Percentile(std::vector<double> sorted, double p) {
  const size_t at = std::min(sorted.size() - 1, static_cast<size_t>(p * static_cast<double>(sorted.size())));
  return sorted[at];
}

int Run(int round_trips) {
  coordinator::LinkServerOptions options;
  core::StatusOr<std::unique_ptr<coordinator::LinkServer>> server = coordinator::LinkServer::Create(
      {"rover1"}, [](int) { return proto::Welcome(); }, options);
  if (!server.ok()) {
    std::fprintf(stderr, "link_benchmark: %s\n", server.status().message().c_str());
    return 1;
  }
  agents::AgentClientOptions client_options;
  client_options.port = (*server)->port();
  client_options.rover = "rover1";
  core::Status client_status;
  std::thread agent([&] {
    client_status = agents::RunAgentClient(
        client_options, [](const proto::Welcome&) -> core::StatusOr<agents::EnvelopeHandler> {
          return agents::EnvelopeHandler(
              [](const proto::Envelope& request) { return MakeReply(request.observation()); });
        });
  });
  core::StatusOr<std::unique_ptr<coordinator::AgentLink>> link = (*server)->Connect(0, {});
  if (!link.ok()) {
    std::fprintf(stderr, "link_benchmark: %s\n", link.status().message().c_str());
    (*server)->Shutdown("benchmark failed");
    agent.join();
    return 1;
  }

  const int warmup = std::min(1000, round_trips / 10);
  std::vector<double> micros;
  micros.reserve(static_cast<size_t>(round_trips));
  size_t reply_frame = 0;
  for (int i = 0; i < warmup + round_trips; ++i) {
    const proto::Envelope observation = MakeObservation(1000 + i);
    const auto start = Clock::now();
    (*link)->Send(observation);
    core::StatusOr<proto::Envelope> answer = (*link)->Receive();
    const auto end = Clock::now();
    if (!answer.ok()) {
      std::fprintf(stderr, "link_benchmark: %s\n", answer.status().message().c_str());
      (*server)->Shutdown("benchmark failed");
      agent.join();
      return 1;
    }
    reply_frame = proto::EncodeFrame(*answer).size();
    if (i >= warmup) {
      micros.push_back(std::chrono::duration<double, std::micro>(end - start).count());
    }
  }
  (*link)->Close("");
  agent.join();
  std::sort(micros.begin(), micros.end());
  std::printf("link round trip over loopback TCP, %d round trips (after %d warm-up)\n",
              round_trips, warmup);
  std::printf("  p50 %.1f us   p99 %.1f us   max %.1f us\n", Percentile(micros, 0.50),
              Percentile(micros, 0.99), micros.back());
  std::printf("  observation frame %zu bytes, reply frame %zu bytes (4-byte header included)\n",
              proto::EncodeFrame(MakeObservation(1000)).size(), reply_frame);
  if (!client_status.ok()) {
    std::fprintf(stderr, "link_benchmark: agent: %s\n", client_status.message().c_str());
    return 1;
  }
  return 0;
}

}  // namespace
}  // namespace roverloop

int main(int argc, char** argv) {
  const int round_trips = argc > 1 ? std::atoi(argv[1]) : 20000;
  if (round_trips <= 0) {
    std::fprintf(stderr, "link_benchmark: round_trips = %s: must be > 0\n", argv[1]);
    return 2;
  }
  return roverloop::Run(round_trips);
}
