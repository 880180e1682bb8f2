#include "core/benchmark_readers.h"

#include <cctype>
#include <cerrno>
#include <charconv>
#include <filesystem>
#include <fstream>
#include <string_view>
#include <system_error>
#include <utility>

#include "core/check.h"

namespace roverloop::core {
namespace {

// Bounds on what a benchmark file may say, so that sums of times cannot overflow
// and a lying header cannot make us allocate without limit.
constexpr int64_t kMaxNumber = 1'000'000'000'000;
constexpr int64_t kMaxCount = 1'000'000;

// One non-blank line of a file, split on whitespace.
struct Line {
  int number = 0;  // 1-based
  std::vector<std::string> tokens;
};

// Hands out the non-blank lines of a text stream, with their line numbers, and
// formats errors as "<name>:<line>: <message>". CRLF line endings are accepted.
class LineReader {
 public:
  LineReader(std::istream& in, std::string name, bool skip_hash_comments)
      : in_(in), name_(std::move(name)), skip_hash_comments_(skip_hash_comments) {}

  // The next line that is neither blank nor (if enabled) a '#' comment; false at the
  // end of the stream.
  bool Next(Line* line) {
    std::string text;
    while (std::getline(in_, text)) {
      ++last_line_;
      if (skip_hash_comments_ && !text.empty() && text[0] == '#') continue;
      line->number = last_line_;
      line->tokens.clear();
      size_t i = 0;
      while (i < text.size()) {
        while (i < text.size() && std::isspace(static_cast<unsigned char>(text[i]))) ++i;
        size_t j = i;
        while (j < text.size() && !std::isspace(static_cast<unsigned char>(text[j]))) ++j;
        if (j > i) line->tokens.emplace_back(text, i, j - i);
        i = j;
      }
      if (!line->tokens.empty()) return true;
    }
    return false;
  }

  // The line number a truncated file is reported at: just past its last line.
  int end_line() const { return last_line_ + 1; }

  Status Error(int line, const std::string& message) const {
    return Status::Error(name_ + ":" + std::to_string(line) + ": " + message);
  }
  // "expected <what>, found end of file".
  Status EndOfFile(const std::string& what) const {
    return Error(end_line(), "expected " + what + ", found end of file");
  }
  // Fails unless the file has nothing more than blank (or comment) lines.
  Status ExpectEnd(const std::string& after) {
    Line line;
    if (!Next(&line)) return Status();
    return Error(line.number,
                 "expected end of file after " + after + ", found '" + line.tokens[0] + "'");
  }

