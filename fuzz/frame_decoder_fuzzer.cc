// Fuzzes the link's frame decoder (proto/link_frame.h) as a peer's byte stream reaches
// it: in pieces of any size. Input layout:
//   byte 0      bit 0: the decoder's limit (0: kMaxHandshakeFrameBytes, 1: kMaxFrameBytes)
//   byte 1      k, the number of piece sizes that follow
//   k bytes     piece sizes minus one (1..256 bytes), used in turn, cyclically
//   the rest    the stream
// Every frame is decoded until the decoder needs more or fails. Property: a decoded
// envelope, re-encoded with EncodeFrame, decodes to an envelope of the same bytes.

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>

#include "core/check.h"
#include "proto/link_frame.h"

using namespace roverloop;

namespace {

void CheckRoundTrip(const proto::Envelope& envelope) {
  const std::string bytes = envelope.SerializeAsString();
  const std::string frame = proto::EncodeFrame(envelope);
  ROVERLOOP_CHECK(frame.size() == proto::kFrameHeaderBytes + bytes.size());
  proto::FrameDecoder decoder(proto::kMaxFrameBytes);
  decoder.Append(frame);
  proto::Envelope again;
  ROVERLOOP_CHECK(decoder.Next(&again) == proto::FrameDecoder::Result::kFrame);
  ROVERLOOP_CHECK(again.SerializeAsString() == bytes);
  ROVERLOOP_CHECK(!decoder.mid_frame());
  ROVERLOOP_CHECK(decoder.Next(&again) == proto::FrameDecoder::Result::kNeedMore);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size < 2) return 0;
  const size_t limit = (data[0] & 1) != 0 ? proto::kMaxFrameBytes : proto::kMaxHandshakeFrameBytes;
  const size_t num_sizes = std::min<size_t>(data[1], size - 2);
  const uint8_t* sizes = data + 2;
  std::string_view stream(reinterpret_cast<const char*>(sizes + num_sizes),
                          size - 2 - num_sizes);

  proto::FrameDecoder decoder(limit);
  bool failed = false;
  for (size_t piece = 0; !stream.empty() && !failed; ++piece) {
    const size_t length =
        std::min<size_t>(stream.size(), num_sizes == 0 ? stream.size() : sizes[piece % num_sizes] + 1u);
    decoder.Append(stream.substr(0, length));
    stream.remove_prefix(length);
    for (;;) {
      proto::Envelope envelope;
      const proto::FrameDecoder::Result result = decoder.Next(&envelope);
      if (result == proto::FrameDecoder::Result::kNeedMore) break;
      if (result == proto::FrameDecoder::Result::kError) {
        ROVERLOOP_CHECK(!decoder.error().empty());
        // A bad stream stays bad.
        ROVERLOOP_CHECK(decoder.Next(&envelope) == proto::FrameDecoder::Result::kError);
        failed = true;
        break;
      }
      CheckRoundTrip(envelope);
    }
  }
  return 0;
}
