#include "cli/run_command.h"

#include <sys/resource.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <limits>
#include <memory>
#include <optional>
#include <thread>
#include <atomic>
#include <condition_variable>
#include <mutex>

#include <google/protobuf/util/json_util.h>

#include "cli/flag_checks.h"
#include "cli/gantt_svg.h"
#include "cli/path_svg.h"
#include "cli/robot_report.h"
#include "cli/viewer_data.h"
#include "agents/agent_client.h"
#include "agents/agent_session.h"
#include "coordinator/agent_processes.h"
#include "coordinator/in_process_agents.h"
#include "coordinator/link_server.h"
#include "coordinator/simulation.h"
#include "coordinator/trace.h"
#include "core/fleet_bound.h"
#include "proto/event_validator.h"
#include "proto/scenario_loader.h"

namespace roverloop::cli {
namespace {

namespace fs = std::filesystem;

// Default --wall-limit, seconds: generous (a 300-job mission runs in minutes), a cap
// for runs that would otherwise go on unattended.
constexpr double kDefaultWallLimitSeconds = 3600;
// Without a terminal, a progress line on stderr at most this often, seconds.
constexpr double kProgressEverySeconds = 5;
// A run past --wall-limit by this much has not reached a point where it can stop with
// its report (one long plan): it is ended, saying so.
constexpr double kWallGraceSeconds = 5;

struct RunFlags {
  // `run` or `coordinator`, for messages.
  std::string command = "run";
  std::string path;
  std::optional<uint64_t> seed;
  std::string strategy = "local";
  std::string dispatch = "auction";
  bool iflat = false;
  std::string events;
  std::string out;
  int64_t step = 1;
  // Simulated time at which the mission stops with a failure (0: the simulation's default).
  int64_t max_time = 0;
  // Wall-clock seconds after which the run stops, saying so (exit 2).
  double wall_limit_s = kDefaultWallLimitSeconds;
  // Where the agents run: inproc, threads or processes (run); with `listen` set
  // (coordinator), wherever they connect from.
  std::string agents = "inproc";
  int threads = 0;
  std::string listen;
  std::string token;
  double join_timeout_s = 30;
  double reply_timeout_s = 60;
  double rejoin_wait_s = 0;
};

// "HOST:PORT" into its parts; the error names the flag and the value.
core::StatusOr<std::pair<std::string, uint16_t>> ParseHostPort(const std::string& flag, const std::string& text) {
  const size_t colon = text.rfind(':');
  const std::string usage = flag + " = '" + text + "': expected HOST:PORT with PORT in [0, 65535], e.g. 127.0.0.1:7400";
  if (colon == std::string::npos || colon == 0) return core::Status::Error(usage);
  const std::string port = text.substr(colon + 1);
  if (port.empty() || port.size() > 5 || port.find_first_not_of("0123456789") != std::string::npos) {
    return core::Status::Error(usage);
  }
  const int value = std::stoi(port);
  if (value > 65535) return core::Status::Error(usage);
  return std::make_pair(text.substr(0, colon), static_cast<uint16_t>(value));
}

// The agents of a run, wherever they are, and what keeps them alive.
struct Fleet {
  std::unique_ptr<coordinator::AgentConnector> agents;
  coordinator::LinkServer* server = nullptr;
  std::unique_ptr<coordinator::AgentProcesses> processes;
};

core::StatusOr<Fleet> MakeFleet(const RunFlags& flags, const proto::Scenario& scenario,
                                const coordinator::RunOptions& options) {
  Fleet fleet;
  if (flags.listen.empty() && flags.agents != "processes") {
    const int cores = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
    const int threads = flags.agents == "threads" ? (flags.threads > 0 ? flags.threads : cores) : 0;
    fleet.agents = std::make_unique<coordinator::InProcessAgents>(threads);
    return fleet;
  }
  coordinator::LinkServerOptions server_options;
  if (!flags.listen.empty()) {
    core::StatusOr<std::pair<std::string, uint16_t>> where = ParseHostPort("--listen", flags.listen);
    if (!where.ok()) return where.status();
    server_options.host = where->first;
    server_options.port = where->second;
  }
  server_options.token = flags.token;
  auto millis = [](double s) { return std::chrono::milliseconds(static_cast<int64_t>(s * 1000)); };
  server_options.join_deadline = millis(flags.join_timeout_s);
  server_options.reply_deadline = millis(flags.reply_timeout_s);
  std::vector<std::string> names;
  for (const proto::Rover& rover : scenario.rovers()) names.push_back(rover.name());
  core::StatusOr<std::unique_ptr<coordinator::LinkServer>> server = coordinator::LinkServer::Create(
      names, [scenario, options](int rover) { return coordinator::MakeWelcome(scenario, options, rover); },
      server_options);
  if (!server.ok()) return server.status();
  fleet.server = server->get();
  fleet.agents = std::move(server).value();
  if (flags.listen.empty()) {
    // One `roverloop agent` process per rover, on loopback.
    std::error_code error;
    const fs::path self = fs::read_symlink("/proc/self/exe", error);
    if (error) return core::Status::Error("cannot find this program to start its agents: " + error.message());
    coordinator::AgentProcessOptions process_options;
    process_options.exe = self.string();
    process_options.host = server_options.host;
    process_options.port = fleet.server->port();
    process_options.token = flags.token;
    core::StatusOr<std::unique_ptr<coordinator::AgentProcesses>> started =
        coordinator::AgentProcesses::Start(process_options, names);
    if (!started.ok()) return started.status();
    fleet.processes = std::move(started).value();
  } else {
    std::cerr << "roverloop coordinator: listening on " << server_options.host << ":" << fleet.server->port()
              << ", waiting for " << names.size() << " rover(s):";
    for (const std::string& n : names) std::cerr << " " << n;
    std::cerr << std::endl;
  }
  return fleet;
}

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
  report["dispatch"] = coordinator::DispatchName(sim.options().dispatch);
  nlohmann::ordered_json dealt = nlohmann::ordered_json::object();
  for (size_t r = 0; r < result.dealt.size() && r < sim.world().rover_names().size(); ++r) {
    dealt[sim.world().rover_names()[r]] = result.dealt[r];
  }
  report["dealt"] = dealt;
  report["auction_rounds"] = result.auction_rounds;
  report["bids"] = result.bids;
  report["rovers_disabled"] = result.rovers_disabled;
  report["total_jobs"] = result.total_jobs;
  report["completed_jobs"] = result.completed_jobs;
  report["completed"] = result.completed;
  report["failed"] = result.failed;
  report["failure"] = result.failure;
  report["makespan_planned"] = result.planned_makespan;
  report["makespan_actual"] = result.actual_makespan;
  // The fleet lower bound (whatever the assignment), for scripts/fleet-scaling's ratios.
  report["lower_bound"] = core::CalcFleetLowerBound(sim.problem()).makespan;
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
    // A run stopped before its first observation sensed no battery (RunResult holds
    // INT64_MAX then): the level is absent, not a number.
    nlohmann::ordered_json entry = {{"rover", rep.rover()}};
    if (result.lowest_battery[r] != std::numeric_limits<int64_t>::max()) {
      entry["lowest"] = result.lowest_battery[r];
      entry["lowest_time"] = result.lowest_battery_time[r];
    }
    battery.push_back(std::move(entry));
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
  report["wall_s"] = wall_s;
  // CPU seconds of this process and of the agent processes it started and reaped.
  rusage self{}, children{};
  getrusage(RUSAGE_SELF, &self);
  getrusage(RUSAGE_CHILDREN, &children);
  auto seconds = [](const rusage& u) {
    return static_cast<double>(u.ru_utime.tv_sec + u.ru_stime.tv_sec) +
           1e-6 * static_cast<double>(u.ru_utime.tv_usec + u.ru_stime.tv_usec);
  };
  report["cpu_s"] = {{"coordinator", seconds(self)}, {"agent_processes", seconds(children)}};
  report["trace_hash"] = result.trace_hash;
  return report;
}

int RunMission(const RunFlags& flags) {
  const std::string prefix = "roverloop " + flags.command + ": ";
  core::StatusOr<proto::Scenario> scenario = proto::LoadScenarioFile(flags.path);
  if (!scenario.ok()) {
    std::cerr << prefix << scenario.status().message() << "\n";
    return 1;
  }
  coordinator::RunOptions options;
  options.seed = flags.seed.value_or(scenario->seed());
  options.strategy = flags.strategy == "global" ? proto::RepairRecord::GLOBAL : proto::RepairRecord::LOCAL;
  options.iflat_after_repair = flags.iflat;
  options.dispatch = coordinator::ParseDispatch(flags.dispatch).value();  // checked by CLI11
  options.step = flags.step;
  options.max_time = flags.max_time;
  options.rejoin_wait_ms = static_cast<int64_t>(flags.rejoin_wait_s * 1000);
  std::optional<proto::EventScript> script;
  if (!flags.events.empty()) {
    core::StatusOr<proto::EventScript> loaded = proto::LoadEventScriptFile(flags.events);
    if (!loaded.ok()) {
      std::cerr << prefix << loaded.status().message() << "\n";
      return 1;
    }
    if (core::Status status = proto::ValidateEventScript(*scenario, *loaded); !status.ok()) {
      std::cerr << prefix << flags.events << ": " << status.message() << "\n";
      return 1;
    }
    script = std::move(loaded).value();
  }
  coordinator::GatherEvents(*scenario, script ? &*script : nullptr, options);
  const bool tty = isatty(STDERR_FILENO);
  // On a terminal the progress line is redrawn each cycle; otherwise (a log, a CI job)
  // a line every kProgressEverySeconds, so a long run shows it is alive.
  const auto progress_start = std::chrono::steady_clock::now();
  // When the last line without a terminal was printed (ms since progress_start): the
  // watchdog below prints one while no cycle runs (the agents plan).
  std::atomic<int64_t> last_line_ms{0};
  double next_progress_s = kProgressEverySeconds;
  options.progress = [tty, prefix, progress_start, &next_progress_s, &last_line_ms](const coordinator::RunProgress& p) {
    if (tty) {
      std::fprintf(stderr, "\r\033[Kt=%lld  jobs %d/%d  repairs %d", static_cast<long long>(p.time),
                   p.completed_jobs, p.total_jobs, p.repairs);
      return;
    }
    const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - progress_start).count();
    if (elapsed < next_progress_s) return;
    next_progress_s = elapsed + kProgressEverySeconds;
    last_line_ms = static_cast<int64_t>(elapsed * 1000);
    std::fprintf(stderr, "%st=%lld  jobs %d/%d  repairs %d  (%.0f s)\n", prefix.c_str(),
                 static_cast<long long>(p.time), p.completed_jobs, p.total_jobs, p.repairs, elapsed);
  };
  core::StatusOr<std::unique_ptr<coordinator::Simulation>> sim =
      coordinator::Simulation::Create(*scenario, options);
  if (!sim.ok()) {
    std::cerr << prefix << flags.path << ": " << sim.status().message() << "\n";
    return 1;
  }
  core::StatusOr<Fleet> fleet = MakeFleet(flags, *scenario, options);
  if (!fleet.ok()) {
    std::cerr << prefix << fleet.status().message() << "\n";
    return 1;
  }
  const fs::path out = flags.out.empty() ? fs::path("out") / scenario->name() : fs::path(flags.out);
  std::error_code error;
  fs::create_directories(out, error);
  std::ofstream trace_file(out / "trace.pb", std::ios::binary);
  if (!trace_file) {
    std::cerr << prefix << "cannot write '" << (out / "trace.pb").string() << "'\n";
    return 1;
  }
  coordinator::TraceWriter writer(&trace_file);
  const auto start = std::chrono::steady_clock::now();
  bool wall_stopped = false;
  auto sink = [&](const proto::TraceRecord& record) {
    if (std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count() > flags.wall_limit_s) {
      wall_stopped = true;
      return false;
    }
    return writer.Write(record);
  };
  // The watchdog: while no cycle runs (the agents plan, which can take long), a line
  // every kProgressEverySeconds without a terminal; and the hard cap, for a run that
  // cannot reach the sink to stop cleanly (one long plan): past the limit and a grace,
  // it says so and exits 2.
  std::mutex watchdog_mutex;
  std::condition_variable watchdog_wake;
  bool run_over = false;
  std::thread watchdog([&] {
    std::unique_lock<std::mutex> lock(watchdog_mutex);
    while (!watchdog_wake.wait_for(lock, std::chrono::milliseconds(200), [&] { return run_over; })) {
      const auto now = std::chrono::steady_clock::now();
      const double elapsed = std::chrono::duration<double>(now - progress_start).count();
      if (std::chrono::duration<double>(now - start).count() > flags.wall_limit_s + kWallGraceSeconds) {
        std::fprintf(stderr,
                     "%sstopped at the wall-clock limit after %.3f s (--wall-limit %g) before the run could stop "
                     "cleanly (the agents were still planning or stepping); no report written\n",
                     prefix.c_str(), elapsed, flags.wall_limit_s);
        std::fflush(stderr);
        std::_Exit(2);
      }
      if (!tty && elapsed * 1000 - static_cast<double>(last_line_ms) >= kProgressEverySeconds * 1000) {
        last_line_ms = static_cast<int64_t>(elapsed * 1000);
        std::fprintf(stderr, "%sworking, no cycle finished for %.0f s (the agents plan)  (%.0f s)\n", prefix.c_str(),
                     kProgressEverySeconds, elapsed);
      }
    }
  });
  const coordinator::RunResult result = (*sim)->Run(sink, *fleet->agents);
  {
    std::lock_guard<std::mutex> lock(watchdog_mutex);
    run_over = true;
  }
  watchdog_wake.notify_one();
  watchdog.join();
  const double wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  if (fleet->processes) {
    for (const coordinator::AgentExit& exit : fleet->processes->WaitAll(std::chrono::seconds(10))) {
      if (!exit.exited || exit.exit_code != 0) std::cerr << prefix << exit.Describe() << "\n";
    }
  }
  trace_file.close();
  if (tty) std::fprintf(stderr, "\r\033[K");

