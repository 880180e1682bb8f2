// The host's rule for answers (coordinator/agent_link.h): each request expects exactly
// one kind of answer, and any other answer is an error naming both kinds.

#include "coordinator/agent_link.h"

#include <gtest/gtest.h>

namespace roverloop::coordinator {
namespace {

using proto::Envelope;

TEST(ExpectedAnswerTest, EveryRequestHasItsAnswerAndTheRestNone) {
  EXPECT_EQ(ExpectedAnswer(Envelope::kPlanRequest), Envelope::kPlanReply);
  EXPECT_EQ(ExpectedAnswer(Envelope::kObservation), Envelope::kReply);
  EXPECT_EQ(ExpectedAnswer(Envelope::kReportRequest), Envelope::kReport);
  EXPECT_EQ(ExpectedAnswer(Envelope::kBidRequest), Envelope::kBidReply);
  EXPECT_EQ(ExpectedAnswer(Envelope::kAward), Envelope::kAwardReply);
  for (Envelope::BodyCase not_a_request :
       {Envelope::kHello, Envelope::kWelcome, Envelope::kHeartbeat, Envelope::kGoodbye, Envelope::kPlanReply,
        Envelope::kReply, Envelope::kReport, Envelope::kBidReply, Envelope::kAwardReply, Envelope::BODY_NOT_SET}) {
    EXPECT_EQ(ExpectedAnswer(not_a_request), Envelope::BODY_NOT_SET) << not_a_request;
  }
}

TEST(CheckAnswerTest, TheExpectedKindIsOk) {
  Envelope reply;
  reply.mutable_reply();
  EXPECT_TRUE(CheckAnswer(Envelope::kObservation, reply).ok());
  Envelope bid;
  bid.mutable_bid_reply();
  EXPECT_TRUE(CheckAnswer(Envelope::kBidRequest, bid).ok());
}

TEST(CheckAnswerTest, AnotherKindNamesBoth) {
  Envelope report;
  report.mutable_report();
  EXPECT_EQ(CheckAnswer(Envelope::kObservation, report).message(),
            "answered observation with report: expected reply");
  EXPECT_EQ(CheckAnswer(Envelope::kPlanRequest, Envelope()).message(),
            "answered plan_request with an empty envelope: expected plan_reply");
}

TEST(CheckAnswerTest, AGoodbyeSaysWhy) {
  Envelope bye;
  bye.mutable_goodbye()->set_reason("out of memory");
  EXPECT_EQ(CheckAnswer(Envelope::kAward, bye).message(),
            "answered award with goodbye ('out of memory'): expected award_reply");
  bye.mutable_goodbye()->clear_reason();
  EXPECT_EQ(CheckAnswer(Envelope::kAward, bye).message(), "answered award with goodbye: expected award_reply");
}

}  // namespace
}  // namespace roverloop::coordinator
