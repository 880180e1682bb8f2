/// The cost of ESTA and IFLAT (Cesta, Oddi & Smith 2002) on OR-Library job shops from
/// shared/benchmarks/jsp/instances:
///
///   BM_EstaPass/<instance>        one deterministic ESTA pass from a fresh
///                                 PartialOrderSchedule (the copy is not timed);
///                                 counters: precedences posted, the pass's makespan
///   BM_IflatIterations/<instance> SolveIflat with max_iterations = 200 (no time
///                                 limit, max_fail out of reach); counters: iterations
///                                 run, ms_per_iteration = (run - first pass) / iterations
///                                 in wall time and cpu_ms_per_iteration in process CPU
///                                 time (steadier on a loaded machine), the best makespan
///
///   BM_GeneratedShopPass/<J>/<M>  one ESTA pass on a random J x M job shop (durations
///                                 1..99, fixed seed; 200 x 50 is the scale of issue 10);
///                                 counters as BM_EstaPass
///
/// ft10 is 10x10, la40 15x15 (225 operations), abz7 20x15, yn1 20x20.

#include <benchmark/benchmark.h>

#include <chrono>
#include <ctime>
#include <vector>
#include <cstdint>
#include <string>

#include "core/benchmark_readers.h"
#include "core/esta.h"
#include "core/iflat.h"
#include "core/partial_order_schedule.h"
#include "core/random.h"

namespace roverloop::core {
namespace {

using Clock = std::chrono::steady_clock;

/// The job shop model of `instance`, or an error message when its file cannot be read.
StatusOr<Model> LoadJobShop(const std::string& instance) {
  const std::string path = std::string(ROVERLOOP_BENCHMARKS_DIR) + "/jsp/instances/" + instance;
  StatusOr<JobShopInstance> shop = ReadJobShop(path);
  if (!shop.ok()) return shop.status();
  return MakeJobShopModel(*shop);
}

double CpuSecondsSince(std::clock_t start) {
  return static_cast<double>(std::clock() - start) / CLOCKS_PER_SEC;
}

// One ESTA pass from the empty schedule of `model` per iteration, with its counters.
void RunPasses(benchmark::State& state, const Model& model) {
  StatusOr<PartialOrderSchedule> empty = PartialOrderSchedule::Make(model);
  if (!empty.ok()) {
    state.SkipWithError(empty.status().message().c_str());
    return;
  }
  int64_t steps = 0;
  Time makespan = 0;
  for (auto _ : state) {
    state.PauseTiming();
    PartialOrderSchedule pos = *empty;
    state.ResumeTiming();
    const EstaResult result = RunEsta(pos, EstaOptions(), nullptr);
    if (!result.solved) {
      state.SkipWithError(result.dead_end.c_str());
      return;
    }
    steps = result.steps;
    makespan = pos.CalcMakespan();
    benchmark::DoNotOptimize(makespan);
  }
  state.counters["precedences"] = static_cast<double>(steps);
  state.counters["makespan"] = static_cast<double>(makespan);
  state.counters["operations"] = static_cast<double>(model.activities.size());
}

void BM_EstaPass(benchmark::State& state, const std::string& instance) {
  const StatusOr<Model> model = LoadJobShop(instance);
  if (!model.ok()) {
    state.SkipWithError(model.status().message().c_str());
    return;
  }
  RunPasses(state, *model);
}

// A J x M job shop: each job visits every machine once, in a random order.
Model MakeGeneratedShop(int jobs, int machines) {
  Prng prng(Prng::DeriveSeed(2026, 50));
  Model model;
  model.name = "generated-shop";
  model.unary_resources.resize(static_cast<size_t>(machines));
  for (int j = 0; j < jobs; ++j) {
    std::vector<int> route(static_cast<size_t>(machines));
    for (int m = 0; m < machines; ++m) route[static_cast<size_t>(m)] = m;
    for (int m = machines - 1; m > 0; --m) std::swap(route[static_cast<size_t>(m)], route[static_cast<size_t>(prng.UniformInt(0, m))]);
    ActivityId previous = -1;
    for (int m : route) {
      const ActivityId a = model.AddActivity("", prng.UniformInt(1, 99));
      model.unary_resources[static_cast<size_t>(m)].activities.push_back(a);
      if (previous >= 0) model.AddPrecedence(EndOf(previous), StartOf(a));
      previous = a;
    }
  }
  return model;
}

void BM_GeneratedShopPass(benchmark::State& state) {
  RunPasses(state, MakeGeneratedShop(static_cast<int>(state.range(0)), static_cast<int>(state.range(1))));
}

void BM_IflatIterations(benchmark::State& state, const std::string& instance) {
  const StatusOr<Model> model = LoadJobShop(instance);
  if (!model.ok()) {
    state.SkipWithError(model.status().message().c_str());
    return;
  }
  IflatOptions options;
  options.seed = 1;
  options.max_iterations = 200;
  options.max_fail = int64_t{1} << 40;
  IflatOptions first_only = options;
  first_only.max_iterations = 0;
  double iteration_seconds = 0.0;
  double iteration_cpu_seconds = 0.0;
  int64_t iterations = 0;
  Time makespan = 0;
  for (auto _ : state) {
    // The run less its first ESTA pass (a run of 0 iterations), timed apart.
    state.PauseTiming();
    const Clock::time_point first_start = Clock::now();
    const std::clock_t first_cpu_start = std::clock();
    benchmark::DoNotOptimize(SolveIflat(*model, first_only));
    const double first_cpu = CpuSecondsSince(first_cpu_start);
    const double first_seconds = std::chrono::duration<double>(Clock::now() - first_start).count();
    state.ResumeTiming();
    const Clock::time_point start = Clock::now();
    const std::clock_t cpu_start = std::clock();
    const SolveResult result = SolveIflat(*model, options);
    iteration_cpu_seconds += CpuSecondsSince(cpu_start) - first_cpu;
    iteration_seconds += std::chrono::duration<double>(Clock::now() - start).count() - first_seconds;
    if (!result.found) {
      state.SkipWithError(result.message.c_str());
      return;
    }
    iterations += result.iterations;
    makespan = result.schedule.makespan;
  }
  state.counters["iterations"] =
      static_cast<double>(iterations) / static_cast<double>(state.iterations());
  state.counters["ms_per_iteration"] =
      iterations > 0 ? 1000.0 * iteration_seconds / static_cast<double>(iterations) : 0.0;
  state.counters["cpu_ms_per_iteration"] =
      iterations > 0 ? 1000.0 * iteration_cpu_seconds / static_cast<double>(iterations) : 0.0;
  state.counters["makespan"] = static_cast<double>(makespan);
}

BENCHMARK_CAPTURE(BM_EstaPass, ft10, std::string("ft10"))->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_EstaPass, la40, std::string("la40"))->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_EstaPass, abz7, std::string("abz7"))->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_EstaPass, yn1, std::string("yn1"))->Unit(benchmark::kMillisecond);
BENCHMARK(BM_GeneratedShopPass)->Args({50, 20})->Args({200, 50})->Iterations(1)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_IflatIterations, la40, std::string("la40"))->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace roverloop::core

BENCHMARK_MAIN();
