#include "cli/plan_command.h"

#include <algorithm>
#include <chrono>
#include <fstream>
#include <iostream>
#include <limits>
#include <map>
#include <tuple>
#include <memory>
#include <optional>

#include "cli/flag_checks.h"
#include "cli/gantt_svg.h"
#include "cli/robot_report.h"
#include "coordinator/simulation.h"
#include "core/robot_model.h"
#include "core/solver.h"
#include "core/validator.h"
#include "proto/scenario_generator.h"
#include "proto/scenario_loader.h"

namespace roverloop::cli {
namespace {

// Seconds per activity that the report after a solve takes (measured on a generated
// 10,000-job scenario: about 1.4 s for 70,000 activities).
constexpr double kReportSecondsPerActivity = 2e-5;

struct PlanFlags {
  std::string path;
  std::optional<uint64_t> seed;
  double time_limit_s = 10.0;
  int64_t max_fail = 5000;
  int64_t chaining_above = core::SolverOptions{}.chaining_above;
  bool json = false;
  std::string gantt;
  // Plan the fleet as `run` would (coordinator/goal_dispatch.h), without running it.
  std::string dispatch;
};

// `plan --dispatch`: the jobs dealt and every rover's plan made as `run` makes them (in
// this process), then the per-rover plans, the fleet's makespan and the independent
// validator over the joint plan of all rovers.
int RunFleetPlan(const PlanFlags& flags, const proto::Scenario& scenario, const core::RobotProblem& problem) {
  coordinator::RunOptions options;
  options.seed = flags.seed.value_or(scenario.seed());
  options.dispatch = coordinator::ParseDispatch(flags.dispatch).value();  // checked by CLI11
  options.plan_only = true;
  core::StatusOr<std::unique_ptr<coordinator::Simulation>> sim = coordinator::Simulation::Create(scenario, options);
  if (!sim.ok()) {
    std::cerr << "roverloop plan: " << flags.path << ": " << sim.status().message() << "\n";
    return 1;
  }
  const coordinator::RunResult result = (*sim)->Run(nullptr);
  std::cout << scenario.name() << ": " << problem.jobs.size() << " jobs, " << problem.facilities.size()
            << " facilities, " << problem.rovers.size() << " rover(s); dispatch "
            << coordinator::DispatchName(options.dispatch) << "\n";
  if (result.failed) {
    std::cout << "no fleet plan: " << result.failure << "\n";
    return 2;
  }
  // The joint plan: every rover's planned starts in one model of all rovers.
  std::vector<int> job_rover(problem.jobs.size(), 0);
  std::map<std::tuple<std::string, int, int>, core::Time> planned;
  core::Time makespan = 0;
  for (size_t r = 0; r < result.reports.size(); ++r) {
    const proto::AgentReport& report = result.reports[r];
    std::cout << "rover " << report.rover() << ": " << report.jobs_size() << " jobs";
    for (const std::string& job : report.jobs()) {
      std::cout << " " << job;
      for (size_t j = 0; j < problem.jobs.size(); ++j) {
        if (problem.jobs[j].name == job) job_rover[j] = static_cast<int>(r);
      }
    }
    std::cout << "; makespan " << report.planned_makespan() << "\n";
    makespan = std::max<core::Time>(makespan, report.planned_makespan());
    for (const proto::ActivityReport& a : report.activities()) {
      planned[{a.activity().job(), static_cast<int>(a.activity().kind()), a.activity().index()}] = a.planned_start();
    }
  }
  core::StatusOr<core::RobotModel> joint = core::CompileRobotProblem(problem, job_rover);
  if (!joint.ok()) {
    std::cerr << "roverloop plan: " << flags.path << ": " << joint.status().message() << "\n";
    return 1;
  }
  core::Schedule schedule;
  for (const core::RobotActivity& a : joint->activities) {
    const int kind = a.kind == core::RobotActivityKind::kLoad     ? proto::ActivityRef::LOAD
                     : a.kind == core::RobotActivityKind::kUnload ? proto::ActivityRef::UNLOAD
                                                                  : proto::ActivityRef::PROCESS;
    auto it = planned.find({problem.jobs[static_cast<size_t>(a.job)].name, kind, a.operation + 1});
    schedule.start.push_back(it == planned.end() ? 0 : it->second);
  }
  schedule.makespan = core::CalcMakespan(joint->model, schedule.start);
  const core::ValidationReport report = core::ValidateSchedule(joint->model, schedule);
  std::cout << "fleet makespan " << makespan << "; " << result.auction_rounds << " auction rounds, " << result.bids
            << " bids, " << result.messages << " messages\n";
  std::cout << "first plans: " << result.first_plan_rounds << " improvement rounds (" << result.first_plan_rounds_kept
            << " kept), " << result.first_plans_in_rounds << " plans in them\n";
  std::cout << "valid    " << (report.valid ? "yes" : "NO") << " (the joint plan of all rovers)\n";
  for (const core::Violation& v : report.violations) std::cout << "  " << v.message << "\n";
  return report.valid ? 0 : 2;
}

int RunPlan(const PlanFlags& flags) {
  const auto started = std::chrono::steady_clock::now();
  if (core::Status file = CheckNotADirectory(flags.path); !file.ok()) {
    std::cerr << "roverloop plan: " << file.message() << "\n";
    return 1;
  }
  core::StatusOr<proto::Scenario> scenario = proto::LoadScenarioFile(flags.path);
  if (!scenario.ok()) {
    std::cerr << "roverloop plan: " << scenario.status().message() << "\n";
    return 1;
  }
  core::StatusOr<core::RobotProblem> problem = proto::MakeRobotProblem(*scenario);
  if (!problem.ok()) {
    std::cerr << "roverloop plan: " << flags.path << ": " << problem.status().message() << "\n";
    return 1;
  }
  if (!flags.dispatch.empty()) return RunFleetPlan(flags, *scenario, *problem);
  core::StatusOr<core::RobotModel> robot = core::CompileRobotProblem(*problem);
  if (!robot.ok()) {
    std::cerr << "roverloop plan: " << flags.path << ": " << robot.status().message() << "\n";
    return 1;
  }
  core::SolverOptions options;
  options.seed = flags.seed.value_or(scenario->seed());
  // The limit holds for the whole command: loading and compiling a large scenario
  // takes part of it, and may take all of it.
  const double spent = std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
  const std::optional<double> remaining = RemainingTimeLimit(flags.time_limit_s, spent);
  core::SolveResult result;
  if (remaining) {
    // What follows the solve (the bound, the validator, the printed schedule) takes
    // about kReportSecondsPerActivity per activity (1.4 s for 10,000 jobs): the solve
    // gets the rest, and at least half of what is left.
    const double report_s = kReportSecondsPerActivity * static_cast<double>(robot->model.activities.size());
    options.time_limit_s = *remaining > 0.0 ? std::max(*remaining / 2, *remaining - report_s) : 0.0;
    options.iflat.max_fail = flags.max_fail;
    options.chaining_above = flags.chaining_above;
    result = core::Solve(robot->model, options);
  }
  if (!result.found && (!remaining || result.hit_time_limit)) {
    result.hit_time_limit = true;
    result.message = NoScheduleWithin(flags.time_limit_s, spent);
  }
  // The bound is printed with a schedule, and in JSON.
  const auto lower_bound = [&] {
    return std::max(result.lower_bound, core::CalcRobotLowerBound(*problem, *robot));
  };
  std::optional<core::ValidationReport> report;
  if (result.found) report = core::ValidateSchedule(robot->model, result.schedule);
  const bool valid = report && report->valid;
  if (!flags.gantt.empty() && result.found) {
    std::ofstream file(flags.gantt);
    file << MakeGanttSvg(*problem, *robot, result.schedule, nullptr, scenario->name());
    if (!file) {
      std::cerr << "roverloop plan: cannot write '" << flags.gantt << "'\n";
      return 1;
    }
    std::cerr << "gantt: " << flags.gantt << "\n";
  }

  if (flags.json) {
    nlohmann::ordered_json out;
    out["scenario"] = scenario->name();
    out["seed"] = options.seed;
    out["makespan"] = result.found ? nlohmann::ordered_json(result.schedule.makespan) : nlohmann::ordered_json();
    out["valid"] = valid;
    out["violations"] = nlohmann::ordered_json::array();
    if (report) {
      for (const core::Violation& v : report->violations) out["violations"].push_back(v.message);
    }
    out["first_makespan"] = result.found ? nlohmann::ordered_json(result.first_makespan) : nlohmann::ordered_json();
    out["first_chained"] = result.first_chained;
    out["lower_bound"] = lower_bound();
    out["iterations"] = result.iterations;
    out["stopped"] = result.message;
    out["activities"] = result.found ? ActivitiesJson(*problem, *robot, result.schedule) : nlohmann::ordered_json::array();
    out["battery"] = result.found ? BatteryJson(*problem, *robot, result.schedule) : nlohmann::ordered_json::array();
    out["problem"] = ProblemJson(*problem, proto::TimeUnitOf(*scenario));
    std::cout << out.dump(2) << "\n";
  } else {
    std::cout << scenario->name() << ": " << problem->jobs.size() << " jobs, "
              << problem->facilities.size() << " facilities, " << problem->rovers.size()
              << " rover(s); time unit " << proto::TimeUnitOf(*scenario) << "\n";
    if (!result.found) {
      std::cout << "no schedule: " << result.message << "\n";
      return 2;
    }
    std::cout << FormatRobotSchedule(*problem, *robot, result.schedule);
    std::cout << "makespan " << result.schedule.makespan
              << (result.first_chained ? " (first schedule by chaining " : " (first ESTA pass ")
              << result.first_makespan << ", lower bound " << lower_bound() << "), "
              << result.iterations << " IFLAT iterations\n";
    std::cout << "valid    " << (valid ? "yes" : "NO") << "\n";
    if (report) {
      for (const core::Violation& v : report->violations) std::cout << "  " << v.message << "\n";
    }
  }
  return valid ? 0 : 2;
}

struct GenerateFlags {
  proto::GeneratorOptions options;
  std::string battery = "tight";
  std::string family = "laboratory";
  std::string out;
  bool max_operations_given = false;
};

int RunGenerate(GenerateFlags flags) {
  // Fewer laboratories than the default operations per job: shorten the jobs, unless
  // the user asked for that length.
  if (!flags.max_operations_given && flags.options.max_operations > flags.options.facilities) {
    flags.options.max_operations = std::max(1, flags.options.facilities);
    flags.options.min_operations = std::min(flags.options.min_operations, flags.options.max_operations);
  }
  flags.options.battery = flags.battery == "loose" ? proto::BatteryRegime::kLoose : proto::BatteryRegime::kTight;
  flags.options.family = flags.family == "shared" ? proto::ScenarioFamily::kShared : proto::ScenarioFamily::kLaboratory;
  if (core::Status status = proto::ValidateGeneratorOptions(flags.options); !status.ok()) {
    std::cerr << "roverloop generate: " << status.message() << "\n";
    return 1;
  }
  const std::string text = proto::ScenarioToText(proto::MakeGeneratedScenario(flags.options));
  if (flags.out.empty()) {
    std::cout << text;
    return 0;
  }
  std::ofstream file(flags.out);
  file << text;
  if (!file) {
    std::cerr << "roverloop generate: cannot write '" << flags.out << "'\n";
    return 1;
  }
  std::cerr << "wrote " << flags.out << "\n";
  return 0;
}

}  // namespace

void AddPlanCommands(CLI::App& app) {
  auto flags = std::make_shared<PlanFlags>();
  CLI::App* plan = app.add_subcommand("plan", "Schedule a scenario's jobs for its rover(s)");
  plan->add_option("SCENARIO", flags->path, "Scenario file (protobuf text format)")->required();
  plan->add_option("--seed", flags->seed, "Seed of the search (default: the scenario's seed)")
      ->check(UnsignedWholeNumber());
  plan->add_option("--time-limit", flags->time_limit_s, "Wall-clock safety cap, seconds")
      ->check(FiniteNumberIn(0.0, true, kMaxTimeLimitSeconds, "seconds"));
  plan->add_option("--max-fail", flags->max_fail, "Stop after this many IFLAT iterations without improvement")
      ->check(WholeNumberIn(1, std::numeric_limits<int64_t>::max()));
  plan->add_option("--chaining-above", flags->chaining_above,
                   "Start from a chained serial schedule instead of ESTA when a resource has more than this "
                   "many activities (0: only when ESTA's first pass runs out of its time share)")
      ->check(WholeNumberIn(0, std::numeric_limits<int64_t>::max()));
  plan->add_flag("--json", flags->json, "Print one JSON object: schedule, battery and the problem");
  plan->add_option("--gantt", flags->gantt, "Also write the schedule as an SVG Gantt chart to this file");
  plan->add_option("--dispatch", flags->dispatch,
                   "Plan the fleet as `run` does, without running it: auction, round-robin or central")
      ->check(CLI::IsMember({"auction", "round-robin", "central"}));
  plan->callback([flags] { throw CLI::RuntimeError(RunPlan(*flags)); });

  auto gen = std::make_shared<GenerateFlags>();
  CLI::App* generate = app.add_subcommand("generate", "Write a scenario of a generated family");
  generate->add_option("--jobs", gen->options.jobs, "Number of jobs");
  generate->add_option("--facilities", gen->options.facilities, "Number of laboratories");
  generate->add_option("--capacity", gen->options.capacity, "Items a rover carries at once");
  generate->add_option("--battery", gen->battery, "tight (the rover must wait to recharge) or loose")
      ->check(CLI::IsMember({"tight", "loose"}));
  generate->add_option("--rovers", gen->options.rovers, "Number of rovers");
  generate->add_option("--family", gen->family,
                       "laboratory (the paper's: one depot, two storages) or shared (rovers at homes round "
                       "the map, jobs across it through shared laboratories; needs jobs >= 2 x facilities)")
      ->check(CLI::IsMember({"laboratory", "shared"}));
  generate->add_option("--min-operations", gen->options.min_operations, "Fewest operations per job");
  generate->add_option("--max-operations", gen->options.max_operations, "Most operations per job");
  generate->add_option("--rugged-zones", gen->options.rugged_zones, "Rugged terrain zones on the map (0..50)");
  generate->add_option("--seed", gen->options.seed, "Seed of the instance")->check(UnsignedWholeNumber());
  generate->add_option("--out", gen->out, "Write to this file instead of standard output");
  generate->callback([gen, generate] {
    gen->max_operations_given = generate->count("--max-operations") > 0;
    throw CLI::RuntimeError(RunGenerate(*gen));
  });
}

}  // namespace roverloop::cli
