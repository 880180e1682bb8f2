// Fuzzes both ends of the link with one envelope (the bytes as a frame's payload):
// - the coordinator's answer check: CheckAnswer against every request kind accepts
//   exactly the kind ExpectedAnswer names, and an error has a message;
// - the agent's end: a fresh AgentSession for rover "robot" of
//   scenarios/lab-single.textproto handles the envelope (an Observation after a fixed
//   PlanRequest for sample1, so that it reaches a planned agent; an Award after a call
//   for bids on sample1 and sample2, so that it may take a cached insertion). Property: it answers
//   a request with the kind the coordinator expects or a Goodbye with a reason, and
//   anything else with a Heartbeat (to a Heartbeat) or a Goodbye.

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <memory>

#include "agents/agent_session.h"
#include "coordinator/agent_link.h"
#include "core/check.h"
#include "proto/link.pb.h"
#include "proto/link_frame.h"
#include "proto/scenario_loader.h"

using namespace roverloop;

namespace {

// The Welcome of lab-single's only rover, built once (the scenario's path is compiled in).
const proto::Welcome& LabSingleWelcome() {
  static const proto::Welcome welcome = [] {
    core::StatusOr<proto::Scenario> scenario = proto::LoadScenarioFile(ROVERLOOP_LAB_SINGLE);
    if (!scenario.ok()) {
      std::fprintf(stderr, "envelope_fuzzer: %s\n", scenario.status().message().c_str());
      std::abort();
    }
    proto::Welcome w;
    w.set_protocol_version(proto::kLinkProtocolVersion);
    w.set_rover("robot");
    w.set_rover_index(0);
    *w.mutable_scenario() = *scenario;
    w.mutable_setup()->set_seed(1);
    return w;
  }();
  return welcome;
}

void CheckCoordinator(const proto::Envelope& answer) {
  for (const proto::Envelope::BodyCase request :
       {proto::Envelope::kPlanRequest, proto::Envelope::kObservation, proto::Envelope::kReportRequest,
        proto::Envelope::kBidRequest, proto::Envelope::kAward}) {
    const core::Status status = coordinator::CheckAnswer(request, answer);
    ROVERLOOP_CHECK(status.ok() == (answer.body_case() == coordinator::ExpectedAnswer(request)));
    ROVERLOOP_CHECK(status.ok() || !status.message().empty());
  }
}

void CheckSession(const proto::Envelope& request) {
  core::StatusOr<std::unique_ptr<agents::AgentSession>> session =
      agents::AgentSession::Create(LabSingleWelcome());
  ROVERLOOP_CHECK(session.ok());
  if (request.has_observation()) {
    proto::Envelope plan;
    plan.mutable_plan_request()->add_jobs("sample1");
    const proto::Envelope planned = (*session)->Handle(plan);
    ROVERLOOP_CHECK(planned.has_plan_reply() && planned.plan_reply().ok());
  }
  if (request.has_award()) {
    proto::Envelope call;
    call.mutable_bid_request()->add_jobs("sample1");
    call.mutable_bid_request()->add_jobs("sample2");
    const proto::Envelope bids = (*session)->Handle(call);
    ROVERLOOP_CHECK(bids.has_bid_reply() && bids.bid_reply().bids_size() == 2);
  }
  const proto::Envelope answer = (*session)->Handle(request);
  const proto::Envelope::BodyCase expected = coordinator::ExpectedAnswer(request.body_case());
  if (answer.has_goodbye()) {
    ROVERLOOP_CHECK(!answer.goodbye().reason().empty());
  } else if (expected != proto::Envelope::BODY_NOT_SET) {
    ROVERLOOP_CHECK(coordinator::CheckAnswer(request.body_case(), answer).ok());
  } else {
    ROVERLOOP_CHECK(request.has_heartbeat() && answer.has_heartbeat());
  }
}

}  // namespace

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  LabSingleWelcome();
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  proto::Envelope envelope;
  if (!envelope.ParseFromArray(data, static_cast<int>(size))) return 0;
  CheckCoordinator(envelope);
  CheckSession(envelope);
  return 0;
}
