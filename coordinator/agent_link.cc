#include "coordinator/agent_link.h"

namespace roverloop::coordinator {

proto::Envelope::BodyCase ExpectedAnswer(proto::Envelope::BodyCase request) {
  switch (request) {
    case proto::Envelope::kPlanRequest:
      return proto::Envelope::kPlanReply;
    case proto::Envelope::kObservation:
      return proto::Envelope::kReply;
    case proto::Envelope::kReportRequest:
      return proto::Envelope::kReport;
    default:
      return proto::Envelope::BODY_NOT_SET;
  }
}

namespace {

std::string BodyName(proto::Envelope::BodyCase body) {
  if (body == proto::Envelope::BODY_NOT_SET) return "an empty envelope";
  const auto* field = proto::Envelope::descriptor()->FindFieldByNumber(static_cast<int>(body));
  return field != nullptr ? field->name() : "field " + std::to_string(static_cast<int>(body));
}

}  // namespace

core::Status CheckAnswer(proto::Envelope::BodyCase request, const proto::Envelope& answer) {
  const proto::Envelope::BodyCase expected = ExpectedAnswer(request);
  if (answer.body_case() == expected) return core::Status();
  std::string why = "answered " + BodyName(request) + " with " + BodyName(answer.body_case());
  if (answer.has_goodbye() && !answer.goodbye().reason().empty()) {
    why += " ('" + answer.goodbye().reason() + "')";
  }
  return core::Status::Error(why + ": expected " + BodyName(expected));
}

}  // namespace roverloop::coordinator
