// Where the time of loading a large scenario goes, step by step: parsing the text
// (proto::ParseScenarioText), validating it (proto::ValidateScenario), building the
// robot problem (proto::MakeRobotProblem, which validates again inside) and compiling
// it into the scheduling model (core::CompileRobotProblem). A plain main() over a
// generated laboratory scenario (default options, seed 1) of each job count given:
//
//   scenario_loading_benchmark [JOBS...]     (default 1000 10000 100000)
//
// Prints one line per job count: the text size and the wall seconds of each step
// (each timed once: at 100k jobs a step takes long enough to read off one run).

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "core/robot_model.h"
#include "proto/scenario_generator.h"
#include "proto/scenario_loader.h"

namespace {

double SecondsSince(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

}  // namespace

int main(int argc, char** argv) {
  using namespace roverloop;
  std::vector<int> counts;
  for (int i = 1; i < argc; ++i) counts.push_back(std::atoi(argv[i]));
  if (counts.empty()) counts = {1000, 10000, 100000};
  std::printf("%8s %10s %8s %9s %9s %9s %9s\n", "jobs", "bytes", "parse s", "validate s", "problem s",
              "compile s", "total s");
  for (const int jobs : counts) {
    proto::GeneratorOptions options;
    options.jobs = jobs;
    if (core::Status status = proto::ValidateGeneratorOptions(options); !status.ok()) {
      std::fprintf(stderr, "scenario_loading_benchmark: %s\n", status.message().c_str());
      return 1;
    }
    const std::string text = proto::ScenarioToText(proto::MakeGeneratedScenario(options));

    auto start = std::chrono::steady_clock::now();
    core::StatusOr<proto::Scenario> scenario = proto::ParseScenarioText(text, "generated");
    const double parse = SecondsSince(start);
    if (!scenario.ok()) {
      std::fprintf(stderr, "scenario_loading_benchmark: %s\n", scenario.status().message().c_str());
      return 1;
    }
    start = std::chrono::steady_clock::now();
    const core::Status valid = proto::ValidateScenario(*scenario);
    const double validate = SecondsSince(start);
    start = std::chrono::steady_clock::now();
    core::StatusOr<core::RobotProblem> problem = proto::MakeRobotProblem(*scenario);
    const double make = SecondsSince(start);
    if (!valid.ok() || !problem.ok()) {
      std::fprintf(stderr, "scenario_loading_benchmark: %s\n", valid.ok() ? problem.status().message().c_str()
                                                                          : valid.message().c_str());
      return 1;
    }
    start = std::chrono::steady_clock::now();
    core::StatusOr<core::RobotModel> robot = core::CompileRobotProblem(*problem);
    const double compile = SecondsSince(start);
    if (!robot.ok()) {
      std::fprintf(stderr, "scenario_loading_benchmark: %s\n", robot.status().message().c_str());
      return 1;
    }
    // What a command spends: parse, then MakeRobotProblem (validation included), then compile.
    std::printf("%8d %10zu %8.3f %9.3f %9.3f %9.3f %9.3f\n", jobs, text.size(), parse, validate, make,
                compile, parse + make + compile);
  }
  return 0;
}
