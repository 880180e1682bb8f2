#pragma once
/// The pieces the scenario and event-script validators share (proto/scenario_validator.h,
/// proto/event_validator.h): a list of errors in the order the rules are checked, the
/// name tables that resolve references, and the checks of one value against one rule.
/// Internal to roverloop_proto; callers use the two validators.

#include <charconv>
#include <cstdint>
#include <map>
#include <unordered_map>
#include <string>
#include <string_view>
#include <type_traits>
#include <vector>

#include "core/status.h"
#include "proto/scenario.pb.h"

namespace roverloop::proto::validation {

/// `value` as text: integers in full, doubles in their shortest round-trip form.
template <typename T>
std::string Num(T value) {
  if constexpr (std::is_floating_point_v<T>) {
    char buffer[64];
    const auto result = std::to_chars(buffer, buffer + sizeof(buffer), value);
    return std::string(buffer, result.ptr);
  } else {
    return std::to_string(value);
  }
}

/// `text` in single quotes.
std::string Quote(std::string_view text);

/// True when `text` is well-formed UTF-8 (protobuf strings must be: a name that is not
/// cannot cross a link or go into JSON).
bool IsValidUtf8(std::string_view text);

/// Collects messages in the order the rules are checked, at most about 50 (a last line
/// counts the rest).
class ErrorList {
 public:
  void Add(std::string message);
  bool empty() const { return messages_.empty() && dropped_ == 0; }
  /// Ok when empty, else an error with one message per line.
  core::Status ToStatus() const;

 private:
  std::vector<std::string> messages_;
  size_t dropped_ = 0;
};

/// The names of one kind of entity, their first index, and how to list them.
class NameTable {
 public:
  NameTable(std::string_view singular, std::string_view plural)
      : singular_(singular), plural_(plural) {}

  /// Checks that `name` (at `index` of `list`) is non-empty, valid UTF-8 and new, and
  /// records it.
  void Add(std::string_view list, int index, const std::string& name, ErrorList& errors);

  /// The index of `name`, or -1.
  int Find(const std::string& name) const;

  /// Checks a reference: `path` names the referring field, `value` the name it holds.
  /// Returns the index, or -1 after adding an error.
  int Resolve(const std::string& path, const std::string& value, ErrorList& errors) const;

  /// "(sites are: a, b, c)".
  std::string Listing() const;

 private:
  std::string singular_;
  std::string plural_;
  std::unordered_map<std::string, int> index_;  // never iterated: ordered_ lists them
  std::vector<std::string> ordered_;
};

/// Every name table of a scenario.
struct Names {
  NameTable sites{"site", "sites"};
  NameTable terrain{"terrain zone", "terrain zones"};
  NameTable facilities{"facility", "facilities"};
  NameTable jobs{"job", "jobs"};
  NameTable rovers{"rover", "rovers"};
};

/// The name tables of `scenario`, with an error for each empty, invalid or repeated name.
Names CollectNames(const Scenario& scenario, ErrorList& errors);

/// Each returns whether the value passed, adding an error at `path` otherwise. NaN never
/// passes.
bool CheckPositive(const std::string& path, double value, ErrorList& errors);
bool CheckNonNegative(const std::string& path, double value, ErrorList& errors);
/// `value` in [lo, hi]; `what` (the unit, or why) is added to the message when non-empty.
bool CheckInRange(const std::string& path, int64_t value, int64_t lo, int64_t hi,
                  std::string_view what, ErrorList& errors);
/// A time in [0, kMaxScenarioTime].
bool CheckTime(const std::string& path, int64_t value, ErrorList& errors);
/// A coordinate, finite and within +-kMaxCoordinate.
bool CheckCoordinate(const std::string& path, double value, ErrorList& errors);

}  // namespace roverloop::proto::validation
