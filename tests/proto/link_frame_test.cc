#include "proto/link_frame.h"

#include <gtest/gtest.h>

#include <string>
#include <vector>

namespace roverloop::proto {
namespace {

Envelope MakeObservation(int64_t time) {
  Envelope envelope;
  Observation* observation = envelope.mutable_observation();
  observation->set_time(time);
  observation->set_rover("rover1");
  observation->set_battery_level(250);
  FacilityState* facility = observation->add_facilities();
  facility->set_facility("lab1");
  facility->set_available(true);
  return envelope;
}

std::string Header(uint32_t length) {
  std::string header(4, '\0');
  header[0] = static_cast<char>(length >> 24);
  header[1] = static_cast<char>((length >> 16) & 0xff);
  header[2] = static_cast<char>((length >> 8) & 0xff);
  header[3] = static_cast<char>(length & 0xff);
  return header;
}

TEST(LinkFrame, RoundTrip) {
  const Envelope sent = MakeObservation(42);
  const std::string frame = EncodeFrame(sent);
  ASSERT_EQ(frame.size(), kFrameHeaderBytes + sent.ByteSizeLong());
  EXPECT_EQ(frame.substr(0, 4), Header(static_cast<uint32_t>(sent.ByteSizeLong())));

  FrameDecoder decoder(kMaxFrameBytes);
  decoder.Append(frame);
  Envelope received;
  ASSERT_EQ(decoder.Next(&received), FrameDecoder::Result::kFrame);
  EXPECT_EQ(received.SerializeAsString(), sent.SerializeAsString());
  EXPECT_FALSE(decoder.mid_frame());
  EXPECT_EQ(decoder.Next(&received), FrameDecoder::Result::kNeedMore);
}

TEST(LinkFrame, OneByteAtATime) {
  const Envelope sent = MakeObservation(7);
  const std::string frame = EncodeFrame(sent);
  FrameDecoder decoder(kMaxFrameBytes);
  Envelope received;
  for (size_t i = 0; i + 1 < frame.size(); ++i) {
    decoder.Append(frame.substr(i, 1));
    ASSERT_EQ(decoder.Next(&received), FrameDecoder::Result::kNeedMore) << "after byte " << i;
    EXPECT_TRUE(decoder.mid_frame());
  }
  decoder.Append(frame.substr(frame.size() - 1));
  ASSERT_EQ(decoder.Next(&received), FrameDecoder::Result::kFrame);
  EXPECT_EQ(received.observation().time(), 7);
  EXPECT_FALSE(decoder.mid_frame());
}

TEST(LinkFrame, ArbitraryPiecesAndTwoFramesInOnePiece) {
  std::string stream;
  for (int64_t t = 0; t < 5; ++t) stream += EncodeFrame(MakeObservation(t));
  // Every split point of the stream into pieces of sizes 1..9, cycling.
  for (size_t first = 1; first < 10; ++first) {
    FrameDecoder decoder(kMaxFrameBytes);
    std::vector<int64_t> times;
    size_t at = 0;
    size_t piece = first;
    while (at < stream.size()) {
      decoder.Append(std::string_view(stream).substr(at, piece));
      at += piece;
      piece = piece % 9 + 1;
      Envelope received;
      FrameDecoder::Result result;
      while ((result = decoder.Next(&received)) == FrameDecoder::Result::kFrame) {
        times.push_back(received.observation().time());
      }
      ASSERT_EQ(result, FrameDecoder::Result::kNeedMore);
    }
    EXPECT_EQ(times, (std::vector<int64_t>{0, 1, 2, 3, 4})) << "first piece " << first;
  }

  // Two whole frames in one piece come out as two envelopes.
  FrameDecoder decoder(kMaxFrameBytes);
  decoder.Append(EncodeFrame(MakeObservation(1)) + EncodeFrame(MakeObservation(2)));
  Envelope received;
  ASSERT_EQ(decoder.Next(&received), FrameDecoder::Result::kFrame);
  EXPECT_EQ(received.observation().time(), 1);
  ASSERT_EQ(decoder.Next(&received), FrameDecoder::Result::kFrame);
  EXPECT_EQ(received.observation().time(), 2);
  EXPECT_EQ(decoder.Next(&received), FrameDecoder::Result::kNeedMore);
}

TEST(LinkFrame, OversizedLengthRefusedBeforeItsBody) {
  FrameDecoder decoder;  // the handshake limit
  decoder.Append(Header(0xffffffffu));
  Envelope received;
  ASSERT_EQ(decoder.Next(&received), FrameDecoder::Result::kError);
  EXPECT_EQ(decoder.error(), "frame of 4294967295 bytes: over the limit of 4096");
  EXPECT_FALSE(decoder.mid_frame());  // nothing of it is kept

  // Just over the limit, with the header split in two pieces.
  FrameDecoder split(100);
  split.Append(Header(101).substr(0, 2));
  EXPECT_EQ(split.Next(&received), FrameDecoder::Result::kNeedMore);
  split.Append(Header(101).substr(2));
  ASSERT_EQ(split.Next(&received), FrameDecoder::Result::kError);
  EXPECT_EQ(split.error(), "frame of 101 bytes: over the limit of 100");

  // The limit applies to a later frame too, once the first was fine.
  FrameDecoder later(64);
  const std::string small = EncodeFrame(MakeObservation(3));
  ASSERT_LE(small.size(), 64u);
  later.Append(small + Header(65));
  ASSERT_EQ(later.Next(&received), FrameDecoder::Result::kFrame);
  ASSERT_EQ(later.Next(&received), FrameDecoder::Result::kError);
  EXPECT_EQ(later.error(), "frame of 65 bytes: over the limit of 64");
}

TEST(LinkFrame, LimitMayBeRaisedAfterTheHandshake) {
  Envelope big;
  big.mutable_welcome()->set_rover(std::string(10000, 'r'));
  FrameDecoder decoder;
  decoder.set_max_frame_bytes(kMaxFrameBytes);
  decoder.Append(EncodeFrame(big));
  Envelope received;
  ASSERT_EQ(decoder.Next(&received), FrameDecoder::Result::kFrame);
  EXPECT_EQ(received.welcome().rover().size(), 10000u);
}

TEST(LinkFrame, BytesThatDoNotParse) {
  // Tag 0x0f: field 1 with wire type 7, which does not exist.
  const std::string body = "\x0f\xff\xff\xff";
  FrameDecoder decoder;
  decoder.Append(Header(4) + body);
  Envelope received;
  ASSERT_EQ(decoder.Next(&received), FrameDecoder::Result::kError);
  EXPECT_EQ(decoder.error(), "frame of 4 bytes: does not parse as an Envelope");
}

TEST(LinkFrame, EmptyFrameRefused) {
  FrameDecoder decoder;
  decoder.Append(Header(0));
  Envelope received;
  ASSERT_EQ(decoder.Next(&received), FrameDecoder::Result::kError);
  EXPECT_EQ(decoder.error(),
            "frame of 0 bytes: an envelope with no body (a frame holds one envelope with a body)");
}

TEST(LinkFrame, EveryCallAfterAnErrorFails) {
  FrameDecoder decoder;
  decoder.Append(Header(0));
  Envelope received;
  ASSERT_EQ(decoder.Next(&received), FrameDecoder::Result::kError);
  const std::string error = decoder.error();
  decoder.Append(EncodeFrame(MakeObservation(1)));
  EXPECT_EQ(decoder.Next(&received), FrameDecoder::Result::kError);
  EXPECT_EQ(decoder.Next(&received), FrameDecoder::Result::kError);
  EXPECT_EQ(decoder.error(), error);
  EXPECT_FALSE(decoder.mid_frame());
}

}  // namespace
}  // namespace roverloop::proto