  std::vector<std::optional<RoverRun>> runs;
  for (size_t r = 0; r < result.reports.size(); ++r) {
    runs.push_back(MakeRoverRun((*sim)->problem(), static_cast<int>(r), result.reports[r]));
  }
  const nlohmann::ordered_json report = MakeReport(**sim, result, runs, wall_s);
  WriteFile(out / "report.json", report.dump(2) + "\n");
  for (size_t r = 0; r < runs.size(); ++r) {
    const std::string& rover = result.reports[r].rover();
    if (!runs[r]) {
      if (result.reports[r].activities_size() > 0) {
        std::cerr << prefix << "no Gantt chart for rover " << rover
                  << ": its report names an activity its jobs' compiled model does not have\n";
      }
      continue;
    }
    const std::string name = runs.size() == 1 ? "gantt.svg" : "gantt-" + rover + ".svg";
    WriteFile(out / name, MakeGanttSvg(runs[r]->problem, runs[r]->robot, runs[r]->planned, &runs[r]->executed,
                                       scenario->name() + ": planned (faded) and executed, rover " + rover));
  }
  WriteFile(out / "path.svg", MakePathSvg((*sim)->world(), scenario->name() + ": rover paths"));
  if (const auto written = coordinator::ReadTraceFile((out / "trace.pb").string()); written.ok()) {
    WriteFile(out / "viewer.html", MakeViewerHtml(MakeViewerData(**sim, &result, *written)));
  }

