/// The cost of one ESTA pass (Cesta, Oddi & Smith 2002, extended to the robot's arm with
/// travel setups and the battery) on a 20-job robot problem built in code, in the shape
/// of the generated laboratory family (proto/scenario_generator.h), since this target
/// links roverloop_core only:
///
///   BM_RobotEstaPass/<battery>/<C>  one deterministic ESTA pass from a fresh
///                               PartialOrderSchedule of the compiled problem (the copy
///                               is not timed), whether or not it dead-ends; counters:
///                               solved (1 or 0), precedences posted, the pass's
///                               makespan (0 on a dead end), the lower bound, activities
///
/// Layout (fixed seed): a depot, an input and an output store and 6 laboratory bays at
/// integer positions in a 200 m square; 20 jobs of 3-4 operations of 20..120 s on
/// distinct laboratories; 1 m/s, 10 s per load and unload, capacity C (the benchmark's
/// argument). `loose`: the
/// battery never needs charging; `tight`: 1 energy unit per metre and 5 per load and
/// unload against a usable 800 units, charged at 1 unit/s.

#include <benchmark/benchmark.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <string>

#include "core/esta.h"
#include "core/partial_order_schedule.h"
#include "core/random.h"
#include "core/robot_model.h"

namespace roverloop::core {
namespace {

/// The 20-job problem described in the file comment.
RobotProblem MakeTwentyJobProblem(bool tight_battery, int capacity) {
  constexpr int kJobs = 20, kLabs = 6;
  Prng prng(Prng::DeriveSeed(2024, 20));
  RobotProblem problem;
  problem.name = tight_battery ? "lab20-tight" : "lab20-loose";
  for (const char* name : {"depot", "store_in", "store_out"}) {
    problem.sites.push_back({name, static_cast<double>(prng.UniformInt(0, 200)),
                             static_cast<double>(prng.UniformInt(0, 200))});
  }
  for (int k = 1; k <= kLabs; ++k) {
    problem.sites.push_back({"bay" + std::to_string(k), static_cast<double>(prng.UniformInt(0, 200)),
                             static_cast<double>(prng.UniformInt(0, 200))});
    problem.facilities.push_back({"lab" + std::to_string(k), 2 + k});
  }
  const size_t n = problem.sites.size();
  std::vector<std::vector<Time>> travel(n, std::vector<Time>(n));
  std::vector<std::vector<int64_t>> energy(n, std::vector<int64_t>(n));
  for (size_t i = 0; i < n; ++i) {
    for (size_t j = 0; j < n; ++j) {
      const double d = std::hypot(problem.sites[i].x - problem.sites[j].x, problem.sites[i].y - problem.sites[j].y);
      travel[i][j] = static_cast<Time>(std::ceil(d - 1e-9));
      energy[i][j] = tight_battery ? static_cast<int64_t>(std::ceil(d - 1e-9)) : 0;
    }
  }
  // Close under shortest paths so that the triangle inequality holds exactly.
  for (size_t k = 0; k < n; ++k) {
    for (size_t i = 0; i < n; ++i) {
      for (size_t j = 0; j < n; ++j) travel[i][j] = std::min(travel[i][j], travel[i][k] + travel[k][j]);
    }
  }
  problem.travel = {travel};
  problem.transport_energy = {energy};
  for (int j = 0; j < kJobs; ++j) {
    RobotJob job;
    job.name = "j" + std::to_string(j + 1);
    job.origin = 1;
    job.destination = 2;
    std::vector<int> labs(kLabs);
    for (int k = 0; k < kLabs; ++k) labs[static_cast<size_t>(k)] = k;
    const int ops = static_cast<int>(prng.UniformInt(3, 4));
    for (int o = 0; o < ops; ++o) {
      const size_t pick = static_cast<size_t>(prng.UniformInt(o, kLabs - 1));
      std::swap(labs[static_cast<size_t>(o)], labs[pick]);
      job.operations.push_back({labs[static_cast<size_t>(o)], prng.UniformInt(20, 120)});
    }
    problem.jobs.push_back(std::move(job));
  }
  RoverSpec rover;
  rover.name = "r1";
  rover.load_duration = 10;
  rover.unload_duration = 10;
  rover.capacity = capacity;
  rover.energy_per_load = tight_battery ? 5 : 0;
  rover.energy_per_unload = tight_battery ? 5 : 0;
  rover.battery_capacity = 1000;
  rover.usage_threshold = 0.8;
  rover.initial_level = 1000;
  rover.charge_rate = 1;
  problem.rovers.push_back(rover);
  return problem;
}

void BM_RobotEstaPass(benchmark::State& state, bool tight_battery) {
  const RobotProblem problem = MakeTwentyJobProblem(tight_battery, static_cast<int>(state.range(0)));
  const StatusOr<RobotModel> robot = CompileRobotProblem(problem);
  if (!robot.ok()) {
    state.SkipWithError(robot.status().message().c_str());
    return;
  }
  StatusOr<PartialOrderSchedule> empty = PartialOrderSchedule::Make(robot->model);
  if (!empty.ok()) {
    state.SkipWithError(empty.status().message().c_str());
    return;
  }
  // A pass that dead-ends is timed too (it is what IFLAT pays for a failed
  // flattening); `solved` says which it was, and the makespan is 0 then.
  int64_t steps = 0;
  Time makespan = 0;
  bool solved = false;
  for (auto _ : state) {
    state.PauseTiming();
    PartialOrderSchedule pos = *empty;
    state.ResumeTiming();
    const EstaResult result = RunEsta(pos, EstaOptions(), nullptr);
    steps = result.steps;
    solved = result.solved;
    makespan = solved ? pos.CalcMakespan() : 0;
    benchmark::DoNotOptimize(makespan);
  }
  state.counters["solved"] = solved ? 1.0 : 0.0;
  state.counters["precedences"] = static_cast<double>(steps);
  state.counters["makespan"] = static_cast<double>(makespan);
  state.counters["lower_bound"] = static_cast<double>(CalcRobotLowerBound(problem, *robot));
  state.counters["activities"] = static_cast<double>(robot->model.activities.size());
}

// The argument is the capacity C (20: never a capacity conflict).
BENCHMARK_CAPTURE(BM_RobotEstaPass, loose, false)->Arg(1)->Arg(2)->Arg(3)->Arg(20)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_RobotEstaPass, tight, true)->Arg(1)->Arg(2)->Arg(3)->Arg(20)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace roverloop::core

BENCHMARK_MAIN();