 private:
  std::istream& in_;
  std::string name_;
  bool skip_hash_comments_;
  int last_line_ = 0;
};

// Parses `token` as an integer of magnitude at most kMaxNumber.
Status ParseInt(const LineReader& reader, int line, std::string_view token, int64_t* value) {
  const char* first = token.data();
  const char* last = token.data() + token.size();
  if (first != last && *first == '+') ++first;
  const auto [end, error] = std::from_chars(first, last, *value);
  if (first == last || end != last ||
      (error != std::errc() && error != std::errc::result_out_of_range)) {
    return reader.Error(line, "expected an integer, found '" + std::string(token) + "'");
  }
  if (error == std::errc::result_out_of_range || *value > kMaxNumber || *value < -kMaxNumber) {
    return reader.Error(line, "integer " + std::string(token) + " out of range [-" +
                                  std::to_string(kMaxNumber) + ", " + std::to_string(kMaxNumber) +
                                  "]");
  }
  return Status();
}

// Parses every token of `line` as an integer.
Status ParseInts(const LineReader& reader, const Line& line, std::vector<int64_t>* values) {
  values->assign(line.tokens.size(), 0);
  for (size_t i = 0; i < line.tokens.size(); ++i) {
    Status status = ParseInt(reader, line.number, line.tokens[i], &(*values)[i]);
    if (!status.ok()) return status;
  }
  return Status();
}

// Fails unless `line` holds exactly `count` tokens; `what` says what they are.
Status ExpectCount(const LineReader& reader, const Line& line, size_t count,
                   const std::string& what) {
  if (line.tokens.size() == count) return Status();
  return reader.Error(line.number, "expected " + std::to_string(count) + " numbers (" + what +
                                       "), found " + std::to_string(line.tokens.size()));
}

// Fails unless `lo <= value <= hi`, naming the field: "n_jobs = 0: must be in [1, 1000000]".
Status ExpectInRange(const LineReader& reader, int line, const std::string& field, int64_t value,
                     int64_t lo, int64_t hi) {
  if (value >= lo && value <= hi) return Status();
  return reader.Error(line, field + " = " + std::to_string(value) + ": must be in [" +
                                std::to_string(lo) + ", " + std::to_string(hi) + "]");
}

std::string Stem(const std::string& path) { return std::filesystem::path(path).stem().string(); }

// Opens `path` and runs `read` on it with `path` as the name in errors; the result is
// named after the file's stem.
template <typename Instance, typename Reader>
StatusOr<Instance> ReadFile(const std::string& path, Reader read) {
  std::error_code error;
  if (std::filesystem::is_directory(path, error)) {
    return Status::Error("'" + path + "' is a directory, expected a file");
  }
  std::ifstream in(path);
  if (!in) {
    const int open_errno = errno != 0 ? errno : ENOENT;
    return Status::Error("cannot open '" + path +
                         "': " + std::generic_category().message(open_errno));
  }
  StatusOr<Instance> instance = read(in, path);
  if (instance.ok()) instance->name = Stem(path);
  return instance;
}

// Appends an operation to `job`, checking the machine and the duration; `machine` is
// as in the file, `first_machine` the number of machine 0 there (0 or 1).
Status AddOperation(const LineReader& reader, int line, int job, int64_t machine,
                    int64_t first_machine, int num_machines, int64_t duration,
                    std::vector<bool>* visited, std::vector<JobShopOperation>* operations) {
  const int operation = static_cast<int>(operations->size());
  if (machine < first_machine || machine >= first_machine + num_machines) {
    const std::string range = first_machine == 0 ? "[0, " + std::to_string(num_machines) + ")"
                                                 : "[1, " + std::to_string(num_machines) + "]";
    return reader.Error(line, "job " + std::to_string(job) + " operation " +
                                  std::to_string(operation) + ": machine " +
                                  std::to_string(machine) + " out of range " + range);
  }
  const int m = static_cast<int>(machine - first_machine);
  if ((*visited)[m]) {
    return reader.Error(line, "job " + std::to_string(job) + " visits machine " +
                                  std::to_string(machine) + " twice");
  }
  (*visited)[m] = true;
  if (duration < 0) {
    return reader.Error(line, "job " + std::to_string(job) + " operation " +
                                  std::to_string(operation) + " has negative duration " +
                                  std::to_string(duration));
  }
  operations->push_back({m, duration, -1});
  return Status();
}

// "[9]" -> 9.
Status ParseLag(const LineReader& reader, int line, const std::string& token, int64_t* lag) {
  if (token.size() < 3 || token.front() != '[' || token.back() != ']') {
    return reader.Error(line, "expected a lag in brackets like '[5]', found '" + token + "'");
  }
  return ParseInt(reader, line, std::string_view(token).substr(1, token.size() - 2), lag);
}

std::string FormatList(const std::vector<int64_t>& values) {
  std::string text = "[";
  for (size_t i = 0; i < values.size(); ++i) {
    if (i > 0) text += ", ";
    text += std::to_string(values[i]);
  }
  return text + "]";
}

}  // namespace

StatusOr<JobShopInstance> ReadJobShop(std::istream& in, const std::string& name) {
  LineReader reader(in, name, /*skip_hash_comments=*/true);
  JobShopInstance instance;
  instance.name = name;
  Line line;
  std::vector<int64_t> numbers;
  if (!reader.Next(&line)) return reader.EndOfFile("'n_jobs n_machines'");
  if (Status status = ExpectCount(reader, line, 2, "n_jobs n_machines"); !status.ok())
    return status;
  if (Status status = ParseInts(reader, line, &numbers); !status.ok()) return status;
  if (Status status = ExpectInRange(reader, line.number, "n_jobs", numbers[0], 1, kMaxCount);
      !status.ok())
    return status;
  if (Status status = ExpectInRange(reader, line.number, "n_machines", numbers[1], 1, kMaxCount);
      !status.ok())
    return status;
  const int num_jobs = static_cast<int>(numbers[0]);
  instance.num_machines = static_cast<int>(numbers[1]);
  const size_t pairs = static_cast<size_t>(instance.num_machines);

  for (int j = 0; j < num_jobs; ++j) {
    if (!reader.Next(&line)) {
      return reader.EndOfFile("the line of job " + std::to_string(j) + " (" +
                              std::to_string(num_jobs) + " jobs)");
    }
    if (Status status =
            ExpectCount(reader, line, 2 * pairs, std::to_string(pairs) + " machine/duration pairs");
        !status.ok())
      return status;
    if (Status status = ParseInts(reader, line, &numbers); !status.ok()) return status;
    std::vector<bool> visited(pairs, false);
    std::vector<JobShopOperation> operations;
    for (size_t k = 0; k < pairs; ++k) {
      if (Status status =
              AddOperation(reader, line.number, j, numbers[2 * k], 0, instance.num_machines,
                           numbers[2 * k + 1], &visited, &operations);
          !status.ok())
        return status;
    }
    instance.jobs.push_back(std::move(operations));
  }
  if (Status status = reader.ExpectEnd(std::to_string(num_jobs) + " jobs"); !status.ok())
    return status;
  return instance;
}

StatusOr<JobShopInstance> ReadJobShop(const std::string& path) {
  return ReadFile<JobShopInstance>(
      path, [](std::istream& in, const std::string& name) { return ReadJobShop(in, name); });
}

StatusOr<JobShopInstance> ReadSetupJobShop(std::istream& in, const std::string& name) {
  LineReader reader(in, name, /*skip_hash_comments=*/false);
  JobShopInstance instance;
  instance.name = name;
  Line line;
  std::vector<int64_t> numbers;
  if (!reader.Next(&line)) return reader.EndOfFile("'n_machines n_jobs n_families'");
  if (Status status = ExpectCount(reader, line, 3, "n_machines n_jobs n_families"); !status.ok())
    return status;
  if (Status status = ParseInts(reader, line, &numbers); !status.ok()) return status;
  if (Status status = ExpectInRange(reader, line.number, "n_machines", numbers[0], 1, kMaxCount);
      !status.ok())
    return status;
  if (Status status = ExpectInRange(reader, line.number, "n_jobs", numbers[1], 1, kMaxCount);
      !status.ok())
    return status;
  if (Status status = ExpectInRange(reader, line.number, "n_families", numbers[2], 1, kMaxCount);
      !status.ok())
    return status;
  instance.num_machines = static_cast<int>(numbers[0]);
  const int num_jobs = static_cast<int>(numbers[1]);
  const int num_families = static_cast<int>(numbers[2]);
  const size_t families = static_cast<size_t>(num_families);

  // Jobs: n_ops, then (duration machine family) triples, all 1-based.
  for (int j = 0; j < num_jobs; ++j) {
    if (!reader.Next(&line)) {
      return reader.EndOfFile("the line of job " + std::to_string(j) + " (" +
                              std::to_string(num_jobs) + " jobs)");
    }
    int64_t num_ops = 0;
    if (Status status = ParseInt(reader, line.number, line.tokens[0], &num_ops); !status.ok())
      return status;
    if (Status status = ExpectInRange(reader, line.number, "job " + std::to_string(j) + " n_ops",
                                      num_ops, 1, instance.num_machines);
        !status.ok())
      return status;
    const size_t ops = static_cast<size_t>(num_ops);
    if (Status status = ExpectCount(reader, line, 1 + 3 * ops,
                                    "n_ops = " + std::to_string(ops) + ", then " +
                                        std::to_string(ops) + " duration/machine/family triples");
        !status.ok())
      return status;
    if (Status status = ParseInts(reader, line, &numbers); !status.ok()) return status;
    std::vector<bool> visited(static_cast<size_t>(instance.num_machines), false);
    std::vector<JobShopOperation> operations;
    for (size_t k = 0; k < ops; ++k) {
      const int64_t duration = numbers[1 + 3 * k];
      const int64_t machine = numbers[2 + 3 * k];
      const int64_t family = numbers[3 + 3 * k];
      if (Status status = AddOperation(reader, line.number, j, machine, 1, instance.num_machines,
                                       duration, &visited, &operations);
          !status.ok())
        return status;
      if (family < 1 || family > num_families) {
        return reader.Error(line.number, "job " + std::to_string(j) + " operation " +
                                             std::to_string(k) + ": family " +
                                             std::to_string(family) + " out of range [1, " +
                                             std::to_string(num_families) + "]");
      }
      operations.back().setup_family = static_cast<int>(family - 1);
    }
    instance.jobs.push_back(std::move(operations));
  }

  // Initial setups, then the setup matrix.
  if (!reader.Next(&line)) return reader.EndOfFile("the initial setup of each family");
  const int initial_line = line.number;
  if (Status status = ExpectCount(reader, line, families, "the initial setup of each family");
      !status.ok())
    return status;
  if (Status status = ParseInts(reader, line, &numbers); !status.ok()) return status;
  for (size_t f = 0; f < families; ++f) {
    if (numbers[f] < 0) {
      return reader.Error(line.number, "initial setup of family " + std::to_string(f + 1) +
                                           " is negative: " + std::to_string(numbers[f]));
    }
  }
  instance.initial_setup = numbers;
  std::vector<int> row_lines;
  for (size_t f = 0; f < families; ++f) {
    const std::string what = "row " + std::to_string(f + 1) + " of the setup matrix";
    if (!reader.Next(&line)) return reader.EndOfFile(what);
    row_lines.push_back(line.number);
    if (Status status = ExpectCount(reader, line, families, what); !status.ok()) return status;
    if (Status status = ParseInts(reader, line, &numbers); !status.ok()) return status;
    for (size_t g = 0; g < families; ++g) {
      if (numbers[g] < 0) {
        return reader.Error(line.number, "setup time from family " + std::to_string(f + 1) +
                                             " to family " + std::to_string(g + 1) +
                                             " is negative: " + std::to_string(numbers[g]));
      }
    }
    instance.setup_matrix.push_back(numbers);
  }

  // The solver's setup reasoning relies on the triangle inequality (DESIGN.md).
  const auto& s = instance.setup_matrix;
  const auto& s0 = instance.initial_setup;
  auto name_of = [](size_t f) { return std::to_string(f + 1); };
  for (size_t f = 0; f < families; ++f) {
    for (size_t g = 0; g < families; ++g) {
      for (size_t h = 0; h < families; ++h) {
        if (s[f][g] > s[f][h] + s[h][g]) {
          return reader.Error(
              row_lines[f], "setup times violate the triangle inequality: s[" + name_of(f) + "][" +
                                name_of(g) + "] = " + std::to_string(s[f][g]) + " > s[" +
                                name_of(f) + "][" + name_of(h) + "] + s[" + name_of(h) + "][" +
                                name_of(g) + "] = " + std::to_string(s[f][h]) + " + " +
                                std::to_string(s[h][g]));
        }
      }
    }
  }
  for (size_t f = 0; f < families; ++f) {
    for (size_t g = 0; g < families; ++g) {
      if (s0[g] > s0[f] + s[f][g]) {
        return reader.Error(initial_line, "initial setups violate the triangle inequality: s0[" +
                                              name_of(g) + "] = " + std::to_string(s0[g]) +
                                              " > s0[" + name_of(f) + "] + s[" + name_of(f) + "][" +
                                              name_of(g) + "] = " + std::to_string(s0[f]) + " + " +
                                              std::to_string(s[f][g]));
      }
    }
  }

  // Successor lists: only the chain of each job is supported.
  int64_t first_op = 1;  // global 1-based number of the job's first operation
  for (int j = 0; j < num_jobs; ++j) {
    if (!reader.Next(&line)) {
      return reader.EndOfFile("the successor lists of job " + std::to_string(j));
    }
    if (Status status = ParseInts(reader, line, &numbers); !status.ok()) return status;
    const int64_t ops = static_cast<int64_t>(instance.jobs[static_cast<size_t>(j)].size());
    size_t at = 0;
    for (int64_t k = 0; k < ops; ++k) {
      const int64_t op = first_op + k;
      const std::string who = "operation " + std::to_string(op) + " (job " + std::to_string(j) +
                              ", operation " + std::to_string(k) + ")";
      if (at >= numbers.size()) {
        return reader.Error(line.number,
                            "expected the successor list of " + who + ", found end of line");
      }
      const int64_t count = numbers[at++];
      if (count < 0 || count > static_cast<int64_t>(numbers.size() - at)) {
        return reader.Error(line.number, "expected " + std::to_string(count) + " successors of " +
                                             who + ", found " +
                                             std::to_string(numbers.size() - at) + " numbers");
      }
      const std::vector<int64_t> listed(
          numbers.begin() + static_cast<std::ptrdiff_t>(at),
          numbers.begin() + static_cast<std::ptrdiff_t>(at) + static_cast<std::ptrdiff_t>(count));
      at += static_cast<size_t>(count);
      const std::vector<int64_t> chain =
          k + 1 < ops ? std::vector<int64_t>{op + 1} : std::vector<int64_t>{};
      if (listed != chain) {
        return reader.Error(line.number, who + " has successors " + FormatList(listed) +
                                             ", expected " + FormatList(chain) +
                                             " (the chain of job " + std::to_string(j) + ")");
      }
    }
    if (at < numbers.size()) {
      return reader.Error(line.number, "expected end of line after the successor lists of job " +
                                           std::to_string(j) + ", found '" + line.tokens[at] + "'");
    }
    first_op += ops;
  }
  if (Status status = reader.ExpectEnd("the successor lists"); !status.ok()) return status;
  return instance;
}

StatusOr<JobShopInstance> ReadSetupJobShop(const std::string& path) {
  return ReadFile<JobShopInstance>(
      path, [](std::istream& in, const std::string& name) { return ReadSetupJobShop(in, name); });
}

StatusOr<RcpspMaxInstance> ReadRcpspMax(std::istream& in, const std::string& name) {
  LineReader reader(in, name, /*skip_hash_comments=*/false);
  RcpspMaxInstance instance;
  instance.name = name;
  Line line;
  std::vector<int64_t> numbers;
  const std::string header = "n_activities n_resources n_nonrenewable n_doubly_constrained";
  if (!reader.Next(&line)) return reader.EndOfFile("'" + header + "'");
  if (Status status = ExpectCount(reader, line, 4, header); !status.ok()) return status;
  if (Status status = ParseInts(reader, line, &numbers); !status.ok()) return status;
  if (Status status = ExpectInRange(reader, line.number, "n_activities", numbers[0], 0, kMaxCount);
      !status.ok())
    return status;
  if (Status status = ExpectInRange(reader, line.number, "n_resources", numbers[1], 0, kMaxCount);
      !status.ok())
    return status;
  if (numbers[2] != 0 || numbers[3] != 0) {
    return reader.Error(line.number,
                        "only renewable resources are supported: expected 0 0 "
                        "non-renewable and doubly constrained resources, found " +
                            std::to_string(numbers[2]) + " " + std::to_string(numbers[3]));
  }
  const int64_t last = numbers[0] + 1;  // the sink
  instance.num_resources = static_cast<int>(numbers[1]);
  const size_t resources = static_cast<size_t>(instance.num_resources);

  // Checks the "activity mode" fields that open both sections.
  auto check_activity = [&](const Line& l, int64_t expected, int64_t activity,
                            int64_t mode) -> Status {
    if (activity != expected) {
      return reader.Error(l.number, "expected activity " + std::to_string(expected) +
                                        ", found activity " + std::to_string(activity));
    }
    if (mode != 1) {
      return reader.Error(l.number, "activity " + std::to_string(activity) + " has mode " +
                                        std::to_string(mode) +
                                        ": only single-mode instances (mode 1) are supported");
    }
    return Status();
  };

  // Precedences: activity mode n_succ succ... [lag]...
  for (int64_t i = 0; i <= last; ++i) {
    if (!reader.Next(&line)) {
      return reader.EndOfFile("the successors of activity " + std::to_string(i));
    }
    if (line.tokens.size() < 3) {
      return reader.Error(line.number,
                          "expected at least 3 numbers (activity mode n_successors), found " +
                              std::to_string(line.tokens.size()));
    }
    int64_t head[3];
    for (size_t t = 0; t < 3; ++t) {
      if (Status status = ParseInt(reader, line.number, line.tokens[t], &head[t]); !status.ok())
        return status;
    }
    if (Status status = check_activity(line, i, head[0], head[1]); !status.ok()) return status;
    const std::string activity = "activity " + std::to_string(i);
    size_t t = 3;
    std::vector<int64_t> successors;
    while (t < line.tokens.size() && line.tokens[t].front() != '[') {
      int64_t successor = 0;
      if (Status status = ParseInt(reader, line.number, line.tokens[t], &successor); !status.ok())
        return status;
      if (successor < 0 || successor > last) {
        return reader.Error(line.number, activity + ": successor " + std::to_string(successor) +
                                             " out of range [0, " + std::to_string(last) + "]");
      }
      successors.push_back(successor);
      ++t;
    }
    std::vector<int64_t> lags;
    for (; t < line.tokens.size(); ++t) {
      int64_t lag = 0;
      if (Status status = ParseLag(reader, line.number, line.tokens[t], &lag); !status.ok())
        return status;
      lags.push_back(lag);
    }
    if (static_cast<int64_t>(successors.size()) != head[2]) {
      return reader.Error(line.number, activity + " declares " + std::to_string(head[2]) +
                                           " successors but lists " +
                                           std::to_string(successors.size()));
    }
    if (lags.size() != successors.size()) {
      return reader.Error(line.number, activity + " lists " + std::to_string(successors.size()) +
                                           " successors but " + std::to_string(lags.size()) +
                                           " lags");
    }
    for (size_t s = 0; s < successors.size(); ++s) {
      instance.arcs.push_back({static_cast<int>(i), static_cast<int>(successors[s]), lags[s]});
    }
  }

  // Durations and demands: activity mode duration r_1..r_K.
  for (int64_t i = 0; i <= last; ++i) {
    if (!reader.Next(&line)) {
      return reader.EndOfFile("the duration and demands of activity " + std::to_string(i));
    }
    if (Status status =
            ExpectCount(reader, line, 3 + resources,
                        "activity, mode, duration and " + std::to_string(resources) + " demands");
        !status.ok())
      return status;
    if (Status status = ParseInts(reader, line, &numbers); !status.ok()) return status;
    if (Status status = check_activity(line, i, numbers[0], numbers[1]); !status.ok())
      return status;
    const std::string activity = "activity " + std::to_string(i);
    if (numbers[2] < 0) {
      return reader.Error(line.number,
                          activity + " has negative duration " + std::to_string(numbers[2]));
    }
    for (size_t r = 0; r < resources; ++r) {
      if (numbers[3 + r] < 0) {
        return reader.Error(line.number, activity + " has negative demand " +
                                             std::to_string(numbers[3 + r]) + " of resource " +
                                             std::to_string(r));
      }
    }
    instance.durations.push_back(numbers[2]);
    instance.demands.emplace_back(numbers.begin() + 3, numbers.end());
  }

  // Capacities.
  if (!reader.Next(&line)) return reader.EndOfFile("the capacity of each resource");
  if (Status status = ExpectCount(reader, line, resources, "the capacity of each resource");
      !status.ok())
    return status;
  if (Status status = ParseInts(reader, line, &numbers); !status.ok()) return status;
  for (size_t r = 0; r < resources; ++r) {
    if (numbers[r] < 0) {
      return reader.Error(line.number, "capacity of resource " + std::to_string(r) +
                                           " is negative: " + std::to_string(numbers[r]));
    }
  }
  instance.capacities = numbers;
  if (Status status = reader.ExpectEnd("the capacities"); !status.ok()) return status;
  return instance;
}

StatusOr<RcpspMaxInstance> ReadRcpspMax(const std::string& path) {
  return ReadFile<RcpspMaxInstance>(
      path, [](std::istream& in, const std::string& name) { return ReadRcpspMax(in, name); });
}

ActivityId JobShopActivity(const JobShopInstance& instance, int job, int operation) {
  ROVERLOOP_CHECK(job >= 0 && job < static_cast<int>(instance.jobs.size()));
  ROVERLOOP_CHECK(operation >= 0 &&
                  operation < static_cast<int>(instance.jobs[static_cast<size_t>(job)].size()));
  ActivityId id = 0;
  for (int j = 0; j < job; ++j) {
    id += static_cast<ActivityId>(instance.jobs[static_cast<size_t>(j)].size());
  }
  return id + operation;
}

Model MakeJobShopModel(const JobShopInstance& instance) {
  Model model;
  model.name = instance.name;
  const bool has_setups = !instance.setup_matrix.empty();
  model.unary_resources.resize(static_cast<size_t>(instance.num_machines));
  for (size_t m = 0; m < model.unary_resources.size(); ++m) {
    UnaryResource& machine = model.unary_resources[m];
    machine.name = "m" + std::to_string(m);
    if (has_setups) {
      machine.setup_matrix = instance.setup_matrix;
      machine.initial_setup = instance.initial_setup;
    }
  }
  const int num_families = static_cast<int>(instance.setup_matrix.size());
  for (size_t j = 0; j < instance.jobs.size(); ++j) {
    const std::vector<JobShopOperation>& job = instance.jobs[j];
    for (size_t k = 0; k < job.size(); ++k) {
      const JobShopOperation& op = job[k];
      ROVERLOOP_CHECK(op.machine >= 0 && op.machine < instance.num_machines);
      const ActivityId a =
          model.AddActivity("j" + std::to_string(j) + ".o" + std::to_string(k), op.duration);
      if (k > 0) model.AddPrecedence(EndOf(a - 1), StartOf(a));
      UnaryResource& machine = model.unary_resources[static_cast<size_t>(op.machine)];
      machine.activities.push_back(a);
      if (has_setups) {
        ROVERLOOP_CHECK(op.setup_family >= 0 && op.setup_family < num_families);
        machine.setup_class.push_back(op.setup_family);
      }
    }
  }
  return model;
}

Model MakeRcpspMaxModel(const RcpspMaxInstance& instance) {
  Model model;
  model.name = instance.name;
  const size_t n = instance.durations.size();
  ROVERLOOP_CHECK(instance.demands.size() == n);
  for (size_t i = 0; i < n; ++i) model.AddActivity("a" + std::to_string(i), instance.durations[i]);
  for (const RcpspMaxArc& arc : instance.arcs) {
    ROVERLOOP_CHECK(arc.from >= 0 && static_cast<size_t>(arc.from) < n);
    ROVERLOOP_CHECK(arc.to >= 0 && static_cast<size_t>(arc.to) < n);
    model.AddPrecedence(StartOf(arc.from), StartOf(arc.to), arc.lag);
  }
  const size_t resources = static_cast<size_t>(instance.num_resources);
  ROVERLOOP_CHECK(instance.capacities.size() == resources);
  for (size_t r = 0; r < resources; ++r) {
    CumulativeResource resource;
    resource.name = "r" + std::to_string(r);
    resource.capacity = instance.capacities[r];
    for (size_t i = 0; i < n; ++i) {
      ROVERLOOP_CHECK(instance.demands[i].size() == resources);
      const int64_t demand = instance.demands[i][r];
      if (demand <= 0) continue;
      const ActivityId a = static_cast<ActivityId>(i);
      resource.uses.push_back({StartOf(a), EndOf(a), demand, ""});
    }
    model.cumulative_resources.push_back(std::move(resource));
  }
  return model;
}

}  // namespace roverloop::core