  std::cout << scenario->name() << ": " << (result.completed ? "completed" : "NOT completed") << " "
            << result.completed_jobs << "/" << result.total_jobs << " jobs (" << StrategyText(options)
            << " repair, seed " << options.seed << ")\n";
  if (result.failed) std::cout << "failure: " << result.failure << "\n";
  for (const coordinator::JobOutcome& job : result.jobs) {
    if (!job.delivered) {
      std::cout << "job " << job.job << " (rover " << (job.rover.empty() ? "none" : job.rover)
                << "): " << (job.why.empty() ? "not given to a rover when the run ended" : job.why) << "\n";
    }
  }
  if (result.agents_lost > 0) {
    std::cout << "agents lost " << result.agents_lost << ", rejoined " << result.agents_rejoined << "\n";
  }
  if (result.rovers_disabled > 0) std::cout << "rovers disabled " << result.rovers_disabled << "\n";
  if (result.dealt.size() > 1) {
    std::cout << "dispatch " << coordinator::DispatchName(options.dispatch);
    if (result.auction_rounds > 0) std::cout << ": " << result.auction_rounds << " auction rounds, " << result.bids << " bids";
    std::cout << "; messages " << result.messages << "\n";
  }
  std::cout << "makespan planned " << result.planned_makespan << ", actual " << result.actual_makespan << "\n";
  char line[200];
  std::snprintf(line, sizeof line, "repairs %zu (latency mean %.2f ms, worst %.2f ms)\n",
                report["repairs"].size(), report["repair_latency_ms"]["mean"].get<double>(),
                report["repair_latency_ms"]["worst"].get<double>());
  std::cout << line;
  for (const auto& b : report["battery"]) {
    std::cout << "lowest battery " << b["rover"].get<std::string>() << ": ";
    if (b.contains("lowest")) {
      std::cout << b["lowest"].get<int64_t>() << " at t=" << b["lowest_time"].get<int64_t>() << "\n";
    } else {
      std::cout << "n/a (not observed before the run stopped)\n";
    }
  }
  std::cout << "events " << options.events.size() << " scripted";
  if (!options.campaigns.empty()) std::cout << " + " << options.campaigns.size() << " random campaign(s)";
  std::cout << ", " << report["events"].size() << " injected\n";
  std::snprintf(line, sizeof line, "simulated %lld time units in %.3f s wall (%.0fx)\n",
                static_cast<long long>(result.end_time), wall_s,
                wall_s > 0 ? static_cast<double>(result.end_time) / wall_s : 0.0);
  std::cout << line;
  std::cout << "out: " << out.string() << " (trace.pb, report.json, "
            << (runs.size() == 1 ? "gantt.svg" : "gantt-<rover>.svg") << ", path.svg, viewer.html)\n";
  std::cout << "trace-hash: " << result.trace_hash << "\n";
  if (wall_stopped) {
    char stopped[200];
    std::snprintf(stopped, sizeof stopped, "stopped at the wall-clock limit after %.3f s (--wall-limit %g) at t=%lld",
                  wall_s, flags.wall_limit_s, static_cast<long long>(result.end_time));
    std::cerr << prefix << stopped << ", " << result.completed_jobs << "/" << result.total_jobs
              << " jobs delivered; the trace and report hold the run so far\n";
    return 2;
  }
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

// The options `run` and `coordinator` share.
void AddMissionOptions(CLI::App* command, RunFlags& flags) {
  command->add_option("SCENARIO", flags.path, "Scenario file (protobuf text format)")->required();
  command->add_option("--seed", flags.seed, "Seed of the world and the agents (default: the scenario's)");
  command->add_option("--strategy", flags.strategy, "Repair strategy: local or global")
      ->check(CLI::IsMember({"local", "global"}));
  command->add_option("--dispatch", flags.dispatch,
                      "How jobs are dealt to the rovers: auction, round-robin or central (default auction)")
      ->check(CLI::IsMember({"auction", "round-robin", "central"}));
  command->add_flag("--iflat", flags.iflat, "Run IFLAT within a work budget after each repair");
  command->add_option("--events", flags.events, "An EventScript file of events to inject");
  command->add_option("--out", flags.out, "Folder for trace.pb, report.json and the SVGs (default out/<scenario>)");
  command->add_option("--step", flags.step, "Clock step, time units (at most 1000000)")
      ->check(WholeNumberIn(1, coordinator::kMaxStep, "time units"));
  command->add_option("--max-time", flags.max_time,
                      "Stop the mission, as failed, at this simulated time, time units "
                      "(default: ten times the planned makespan plus 1000)")
      ->check(WholeNumberIn(1, proto::kMaxScenarioTime, "time units"));
  command->add_option("--wall-limit", flags.wall_limit_s,
                      "Stop the run after this many wall-clock seconds, saying so (exit 2)")
      ->check(FiniteNumberIn(0.0, true, kMaxTimeLimitSeconds, "seconds"))
      ->capture_default_str();
  command->add_option("--token", flags.token, "A shared token the agents must present (TCP layouts)");
  command->add_option("--join-timeout", flags.join_timeout_s, "Seconds to wait for each rover's agent to join (TCP)")
      ->check(CLI::PositiveNumber);
  command->add_option("--reply-timeout", flags.reply_timeout_s, "Seconds an agent may take to answer (TCP)")
      ->check(CLI::PositiveNumber);
  command->add_option("--rejoin-wait", flags.rejoin_wait_s,
                      "Seconds to wait for a lost agent to rejoin when only its jobs are left (TCP)")
      ->check(CLI::NonNegativeNumber);
}

int RunAgent(const std::string& connect, const std::string& rover, const std::string& token) {
  core::StatusOr<std::pair<std::string, uint16_t>> where = ParseHostPort("--connect", connect);
  if (!where.ok()) {
    std::cerr << "roverloop agent: " << where.status().message() << "\n";
    return 1;
  }
  agents::AgentClientOptions options;
  options.host = where->first;
  options.port = where->second;
  options.rover = rover;
  options.token = token;
  auto make_session = [](const proto::Welcome& welcome) -> core::StatusOr<agents::EnvelopeHandler> {
    core::StatusOr<std::unique_ptr<agents::AgentSession>> session = agents::AgentSession::Create(welcome);
    if (!session.ok()) return session.status();
    std::shared_ptr<agents::AgentSession> shared = std::move(session).value();
    return agents::EnvelopeHandler([shared](const proto::Envelope& request) { return shared->Handle(request); });
  };
  if (const core::Status status = agents::RunAgentClient(options, make_session); !status.ok()) {
    std::cerr << "roverloop agent" << (rover.empty() ? "" : " " + rover) << ": " << status.message() << "\n";
    return 1;
  }
  return 0;
}

}  // namespace

