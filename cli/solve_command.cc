#include "cli/solve_command.h"

#include <algorithm>
#include <charconv>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <limits>
#include <memory>
#include <optional>
#include <sstream>

#include <unistd.h>

#include "cli/benchmark_problem.h"
#include "cli/flag_checks.h"
#include "core/fleet_bound.h"
#include "core/fleet_solve.h"
#include "core/fms_reader.h"
#include "core/robot_model.h"
#include "core/solver.h"
#include "core/validator.h"
#include "proto/scenario_loader.h"

namespace roverloop::cli {
namespace {

namespace fs = std::filesystem;

// --fms-makespan: "delivery" (today's meaning: a job ends with its unload at the L/U
// station) or "last-operation" (the literature's: it ends with its last operation).
constexpr const char* kDeliveryMakespan = "delivery";
constexpr const char* kLastOperationMakespan = "last-operation";

struct SolveFlags {
  std::string path;
  BenchmarkFormat format = BenchmarkFormat::kJobShop;
  uint64_t seed = 1;
  double time_limit_s = 10.0;
  int64_t max_fail = 5000;
  int64_t chaining_above = core::SolverOptions{}.chaining_above;
  bool json = false;
  std::string csv;
  // fms only: vehicles, and what the makespan counts.
  int vehicles = 1;
  std::string fms_makespan = kDeliveryMakespan;
  // fms fleet solves: assignments the local search schedules (FleetSolveOptions).
  int64_t fleet_evaluations = core::FleetSolveOptions{}.max_evaluations;
  int iflat_candidates = core::FleetSolveOptions{}.iflat_candidates;
  // bench only: a best-known table to use instead of the folder's BEST_KNOWN.tsv.
  std::string best_known;
};

void AddSearchFlags(CLI::App& command, SolveFlags& flags) {
  command
      .add_option_function<std::string>(
          "--format",
          [&flags](const std::string& name) { flags.format = ParseFormat(name).value(); },
          "File format: jsp, rcpsp-max, sdst, scenario (a scenario file) or fms (Bilge & "
          "Ulusoy: JobsetNN.txt+LayoutK.txt)")
      ->required()
      ->check(CLI::IsMember(FormatNames()));
  command.add_option("--seed", flags.seed, "Seed of the search (IFLAT's relaxations)")
      ->check(UnsignedWholeNumber());
  command.add_option("--time-limit", flags.time_limit_s, "Wall-clock safety cap per instance, seconds")
      ->check(FiniteNumberIn(0.0, true, kMaxTimeLimitSeconds, "seconds"));
  command.add_option("--max-fail", flags.max_fail,
                     "Stop after this many IFLAT iterations without improvement")
      ->check(WholeNumberIn(1, std::numeric_limits<int64_t>::max()));
  command.add_option("--chaining-above", flags.chaining_above,
                     "Start from a chained serial schedule instead of ESTA when a resource has more than "
                     "this many activities (0: only when ESTA's first pass runs out of its time share)")
      ->check(WholeNumberIn(0, std::numeric_limits<int64_t>::max()));
  command.add_option("--vehicles", flags.vehicles,
                     "fms: vehicles (AGVs of capacity 1 at the L/U station); more than one plans them "
                     "jointly (core/fleet_solve.h)")
      ->check(WholeNumberIn(1, core::kMaxFmsVehicles));
  command.add_option("--fms-makespan", flags.fms_makespan,
                     "fms: delivery (a job ends with its unload back at the L/U station; the default) or "
                     "last-operation (the literature's: a job ends with its last operation, the trip back "
                     "is not counted)")
      ->check(CLI::IsMember({kDeliveryMakespan, kLastOperationMakespan}));
  command.add_option("--fleet-evaluations", flags.fleet_evaluations,
                     "fms with --vehicles > 1 or last-operation: assignments of trips to vehicles the local "
                     "search schedules with ESTA (deterministic work)")
      ->check(WholeNumberIn(0, int64_t{1} << 40));
  command.add_option("--fleet-iflat", flags.iflat_candidates,
                     "fms fleet solves: IFLAT improves the plans of this many best assignments")
      ->check(WholeNumberIn(1, 1000));
}

// Flags that only mean something for one format; an error message, or empty.
std::string CheckFormatFlags(const SolveFlags& flags) {
  if (flags.format != BenchmarkFormat::kFms && (flags.vehicles != 1 || flags.fms_makespan != kDeliveryMakespan)) {
    return "--vehicles and --fms-makespan apply to --format fms only (the format is " + std::string(FormatName(flags.format)) + ")";
  }
  return "";
}

// Bilge & Ulusoy instances with several vehicles, or under the literature's makespan,
// are planned over all vehicles at once with SolveFleet.
bool UsesFleetSolve(const SolveFlags& flags) {
  return flags.format == BenchmarkFormat::kFms &&
         (flags.vehicles > 1 || flags.fms_makespan == kLastOperationMakespan);
}

core::SolverOptions MakeOptions(const SolveFlags& flags) {
  core::SolverOptions options;
  options.seed = flags.seed;
  options.time_limit_s = flags.time_limit_s;
  options.iflat.max_fail = flags.max_fail;
  options.chaining_above = flags.chaining_above;
  return options;
}

std::string FormatSeconds(double s) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.3f", s);
  return buffer;
}

// The two paths of "JOBSET+LAYOUT"; a bare file name on one side lives in the other's
// folder ("dir/Jobset01.txt+Layout1.txt").
std::pair<fs::path, fs::path> SplitFmsPair(const std::string& path) {
  const size_t plus = path.rfind('+');
  fs::path jobset(path.substr(0, plus)), layout(path.substr(plus + 1));
  if (!layout.has_parent_path()) layout = jobset.parent_path() / layout;
  if (!jobset.has_parent_path()) jobset = layout.parent_path() / jobset;
  return {jobset, layout};
}

// A robot problem compiled like a benchmark instance: job_operations holds each job's
// chain (L0, U1, P1, L1, ..., U_end), so StartsJson lists the chain's starts per job.
core::StatusOr<BenchmarkProblem> CompileRobotInstance(const core::StatusOr<core::RobotProblem>& robot_problem,
                                                      const std::string& path, core::Time* robot_lower_bound) {
  if (!robot_problem.ok()) return core::Status::Error(path + ": " + robot_problem.status().message());
  core::StatusOr<core::RobotModel> robot = core::CompileRobotProblem(*robot_problem);
  if (!robot.ok()) return core::Status::Error(path + ": " + robot.status().message());
  *robot_lower_bound = core::CalcRobotLowerBound(*robot_problem, *robot);
  BenchmarkProblem problem;
  problem.name = robot_problem->name;
  problem.format = BenchmarkFormat::kJobShop;  // for StartsJson: starts per job
  problem.model = std::move(robot->model);
  problem.job_operations = std::move(robot->job_activities);
  return problem;
}

// Loads `path` in the flags' format. For robot formats, `robot_lower_bound` gets
// CalcRobotLowerBound (else 0). When UsesFleetSolve, `fleet` gets the robot problem and
// the returned problem holds only its name: SolveFleetInstance compiles the model.
core::StatusOr<BenchmarkProblem> LoadInstance(const std::string& path, const SolveFlags& flags,
                                              core::Time* robot_lower_bound,
                                              std::optional<core::RobotProblem>* fleet) {
  *robot_lower_bound = 0;
  fleet->reset();
  if (flags.format == BenchmarkFormat::kScenario) {
    if (core::Status file = CheckNotADirectory(path); !file.ok()) return file;
    core::StatusOr<proto::Scenario> scenario = proto::LoadScenarioFile(path);
    if (!scenario.ok()) return scenario.status();
    return CompileRobotInstance(proto::MakeRobotProblem(*scenario), path, robot_lower_bound);
  }
  if (flags.format == BenchmarkFormat::kFms) {
    const size_t plus = path.rfind('+');
    if (plus == std::string::npos || plus == 0 || plus + 1 == path.size()) {
      return core::Status::Error("'" + path +
                                 "': an fms instance is a job set and a layout joined by '+', e.g. "
                                 "dir/Jobset01.txt+Layout1.txt");
    }
    const auto [jobset, layout] = SplitFmsPair(path);
    for (const fs::path& part : {jobset, layout}) {
      if (core::Status file = CheckNotADirectory(part.string()); !file.ok()) return file;
    }
    core::StatusOr<core::RobotProblem> read = core::ReadBilgeUlusoy(jobset.string(), layout.string(), flags.vehicles);
    if (!UsesFleetSolve(flags) || !read.ok()) return CompileRobotInstance(read, path, robot_lower_bound);
    BenchmarkProblem problem;
    problem.name = read->name;
    problem.format = BenchmarkFormat::kJobShop;  // for StartsJson: starts per job
    *fleet = std::move(*read);
    return problem;
  }
  return LoadBenchmarkProblem(path, flags.format);
}

// Plans `robot_problem` over all its vehicles (SolveFleet) and reports it as a
// SolveResult: `problem` gets the joint plan's model and chains, `job_rover` the
// vehicle of each job. first_makespan is the greedy assignment's ESTA makespan and
// `iterations` the assignments ESTA scheduled.
core::SolveResult SolveFleetInstance(const core::RobotProblem& robot_problem, const SolveFlags& flags,
                                     BenchmarkProblem* problem, std::vector<int>* job_rover) {
  // Each trip is its own job, so that each may go to any vehicle (as in the literature).
  core::FmsTrips trips = core::SplitIntoTrips(robot_problem, flags.fms_makespan != kLastOperationMakespan);
  core::FleetSolveOptions options;
  options.seed = flags.seed;
  options.time_limit_s = flags.time_limit_s;
  options.iflat_max_fail = flags.max_fail;
  options.max_evaluations = flags.fleet_evaluations;
  options.iflat_candidates = flags.iflat_candidates;
  options.final_delivery = false;
  options.job_precedences = std::move(trips.precedences);
  core::SolveResult result;
  core::StatusOr<core::FleetPlan> plan = core::SolveFleet(trips.problem, options);
  if (!plan.ok()) {
    result.message = plan.status().message();
    return result;
  }
  problem->model = std::move(plan->robot.model);
  problem->job_operations = std::move(plan->robot.job_activities);
  *job_rover = plan->job_rover;
  result.found = true;
  result.schedule = std::move(plan->schedule);
  result.first_makespan = plan->greedy_makespan;
  // The bound of the whole jobs holds for their trips: the same chains, facilities and arm work.
  result.lower_bound =
      core::CalcFleetLowerBound(robot_problem, flags.fms_makespan != kLastOperationMakespan).makespan;
  result.iterations = plan->evaluations;
  result.seconds = result.seconds_to_best = plan->seconds;
  result.hit_time_limit = plan->hit_time_limit;
  result.message = plan->hit_time_limit ? "stopped at the time limit"
                                        : "fleet search: " + std::to_string(plan->evaluations) +
                                              " assignments scheduled by ESTA, IFLAT on the best " +
                                              std::to_string(options.iflat_candidates);
  return result;
}

// Loads and solves one instance: the solver, or SolveFleetInstance (UsesFleetSolve).
struct SolvedInstance {
  BenchmarkProblem problem;
  core::SolveResult result;
  core::Time robot_lower_bound = 0;
  /// The vehicle of each job, for fleet solves.
  std::vector<int> job_rover;
};

core::StatusOr<SolvedInstance> LoadAndSolve(const std::string& path, const SolveFlags& flags) {
  const auto started = std::chrono::steady_clock::now();
  SolvedInstance out;
  std::optional<core::RobotProblem> fleet;
  core::StatusOr<BenchmarkProblem> problem = LoadInstance(path, flags, &out.robot_lower_bound, &fleet);
  if (!problem.ok()) return problem.status();
  out.problem = std::move(*problem);
  // The limit holds for the whole solve: reading a large instance takes part of it, and
  // may take all of it.
  SolveFlags limited = flags;
  const double spent = std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
  const std::optional<double> remaining = RemainingTimeLimit(flags.time_limit_s, spent);
  if (remaining) {
    limited.time_limit_s = *remaining;
    out.result = fleet ? SolveFleetInstance(*fleet, limited, &out.problem, &out.job_rover)
                       : core::Solve(out.problem.model, MakeOptions(limited));
  }
  if (!out.result.found && (!remaining || out.result.hit_time_limit)) {
    out.result.hit_time_limit = true;
    out.result.message = NoScheduleWithin(flags.time_limit_s, spent);
  }
  return out;
}

int RunSolve(const SolveFlags& flags) {
  if (const std::string error = CheckFormatFlags(flags); !error.empty()) {
    std::cerr << "roverloop solve: " << error << "\n";
    return 1;
  }
  core::StatusOr<SolvedInstance> solved = LoadAndSolve(flags.path, flags);
  if (!solved.ok()) {
    std::cerr << "roverloop solve: " << solved.status().message() << "\n";
    return 1;
  }
  const BenchmarkProblem* problem = &solved->problem;
  const core::Model& model = problem->model;
  core::SolveResult& result = solved->result;
  const core::Time robot_lower_bound = solved->robot_lower_bound;
  // Both bounds hold; the robot one sees travel, facilities and energy together.
  result.lower_bound = std::max(result.lower_bound, robot_lower_bound);
  std::optional<core::ValidationReport> report;
  if (result.found) report = core::ValidateSchedule(model, result.schedule);
  const bool valid = report && report->valid;

  if (flags.json) {
    nlohmann::ordered_json out;
    out["instance"] = problem->name;
    out["format"] = FormatName(flags.format);
    out["makespan"] = result.found ? nlohmann::ordered_json(result.schedule.makespan) : nlohmann::ordered_json();
    out["valid"] = valid;
    out["starts"] = result.found ? StartsJson(*problem, result.schedule) : nlohmann::json::array();
    if (!solved->job_rover.empty()) out["trip_vehicle"] = solved->job_rover;
    out["lower_bound"] = result.lower_bound;
    out["first_makespan"] = result.found ? nlohmann::ordered_json(result.first_makespan) : nlohmann::ordered_json();
    out["first_chained"] = result.first_chained;
    out["iterations"] = result.iterations;
    out["local_search_iterations"] = result.local_search_iterations;
    out["iteration_of_best"] = result.iteration_of_best;
    out["seconds_to_best"] = result.seconds_to_best;
    out["seed"] = flags.seed;
    out["stopped"] = result.message;
    if (report) {
      for (const core::Violation& v : report->violations) out["violations"].push_back(v.message);
    }
    std::cout << out.dump(2) << "\n";
  } else {
    std::cout << problem->name << "  (" << FormatName(flags.format) << ": "
              << model.activities.size() << " activities, " << model.unary_resources.size()
              << " unary and " << model.cumulative_resources.size()
              << " cumulative resources)\n";
    if (result.found) {
      std::cout << "makespan    " << result.schedule.makespan << "  (lower bound "
                << result.lower_bound << (result.first_chained ? ", first schedule by chaining " : ", first ESTA pass ")
                << result.first_makespan << ")\n";
      std::cout << "valid       " << (valid ? "yes" : "NO") << "\n";
      if (report) {
        for (const core::Violation& v : report->violations) std::cout << "  " << v.message << "\n";
      }
    } else {
      std::cout << "makespan    none\n";
    }
    if (!solved->job_rover.empty()) {
      std::cout << "vehicles    of the trips, job by job:";
      for (int r : solved->job_rover) std::cout << " " << r + 1;
      std::cout << "\niterations  " << result.iterations << " assignments scheduled by ESTA (first ESTA pass: "
                << "the greedy assignment)";
    } else {
      std::cout << "iterations  " << result.iterations << " IFLAT (best at " << result.iteration_of_best << ")";
    }
    if (result.local_search_iterations > 0) {
      std::cout << ", " << result.local_search_iterations << " tabu search moves"
                << (result.improved_by_local_search ? " (improved)" : "");
    }
    std::cout << "; " << FormatSeconds(result.seconds_to_best) << " s to best, "
              << FormatSeconds(result.seconds) << " s in all\n";
    std::cout << "stopped     " << result.message << "\n";
  }
  return valid ? 0 : 2;
}

// Best-known values, from the BEST_KNOWN.tsv of the folder or of its parent: keyed
// by the instance path relative to the table's folder ("j10/PSP1.SCH", "instances/ft06")
// and by the bare file name.
struct BestKnown {
  std::optional<int64_t> lower;
  std::optional<int64_t> upper;
  bool optimal = false;
  bool infeasible = false;
};

struct BestKnownTable {
  fs::path folder;
  std::map<std::string, BestKnown> rows;

