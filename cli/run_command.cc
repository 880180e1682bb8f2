#include "cli/run_command.h"

#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <optional>

#include <google/protobuf/util/json_util.h>

#include "cli/gantt_svg.h"
#include "cli/path_svg.h"
#include "cli/robot_report.h"
#include "coordinator/simulation.h"
#include "coordinator/trace.h"
#include "proto/scenario_loader.h"

namespace roverloop::cli {
namespace {

namespace fs = std::filesystem;

struct RunFlags {
  std::string path;
  std::optional<uint64_t> seed;
  std::string strategy = "local";
  bool iflat = false;
  std::string events;
  std::string out;
  int64_t step = 1;
};

std::string StrategyText(const coordinator::RunOptions& options) {
  return std::string(options.strategy == proto::RepairRecord::GLOBAL ? "global" : "local") +
         (options.iflat_after_repair ? "+iflat" : "");
}

nlohmann::ordered_json EventJson(const proto::Event& event) {
  std::string json;
  google::protobuf::util::JsonPrintOptions options;
  options.preserve_proto_field_names = true;
  (void)google::protobuf::util::MessageToJsonString(event, &json, options);
  return nlohmann::ordered_json::parse(json, nullptr, false);
}

// One rover's part of a run, rebuilt from its agent's report: its own problem (its
// jobs, itself alone) compiled as the agent compiled it, and the planned (initial plan)
// and executed (actual, or still scheduled) schedules, indexed like that model.
struct RoverRun {
  core::RobotProblem problem;
  core::RobotModel robot;
  core::Schedule planned;
  core::Schedule executed;
};

std::optional<RoverRun> MakeRoverRun(const core::RobotProblem& problem, int rover, const proto::AgentReport& report) {
  std::vector<int> jobs;
  for (const std::string& name : report.jobs()) {
    for (size_t j = 0; j < problem.jobs.size(); ++j) {
      if (problem.jobs[j].name == name) jobs.push_back(static_cast<int>(j));
    }
  }
  if (jobs.empty()) return std::nullopt;
  core::StatusOr<core::RobotProblem> own = core::MakeRoverProblem(problem, rover, jobs);
  if (!own.ok()) return std::nullopt;
  core::StatusOr<core::RobotModel> robot = core::CompileRobotProblem(*own);
  if (!robot.ok() || robot->activities.size() != static_cast<size_t>(report.activities_size())) return std::nullopt;
  RoverRun run{std::move(own).value(), std::move(robot).value(), {}, {}};
  for (const proto::ActivityReport& a : report.activities()) {
    run.planned.start.push_back(a.planned_start());
    run.executed.start.push_back(a.actual_start() >= 0 ? a.actual_start() : a.scheduled_start());
  }
  run.planned.makespan = core::CalcMakespan(run.robot.model, run.planned.start);
  run.executed.makespan = core::CalcMakespan(run.robot.model, run.executed.start);
  return run;
}

void WriteFile(const fs::path& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary);
  out << text;
}

nlohmann::ordered_json MakeReport(const coordinator::Simulation& sim, const coordinator::RunResult& result,
                                  const std::vector<std::optional<RoverRun>>& runs, double wall_s) {
  nlohmann::ordered_json report;
  report["scenario"] = sim.scenario().name();
  report["seed"] = sim.options().seed;
  report["strategy"] = StrategyText(sim.options());
  report["total_jobs"] = result.total_jobs;
  report["completed_jobs"] = result.completed_jobs;
  report["completed"] = result.completed;
  report["failed"] = result.failed;
  report["failure"] = result.failure;
  report["makespan_planned"] = result.planned_makespan;
  report["makespan_actual"] = result.actual_makespan;
  nlohmann::ordered_json repairs = nlohmann::ordered_json::array();
  double latency_sum = 0.0, latency_worst = 0.0;
  int latency_count = 0;
  nlohmann::ordered_json activities = nlohmann::ordered_json::array();
  nlohmann::ordered_json battery = nlohmann::ordered_json::array();
  for (size_t r = 0; r < result.reports.size(); ++r) {
    const proto::AgentReport& rep = result.reports[r];
    for (int k = 0; k < rep.repairs_size(); ++k) {
      const proto::RepairRecord& repair = rep.repairs(k);
      const double ms = k < rep.repair_wall_seconds_size() ? 1000.0 * rep.repair_wall_seconds(k) : 0.0;
      latency_sum += ms;
      latency_worst = std::max(latency_worst, ms);
      ++latency_count;
      repairs.push_back({{"time", repair.time()},
                         {"rover", repair.rover()},
                         {"strategy", proto::RepairRecord::Strategy_Name(repair.strategy())},
                         {"cause", repair.cause()},
                         {"succeeded", repair.succeeded()},
                         {"makespan_before", repair.makespan_before()},
                         {"makespan_after", repair.makespan_after()},
                         {"work", repair.work()},
                         {"latency_ms", ms}});
    }
    if (runs[r]) {
      for (int a = 0; a < rep.activities_size(); ++a) {
        const proto::ActivityReport& act = rep.activities(a);
        nlohmann::ordered_json entry =
            ActivityJson(runs[r]->problem, runs[r]->robot, static_cast<core::ActivityId>(a), act.actual_start());
        entry["start"] = act.actual_start() >= 0 ? nlohmann::ordered_json(act.actual_start()) : nlohmann::ordered_json();
        entry["end"] = act.actual_end() >= 0 ? nlohmann::ordered_json(act.actual_end()) : nlohmann::ordered_json();
        entry["planned_start"] = act.planned_start();
        entry["planned_end"] = act.planned_end();
        activities.push_back(std::move(entry));
      }
    }
    battery.push_back({{"rover", rep.rover()},
                       {"lowest", result.lowest_battery[r]},
                       {"lowest_time", result.lowest_battery_time[r]}});
  }
  report["repairs"] = std::move(repairs);
  report["repair_latency_ms"] = {{"mean", latency_count > 0 ? latency_sum / latency_count : 0.0},
                                 {"worst", latency_worst}};
  report["activities"] = std::move(activities);
  report["battery"] = std::move(battery);
  nlohmann::ordered_json jobs = nlohmann::ordered_json::array();
  for (const coordinator::JobOutcome& job : result.jobs) {
    jobs.push_back({{"job", job.job}, {"rover", job.rover}, {"delivered", job.delivered}, {"why", job.why}});
  }
  report["jobs"] = std::move(jobs);
  nlohmann::ordered_json events = nlohmann::ordered_json::array();
  for (const proto::Event& e : result.events) events.push_back(EventJson(e));
  report["events"] = std::move(events);
  report["cycles"] = result.cycles;
  report["observations"] = result.observations;
  report["messages"] = result.messages;
  report["message_bytes"] = result.message_bytes;
  report["agents_lost"] = result.agents_lost;
  report["agents_rejoined"] = result.agents_rejoined;
  report["real_time_factor"] = wall_s > 0 ? static_cast<double>(result.end_time) / wall_s : 0.0;
  report["trace_hash"] = result.trace_hash;
  return report;
}

int RunMission(const RunFlags& flags) {
  core::StatusOr<proto::Scenario> scenario = proto::LoadScenarioFile(flags.path);
  if (!scenario.ok()) {
    std::cerr << "roverloop run: " << scenario.status().message() << "\n";
    return 1;
  }
  coordinator::RunOptions options;
  options.seed = flags.seed.value_or(scenario->seed());
  options.strategy = flags.strategy == "global" ? proto::RepairRecord::GLOBAL : proto::RepairRecord::LOCAL;
  options.iflat_after_repair = flags.iflat;
  options.step = flags.step;
  std::optional<proto::EventScript> script;
  if (!flags.events.empty()) {
    core::StatusOr<proto::EventScript> loaded = proto::LoadEventScriptFile(flags.events);
    if (!loaded.ok()) {
      std::cerr << "roverloop run: " << loaded.status().message() << "\n";
      return 1;
    }
    if (core::Status status = proto::ValidateEventScript(*scenario, *loaded); !status.ok()) {
      std::cerr << "roverloop run: " << flags.events << ": " << status.message() << "\n";
      return 1;
    }
    script = std::move(loaded).value();
  }
  coordinator::GatherEvents(*scenario, script ? &*script : nullptr, options);
  const bool tty = isatty(STDERR_FILENO);
  options.progress = [tty](const coordinator::RunProgress& p) {
    if (!tty) return;
    std::fprintf(stderr, "\r\033[Kt=%lld  jobs %d/%d  repairs %d", static_cast<long long>(p.time),
                 p.completed_jobs, p.total_jobs, p.repairs);
  };
  core::StatusOr<std::unique_ptr<coordinator::Simulation>> sim =
      coordinator::Simulation::Create(*scenario, options);
  if (!sim.ok()) {
    std::cerr << "roverloop run: " << flags.path << ": " << sim.status().message() << "\n";
    return 1;
  }
  const fs::path out = flags.out.empty() ? fs::path("out") / scenario->name() : fs::path(flags.out);
  std::error_code error;
  fs::create_directories(out, error);
  std::ofstream trace_file(out / "trace.pb", std::ios::binary);
  if (!trace_file) {
    std::cerr << "roverloop run: cannot write '" << (out / "trace.pb").string() << "'\n";
    return 1;
  }
  coordinator::TraceWriter writer(&trace_file);
  const auto start = std::chrono::steady_clock::now();
  const coordinator::RunResult result =
      (*sim)->Run([&writer](const proto::TraceRecord& record) { return writer.Write(record); });
  const double wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  trace_file.close();
  if (tty) std::fprintf(stderr, "\r\033[K");

  std::vector<std::optional<RoverRun>> runs;
  for (size_t r = 0; r < result.reports.size(); ++r) {
    runs.push_back(MakeRoverRun((*sim)->problem(), static_cast<int>(r), result.reports[r]));
  }
  const nlohmann::ordered_json report = MakeReport(**sim, result, runs, wall_s);
  WriteFile(out / "report.json", report.dump(2) + "\n");
  for (size_t r = 0; r < runs.size(); ++r) {
    if (!runs[r]) continue;
    const std::string& rover = result.reports[r].rover();
    const std::string name = runs.size() == 1 ? "gantt.svg" : "gantt-" + rover + ".svg";
    WriteFile(out / name, MakeGanttSvg(runs[r]->problem, runs[r]->robot, runs[r]->planned, &runs[r]->executed,
                                       scenario->name() + ": planned (faded) and executed, rover " + rover));
  }
  WriteFile(out / "path.svg", MakePathSvg((*sim)->world(), scenario->name() + ": rover paths"));

  std::cout << scenario->name() << ": " << (result.completed ? "completed" : "NOT completed") << " "
            << result.completed_jobs << "/" << result.total_jobs << " jobs (" << StrategyText(options)
            << " repair, seed " << options.seed << ")\n";
  if (result.failed) std::cout << "failure: " << result.failure << "\n";
  std::cout << "makespan planned " << result.planned_makespan << ", actual " << result.actual_makespan << "\n";
  char line[200];
  std::snprintf(line, sizeof line, "repairs %zu (latency mean %.2f ms, worst %.2f ms)\n",
                report["repairs"].size(), report["repair_latency_ms"]["mean"].get<double>(),
                report["repair_latency_ms"]["worst"].get<double>());
  std::cout << line;
  for (const auto& b : report["battery"]) {
    std::cout << "lowest battery " << b["rover"].get<std::string>() << ": " << b["lowest"].get<int64_t>()
              << " at t=" << b["lowest_time"].get<int64_t>() << "\n";
  }
  std::cout << "events " << options.events.size() << " scripted";
  if (!options.campaigns.empty()) std::cout << " + " << options.campaigns.size() << " random campaign(s)";
  std::cout << ", " << report["events"].size() << " injected\n";
  std::snprintf(line, sizeof line, "simulated %lld time units in %.3f s wall (%.0fx)\n",
                static_cast<long long>(result.end_time), wall_s,
                wall_s > 0 ? static_cast<double>(result.end_time) / wall_s : 0.0);
  std::cout << line;
  std::cout << "out: " << out.string() << " (trace.pb, report.json, gantt.svg, path.svg)\n";
  std::cout << "trace-hash: " << result.trace_hash << "\n";
  return result.completed ? 0 : 2;
}

int RunReplay(const std::string& path) {
  core::StatusOr<std::vector<proto::TraceRecord>> records = coordinator::ReadTraceFile(path);
  if (!records.ok()) {
    std::cerr << "roverloop replay: " << records.status().message() << "\n";
    return 1;
  }
  const proto::TraceHeader& header = records->front().header();
  coordinator::RunOptions options = coordinator::OptionsOfTrace(*records);
  core::StatusOr<std::unique_ptr<coordinator::Simulation>> sim =
      coordinator::Simulation::Create(header.scenario(), options);
  if (!sim.ok()) {
    std::cerr << "roverloop replay: " << path << ": the recorded scenario does not load: "
              << sim.status().message() << "\n";
    return 1;
  }
  size_t index = 0;
  std::string difference;
  const coordinator::RunResult result = (*sim)->Run([&](const proto::TraceRecord& record) {
    if (index >= records->size()) {
      difference = "the replay goes on past the recorded end (" + std::to_string(records->size()) +
                   " records): replayed " + coordinator::DescribeRecord(record);
      return false;
    }
    const proto::TraceRecord& recorded = (*records)[index];
    if (recorded.SerializeAsString() != record.SerializeAsString()) {
      difference = "record " + std::to_string(index) + " differs: recorded " +
                   coordinator::DescribeRecord(recorded) + ", replayed " + coordinator::DescribeRecord(record);
      return false;
    }
    ++index;
    return true;
  });
  if (difference.empty() && index != records->size()) {
    difference = "the replay ends after " + std::to_string(index) + " of " + std::to_string(records->size()) +
                 " recorded records; the next recorded one is " + coordinator::DescribeRecord((*records)[index]);
  }
  if (!difference.empty()) {
    std::cout << "replay FAILED: " << difference << "\n";
    std::cout << "trace-hash: " << result.trace_hash << "\n";
    return 2;
  }
  std::cout << "replay: " << index << " records identical (" << header.scenario_name() << ", seed "
            << header.seed() << ", " << StrategyText(options) << ")\n";
  std::cout << "trace-hash: " << result.trace_hash << "\n";
  return 0;
}

}  // namespace