void AddRunCommands(CLI::App& app) {
  auto flags = std::make_shared<RunFlags>();
  CLI::App* run = app.add_subcommand("run", "Run a scenario's mission: plan, act, sense, repair");
  AddMissionOptions(run, *flags);
  run->add_option("--agents", flags->agents,
                  "Where the agents run: inproc (this thread), threads (a pool), processes (one per rover, over TCP)")
      ->check(CLI::IsMember({"inproc", "threads", "processes"}));
  run->add_option("--threads", flags->threads, "Threads of the pool with --agents threads (default: one per core)")
      ->check(WholeNumberIn(1, 1024));
  run->callback([flags] { throw CLI::RuntimeError(RunMission(*flags)); });

  auto coordinator_flags = std::make_shared<RunFlags>();
  coordinator_flags->command = "coordinator";
  CLI::App* serve = app.add_subcommand("coordinator", "Host a mission for agents that join over TCP, then run it");
  AddMissionOptions(serve, *coordinator_flags);
  coordinator_flags->listen = "127.0.0.1:7400";
  serve->add_option("--listen", coordinator_flags->listen, "HOST:PORT to listen on (port 0: any free port)")
      ->capture_default_str();
  serve->callback([coordinator_flags] { throw CLI::RuntimeError(RunMission(*coordinator_flags)); });

  auto connect = std::make_shared<std::string>("127.0.0.1:7400");
  auto rover = std::make_shared<std::string>();
  auto token = std::make_shared<std::string>();
  CLI::App* agent = app.add_subcommand("agent", "Join a coordinator over TCP as one rover's agent");
  agent->add_option("--connect", *connect, "The coordinator's HOST:PORT")->capture_default_str();
  agent->add_option("--rover", *rover, "The rover to drive (default: the first not yet joined)");
  agent->add_option("--token", *token, "The coordinator's shared token");
  agent->callback([connect, rover, token] { throw CLI::RuntimeError(RunAgent(*connect, *rover, *token)); });

  auto trace = std::make_shared<std::string>();
  CLI::App* replay = app.add_subcommand("replay", "Run a recorded trace again and check every record");
  replay->add_option("TRACE", *trace, "A trace.pb written by `run`")->required();
  replay->callback([trace] { throw CLI::RuntimeError(RunReplay(*trace)); });
}

}  // namespace roverloop::cli
