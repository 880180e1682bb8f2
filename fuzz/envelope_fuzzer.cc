// Fuzzes what the coordinator does with an answer from an agent: the bytes are parsed
// as one proto::Envelope (as a link does with a frame's payload) and checked with
// CheckAnswer against every request kind. Property: CheckAnswer accepts exactly the
// kind ExpectedAnswer names, and an error has a message.

#include <cstddef>
#include <cstdint>

#include "coordinator/agent_link.h"
#include "core/check.h"
#include "proto/link.pb.h"

using namespace roverloop;

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  proto::Envelope answer;
  if (!answer.ParseFromArray(data, static_cast<int>(size))) return 0;
  for (const proto::Envelope::BodyCase request :
       {proto::Envelope::kPlanRequest, proto::Envelope::kObservation,
        proto::Envelope::kReportRequest}) {
    const core::Status status = coordinator::CheckAnswer(request, answer);
    ROVERLOOP_CHECK(status.ok() == (answer.body_case() == coordinator::ExpectedAnswer(request)));
    ROVERLOOP_CHECK(status.ok() || !status.message().empty());
  }
  return 0;
}