void AddRunCommands(CLI::App& app) {
  auto flags = std::make_shared<RunFlags>();
  CLI::App* run = app.add_subcommand("run", "Run a scenario's mission: plan, act, sense, repair");
  run->add_option("SCENARIO", flags->path, "Scenario file (protobuf text format)")->required();
  run->add_option("--seed", flags->seed, "Seed of the world and the agents (default: the scenario's)");
  run->add_option("--strategy", flags->strategy, "Repair strategy: local or global")
      ->check(CLI::IsMember({"local", "global"}));
  run->add_flag("--iflat", flags->iflat, "Run IFLAT within a work budget after each repair");
  run->add_option("--events", flags->events, "An EventScript file of events to inject");
  run->add_option("--out", flags->out, "Folder for trace.pb, report.json and the SVGs (default out/<scenario>)");
  run->add_option("--step", flags->step, "Clock step, time units")->check(CLI::PositiveNumber);
  run->callback([flags] { throw CLI::RuntimeError(RunMission(*flags)); });

  auto trace = std::make_shared<std::string>();
  CLI::App* replay = app.add_subcommand("replay", "Run a recorded trace again and check every record");
  replay->add_option("TRACE", *trace, "A trace.pb written by `run`")->required();
  replay->callback([trace] { throw CLI::RuntimeError(RunReplay(*trace)); });
}

}  // namespace roverloop::cli
