#pragma once
/// Frames of the agent link on a byte stream (DESIGN.md, "Wire"): a 4-byte big-endian
/// length, then that many bytes of one proto::Envelope (proto/link.proto). The decoder
/// is incremental (bytes arrive in any pieces) and refuses, with a stated reason, a
/// length over its limit before buffering it and bytes that do not parse.

#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>

#include "proto/link.pb.h"

namespace roverloop::proto {

/// The link's protocol version: a Hello or Welcome with another is refused.
inline constexpr uint32_t kLinkProtocolVersion = 1;
/// Largest frame once the handshake is done (a Welcome carries the whole scenario).
inline constexpr size_t kMaxFrameBytes = 64u << 20;
/// Largest frame before it (a Hello is a few bytes).
inline constexpr size_t kMaxHandshakeFrameBytes = 4u << 10;
/// Bytes of the length prefix.
inline constexpr size_t kFrameHeaderBytes = 4;

/// The name of an envelope's body field, e.g. "observation"; "an empty envelope" for
/// none (for messages about what arrived).
std::string EnvelopeBodyName(Envelope::BodyCase body);

/// The frame of `envelope`: its length prefix and its bytes.
std::string EncodeFrame(const Envelope& envelope);

/// Splits a byte stream into envelopes.
class FrameDecoder {
 public:
  enum class Result {
    kNeedMore,  // no whole frame buffered yet
    kFrame,     // one envelope decoded
    kError,     // the stream is bad; error() says why; every later call returns kError
  };

  explicit FrameDecoder(size_t max_frame_bytes = kMaxHandshakeFrameBytes)
      : max_frame_bytes_(max_frame_bytes) {}

  /// Raises or lowers the limit (e.g. to kMaxFrameBytes after the handshake).
  void set_max_frame_bytes(size_t max_frame_bytes) { max_frame_bytes_ = max_frame_bytes; }

  /// Appends bytes received.
  void Append(std::string_view bytes);

  /// Decodes the next buffered frame into `*envelope`.
  Result Next(Envelope* envelope);

  /// Why the stream is bad, e.g. "frame of 4294967295 bytes: over the limit of 4096".
  const std::string& error() const { return error_; }
  /// True when part of a frame is buffered (the peer started a frame: a read deadline
  /// applies until it completes).
  bool mid_frame() const { return !buffer_.empty(); }

 private:
  size_t max_frame_bytes_;
  std::string buffer_;
  std::string error_;
};

}  // namespace roverloop::proto
