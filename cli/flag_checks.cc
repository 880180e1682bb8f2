#include "cli/flag_checks.h"

#include <charconv>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <iomanip>
#include <limits>
#include <sstream>

namespace roverloop::cli {
namespace {

// The largest bound a replaced CLI11 range allows: far above any count or number of
// seconds this program takes, and short to print.
constexpr double kMaxFlagNumber = 1e15;

std::string Unit(const std::string& unit) { return unit.empty() ? "" : " (" + unit + ")"; }

// A number as the rule states it: integers without a fraction, others in %g.
std::string Text(double value) {
  std::ostringstream out;
  out << value;
  return out.str();
}

}  // namespace

CLI::Validator WholeNumberIn(int64_t lo, int64_t hi, const std::string& unit) {
  std::string rule = "must be a whole number";
  if (lo == std::numeric_limits<int64_t>::min() && hi == std::numeric_limits<int64_t>::max()) {
    rule += " (decimal digits)";
  } else if (hi == std::numeric_limits<int64_t>::max()) {
    rule += " >= " + std::to_string(lo);
  } else {
    rule += " in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]";
  }
  rule += Unit(unit);
  const std::string description = lo == std::numeric_limits<int64_t>::min()
                                      ? std::string()
                                      : "[" + std::to_string(lo) + ", " +
                                            (hi == std::numeric_limits<int64_t>::max() ? "..." : std::to_string(hi)) +
                                            "]";
  return CLI::Validator(
      [lo, hi, rule](std::string& input) {
        int64_t value = 0;
        const char* end = input.data() + input.size();
        const auto [at, code] = std::from_chars(input.data(), end, value);
        if (input.empty() || code != std::errc() || at != end || value < lo || value > hi) {
          return "'" + input + "': " + rule;
        }
        return std::string();
      },
      description, "WHOLE");
}

CLI::Validator UnsignedWholeNumber() {
  const std::string rule =
      "must be a whole number in [0, " + std::to_string(std::numeric_limits<uint64_t>::max()) + "]";
  return CLI::Validator(
      [rule](std::string& input) {
        uint64_t value = 0;
        const char* end = input.data() + input.size();
        const auto [at, code] = std::from_chars(input.data(), end, value);
        if (input.empty() || code != std::errc() || at != end) return "'" + input + "': " + rule;
        return std::string();
      },
      "", "UNSIGNED");
}

CLI::Validator FiniteNumberIn(double lo, bool lo_open, double hi, const std::string& unit) {
  const std::string range = (lo_open ? "(" : "[") + Text(lo) + ", " + Text(hi) + "]";
  const std::string rule = "must be a finite number in " + range + Unit(unit);
  return CLI::Validator(
      [lo, lo_open, hi, rule](std::string& input) {
        char* end = nullptr;
        const double value = input.empty() ? std::nan("") : std::strtod(input.c_str(), &end);
        const bool parsed = !input.empty() && end == input.c_str() + input.size();
        const bool above = lo_open ? value > lo : value >= lo;
        if (!parsed || !std::isfinite(value) || !above || value > hi) return "'" + input + "': " + rule;
        return std::string();
      },
      range, "FINITE");
}

void CheckNumbersBeforeConversion(CLI::App& app) {
  for (CLI::Option* option : app.get_options()) {
    // CLI11's own ranges (known by their descriptions; they have no name) become ours,
    // in place, keeping their order.
    for (int index = 0;; ++index) {
      CLI::Validator* check = nullptr;
      try {
        check = option->get_validator(index);
      } catch (const CLI::OptionNotFound&) {
        break;
      }
      const std::string description = check->get_description();
      if (description == "POSITIVE" || description == "NONNEGATIVE") {
        *check = FiniteNumberIn(0.0, description == "POSITIVE", kMaxFlagNumber);
      }
    }
    const std::string type = option->get_type_name();
    if (type.rfind("UINT", 0) == 0) {
      try {
        option->get_validator("UNSIGNED");
      } catch (const CLI::OptionNotFound&) {
        option->check(UnsignedWholeNumber());
      }
    } else if (type.rfind("INT", 0) == 0) {
      try {
        option->get_validator("WHOLE");
      } catch (const CLI::OptionNotFound&) {
        option->check(WholeNumberIn(std::numeric_limits<int64_t>::min(), std::numeric_limits<int64_t>::max()));
      }
    }
  }
  for (CLI::App* command : app.get_subcommands(std::function<bool(CLI::App*)>())) CheckNumbersBeforeConversion(*command);
}

std::optional<double> RemainingTimeLimit(double limit_s, double spent_s) {
  if (limit_s <= 0.0) return 0.0;
  if (spent_s >= limit_s) return std::nullopt;
  return limit_s - spent_s;
}

std::string NoScheduleWithin(double limit_s, double spent_s) {
  std::ostringstream text;
  text << "no schedule within the time limit of " << limit_s << " s (reading the input took "
       << std::setprecision(3) << spent_s << " s of it): raise the time limit";
  return text.str();
}

core::Status CheckNotADirectory(const std::string& path) {
  if (path.empty()) return core::Status::Error("'': no file given: give the path of a file");
  std::error_code error;
  if (std::filesystem::is_directory(path, error)) {
    return core::Status::Error("'" + path + "' is a directory, expected a file");
  }
  return core::Status();
}

}  // namespace roverloop::cli
