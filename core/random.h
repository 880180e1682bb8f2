#pragma once
/// Seeded pseudo-random numbers with results that are the same on every standard
/// library: std::mt19937_64's sequence is fixed by the standard, its distributions are
/// not, so values are drawn through these helpers (STYLE.md, "Determinism").

#include <cstdint>
#include <random>
#include <string_view>

#include "core/fnv1a.h"

namespace roverloop::core {

/// A seeded generator. Pass it explicitly; never share one across components.
class Prng {
 public:
  explicit Prng(uint64_t seed) : engine_(seed) {}

  /// A seed for component `stable_id` of a run seeded with `seed` (splitmix64), so
  /// that streams do not depend on creation order or threads.
  static uint64_t DeriveSeed(uint64_t seed, uint64_t stable_id) {
    uint64_t z = seed + 0x9e3779b97f4a7c15ULL * (stable_id + 1);
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
    return z ^ (z >> 31);
  }

  /// The seed of the stream named `name` (e.g. "agent/r1") of a run seeded with
  /// `seed`: DeriveSeed over the name's FNV-1a hash. Streams are named, never numbered
  /// by index or offset, so adding a rover or a component moves no other stream.
  static uint64_t SeedFor(uint64_t seed, std::string_view name) {
    return DeriveSeed(seed, Fnv1a::Of(name));
  }

  uint64_t Next() { return engine_(); }
  /// An integer uniformly in [lo, hi] (lo <= hi), by rejection (no modulo bias).
  int64_t UniformInt(int64_t lo, int64_t hi) {
    const uint64_t range = static_cast<uint64_t>(hi) - static_cast<uint64_t>(lo);
    if (range == UINT64_MAX) return static_cast<int64_t>(Next());
    const uint64_t span = range + 1;
    const uint64_t limit = UINT64_MAX - UINT64_MAX % span;
    uint64_t x;
    do {
      x = Next();
    } while (x >= limit);
    return lo + static_cast<int64_t>(x % span);
  }
  /// A double uniformly in [0, 1), from the top 53 bits.
  double Uniform01() { return static_cast<double>(Next() >> 11) * 0x1.0p-53; }
  /// True with probability p.
  bool Bernoulli(double p) { return Uniform01() < p; }

 private:
  std::mt19937_64 engine_;
};

}  // namespace roverloop::core
