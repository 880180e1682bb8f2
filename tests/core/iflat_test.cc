#include "core/iflat.h"

#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

#include "core/benchmark_readers.h"
#include "core/random.h"
#include "core/validator.h"

namespace roverloop::core {
namespace {

std::string Describe(const ValidationReport& report) {
  std::string text;
  for (const Violation& v : report.violations) text += v.message + "\n";
  return text;
}

// Small limits so that a whole property test takes well under a second.
IflatOptions FastOptions(uint64_t seed) {
  IflatOptions options;
  options.seed = seed;
  options.max_iterations = 60;
  options.max_fail = 25;
  options.initial_attempts = 20;
  return options;
}

// FastOptions with the other knobs varied by seed, so that the property tests cover
// both samplings, several margins and relaxation strengths.
IflatOptions VariedOptions(uint64_t seed) {
  IflatOptions options = FastOptions(seed);
  options.esta.sampling = seed % 2 == 0 ? McsSampling::kLinear : McsSampling::kQuadratic;
  const double margins[] = {0.1, 0.0, 0.3};
  options.horizon_margin = margins[seed % 3];
  options.relax_probability = seed % 5 == 0 ? 0.5 : 0.2;
  options.relax_rounds = seed % 7 == 0 ? 1 : 2;
  // esta.randomization stays 0: see IflatSolve.RandomizedFlatteningIsAllowed.
  return options;
}

// ---------------------------------------------------------------------------------
// Random instances, drawn through core::Prng only (STYLE.md, "Determinism").

// Fisher-Yates with Prng.
template <typename T>
void Shuffle(Prng& prng, std::vector<T>& items) {
  for (size_t i = items.size(); i > 1; --i) {
    const size_t j = static_cast<size_t>(prng.UniformInt(0, static_cast<int64_t>(i) - 1));
    std::swap(items[i - 1], items[j]);
  }
}

// 3-6 jobs x 3-5 machines, every job visiting every machine once in a random order,
// durations 1-20. With `setups`, 2-4 families and setup(f, g) = |f - g| * k, which
// satisfies the triangle inequality, and initial setups c * f with c <= k (so that
// s0[g] <= s0[f] + s[f][g]).
JobShopInstance MakeRandomJobShop(uint64_t seed, bool setups) {
  Prng prng(Prng::DeriveSeed(seed, setups ? 2 : 1));
  JobShopInstance shop;
  shop.name = (setups ? "sdst" : "jsp") + std::to_string(seed);
  const int num_jobs = static_cast<int>(prng.UniformInt(3, 6));
  shop.num_machines = static_cast<int>(prng.UniformInt(3, 5));
  const int num_families = setups ? static_cast<int>(prng.UniformInt(2, 4)) : 0;
  for (int j = 0; j < num_jobs; ++j) {
    std::vector<int> route(static_cast<size_t>(shop.num_machines));
    for (int m = 0; m < shop.num_machines; ++m) route[static_cast<size_t>(m)] = m;
    Shuffle(prng, route);
    std::vector<JobShopOperation> job;
    for (int machine : route) {
      JobShopOperation op;
      op.machine = machine;
      op.duration = prng.UniformInt(1, 20);
      op.setup_family = setups ? static_cast<int>(prng.UniformInt(0, num_families - 1)) : -1;
      job.push_back(op);
    }
    shop.jobs.push_back(job);
  }
  if (setups) {
    const Time k = prng.UniformInt(1, 6);
    shop.setup_matrix.assign(static_cast<size_t>(num_families),
                             std::vector<Time>(static_cast<size_t>(num_families), 0));
    for (int f = 0; f < num_families; ++f) {
      for (int g = 0; g < num_families; ++g) {
        shop.setup_matrix[static_cast<size_t>(f)][static_cast<size_t>(g)] = std::abs(f - g) * k;
      }
    }
    if (prng.Bernoulli(0.5)) {
      const Time c = prng.UniformInt(0, k);
      for (int f = 0; f < num_families; ++f) shop.initial_setup.push_back(c * f);
    }
  }
  return shop;
}

// RCPSP/max-like: 4-10 real activities between a source and a sink, 1-3 resources,
// forward start-to-start arcs with non-negative lags, some negative (maximal) lags
// back along them, and some negative minimum lags. Some instances are infeasible.
RcpspMaxInstance MakeRandomRcpspMax(uint64_t seed) {
  Prng prng(Prng::DeriveSeed(seed, 3));
  RcpspMaxInstance instance;
  instance.name = "rcpspmax" + std::to_string(seed);
  const int n = static_cast<int>(prng.UniformInt(4, 10));
  instance.num_resources = static_cast<int>(prng.UniformInt(1, 3));
  for (int r = 0; r < instance.num_resources; ++r) {
    instance.capacities.push_back(prng.UniformInt(1, 6));
  }
  for (int i = 0; i < n + 2; ++i) {
    const bool dummy = i == 0 || i == n + 1;
    instance.durations.push_back(dummy ? 0 : prng.UniformInt(1, 8));
    std::vector<int64_t> demand;
    for (int r = 0; r < instance.num_resources; ++r) {
      demand.push_back(dummy || prng.Bernoulli(0.3) ? 0 : prng.UniformInt(1, instance.capacities[static_cast<size_t>(r)]));
    }
    instance.demands.push_back(demand);
  }
  for (int i = 1; i <= n; ++i) {
    instance.arcs.push_back({0, i, 0});
    instance.arcs.push_back({i, n + 1, instance.durations[static_cast<size_t>(i)]});
  }
  for (int i = 1; i <= n; ++i) {
    for (int j = i + 1; j <= n; ++j) {
      if (!prng.Bernoulli(0.25)) continue;
      const Time lag = prng.UniformInt(0, instance.durations[static_cast<size_t>(i)] + 3);
      instance.arcs.push_back({i, j, lag});
      // A maximal time lag S(j) <= S(i) + lag + slack.
      if (prng.Bernoulli(0.3)) instance.arcs.push_back({j, i, -(lag + prng.UniformInt(0, 12))});
    }
  }
  for (int k = 0; k < n / 3; ++k) {
    const int i = static_cast<int>(prng.UniformInt(1, n));
    const int j = static_cast<int>(prng.UniformInt(1, n));
    if (i != j) instance.arcs.push_back({i, j, -prng.UniformInt(0, 10)});
  }
  return instance;
}

// A mix of everything the model has but reservoirs and deadlines from the origin
// (see IflatSolve.DeadlinesDoNotInflateTheLowerBound): releases, end-to-start and
// start-to-start lags (some negative), maximal lags, zero durations, unary resources
// with and without setups (an activity may sit on several), cumulative resources over
// activities and over spans from one activity's start to a successor's end.
Model MakeRandomMix(uint64_t seed) {
  Prng prng(Prng::DeriveSeed(seed, 4));
  Model model;
  model.name = "mix" + std::to_string(seed);
  const int n = static_cast<int>(prng.UniformInt(5, 16));
  for (int i = 0; i < n; ++i) {
    const ActivityId a =
        model.AddActivity("a" + std::to_string(i), prng.Bernoulli(0.1) ? 0 : prng.UniformInt(1, 9));
    if (prng.Bernoulli(0.3)) model.AddPrecedence(kOrigin, StartOf(a), prng.UniformInt(0, 10));
  }
  // Precedences go forward in activity order, so without maximal lags there is no
  // positive cycle; ordered pairs are kept for spans below.
  std::vector<std::pair<ActivityId, ActivityId>> ordered;
  for (ActivityId i = 0; i < n; ++i) {
    for (ActivityId j = i + 1; j < n; ++j) {
      if (!prng.Bernoulli(0.12)) continue;
      const bool from_end = prng.Bernoulli(0.6);
      const Time lo = prng.UniformInt(from_end ? 0 : -3, 6);
      const Time hi = prng.Bernoulli(0.2) ? lo + prng.UniformInt(0, 25) : kNoBound;
      model.AddConstraint(from_end ? EndOf(i) : StartOf(i), StartOf(j), lo, hi);
      if (from_end && lo >= 0) ordered.push_back({i, j});
    }
  }
  const int num_unary = static_cast<int>(prng.UniformInt(0, 2));
  for (int r = 0; r < num_unary; ++r) {
    UnaryResource resource;
    resource.name = "u" + std::to_string(r);
    for (ActivityId a = 0; a < n; ++a) {
      if (prng.Bernoulli(0.4)) resource.activities.push_back(a);
    }
    if (prng.Bernoulli(0.5)) {
      const int families = static_cast<int>(prng.UniformInt(1, 3));
      const Time k = prng.UniformInt(1, 5);
      for (size_t i = 0; i < resource.activities.size(); ++i) {
        resource.setup_class.push_back(static_cast<int>(prng.UniformInt(0, families - 1)));
      }
      resource.setup_matrix.assign(static_cast<size_t>(families),
                                   std::vector<Time>(static_cast<size_t>(families), 0));
      for (int f = 0; f < families; ++f) {
        for (int g = 0; g < families; ++g) {
          resource.setup_matrix[static_cast<size_t>(f)][static_cast<size_t>(g)] = std::abs(f - g) * k;
        }
      }
      if (prng.Bernoulli(0.5)) {
        for (int f = 0; f < families; ++f) resource.initial_setup.push_back(f * k);
      }
    }
    model.unary_resources.push_back(resource);
  }
  const int num_cumulative = static_cast<int>(prng.UniformInt(0, 2));
  for (int r = 0; r < num_cumulative; ++r) {
    CumulativeResource resource;
    resource.name = "c" + std::to_string(r);
    resource.capacity = prng.UniformInt(1, 4);
    for (ActivityId a = 0; a < n; ++a) {
      if (prng.Bernoulli(0.5)) {
        resource.uses.push_back({StartOf(a), EndOf(a), prng.UniformInt(1, resource.capacity), ""});
      }
    }
    for (const auto& [i, j] : ordered) {
      if (prng.Bernoulli(0.2)) {
        resource.uses.push_back({StartOf(i), EndOf(j), prng.UniformInt(1, resource.capacity),
                                 "span a" + std::to_string(i) + "-a" + std::to_string(j)});
      }
    }
    model.cumulative_resources.push_back(resource);
  }
  // Sometimes a deadline: a horizon below the computed one (the validator checks it).
  if (prng.Bernoulli(0.2)) model.horizon = CalcHorizon(model) * prng.UniformInt(4, 10) / 10;
  return model;
}

// The properties every solve must have: a schedule that passes the validator,
// bounds in order, and the same result from the same seed.
struct PropertyTally {
  int found = 0;
  int improved = 0;
};

void CheckSolve(const Model& model, uint64_t seed, PropertyTally& tally) {
  const IflatOptions options = VariedOptions(seed);
  const SolveResult result = SolveIflat(model, options);
  const SolveResult again = SolveIflat(model, options);
  EXPECT_EQ(result.found, again.found) << model.name;
  EXPECT_EQ(result.schedule.start, again.schedule.start) << model.name;
  EXPECT_EQ(result.schedule.makespan, again.schedule.makespan) << model.name;
  EXPECT_EQ(result.iterations, again.iterations) << model.name;
  EXPECT_EQ(result.message, again.message) << model.name;
  EXPECT_FALSE(result.hit_time_limit);
  EXPECT_FALSE(result.message.empty()) << model.name;
  EXPECT_LE(result.iterations, options.max_iterations);
  if (!result.found) {
    EXPECT_TRUE(result.schedule.start.empty()) << model.name;
    return;
  }
  ++tally.found;
  if (result.first_makespan > result.schedule.makespan) ++tally.improved;
  const ValidationReport report = ValidateSchedule(model, result.schedule);
  EXPECT_TRUE(report.valid) << model.name << "\n" << Describe(report);
  EXPECT_EQ(report.makespan, result.schedule.makespan) << model.name;
  EXPECT_GE(result.first_makespan, result.schedule.makespan) << model.name;
  EXPECT_GE(result.schedule.makespan, result.lower_bound) << model.name;
  EXPECT_LE(result.iteration_of_best, result.iterations) << model.name;
}

constexpr uint64_t kPropertySeeds = 150;

// ESTA cannot dead-end on a job shop (no maximal lags, and the computed horizon holds
// any partial order), so every one is solved.
TEST(IflatProperty, RandomJobShops) {
  PropertyTally tally;
  for (uint64_t seed = 1; seed <= kPropertySeeds; ++seed) {
    const Model model = MakeJobShopModel(MakeRandomJobShop(seed, false));
    CheckSolve(model, seed, tally);
  }
  EXPECT_EQ(tally.found, static_cast<int>(kPropertySeeds));
  EXPECT_GT(tally.improved, 0);
}

TEST(IflatProperty, RandomJobShopsWithSetups) {
  PropertyTally tally;
  for (uint64_t seed = 1; seed <= kPropertySeeds; ++seed) {
    const Model model = MakeJobShopModel(MakeRandomJobShop(seed, true));
    CheckSolve(model, seed, tally);
  }
  EXPECT_EQ(tally.found, static_cast<int>(kPropertySeeds));
  EXPECT_GT(tally.improved, 0);
}

TEST(IflatProperty, RandomRcpspMax) {
  PropertyTally tally;
  for (uint64_t seed = 1; seed <= kPropertySeeds; ++seed) {
    const Model model = MakeRcpspMaxModel(MakeRandomRcpspMax(seed));
    CheckSolve(model, seed, tally);
  }
  // Maximal lags make some infeasible (or too hard for a few restarts), not most.
  EXPECT_GT(tally.found, static_cast<int>(kPropertySeeds) / 2);
}

TEST(IflatProperty, RandomMixes) {
  PropertyTally tally;
  for (uint64_t seed = 1; seed <= kPropertySeeds; ++seed) {
    CheckSolve(MakeRandomMix(seed), seed, tally);
  }
  EXPECT_GT(tally.found, static_cast<int>(kPropertySeeds) / 2);
}

// Different seeds explore differently but each stays valid.
TEST(IflatProperty, SeedsOfOneJobShop) {
  const Model model = MakeJobShopModel(MakeRandomJobShop(7, true));
  PropertyTally tally;
  for (uint64_t seed = 1; seed <= 30; ++seed) CheckSolve(model, seed, tally);
  EXPECT_EQ(tally.found, 30);
}

// ---------------------------------------------------------------------------------
// Hand-checked solves.

// A (3) and B (4) on m0, C (5) after B. Horizon 12: A then B keeps 3 - 3 = 0, B then A
// keeps 9 - 4 = 5, so the first pass gives B [0, 4), A [4, 7), C [4, 9): makespan 9,
// which meets the lower bound max(longest path 4 + 5, head 0 + work 7 + tail 0).
TEST(IflatSolve, FirstPassMeetsTheLowerBound) {
  Model model;
  const ActivityId a = model.AddActivity("A", 3);
  const ActivityId b = model.AddActivity("B", 4);
  const ActivityId c = model.AddActivity("C", 5);
  model.AddPrecedence(EndOf(b), StartOf(c));
  model.unary_resources.push_back({"m0", {a, b}, {}, {}, {}});
  ASSERT_EQ(CalcHorizon(model), 12);
  const SolveResult result = SolveIflat(model, FastOptions(1));
  ASSERT_TRUE(result.found) << result.message;
  EXPECT_EQ(result.lower_bound, 9);
  EXPECT_EQ(result.first_makespan, 9);
  EXPECT_EQ(result.schedule.start, (std::vector<Time>{4, 0, 4}));
  EXPECT_EQ(result.iterations, 0);
  EXPECT_EQ(result.message, "optimal: the makespan meets the lower bound");
}

// Head + work + tail on a machine: three activities on m0 with releases 2, 3, 6 and
// tails 1 (every one is followed by a 1-unit activity elsewhere).
TEST(IflatSolve, LowerBoundOfAMachine) {
  Model model;
  model.horizon = 100;
  const Time release[] = {2, 3, 6};
  std::vector<ActivityId> on_machine;
  for (int i = 0; i < 3; ++i) {
    const ActivityId a = model.AddActivity("a" + std::to_string(i), 4);
    const ActivityId t = model.AddActivity("t" + std::to_string(i), 1);
    model.AddPrecedence(kOrigin, StartOf(a), release[i]);
    model.AddPrecedence(EndOf(a), StartOf(t));
    on_machine.push_back(a);
  }
  model.unary_resources.push_back({"m0", on_machine, {}, {}, {}});
  StatusOr<PartialOrderSchedule> pos = PartialOrderSchedule::Make(model);
  ASSERT_TRUE(pos.ok());
  EXPECT_EQ(CalcMakespanLowerBound(*pos), 2 + 12 + 1);
  const SolveResult result = SolveIflat(model, FastOptions(1));
  ASSERT_TRUE(result.found);
  EXPECT_EQ(result.schedule.makespan, 15);
  EXPECT_TRUE(ValidateSchedule(model, result.schedule).valid);
}

// A deadline (an upper bound from the origin) lowers ub(end) without any successor:
// horizon - ub(end) is then no tail, and the bound must not count it. A and B (5 each)
// on m0, both to end by 20, horizon 100: the optimum is 10.
TEST(IflatSolve, DeadlinesDoNotInflateTheLowerBound) {
  Model model;
  model.horizon = 100;
  const ActivityId a = model.AddActivity("A", 5);
  const ActivityId b = model.AddActivity("B", 5);
  model.AddConstraint(kOrigin, EndOf(a), 0, 20);
  model.AddConstraint(kOrigin, EndOf(b), 0, 20);
  model.unary_resources.push_back({"m0", {a, b}, {}, {}, {}});
  StatusOr<PartialOrderSchedule> pos = PartialOrderSchedule::Make(model);
  ASSERT_TRUE(pos.ok());
  EXPECT_LE(CalcMakespanLowerBound(*pos), 10);
  const SolveResult result = SolveIflat(model, FastOptions(1));
  ASSERT_TRUE(result.found) << result.message;
  EXPECT_EQ(result.schedule.makespan, 10);
  EXPECT_LE(result.lower_bound, result.schedule.makespan);
}

TEST(IflatSolve, InconsistentTemporalConstraintsAreReported) {
  Model model;
  model.name = "loop";
  const ActivityId a = model.AddActivity("A", 2);
  const ActivityId b = model.AddActivity("B", 2);
  model.AddPrecedence(EndOf(a), StartOf(b));
  model.AddPrecedence(EndOf(b), StartOf(a));
  const SolveResult result = SolveIflat(model, FastOptions(1));
  EXPECT_FALSE(result.found);
  EXPECT_NE(result.message.find("temporal constraints of 'loop' are inconsistent"), std::string::npos)
      << result.message;
}

// The dead end of EstaUnary.MaximalLagsMakeADeadEnd survives the randomized restarts.
TEST(IflatSolve, DeadEndIsReported) {
  Model model;
  const ActivityId a = model.AddActivity("A", 5);
  const ActivityId b = model.AddActivity("B", 5);
  model.AddConstraint(StartOf(a), StartOf(b), -2, 2);
  model.unary_resources.push_back({"m0", {a, b}, {}, {}, {}});
  const SolveResult result = SolveIflat(model, FastOptions(1));
  EXPECT_FALSE(result.found);
  EXPECT_EQ(result.message,
            "no schedule found: every precedence that would resolve a conflict on 'm0' makes "
            "the temporal "
            "network inconsistent");
}

// An iteration whose critical-path rounds draw nothing relaxes anywhere instead: with
// no critical-path relaxation at all, the wide one alone still improves some of the
// twenty job shops, and every schedule stays valid.
TEST(IflatSolve, WideRelaxationImprovesWhenTheCriticalPathDrawsNothing) {
  int improved = 0;
  for (uint64_t seed = 1; seed <= 20; ++seed) {
    const Model model = MakeJobShopModel(MakeRandomJobShop(seed, false));
    IflatOptions options = FastOptions(seed);
    options.relax_probability = 0.0;
    const SolveResult result = SolveIflat(model, options);
    ASSERT_TRUE(result.found);
    EXPECT_TRUE(ValidateSchedule(model, result.schedule).valid);
    if (result.schedule.makespan < result.first_makespan) ++improved;
  }
  EXPECT_GT(improved, 0);
}

// IflatOptions::esta may ask for a randomized ESTA (EstaOptions::randomization > 0):
// SolveIflat hands its own generator to every pass.
TEST(IflatSolve, RandomizedFlatteningIsAllowed) {
  const Model model = MakeJobShopModel(MakeRandomJobShop(1, false));
  IflatOptions options = FastOptions(1);
  options.esta.randomization = 0.1;
  const SolveResult result = SolveIflat(model, options);
  ASSERT_TRUE(result.found) << result.message;
  EXPECT_TRUE(ValidateSchedule(model, result.schedule).valid);
}

// Without relaxation nothing changes: exactly max_fail iterations, then stop.
TEST(IflatSolve, NoRelaxationStopsAfterMaxFail) {
  PropertyTally tally;
  int checked = 0;
  for (uint64_t seed = 1; seed <= 20; ++seed) {
    const Model model = MakeJobShopModel(MakeRandomJobShop(seed, false));
    IflatOptions options = FastOptions(seed);
    options.relax_probability = 0.0;
    options.wide_relax_probability = 0.0;
    const SolveResult result = SolveIflat(model, options);
    ASSERT_TRUE(result.found);
    EXPECT_EQ(result.schedule.makespan, result.first_makespan);
    if (result.first_makespan == result.lower_bound) continue;
    ++checked;
    EXPECT_EQ(result.iterations, options.max_fail);
    EXPECT_EQ(result.message, "stopped after max_fail iterations without improvement");
  }
  EXPECT_GT(checked, 0);
}

// ---------------------------------------------------------------------------------
// ft06 (Fisher & Thompson 6x6, optimum 55).

std::string BenchmarksDir() {
  const std::string dir = ROVERLOOP_BENCHMARKS_DIR;
  std::error_code error;
  return std::filesystem::is_directory(dir, error) ? dir : "";
}

TEST(IflatBenchmark, Ft06ReachesTheOptimum) {
  const std::string dir = BenchmarksDir();
  if (dir.empty()) GTEST_SKIP() << "benchmark folder " << ROVERLOOP_BENCHMARKS_DIR << " is missing";
  StatusOr<JobShopInstance> ft06 = ReadJobShop(dir + "/jsp/instances/ft06");
  ASSERT_TRUE(ft06.ok()) << ft06.status().message();
  const Model model = MakeJobShopModel(*ft06);
  IflatOptions options;
  options.seed = 1;
  options.max_iterations = 500;
  options.max_fail = 500;
  const SolveResult result = SolveIflat(model, options);
  ASSERT_TRUE(result.found) << result.message;
  EXPECT_EQ(result.schedule.makespan, 55) << result.message;
  EXPECT_GT(result.first_makespan, 55);
  EXPECT_LE(result.lower_bound, 55);
  const ValidationReport report = ValidateSchedule(model, result.schedule);
  EXPECT_TRUE(report.valid) << Describe(report);
  // Deterministic work: the same run again gives the same schedule.
  const SolveResult again = SolveIflat(model, options);
  EXPECT_EQ(again.schedule.start, result.schedule.start);
  EXPECT_EQ(again.iteration_of_best, result.iteration_of_best);
}

// An iteration limit below max_fail stops the run there, and says so.
TEST(IflatBenchmark, Ft06IterationLimit) {
  const std::string dir = BenchmarksDir();
  if (dir.empty()) GTEST_SKIP() << "benchmark folder " << ROVERLOOP_BENCHMARKS_DIR << " is missing";
  StatusOr<JobShopInstance> ft06 = ReadJobShop(dir + "/jsp/instances/ft06");
  ASSERT_TRUE(ft06.ok()) << ft06.status().message();
  const Model model = MakeJobShopModel(*ft06);
  IflatOptions options;
  options.max_iterations = 3;
  options.max_fail = 1000;
  const SolveResult result = SolveIflat(model, options);
  ASSERT_TRUE(result.found);
  EXPECT_EQ(result.iterations, 3);
  EXPECT_EQ(result.message, "stopped at the iteration limit");
  EXPECT_TRUE(ValidateSchedule(model, result.schedule).valid);
}

}  // namespace
}  // namespace roverloop::core

