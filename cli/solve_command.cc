#include "cli/solve_command.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <optional>
#include <sstream>

#include <unistd.h>

#include "cli/benchmark_problem.h"
#include "core/solver.h"
#include "core/validator.h"

namespace roverloop::cli {
namespace {

namespace fs = std::filesystem;

struct SolveFlags {
  std::string path;
  BenchmarkFormat format = BenchmarkFormat::kJobShop;
  uint64_t seed = 1;
  double time_limit_s = 10.0;
  int64_t max_fail = 5000;
  bool json = false;
  std::string csv;
};

void AddSearchFlags(CLI::App& command, SolveFlags& flags) {
  command
      .add_option_function<std::string>(
          "--format",
          [&flags](const std::string& name) {
            for (int f = 0; f < 3; ++f) {
              if (name == kFormatNames[f]) flags.format = static_cast<BenchmarkFormat>(f);
            }
          },
          "File format: jsp, rcpsp-max or sdst")
      ->required()
      ->check(CLI::IsMember({kFormatNames[0], kFormatNames[1], kFormatNames[2]}));
  command.add_option("--seed", flags.seed, "Seed of the search (IFLAT's relaxations)");
  command.add_option("--time-limit", flags.time_limit_s,
                     "Wall-clock safety cap per instance, seconds (0: none)")
      ->check(CLI::NonNegativeNumber);
  command.add_option("--max-fail", flags.max_fail,
                     "Stop after this many IFLAT iterations without improvement")
      ->check(CLI::PositiveNumber);
}

core::SolverOptions MakeOptions(const SolveFlags& flags) {
  core::SolverOptions options;
  options.seed = flags.seed;
  options.time_limit_s = flags.time_limit_s;
  options.iflat.max_fail = flags.max_fail;
  return options;
}

std::string FormatSeconds(double s) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.3f", s);
  return buffer;
}

int RunSolve(const SolveFlags& flags) {
  core::StatusOr<BenchmarkProblem> problem = LoadBenchmarkProblem(flags.path, flags.format);
  if (!problem.ok()) {
    std::cerr << "roverloop solve: " << problem.status().message() << "\n";
    return 1;
  }
  const core::Model& model = problem->model;
  const core::SolveResult result = core::Solve(model, MakeOptions(flags));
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
    out["lower_bound"] = result.lower_bound;
    out["first_makespan"] = result.found ? nlohmann::ordered_json(result.first_makespan) : nlohmann::ordered_json();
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
                << result.lower_bound << ", first ESTA pass " << result.first_makespan << ")\n";
      std::cout << "valid       " << (valid ? "yes" : "NO") << "\n";
      if (report) {
        for (const core::Violation& v : report->violations) std::cout << "  " << v.message << "\n";
      }
    } else {
      std::cout << "makespan    none\n";
    }
    std::cout << "iterations  " << result.iterations << " IFLAT (best at " << result.iteration_of_best
              << ")";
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

  const BestKnown* Find(const fs::path& instance) const {
    const std::string relative = fs::relative(instance, folder).generic_string();
    for (const std::string& key : {relative, instance.filename().string(), instance.stem().string()}) {
      auto it = rows.find(key);
      if (it != rows.end()) return &it->second;
    }
    return nullptr;
  }
};