  const BestKnown* FindKey(const std::string& key) const {
    auto it = rows.find(key);
    return it == rows.end() ? nullptr : &it->second;
  }
  const BestKnown* Find(const fs::path& instance) const {
    const std::string relative = fs::relative(instance, folder).generic_string();
    for (const std::string& key : {relative, instance.filename().string(), instance.stem().string()}) {
      auto it = rows.find(key);
      if (it != rows.end()) return &it->second;
    }
    return nullptr;
  }
};

// The table `file` (instance paths relative to `dir`) when given, else that of `dir` or
// its parent; none when neither has one. Errors: a given file that cannot be read, a
// bound that is neither an integer nor NA (or empty).
core::StatusOr<std::optional<BestKnownTable>> ReadBestKnown(const fs::path& dir, const std::string& file) {
  if (!file.empty()) {
    if (core::Status readable = CheckNotADirectory(file); !readable.ok()) return readable;
    if (!std::ifstream(file)) return core::Status::Error("--best-known '" + file + "': cannot open the file");
  }
  const std::vector<std::pair<fs::path, fs::path>> candidates =
      file.empty() ? std::vector<std::pair<fs::path, fs::path>>{{dir, dir / "BEST_KNOWN.tsv"},
                                                                {dir.parent_path(), dir.parent_path() / "BEST_KNOWN.tsv"}}
                   : std::vector<std::pair<fs::path, fs::path>>{{dir, fs::path(file)}};
  for (const auto& [folder, path] : candidates) {
    std::ifstream in(path);
    if (!in) continue;
    BestKnownTable table;
    table.folder = folder;
    std::string line;
    std::getline(in, line);  // header
    for (int number = 2; std::getline(in, line); ++number) {
      std::vector<std::string> cells;
      std::stringstream row(line);
      std::string cell;
      while (std::getline(row, cell, '\t')) cells.push_back(cell);
      if (line.empty()) continue;
      if (cells.size() < 6) {
        return core::Status::Error(path.string() + ":" + std::to_string(number) + ": " +
                                   std::to_string(cells.size()) +
                                   " tab-separated cells: expected instance, n_jobs, n_machines, lower_bound, "
                                   "upper_bound, optimal[, source]");
      }
      BestKnown known;
      core::Status error;
      auto bound = [&](const std::string& column, const std::string& s) -> std::optional<int64_t> {
        if (s.empty() || s == "NA") return std::nullopt;
        int64_t value = 0;
        const auto [end, code] = std::from_chars(s.data(), s.data() + s.size(), value);
        if (code != std::errc() || end != s.data() + s.size()) {
          error = core::Status::Error(path.string() + ":" + std::to_string(number) + ": " + column + " = '" + s +
                                      "': must be an integer or NA");
        }
        return value;
      };
      known.lower = bound("lower_bound", cells[3]);
      known.upper = bound("upper_bound", cells[4]);
      if (!error.ok()) return error;
      known.optimal = cells[5] == "yes";
      known.infeasible = cells[5] == "infeasible";
      table.rows[cells[0]] = known;
    }
    return std::optional<BestKnownTable>(std::move(table));
  }
  return std::optional<BestKnownTable>();
}

// Orders "PSP2" before "PSP10": digit runs compare as numbers.
bool NaturalLess(const std::string& a, const std::string& b) {
  size_t i = 0, j = 0;
  while (i < a.size() && j < b.size()) {
    if (std::isdigit(static_cast<unsigned char>(a[i])) && std::isdigit(static_cast<unsigned char>(b[j]))) {
      size_t i2 = i, j2 = j;
      while (i2 < a.size() && std::isdigit(static_cast<unsigned char>(a[i2]))) ++i2;
      while (j2 < b.size() && std::isdigit(static_cast<unsigned char>(b[j2]))) ++j2;
      const std::string na = a.substr(i, i2 - i), nb = b.substr(j, j2 - j);
      if (na.size() != nb.size()) return na.size() < nb.size();
      if (na != nb) return na < nb;
      i = i2;
      j = j2;
    } else {
      if (a[i] != b[j]) return a[i] < b[j];
      ++i;
      ++j;
    }
  }
  return a.size() - i < b.size() - j;
}

struct BenchRow {
  std::string instance;
  const BestKnown* known = nullptr;
  core::Time lower_bound = 0;
  std::optional<int64_t> first_makespan;
  std::optional<int64_t> makespan;
  bool valid = false;
  double seconds_to_best = 0.0;
  std::string error;
  /// Why the solver stopped (SolveResult::message), shown when there is no schedule.
  std::string stopped;
};

std::string KnownText(const BestKnown* known) {
  if (known == nullptr) return "?";
  if (known->infeasible) return "infeasible";
  if (!known->upper) return "NA";
  if (known->lower && *known->lower != *known->upper) {
    return std::to_string(*known->lower) + ".." + std::to_string(*known->upper);
  }
  return std::to_string(*known->upper);
}

std::optional<double> Gap(const BenchRow& row) {
  if (!row.makespan || !row.valid || row.known == nullptr || !row.known->upper) return std::nullopt;
  return 100.0 * static_cast<double>(*row.makespan - *row.known->upper) /
         static_cast<double>(*row.known->upper);
}

// Closes the table's CSV file and says where it is; false, after saying so on stderr,
// when it could not be written (the table on stdout holds the same rows).
bool FinishCsv(std::ofstream& csv, const std::string& csv_path) {
  csv.close();
  if (!csv) {
    std::fflush(stdout);
    std::cerr << "roverloop bench: could not write '" << csv_path
              << "': check that its folder exists and is writable, or give another --csv\n";
    return false;
  }
  std::printf("csv: %s\n", csv_path.c_str());
  return true;
}

// The robot formats' table: per instance the lower bound, one ESTA pass and the
// result at the time limit, both as ratios to the bound; then the mean ratios and the
// counts. Returns the command's exit code (2 when a schedule is invalid or a file
// unreadable, 1 when the CSV file could not be written).
int PrintLowerBoundTable(const std::vector<BenchRow>& rows, const std::string& csv_path) {
  auto ratio = [](std::optional<int64_t> value, core::Time bound) -> std::optional<double> {
    if (!value || bound <= 0) return std::nullopt;
    return static_cast<double>(*value) / static_cast<double>(bound);
  };
  auto text = [](std::optional<double> value) {
    if (!value) return std::string("-");
    char buffer[32];
    std::snprintf(buffer, sizeof buffer, "%.3f", *value);
    return std::string(buffer);
  };
  std::printf("%-28s %8s %8s %8s %8s %8s %10s %6s\n", "instance", "LB", "ESTA", "ours", "ESTA/LB",
              "ours/LB", "to best s", "valid");
  std::ofstream csv(csv_path);
  csv << "instance,lower_bound,esta,ours,esta_over_lb,ours_over_lb,seconds_to_best,valid\n";
  double esta_sum = 0.0, ours_sum = 0.0, worst = 0.0;
  int ratios = 0, found = 0, valid = 0, errors = 0, at_bound = 0, improved = 0;
  for (const BenchRow& row : rows) {
    if (!row.error.empty()) {
      // Every line of the message indented under its row (validation lists them all).
      std::string indented = row.error;
      for (size_t at = indented.find('\n'); at != std::string::npos; at = indented.find('\n', at + 1)) {
        indented.insert(at + 1, "    ");
      }
      std::printf("%-28s %8s %8s %8s %8s %8s %10s %6s\n    %s\n", row.instance.c_str(), "-", "-", "-", "-", "-",
                  "-", "error", indented.c_str());
      csv << row.instance << ",,,,,,,error\n";
      ++errors;
      continue;
    }
    const std::optional<double> esta = ratio(row.first_makespan, row.lower_bound);
    const std::optional<double> ours = ratio(row.makespan, row.lower_bound);
    const std::string esta_text = row.first_makespan ? std::to_string(*row.first_makespan) : "-";
    const std::string ours_text = row.makespan ? std::to_string(*row.makespan) : "-";
    const std::string seconds = row.makespan ? FormatSeconds(row.seconds_to_best) : "-";
    const char* valid_text = row.valid ? "yes" : (row.makespan ? "NO" : "-");
    std::printf("%-28s %8lld %8s %8s %8s %8s %10s %6s\n", row.instance.c_str(),
                static_cast<long long>(row.lower_bound), esta_text.c_str(), ours_text.c_str(),
                text(esta).c_str(), text(ours).c_str(), seconds.c_str(), valid_text);
    if (!row.makespan) std::printf("    %s\n", row.stopped.c_str());
    csv << row.instance << "," << row.lower_bound << "," << (row.first_makespan ? esta_text : "") << ","
        << (row.makespan ? ours_text : "") << "," << (esta ? text(esta) : "") << ","
        << (ours ? text(ours) : "") << "," << (row.makespan ? seconds : "") << ","
        << (row.valid ? "yes" : "no") << "\n";
    found += row.makespan.has_value();
    valid += row.valid;
    if (row.makespan && row.first_makespan) improved += *row.makespan < *row.first_makespan;
    if (row.makespan) at_bound += *row.makespan <= row.lower_bound;
    if (esta && ours && row.valid) {
      esta_sum += *esta;
      ours_sum += *ours;
      worst = std::max(worst, *ours);
      ++ratios;
    }
  }
  std::printf("\n%zu instances: %d with a schedule, %d valid", rows.size(), found, valid);
  if (errors > 0) std::printf(", %d unreadable", errors);
  std::printf("\n");
  if (ratios > 0) {
    std::printf("mean ESTA/LB %.3f, mean ours/LB %.3f (worst %.3f) over %d valid; improved on ESTA: %d; "
                "at the lower bound: %d\n",
                esta_sum / ratios, ours_sum / ratios, worst, ratios, improved, at_bound);
  }
  if (!FinishCsv(csv, csv_path)) return 1;
  return valid == found && errors == 0 ? 0 : 2;
}

int RunBench(const SolveFlags& flags) {
  const fs::path dir(flags.path);
  std::error_code error;
  if (!fs::is_directory(dir, error)) {
    std::cerr << "roverloop bench: '" << flags.path
              << "' is not a folder: give a folder of instances, e.g. ../shared/benchmarks/jsp\n";
    return 1;
  }
  // The instances: (name in the table, what LoadInstance reads), in natural order.
  std::vector<std::pair<std::string, std::string>> items;
  if (const std::string flag_error = CheckFormatFlags(flags); !flag_error.empty()) {
    std::cerr << "roverloop bench: " << flag_error << "\n";
    return 1;
  }
  const core::StatusOr<std::optional<BestKnownTable>> table_or = ReadBestKnown(dir, flags.best_known);
  if (!table_or.ok()) {
    std::cerr << "roverloop bench: " << table_or.status().message() << "\n";
    return 1;
  }
  const std::optional<BestKnownTable>& table = *table_or;
  if (flags.format == BenchmarkFormat::kFms) {
    // Every job set with every layout of the folder, named "Jobset01+Layout1".
    std::vector<fs::path> jobsets, layouts;
    for (const auto& entry : fs::directory_iterator(dir, error)) {
      const std::string name = entry.path().filename().string();
      if (!entry.is_regular_file() || entry.path().extension() != ".txt") continue;
      if (name.rfind("Jobset", 0) == 0) jobsets.push_back(entry.path());
      if (name.rfind("Layout", 0) == 0) layouts.push_back(entry.path());
    }
    auto natural = [](const fs::path& a, const fs::path& b) {
      return NaturalLess(a.generic_string(), b.generic_string());
    };
    std::sort(jobsets.begin(), jobsets.end(), natural);
    std::sort(layouts.begin(), layouts.end(), natural);
    for (const fs::path& jobset : jobsets) {
      for (const fs::path& layout : layouts) {
        items.emplace_back(jobset.stem().string() + "+" + layout.stem().string(),
                           jobset.string() + "+" + layout.string());
      }
    }
  } else {
    std::vector<fs::path> files;
    for (const auto& entry : fs::recursive_directory_iterator(dir, error)) {
      const bool wanted = LooksLikeInstance(entry.path().string(), flags.format);
      if (entry.is_regular_file() && wanted) files.push_back(entry.path());
    }
    std::sort(files.begin(), files.end(), [](const fs::path& a, const fs::path& b) {
      return NaturalLess(a.generic_string(), b.generic_string());
    });
    for (const fs::path& file : files) {
      items.emplace_back(table ? fs::relative(file, table->folder).generic_string()
                               : fs::relative(file, dir).generic_string(),
                         file.string());
    }
  }
  if (items.empty()) {
    std::cerr << "roverloop bench: no " << FormatName(flags.format) << " instance in '" << flags.path << "'\n";
    return 1;
  }
  if (!table && !IsRobotFormat(flags.format)) {
    std::cerr << "roverloop bench: no BEST_KNOWN.tsv in or above '" << flags.path
              << "': gaps are not computed\n";
  }

  const bool tty = isatty(STDERR_FILENO);
  std::vector<BenchRow> rows;
  for (size_t i = 0; i < items.size(); ++i) {
    BenchRow row;
    row.instance = items[i].first;
    if (table) {
      row.known = flags.format == BenchmarkFormat::kFms ? table->FindKey(row.instance) : table->Find(items[i].second);
    }
    std::cerr << (tty ? "\r\033[K" : "") << "[" << (i + 1) << "/" << items.size() << "] "
              << row.instance << " ..." << (tty ? "" : "\n") << std::flush;
    core::StatusOr<SolvedInstance> solved = LoadAndSolve(items[i].second, flags);
    if (!solved.ok()) {
      row.error = solved.status().message();
    } else {
      const core::SolveResult& result = solved->result;
      row.lower_bound = std::max(result.lower_bound, solved->robot_lower_bound);
      row.stopped = result.message;
      if (result.found) {
        row.first_makespan = result.first_makespan;
        row.makespan = result.schedule.makespan;
        row.valid = core::ValidateSchedule(solved->problem.model, result.schedule).valid;
        row.seconds_to_best = result.seconds_to_best;
      }
    }
    rows.push_back(row);
  }
  if (tty) std::cerr << "\r\033[K";
  const std::string csv_path =
      flags.csv.empty() ? std::string("bench-") + FormatName(flags.format) + "-" +
                              fs::absolute(dir).lexically_normal().filename().string() + ".csv"
                        : flags.csv;
  // Robot formats compare with their lower bound, unless a table gives best-known values.
  const bool any_known = std::any_of(rows.begin(), rows.end(), [](const BenchRow& row) {
    return row.known != nullptr && row.known->upper.has_value();
  });
  if (IsRobotFormat(flags.format) && !any_known) return PrintLowerBoundTable(rows, csv_path);

  // The table, then the summary; the same rows go to the CSV file.
  // Robot formats add their lower bound after the best known.
  const bool with_bound = IsRobotFormat(flags.format);
  std::printf("%-22s %12s%s %10s %8s %10s %6s\n", "instance", "best known", with_bound ? "       LB" : "", "ours",
              "gap %", "to best s", "valid");
  std::ofstream csv(csv_path);
  csv << "instance,best_known," << (with_bound ? "lower_bound," : "") << "ours,gap_percent,seconds_to_best,valid\n";
  double gap_sum = 0.0, gap_max = 0.0;
  int gaps = 0, at_best = 0, valid = 0, found = 0, known_feasible = 0, found_known_feasible = 0,
      infeasible_reported_valid = 0, errors = 0;
  for (const BenchRow& row : rows) {
    const std::optional<double> gap = Gap(row);
    const std::string ours = row.makespan ? std::to_string(*row.makespan) : "-";
    const std::string gap_text = gap ? FormatSeconds(*gap).substr(0, FormatSeconds(*gap).size() - 1) : "-";
    char bound[32] = "";
    if (with_bound) std::snprintf(bound, sizeof bound, " %8lld", static_cast<long long>(row.lower_bound));
    std::printf("%-22s %12s%s %10s %8s %10s %6s\n", row.instance.c_str(), KnownText(row.known).c_str(), bound,
                ours.c_str(), gap_text.c_str(),
                row.makespan ? FormatSeconds(row.seconds_to_best).c_str() : "-",
                row.error.empty() ? (row.valid ? "yes" : (row.makespan ? "NO" : "-")) : "error");
    if (!row.error.empty()) std::printf("    %s\n", row.error.c_str());
    csv << row.instance << "," << KnownText(row.known) << ","
        << (with_bound ? std::to_string(row.lower_bound) + "," : "") << (row.makespan ? ours : "") << ","
        << (gap ? gap_text : "") << "," << (row.makespan ? FormatSeconds(row.seconds_to_best) : "")
        << "," << (row.valid ? "yes" : "no") << "\n";
    errors += !row.error.empty();
    found += row.makespan.has_value();
    valid += row.valid;
    const bool feasible_known = row.known && !row.known->infeasible && row.known->upper;
    known_feasible += feasible_known;
    found_known_feasible += feasible_known && row.valid;
    if (row.known && row.known->infeasible && row.valid) ++infeasible_reported_valid;
    if (gap) {
      gap_sum += *gap;
      gap_max = std::max(gap_max, *gap);
      ++gaps;
      at_best += *row.makespan <= *row.known->upper;
    }
  }
  std::printf("\n%zu instances: %d with a schedule, %d valid", rows.size(), found, valid);
  if (errors > 0) std::printf(", %d unreadable", errors);
  std::printf("\n");
  if (known_feasible > 0) {
    std::printf("known feasible: %d, valid schedule for %d (%.1f%%)\n", known_feasible,
                found_known_feasible, 100.0 * found_known_feasible / known_feasible);
  }
  if (gaps > 0) {
    std::printf("gap to best known: mean %.2f%%, max %.2f%%; at the best known: %d of %d\n",
                gap_sum / gaps, gap_max, at_best, gaps);
  }
  if (table) {
    int infeasible = 0;
    for (const BenchRow& row : rows) infeasible += row.known && row.known->infeasible;
    if (infeasible > 0) {
      std::printf("known infeasible: %d, reported valid: %d\n", infeasible, infeasible_reported_valid);
    }
  }
  if (!FinishCsv(csv, csv_path)) return 1;
  return valid == found && errors == 0 && infeasible_reported_valid == 0 ? 0 : 2;
}

}  // namespace