namespace roverloop::core {
namespace {

// A time limit that has passed before the first step: the first pass stops at once,
// and the solve says there is no schedule within the limit (the CLI exits 2 on it).
TEST(IflatTimeLimit, APassedDeadlineStopsTheFirstPass) {
  const Model model = MakeJobShopModel(MakeRandomJobShop(3, true));
  StatusOr<PartialOrderSchedule> pos = PartialOrderSchedule::Make(model);
  ASSERT_TRUE(pos.ok());
  EstaOptions esta;
  esta.deadline = std::chrono::steady_clock::now();
  const EstaResult pass = RunEsta(*pos, esta, nullptr);
  EXPECT_FALSE(pass.solved);
  EXPECT_TRUE(pass.hit_time_limit);
  EXPECT_EQ(pass.steps, 0);

  IflatOptions options = FastOptions(3);
  options.time_limit_s = 1e-9;
  const SolveResult result = SolveIflat(model, options);
  EXPECT_FALSE(result.found);
  EXPECT_TRUE(result.hit_time_limit);
  EXPECT_EQ(result.message, "no schedule within the time limit of 1e-09 s: raise the time limit");
}

// The same pass without a deadline solves it: the limit, not the problem, stopped it.
TEST(IflatTimeLimit, WithoutADeadlineThePassSolves) {
  const Model model = MakeJobShopModel(MakeRandomJobShop(3, true));
  StatusOr<PartialOrderSchedule> pos = PartialOrderSchedule::Make(model);
  ASSERT_TRUE(pos.ok());
  const EstaResult pass = RunEsta(*pos, EstaOptions(), nullptr);
  EXPECT_TRUE(pass.solved);
  EXPECT_FALSE(pass.hit_time_limit);
}

}  // namespace
}  // namespace roverloop::core
