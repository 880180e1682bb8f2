#pragma once
/// Checks of command-line values, run on the text before CLI11 converts it, and the
/// check of a path that must name a file.
///
/// CLI11 2.1 reads integers with strtoull/strtoll in base 0, so "-1" wraps to 2^64 - 1
/// for an unsigned flag and "010" is octal; it lets nan through its ranges, and its
/// PositiveNumber/NonNegativeNumber print the largest double in 309 digits. These
/// checks take decimal text only and state their limits. CLI11 puts the flag's name in
/// front of the message, e.g.
///   --step: '0': must be a whole number in [1, 1000000] (time units)

#include <cstdint>
#include <optional>
#include <string>

#include <CLI/CLI.hpp>

#include "core/status.h"

namespace roverloop::cli {

/// Largest `--time-limit`, seconds (about 11.6 days): a safety cap on wall time, so any
/// finite value would do, but one this size keeps the deadline arithmetic exact.
inline constexpr double kMaxTimeLimitSeconds = 1e6;

/// `--time-limit` holds for a whole command, reading the input included. What is left of
/// `limit_s` after `spent_s` went on reading and compiling: the solver's limit, or
/// nothing when reading took it all (then the command answers NoScheduleWithin at once).
/// A `limit_s` of 0 means no limit and stays 0.
std::optional<double> RemainingTimeLimit(double limit_s, double spent_s);

/// "no schedule within the time limit of S s (reading the input took R s of it): raise
/// the time limit", with the user's limit S, not what was left of it for the solver.
std::string NoScheduleWithin(double limit_s, double spent_s);

/// A decimal whole number in [lo, hi]: digits, with a leading '-' only for a negative
/// value. `unit`, when given, follows the rule in parentheses.
CLI::Validator WholeNumberIn(int64_t lo, int64_t hi, const std::string& unit = "");

/// A decimal whole number in [0, 2^64 - 1], for seeds: "-1" is refused, not wrapped.
CLI::Validator UnsignedWholeNumber();

/// A finite number in (lo, hi] when `lo_open`, else in [lo, hi]; nan and inf are
/// refused. `unit` as for WholeNumberIn.
CLI::Validator FiniteNumberIn(double lo, bool lo_open, double hi, const std::string& unit = "");

/// For every option of `app` and its subcommands: an unsigned integer flag (CLI11 type
/// UINT) gets UnsignedWholeNumber; CLI11's PositiveNumber and NonNegativeNumber are
/// replaced by FiniteNumberIn over (0, 1e15] and [0, 1e15]. Call once, after every
/// subcommand is registered, so that no flag escapes these rules.
void CheckNumbersBeforeConversion(CLI::App& app);

/// Ok when `path` can be opened as a file; otherwise "'PATH' is a directory, expected
/// a file" (or "'' : no file given" for an empty path). A missing file is left to the
/// reader, which says so.
core::Status CheckNotADirectory(const std::string& path);

}  // namespace roverloop::cli
