/// The first schedule that scales (core/chaining.h) on generated single-rover scenarios
/// (proto::MakeGeneratedScenario: N jobs, tight battery, seed 1), the model compiled once
/// (not timed):
///
///   BM_SerialSchedule/<jobs>   MakeSerialSchedule over the whole model.
///   BM_ChainSchedule/<jobs>    PartialOrderSchedule::Make, then ChainSchedule of the
///                              serial schedule (the partial order IFLAT starts from).
///
/// Counters: activities, the arm's activities, the makespan (serial; chained earliest
/// starts), precedences posted. Both should grow as n log n with the jobs, not n^2.

#include <benchmark/benchmark.h>

#include <optional>

#include "core/chaining.h"
#include "core/robot_model.h"
#include "core/solver.h"
#include "proto/scenario_generator.h"
#include "proto/scenario_loader.h"

namespace roverloop::core {
namespace {

std::optional<Model> MakeModel(int jobs) {
  proto::GeneratorOptions generator;
  generator.jobs = jobs;
  generator.seed = 1;
  const StatusOr<RobotProblem> problem = proto::MakeRobotProblem(proto::MakeGeneratedScenario(generator));
  if (!problem.ok()) return std::nullopt;
  StatusOr<RobotModel> robot = CompileRobotProblem(*problem);
  if (!robot.ok()) return std::nullopt;
  return robot->model;
}

void BM_SerialSchedule(benchmark::State& state) {
  const std::optional<Model> model = MakeModel(static_cast<int>(state.range(0)));
  if (!model) return state.SkipWithError("cannot generate the scenario");
  Time makespan = 0;
  for (auto _ : state) {
    StatusOr<Schedule> serial = MakeSerialSchedule(*model);
    if (!serial.ok()) return state.SkipWithError(serial.status().message().c_str());
    makespan = serial->makespan;
    benchmark::DoNotOptimize(makespan);
  }
  state.counters["activities"] = static_cast<double>(model->activities.size());
  state.counters["largest_resource"] = static_cast<double>(CalcLargestResource(*model));
  state.counters["makespan"] = static_cast<double>(makespan);
}
BENCHMARK(BM_SerialSchedule)->Arg(1000)->Arg(10000)->Unit(benchmark::kMillisecond);

void BM_ChainSchedule(benchmark::State& state) {
  const std::optional<Model> model = MakeModel(static_cast<int>(state.range(0)));
  if (!model) return state.SkipWithError("cannot generate the scenario");
  const StatusOr<Schedule> serial = MakeSerialSchedule(*model);
  if (!serial.ok()) return state.SkipWithError(serial.status().message().c_str());
  Time makespan = 0;
  int posted = 0;
  for (auto _ : state) {
    StatusOr<PartialOrderSchedule> pos = PartialOrderSchedule::Make(*model);
    if (!pos.ok()) return state.SkipWithError(pos.status().message().c_str());
    if (Status chained = ChainSchedule(*serial, *pos, 0.1); !chained.ok()) {
      return state.SkipWithError(chained.message().c_str());
    }
    makespan = pos->CalcMakespan();
    posted = pos->num_posted();
    benchmark::DoNotOptimize(makespan);
  }
  state.counters["serial_makespan"] = static_cast<double>(serial->makespan);
  state.counters["chained_makespan"] = static_cast<double>(makespan);
  state.counters["precedences"] = posted;
}
BENCHMARK(BM_ChainSchedule)->Arg(1000)->Arg(10000)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace roverloop::core

BENCHMARK_MAIN();
