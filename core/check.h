#pragma once
/// ROVERLOOP_CHECK: an always-on assertion for broken invariants (bugs), never
/// for input validation (that returns a Status). Modelled on Drake's DRAKE_DEMAND.

#include <cstdio>
#include <cstdlib>

namespace roverloop::core::internal {
[[noreturn]] inline void CheckFailed(const char* condition, const char* file, int line) {
  std::fprintf(stderr, "roverloop: internal check failed: %s at %s:%d\n", condition, file, line);
  std::abort();
}
}  // namespace roverloop::core::internal

#define ROVERLOOP_CHECK(condition)                                                   \
  do {                                                                               \
    if (!(condition)) {                                                              \
      ::roverloop::core::internal::CheckFailed(#condition, __FILE__, __LINE__);      \
    }                                                                                \
  } while (false)
