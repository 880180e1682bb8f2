#pragma once
/// A benchmark instance loaded for `roverloop solve` and `roverloop bench`: the file
/// format, the compiled core model, and how to report a schedule in the file's terms.

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "core/model.h"
#include "core/status.h"

namespace roverloop::cli {

/// The benchmark file formats of shared/benchmarks.
enum class BenchmarkFormat {
  kJobShop,       // "jsp": OR-Library job shop
  kRcpspMax,      // "rcpsp-max": ProGen/max .sch
  kSetupJobShop,  // "sdst": Brucker-Thiele job shop with setup times
};

/// The command-line names, in the order above.
inline constexpr const char* kFormatNames[] = {"jsp", "rcpsp-max", "sdst"};
const char* FormatName(BenchmarkFormat format);

struct BenchmarkProblem {
  std::string name;
  BenchmarkFormat format = BenchmarkFormat::kJobShop;
  core::Model model;
  /// For job shops: the activity of each operation of each job, in visiting order.
  std::vector<std::vector<core::ActivityId>> job_operations;
};

/// Reads and compiles `path` as `format`. Errors name the file, the line and what was
/// expected (see core/benchmark_readers.h).
core::StatusOr<BenchmarkProblem> LoadBenchmarkProblem(const std::string& path,
                                                      BenchmarkFormat format);

/// The start times of `schedule` in the file's terms: for job shops a list per job of
/// its operations' starts in visiting order; for RCPSP/max one start per activity in
/// file order (0 .. n+1).
nlohmann::json StartsJson(const BenchmarkProblem& problem, const core::Schedule& schedule);

/// Whether `path`'s name looks like an instance of `format` (for scanning folders).
bool LooksLikeInstance(const std::string& path, BenchmarkFormat format);

}  // namespace roverloop::cli
