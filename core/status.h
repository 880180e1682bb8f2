#pragma once
/// Status and StatusOr: how bad input is reported across the library boundary.
/// No exception crosses it; every error carries a message naming what is wrong
/// and what to fix (see STYLE.md, "Errors").

#include <optional>
#include <string>
#include <utility>
#include <variant>

namespace roverloop::core {

/// The outcome of an operation that can fail on bad input: ok, or an error message.
class [[nodiscard]] Status {
 public:
  /// An ok status.
  Status() = default;
  /// An error with `message`, e.g. "rovers[2].max_speed = -1: must be > 0".
  static Status Error(std::string message) { return Status(std::move(message)); }

  bool ok() const { return !message_.has_value(); }
  /// The error text; empty when ok.
  const std::string& message() const {
    static const std::string kEmpty;
    return message_ ? *message_ : kEmpty;
  }

 private:
  explicit Status(std::string message) : message_(std::move(message)) {}
  std::optional<std::string> message_;
};

/// A value of type T, or the Status that says why there is none.
template <typename T>
class [[nodiscard]] StatusOr {
 public:
  StatusOr(T value) : value_(std::move(value)) {}  // NOLINT: implicit by design
  StatusOr(Status status) : value_(std::move(status)) {}  // NOLINT: implicit by design

  bool ok() const { return std::holds_alternative<T>(value_); }
  Status status() const { return ok() ? Status() : std::get<Status>(value_); }
  const T& value() const& { return std::get<T>(value_); }
  T& value() & { return std::get<T>(value_); }
  T&& value() && { return std::get<T>(std::move(value_)); }
  const T& operator*() const& { return value(); }
  T& operator*() & { return value(); }
  const T* operator->() const { return &value(); }
  T* operator->() { return &value(); }

 private:
  std::variant<T, Status> value_;
};

}  // namespace roverloop::core