std::optional<BestKnownTable> ReadBestKnown(const fs::path& dir) {
  for (const fs::path& folder : {dir, dir.parent_path()}) {
    std::ifstream in(folder / "BEST_KNOWN.tsv");
    if (!in) continue;
    BestKnownTable table;
    table.folder = folder;
    std::string line;
    std::getline(in, line);  // header
    while (std::getline(in, line)) {
      std::vector<std::string> cells;
      std::stringstream row(line);
      std::string cell;
      while (std::getline(row, cell, '\t')) cells.push_back(cell);
      if (cells.size() < 6) continue;
      BestKnown known;
      auto number = [](const std::string& s) -> std::optional<int64_t> {
        if (s.empty() || s == "NA") return std::nullopt;
        return std::stoll(s);
      };
      known.lower = number(cells[3]);
      known.upper = number(cells[4]);
      known.optimal = cells[5] == "yes";
      known.infeasible = cells[5] == "infeasible";
      table.rows[cells[0]] = known;
    }
    return table;
  }
  return std::nullopt;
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
  std::optional<int64_t> makespan;
  bool valid = false;
  double seconds_to_best = 0.0;
  std::string error;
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

int RunBench(const SolveFlags& flags) {
  const fs::path dir(flags.path);
  std::error_code error;
  if (!fs::is_directory(dir, error)) {
    std::cerr << "roverloop bench: '" << flags.path
              << "' is not a folder: give a folder of instances, e.g. ../shared/benchmarks/jsp\n";
    return 1;
  }
  std::vector<fs::path> files;
  for (const auto& entry : fs::recursive_directory_iterator(dir, error)) {
    if (entry.is_regular_file() && LooksLikeInstance(entry.path().string(), flags.format)) {
      files.push_back(entry.path());
    }
  }
  std::sort(files.begin(), files.end(), [](const fs::path& a, const fs::path& b) {
    return NaturalLess(a.generic_string(), b.generic_string());
  });
  if (files.empty()) {
    std::cerr << "roverloop bench: no " << FormatName(flags.format) << " instance in '"
              << flags.path << "'\n";
    return 1;
  }
  const std::optional<BestKnownTable> table = ReadBestKnown(dir);
  if (!table) std::cerr << "roverloop bench: no BEST_KNOWN.tsv in or above '" << flags.path
                        << "': gaps are not computed\n";

  const bool tty = isatty(STDERR_FILENO);
  std::vector<BenchRow> rows;
  for (size_t i = 0; i < files.size(); ++i) {
    BenchRow row;
    row.instance = table ? fs::relative(files[i], table->folder).generic_string()
                         : fs::relative(files[i], dir).generic_string();
    if (table) row.known = table->Find(files[i]);
    std::cerr << (tty ? "\r\033[K" : "") << "[" << (i + 1) << "/" << files.size() << "] "
              << row.instance << " ..." << (tty ? "" : "\n") << std::flush;
    core::StatusOr<BenchmarkProblem> problem = LoadBenchmarkProblem(files[i].string(), flags.format);
    if (!problem.ok()) {
      row.error = problem.status().message();
    } else {
      const core::SolveResult result = core::Solve(problem->model, MakeOptions(flags));
      if (result.found) {
        row.makespan = result.schedule.makespan;
        row.valid = core::ValidateSchedule(problem->model, result.schedule).valid;
        row.seconds_to_best = result.seconds_to_best;
      }
    }
    rows.push_back(row);
  }
  if (tty) std::cerr << "\r\033[K";

  // The table, then the summary; the same rows go to the CSV file.
  std::printf("%-22s %12s %10s %8s %10s %6s\n", "instance", "best known", "ours", "gap %",
              "to best s", "valid");
  std::string csv_path = flags.csv.empty()
                             ? "bench-" + std::string(FormatName(flags.format)) + "-" +
                                   fs::absolute(dir).lexically_normal().filename().string() + ".csv"
                             : flags.csv;
  std::ofstream csv(csv_path);
  csv << "instance,best_known,ours,gap_percent,seconds_to_best,valid\n";
  double gap_sum = 0.0, gap_max = 0.0;
  int gaps = 0, at_best = 0, valid = 0, found = 0, known_feasible = 0, found_known_feasible = 0,
      infeasible_reported_valid = 0, errors = 0;
  for (const BenchRow& row : rows) {
    const std::optional<double> gap = Gap(row);
    const std::string ours = row.makespan ? std::to_string(*row.makespan) : "-";
    const std::string gap_text = gap ? FormatSeconds(*gap).substr(0, FormatSeconds(*gap).size() - 1) : "-";
    std::printf("%-22s %12s %10s %8s %10s %6s\n", row.instance.c_str(), KnownText(row.known).c_str(),
                ours.c_str(), gap_text.c_str(),
                row.makespan ? FormatSeconds(row.seconds_to_best).c_str() : "-",
                row.error.empty() ? (row.valid ? "yes" : (row.makespan ? "NO" : "-")) : "error");
    if (!row.error.empty()) std::printf("    %s\n", row.error.c_str());
    csv << row.instance << "," << KnownText(row.known) << "," << (row.makespan ? ours : "") << ","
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
  std::printf("csv: %s\n", csv_path.c_str());
  return valid == found && errors == 0 && infeasible_reported_valid == 0 ? 0 : 2;
}

}  // namespace

void AddSolveCommands(CLI::App& app) {
  auto flags = std::make_shared<SolveFlags>();
  CLI::App* solve = app.add_subcommand("solve", "Solve one benchmark file for minimum makespan");
  solve->add_option("FILE", flags->path, "Instance file")->required();
  AddSearchFlags(*solve, *flags);
  solve->add_flag("--json", flags->json, "Print one JSON object");
  solve->callback([flags] { throw CLI::RuntimeError(RunSolve(*flags)); });

  auto bench_flags = std::make_shared<SolveFlags>();
  CLI::App* bench = app.add_subcommand("bench", "Solve every instance of a folder and compare with the best known");
  bench->add_option("DIR", bench_flags->path, "Folder of instances (searched recursively)")->required();
  AddSearchFlags(*bench, *bench_flags);
  bench->add_option("--csv", bench_flags->csv, "Where to write the table as CSV (default bench-<format>-<dir>.csv)");
  bench->callback([bench_flags] { throw CLI::RuntimeError(RunBench(*bench_flags)); });
}

}  // namespace roverloop::cli