void AddSolveCommands(CLI::App& app) {
  auto flags = std::make_shared<SolveFlags>();
  CLI::App* solve = app.add_subcommand("solve", "Solve one benchmark file for minimum makespan");
  solve->add_option("FILE", flags->path,
                    "Instance file (fms: JOBSET+LAYOUT, e.g. dir/Jobset01.txt+Layout1.txt)")
      ->required();
  AddSearchFlags(*solve, *flags);
  solve->add_flag("--json", flags->json, "Print one JSON object");
  solve->callback([flags] { throw CLI::RuntimeError(RunSolve(*flags)); });

  auto bench_flags = std::make_shared<SolveFlags>();
  CLI::App* bench = app.add_subcommand("bench", "Solve every instance of a folder and compare with the best known");
  bench->add_option("DIR", bench_flags->path, "Folder of instances (searched recursively)")->required();
  AddSearchFlags(*bench, *bench_flags);
  bench->add_option("--csv", bench_flags->csv, "Where to write the table as CSV (default bench-<format>-<dir>.csv)");
  bench->add_option("--best-known", bench_flags->best_known,
                    "Best-known table (BEST_KNOWN.tsv columns) to use instead of the folder's, e.g. "
                    "benchmarks/bilge_ulusoy_2agv_best_known.tsv");
  bench->callback([bench_flags] { throw CLI::RuntimeError(RunBench(*bench_flags)); });
}

}  // namespace roverloop::cli
