#pragma once
/// FNV-1a, 64 bits: the one hash of names, trace records and world states. Stable
/// across platforms and runs (it is a function of the bytes alone).

#include <cstdint>
#include <string_view>

namespace roverloop::core {

/// Hashes bytes as they come, order-sensitive.
class Fnv1a {
 public:
  void Add(std::string_view bytes) {
    for (unsigned char c : bytes) hash_ = (hash_ ^ c) * kPrime;
  }
  /// The 8 bytes of `value`, least significant first.
  void AddWord(uint64_t value) {
    for (int i = 0; i < 8; ++i) {
      hash_ = (hash_ ^ (value & 0xff)) * kPrime;
      value >>= 8;
    }
  }
  uint64_t value() const { return hash_; }

  /// The hash of `bytes` alone.
  static uint64_t Of(std::string_view bytes) {
    Fnv1a h;
    h.Add(bytes);
    return h.value();
  }

 private:
  static constexpr uint64_t kPrime = 0x100000001b3ULL;
  uint64_t hash_ = 0xcbf29ce484222325ULL;
};

}  // namespace roverloop::core
