#include "proto/link_frame.h"

namespace roverloop::proto {

namespace {

uint32_t ReadLength(const std::string& buffer) {
  return (static_cast<uint32_t>(static_cast<unsigned char>(buffer[0])) << 24) |
         (static_cast<uint32_t>(static_cast<unsigned char>(buffer[1])) << 16) |
         (static_cast<uint32_t>(static_cast<unsigned char>(buffer[2])) << 8) |
         static_cast<uint32_t>(static_cast<unsigned char>(buffer[3]));
}

}  // namespace

std::string EncodeFrame(const Envelope& envelope) {
  const size_t size = envelope.ByteSizeLong();
  std::string frame(kFrameHeaderBytes + size, '\0');
  frame[0] = static_cast<char>((size >> 24) & 0xff);
  frame[1] = static_cast<char>((size >> 16) & 0xff);
  frame[2] = static_cast<char>((size >> 8) & 0xff);
  frame[3] = static_cast<char>(size & 0xff);
  envelope.SerializeWithCachedSizesToArray(reinterpret_cast<uint8_t*>(frame.data()) +
                                           kFrameHeaderBytes);
  return frame;
}

void FrameDecoder::Append(std::string_view bytes) {
  if (!error_.empty()) return;
  // A frame over the limit is refused as soon as its length is known, before its body
  // is buffered (a peer cannot make us hold what it announces).
  if (buffer_.size() < kFrameHeaderBytes && buffer_.size() + bytes.size() >= kFrameHeaderBytes) {
    std::string header = buffer_;
    header.append(bytes.substr(0, kFrameHeaderBytes - buffer_.size()));
    const uint32_t length = ReadLength(header);
    if (length > max_frame_bytes_) {
      error_ = "frame of " + std::to_string(length) + " bytes: over the limit of " +
               std::to_string(max_frame_bytes_);
      buffer_.clear();
      buffer_.shrink_to_fit();
      return;
    }
  }
  buffer_.append(bytes);
}

FrameDecoder::Result FrameDecoder::Next(Envelope* envelope) {
  if (!error_.empty()) return Result::kError;
  if (buffer_.size() < kFrameHeaderBytes) return Result::kNeedMore;
  const uint32_t length = ReadLength(buffer_);
  if (length > max_frame_bytes_) {
    error_ = "frame of " + std::to_string(length) + " bytes: over the limit of " +
             std::to_string(max_frame_bytes_);
    buffer_.clear();
    buffer_.shrink_to_fit();
    return Result::kError;
  }
  if (buffer_.size() - kFrameHeaderBytes < length) return Result::kNeedMore;
  envelope->Clear();
  const bool parsed = envelope->ParseFromArray(buffer_.data() + kFrameHeaderBytes,
                                               static_cast<int>(length));
  if (!parsed) {
    error_ = "frame of " + std::to_string(length) + " bytes: does not parse as an Envelope";
  } else if (envelope->body_case() == Envelope::BODY_NOT_SET) {
    error_ = "frame of " + std::to_string(length) +
             " bytes: an envelope with no body (a frame holds one envelope with a body)";
  }
  if (!error_.empty()) {
    buffer_.clear();
    buffer_.shrink_to_fit();
    return Result::kError;
  }
  buffer_.erase(0, kFrameHeaderBytes + length);
  return Result::kFrame;
}

}  // namespace roverloop::proto
