// The scheduler as one call (core/solver.h): IFLAT, then the tabu search on sequencing
// models only, keeping the better schedule, with the seed and the limits passed on.

#include "core/solver.h"

#include <gtest/gtest.h>

#include <vector>

#include "core/job_shop_reader.h"
#include "core/random.h"
#include "core/validator.h"

namespace roverloop::core {
namespace {

// A random jobs x machines job shop (each job visits every machine once).
Model RandomJobShop(uint64_t seed, int jobs, int machines) {
  Prng prng(seed);
  JobShopInstance instance;
  instance.name = "random";
  instance.num_machines = machines;
  for (int j = 0; j < jobs; ++j) {
    std::vector<int> route(static_cast<size_t>(machines));
    for (int m = 0; m < machines; ++m) route[static_cast<size_t>(m)] = m;
    for (int m = machines - 1; m > 0; --m) {
      std::swap(route[static_cast<size_t>(m)], route[static_cast<size_t>(prng.UniformInt(0, m))]);
    }
    std::vector<JobShopOperation> ops;
    for (int m : route) ops.push_back({m, prng.UniformInt(1, 20), -1});
    instance.jobs.push_back(ops);
  }
  return MakeJobShopModel(instance);
}

SolverOptions Weak(uint64_t seed) {
  SolverOptions options;
  options.seed = seed;
  options.iflat.max_fail = 5;  // a weak IFLAT leaves the tabu search work to do
  options.local_search_max_stall = 2000;
  return options;
}

// Two activities on a cumulative resource of capacity 1 (not a sequencing model): Solve
// is IFLAT alone, with the same seed.
TEST(SolveTest, ANonSequencingModelIsIflatAlone) {
  Model model;
  const ActivityId a = model.AddActivity("a", 3);
  const ActivityId b = model.AddActivity("b", 4);
  model.cumulative_resources.push_back({"c", 1, {{StartOf(a), EndOf(a), 1, ""}, {StartOf(b), EndOf(b), 1, ""}}});
  const SolveResult solved = Solve(model, Weak(3));
  ASSERT_TRUE(solved.found) << solved.message;
  EXPECT_EQ(solved.schedule.makespan, 7);
  EXPECT_EQ(solved.local_search_iterations, 0);
  EXPECT_FALSE(solved.improved_by_local_search);
  IflatOptions iflat = Weak(3).iflat;
  iflat.seed = 3;
  EXPECT_EQ(SolveIflat(model, iflat).schedule.start, solved.schedule.start);
}

// On job shops the tabu search follows IFLAT; the result is never worse than IFLAT's,
// and valid.
TEST(SolveTest, OnJobShopsTheTabuSearchFollowsAndNeverWorsens) {
  int improved = 0;
  for (uint64_t seed = 1; seed <= 6; ++seed) {
    const Model model = RandomJobShop(seed, 6, 5);
    SolverOptions without = Weak(seed);
    without.local_search = false;
    const SolveResult iflat_only = Solve(model, without);
    const SolveResult solved = Solve(model, Weak(seed));
    ASSERT_TRUE(iflat_only.found && solved.found) << "seed " << seed;
    EXPECT_EQ(iflat_only.local_search_iterations, 0);
    EXPECT_LE(solved.schedule.makespan, iflat_only.schedule.makespan) << "seed " << seed;
    EXPECT_GE(solved.schedule.makespan, solved.lower_bound);
    EXPECT_TRUE(ValidateSchedule(model, solved.schedule).valid) << "seed " << seed;
    if (solved.schedule.makespan < iflat_only.schedule.makespan) {
      ++improved;
      EXPECT_TRUE(solved.improved_by_local_search);
      EXPECT_GT(solved.local_search_iterations, 0);
    }
    if (solved.schedule.makespan > solved.lower_bound) {
      EXPECT_GT(solved.local_search_iterations, 0) << "seed " << seed << ": the search ran";
      EXPECT_EQ(solved.message, "stopped at the local search's work limit");
    } else {
      EXPECT_EQ(solved.message, "optimal: the makespan meets the lower bound");
    }
  }
  EXPECT_GT(improved, 0) << "on none of 6 shops did the tabu search improve on a weak IFLAT";
}

TEST(SolveTest, AScheduleAtTheLowerBoundSkipsTheSearch) {
  // One machine: any order is optimal, makespan 3 + 4 = the bound.
  JobShopInstance instance;
  instance.num_machines = 1;
  instance.jobs = {{{0, 3, -1}}, {{0, 4, -1}}};
  const SolveResult solved = Solve(MakeJobShopModel(instance), Weak(1));
  ASSERT_TRUE(solved.found);
  EXPECT_EQ(solved.schedule.makespan, 7);
  EXPECT_EQ(solved.lower_bound, 7);
  EXPECT_EQ(solved.local_search_iterations, 0);
}

TEST(SolveTest, TheSameSeedGivesTheSameSchedule) {
  const Model model = RandomJobShop(11, 5, 5);
  const SolveResult a = Solve(model, Weak(7));
  const SolveResult b = Solve(model, Weak(7));
  EXPECT_EQ(a.schedule.start, b.schedule.start);
  EXPECT_EQ(a.local_search_iterations, b.local_search_iterations);
}

}  // namespace
}  // namespace roverloop::core
