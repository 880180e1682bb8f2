#include "core/esta.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdlib>
#include <limits>
#include <set>
#include <string>
#include <vector>

#include "core/partial_order_schedule.h"
#include "core/random.h"
#include "core/robot_model.h"
#include "core/validator.h"
#include "tests/core/random_fleet.h"

namespace roverloop::core {
namespace {

PartialOrderSchedule MakeSchedule(const Model& model) {
  StatusOr<PartialOrderSchedule> made = PartialOrderSchedule::Make(model);
  EXPECT_TRUE(made.ok()) << made.status().message();
  return std::move(made).value();
}

// The activities a conflict is about: the owners of its options' points.
std::set<ActivityId> ConflictActivities(const ResourceConflict& conflict) {
  std::set<ActivityId> activities;
  for (const Precedence& p : conflict.options) {
    activities.insert(ActivityOf(p.from));
    activities.insert(ActivityOf(p.to));
  }
  return activities;
}

std::set<std::set<ActivityId>> ConflictSets(const std::vector<ResourceConflict>& conflicts) {
  std::set<std::set<ActivityId>> sets;
  for (const ResourceConflict& c : conflicts) sets.insert(ConflictActivities(c));
  return sets;
}

std::string Describe(const ValidationReport& report) {
  std::string text;
  for (const Violation& v : report.violations) text += v.message + "\n";
  return text;
}

// A model with one cumulative resource "pool" of `capacity` and one activity per
// entry of `demands`, each of `duration`, all free to start at 0.
Model MakePoolModel(int64_t capacity, const std::vector<int64_t>& demands, Time duration) {
  Model model;
  model.name = "pool";
  model.horizon = 100;
  CumulativeResource pool;
  pool.name = "pool";
  pool.capacity = capacity;
  for (size_t i = 0; i < demands.size(); ++i) {
    const ActivityId a = model.AddActivity("a" + std::to_string(i), duration);
    pool.uses.push_back({StartOf(a), EndOf(a), demands[i], ""});
  }
  model.cumulative_resources.push_back(pool);
  return model;
}

// ---------------------------------------------------------------------------------
// Unary resources.

// A (3 units, released at 4) and B (5 units) on one machine, horizon 20. A then B
// keeps ub(start B) - lb(end A) = 15 - 7 = 8; B then A keeps ub(start A) - lb(end B)
// = 17 - 5 = 12, so ESTA posts end(B) <= start(A): B [0, 5), A [5, 8).
TEST(EstaUnary, TwoActivitiesTakeTheOrderingWithMoreSlack) {
  Model model;
  model.horizon = 20;
  const ActivityId a = model.AddActivity("A", 3);
  const ActivityId b = model.AddActivity("B", 5);
  model.AddPrecedence(kOrigin, StartOf(a), 4);
  model.unary_resources.push_back({"m0", {a, b}, {}, {}, {}});
  PartialOrderSchedule pos = MakeSchedule(model);

  const std::vector<ResourceConflict> conflicts = CalcResourceConflicts(pos, McsSampling::kLinear);
  ASSERT_EQ(conflicts.size(), 1u);
  EXPECT_EQ(conflicts[0].resource, "m0");
  EXPECT_EQ(conflicts[0].options.size(), 2u);

  const EstaResult result = RunEsta(pos, EstaOptions(), nullptr);
  ASSERT_TRUE(result.solved) << result.dead_end;
  EXPECT_EQ(result.steps, 1);
  ASSERT_EQ(pos.num_posted(), 1);
  EXPECT_EQ(pos.posted(0).from, EndOf(b));
  EXPECT_EQ(pos.posted(0).to, StartOf(a));
  EXPECT_EQ(pos.posted(0).lag, 0);
  const Schedule schedule = pos.EarliestSchedule();
  EXPECT_EQ(schedule.start, (std::vector<Time>{5, 0}));
  EXPECT_EQ(schedule.makespan, 8);
  EXPECT_TRUE(ValidateSchedule(model, schedule).valid);
  EXPECT_TRUE(CalcResourceConflicts(pos, McsSampling::kLinear).empty());
}

// Activities that already follow each other in the earliest-start schedule do not
// conflict, with or without a gap.
TEST(EstaUnary, SequencedActivitiesDoNotConflict) {
  Model model;
  model.horizon = 30;
  const ActivityId a = model.AddActivity("A", 3);
  const ActivityId b = model.AddActivity("B", 5);
  const ActivityId c = model.AddActivity("C", 2);
  model.AddPrecedence(EndOf(a), StartOf(b), 0);
  model.AddPrecedence(EndOf(b), StartOf(c), 4);
  model.unary_resources.push_back({"m0", {c, a, b}, {}, {}, {}});
  PartialOrderSchedule pos = MakeSchedule(model);
  EXPECT_TRUE(CalcResourceConflicts(pos, McsSampling::kLinear).empty());
  const EstaResult result = RunEsta(pos, EstaOptions(), nullptr);
  EXPECT_TRUE(result.solved);
  EXPECT_EQ(result.steps, 0);
  EXPECT_EQ(pos.num_posted(), 0);
}

// A (class 0) and B (class 1), 3 units each, setup(0, 1) = 4, setup(1, 0) = 1,
// horizon 30. A then B keeps 27 - 3 - 4 = 20, B then A keeps 27 - 3 - 1 = 23: ESTA
// posts start(A) >= end(B) + 1, so B [0, 3) and A [4, 7).
TEST(EstaUnary, SetupIsTheLagOfTheChosenPrecedence) {
  Model model;
  model.horizon = 30;
  const ActivityId a = model.AddActivity("A", 3);
  const ActivityId b = model.AddActivity("B", 3);
  model.unary_resources.push_back({"m0", {a, b}, {0, 1}, {{0, 4}, {1, 0}}, {}});
  PartialOrderSchedule pos = MakeSchedule(model);

  const std::vector<ResourceConflict> conflicts = CalcResourceConflicts(pos, McsSampling::kLinear);
  ASSERT_EQ(conflicts.size(), 1u);
  std::vector<Time> lags;
  for (const Precedence& p : conflicts[0].options) lags.push_back(p.lag);
  std::sort(lags.begin(), lags.end());
  EXPECT_EQ(lags, (std::vector<Time>{1, 4}));

  const EstaResult result = RunEsta(pos, EstaOptions(), nullptr);
  ASSERT_TRUE(result.solved) << result.dead_end;
  ASSERT_EQ(pos.num_posted(), 1);
  EXPECT_EQ(pos.posted(0).from, EndOf(b));
  EXPECT_EQ(pos.posted(0).to, StartOf(a));
  EXPECT_EQ(pos.posted(0).lag, 1);
  const Schedule schedule = pos.EarliestSchedule();
  EXPECT_EQ(schedule.start, (std::vector<Time>{4, 0}));
  EXPECT_EQ(schedule.makespan, 7);
  EXPECT_TRUE(ValidateSchedule(model, schedule).valid);
}

// Activities that do not overlap but are closer than their setup conflict: A [0, 3)
// and B [4, 6) with setup(A, B) = 2 (and setup(B, A) = 2).
TEST(EstaUnary, GapShorterThanTheSetupIsAConflict) {
  Model model;
  model.horizon = 30;
  const ActivityId a = model.AddActivity("A", 3);
  const ActivityId b = model.AddActivity("B", 2);
  model.AddPrecedence(kOrigin, StartOf(b), 4);
  model.unary_resources.push_back({"m0", {a, b}, {0, 1}, {{0, 2}, {2, 0}}, {}});
  PartialOrderSchedule pos = MakeSchedule(model);
  ASSERT_EQ(CalcResourceConflicts(pos, McsSampling::kLinear).size(), 1u);
  const EstaResult result = RunEsta(pos, EstaOptions(), nullptr);
  ASSERT_TRUE(result.solved) << result.dead_end;
  const Schedule schedule = pos.EarliestSchedule();
  EXPECT_EQ(schedule.start, (std::vector<Time>{0, 5}));
  EXPECT_TRUE(ValidateSchedule(model, schedule).valid);
}

// Two activities of 5 units whose starts are at most 2 apart cannot share a machine:
// both orderings close a negative cycle, and the pass says which resource.
TEST(EstaUnary, MaximalLagsMakeADeadEnd) {
  Model model;
  model.name = "tight";
  const ActivityId a = model.AddActivity("A", 5);
  const ActivityId b = model.AddActivity("B", 5);
  model.AddConstraint(StartOf(a), StartOf(b), -2, 2);
  model.unary_resources.push_back({"m0", {a, b}, {}, {}, {}});
  PartialOrderSchedule pos = MakeSchedule(model);
  const EstaResult result = RunEsta(pos, EstaOptions(), nullptr);
  EXPECT_FALSE(result.solved);
  EXPECT_EQ(result.steps, 0);
  EXPECT_NE(result.dead_end.find("'m0'"), std::string::npos) << result.dead_end;
  EXPECT_EQ(pos.num_posted(), 0);
}

// ---------------------------------------------------------------------------------
// Cumulative resources.

// Capacity 2, three overlapping uses of 1: the peak {a0, a1, a2} is the one MCS (every
// pair fits), with its six orderings as options. One precedence levels it.
TEST(EstaCumulative, ThreeUnitUsesOnCapacityTwo) {
  const Model model = MakePoolModel(2, {1, 1, 1}, 4);
  PartialOrderSchedule pos = MakeSchedule(model);

  const std::vector<ResourceConflict> conflicts = CalcResourceConflicts(pos, McsSampling::kLinear);
  ASSERT_EQ(conflicts.size(), 1u);
  EXPECT_EQ(conflicts[0].resource, "pool");
  EXPECT_EQ(conflicts[0].options.size(), 6u);
  EXPECT_EQ(ConflictActivities(conflicts[0]), (std::set<ActivityId>{0, 1, 2}));
  for (const Precedence& p : conflicts[0].options) {
    EXPECT_FALSE(IsStart(p.from));
    EXPECT_TRUE(IsStart(p.to));
    EXPECT_EQ(p.lag, 0);
  }

  const EstaResult result = RunEsta(pos, EstaOptions(), nullptr);
  ASSERT_TRUE(result.solved) << result.dead_end;
  EXPECT_EQ(result.steps, 1);
  const Schedule schedule = pos.EarliestSchedule();
  EXPECT_EQ(schedule.makespan, 8);
  const ValidationReport report = ValidateSchedule(model, schedule);
  EXPECT_TRUE(report.valid) << Describe(report);
}

// Capacity 2, demands 2 + 1 + 1: {a0, a1} and {a0, a2} are the MCSs ({a1, a2} fits).
// Linear sampling takes the first over-committing prefix from each start index, so it
// sees {a0, a1} only; quadratic sampling also sees {a0, a2}. Levelling puts a0 apart
// from both, and a1, a2 side by side: makespan 8.
TEST(EstaCumulative, DemandTwoOneOneOnCapacityTwo) {
  const Model model = MakePoolModel(2, {2, 1, 1}, 4);
  PartialOrderSchedule pos = MakeSchedule(model);
  EXPECT_EQ(ConflictSets(CalcResourceConflicts(pos, McsSampling::kLinear)),
            (std::set<std::set<ActivityId>>{{0, 1}}));
  EXPECT_EQ(ConflictSets(CalcResourceConflicts(pos, McsSampling::kQuadratic)),
            (std::set<std::set<ActivityId>>{{0, 1}, {0, 2}}));

  for (McsSampling sampling : {McsSampling::kLinear, McsSampling::kQuadratic}) {
    PartialOrderSchedule levelled = MakeSchedule(model);
    EstaOptions options;
    options.sampling = sampling;
    const EstaResult result = RunEsta(levelled, options, nullptr);
    ASSERT_TRUE(result.solved) << result.dead_end;
    EXPECT_EQ(result.steps, 2);
    const Schedule schedule = levelled.EarliestSchedule();
    EXPECT_EQ(schedule.makespan, 8);
    EXPECT_EQ(schedule.start[1], schedule.start[2]);
    const ValidationReport report = ValidateSchedule(model, schedule);
    EXPECT_TRUE(report.valid) << Describe(report);
  }
}

// Capacity 2, four overlapping uses of 1: linear sampling finds {0, 1, 2} and
// {1, 2, 3}; quadratic adds {0, 2, 3}.
TEST(EstaCumulative, QuadraticSamplingFindsMore) {
  const Model model = MakePoolModel(2, {1, 1, 1, 1}, 3);
  PartialOrderSchedule pos = MakeSchedule(model);
  const auto linear = ConflictSets(CalcResourceConflicts(pos, McsSampling::kLinear));
  const auto quadratic = ConflictSets(CalcResourceConflicts(pos, McsSampling::kQuadratic));
  EXPECT_EQ(linear, (std::set<std::set<ActivityId>>{{0, 1, 2}, {1, 2, 3}}));
  EXPECT_EQ(quadratic, (std::set<std::set<ActivityId>>{{0, 1, 2}, {0, 2, 3}, {1, 2, 3}}));
}

// Uses that end exactly when another starts do not overlap ([s, e) intervals), and a
// use of zero length holds nothing.
TEST(EstaCumulative, TouchingAndEmptyUsesDoNotConflict) {
  Model model;
  model.horizon = 50;
  CumulativeResource pool{"pool", 1, {}};
  const ActivityId a = model.AddActivity("A", 4);
  const ActivityId b = model.AddActivity("B", 4);
  const ActivityId c = model.AddActivity("C", 0);
  model.AddPrecedence(EndOf(a), StartOf(b), 0);
  model.AddPrecedence(kOrigin, StartOf(c), 2);
  for (ActivityId x : {a, b, c}) pool.uses.push_back({StartOf(x), EndOf(x), 1, ""});
  model.cumulative_resources.push_back(pool);
  PartialOrderSchedule pos = MakeSchedule(model);
  EXPECT_TRUE(CalcResourceConflicts(pos, McsSampling::kQuadratic).empty());
}

// ---------------------------------------------------------------------------------
// Properties over random cumulative profiles.

// A random set of activities with random releases on one or two cumulative resources.
Model MakeRandomProfile(uint64_t seed) {
  Prng prng(Prng::DeriveSeed(seed, 7));
  Model model;
  model.name = "profile" + std::to_string(seed);
  const int n = static_cast<int>(prng.UniformInt(3, 9));
  for (int i = 0; i < n; ++i) {
    const ActivityId a = model.AddActivity("a" + std::to_string(i), prng.UniformInt(1, 6));
    model.AddPrecedence(kOrigin, StartOf(a), prng.UniformInt(0, 5));
  }
  const int resources = static_cast<int>(prng.UniformInt(1, 2));
  for (int r = 0; r < resources; ++r) {
    CumulativeResource resource;
    resource.name = "r" + std::to_string(r);
    resource.capacity = prng.UniformInt(1, 5);
    for (ActivityId a = 0; a < n; ++a) {
      if (prng.Bernoulli(0.2)) continue;
      resource.uses.push_back({StartOf(a), EndOf(a), prng.UniformInt(1, resource.capacity), ""});
    }
    model.cumulative_resources.push_back(resource);
  }
  return model;
}

// The demand `conflict`'s activities put on `resource` (each activity uses it once).
int64_t Demand(const CumulativeResource& resource, const std::set<ActivityId>& activities) {
  int64_t demand = 0;
  for (const ResourceUse& use : resource.uses) {
    if (activities.count(ActivityOf(use.from))) demand += use.amount;
  }
  return demand;
}

// Every sampled conflict is a Minimal Critical Set: its activities overlap in the
// earliest-start schedule, over-commit the resource, and no proper subset does
// (dropping any one activity fits). Quadratic sampling finds every MCS linear does.
TEST(EstaProperty, SampledConflictsAreMinimalCriticalSets) {
  int conflicts_seen = 0;
  for (uint64_t seed = 1; seed <= 300; ++seed) {
    const Model model = MakeRandomProfile(seed);
    PartialOrderSchedule pos = MakeSchedule(model);
    const std::vector<ResourceConflict> linear = CalcResourceConflicts(pos, McsSampling::kLinear);
    const std::vector<ResourceConflict> quadratic =
        CalcResourceConflicts(pos, McsSampling::kQuadratic);
    for (const std::vector<ResourceConflict>* set : {&linear, &quadratic}) {
      for (const ResourceConflict& conflict : *set) {
        ++conflicts_seen;
        const auto it = std::find_if(model.cumulative_resources.begin(),
                                     model.cumulative_resources.end(),
                                     [&](const CumulativeResource& r) { return r.name == conflict.resource; });
        ASSERT_NE(it, model.cumulative_resources.end()) << "seed " << seed;
        const std::set<ActivityId> activities = ConflictActivities(conflict);
        ASSERT_GE(activities.size(), 2u);
        EXPECT_EQ(conflict.options.size(), activities.size() * (activities.size() - 1));
        Time latest_start = 0;
        Time earliest_end = kNoBound;
        for (ActivityId a : activities) {
          latest_start = std::max(latest_start, pos.lb(StartOf(a)));
          earliest_end = std::min(earliest_end, pos.lb(EndOf(a)));
        }
        EXPECT_LT(latest_start, earliest_end) << "seed " << seed << ": the set does not overlap";
        EXPECT_GT(Demand(*it, activities), it->capacity) << "seed " << seed;
        for (ActivityId drop : activities) {
          std::set<ActivityId> rest = activities;
          rest.erase(drop);
          EXPECT_LE(Demand(*it, rest), it->capacity) << "seed " << seed << ": not minimal";
        }
      }
    }
    const auto linear_sets = ConflictSets(linear);
    const auto quadratic_sets = ConflictSets(quadratic);
    EXPECT_TRUE(std::includes(quadratic_sets.begin(), quadratic_sets.end(), linear_sets.begin(),
                              linear_sets.end()))
        << "seed " << seed;
    // A profile over capacity somewhere has a conflict, with either sampling.
    EXPECT_EQ(linear.empty(), quadratic.empty()) << "seed " << seed;
  }
  EXPECT_GT(conflicts_seen, 300);
}

// ESTA with either sampling levels every random profile (releases only, so no dead
// end is possible), and the result passes the validator with no conflict left.
TEST(EstaProperty, LevelsRandomProfiles) {
  for (uint64_t seed = 1; seed <= 300; ++seed) {
    const Model model = MakeRandomProfile(seed);
    for (McsSampling sampling : {McsSampling::kLinear, McsSampling::kQuadratic}) {
      PartialOrderSchedule pos = MakeSchedule(model);
      EstaOptions options;
      options.sampling = sampling;
      const EstaResult result = RunEsta(pos, options, nullptr);
      ASSERT_TRUE(result.solved) << "seed " << seed << ": " << result.dead_end;
      EXPECT_EQ(result.steps, pos.num_posted());
      EXPECT_TRUE(CalcResourceConflicts(pos, sampling).empty()) << "seed " << seed;
      const ValidationReport report = ValidateSchedule(model, pos.EarliestSchedule());
      EXPECT_TRUE(report.valid) << "seed " << seed << "\n" << Describe(report);
    }
  }
}

// The randomized pass is a function of its generator's seed.
TEST(EstaProperty, RandomizedPassIsDeterministic) {
  for (uint64_t seed = 1; seed <= 50; ++seed) {
    const Model model = MakeRandomProfile(seed);
    EstaOptions options;
    options.randomization = 0.5;
    PartialOrderSchedule first = MakeSchedule(model);
    PartialOrderSchedule second = MakeSchedule(model);
    Prng prng1(seed);
    Prng prng2(seed);
    ASSERT_TRUE(RunEsta(first, options, &prng1).solved);
    ASSERT_TRUE(RunEsta(second, options, &prng2).solved);
    EXPECT_EQ(first.EarliestSchedule().start, second.EarliestSchedule().start) << "seed " << seed;
    EXPECT_TRUE(ValidateSchedule(model, first.EarliestSchedule()).valid) << "seed " << seed;
  }
}

// A job shop with setup times drawn from `seed`: 2-3 machines, 4-9 jobs of 1-3
// operations, setups by class as distances on a line (so the triangle inequality
// holds), release times, and now and then a maximal lag between two operations of a job.
Model MakeRandomSetupShop(uint64_t seed) {
  Prng prng(Prng::DeriveSeed(seed, 77));
  Model model;
  model.name = "setup-shop";
  const int machines = static_cast<int>(prng.UniformInt(2, 3));
  const int classes = static_cast<int>(prng.UniformInt(1, 4));
  std::vector<Time> place(static_cast<size_t>(classes));
  for (Time& x : place) x = prng.UniformInt(0, 12);
  model.unary_resources.resize(static_cast<size_t>(machines));
  for (int m = 0; m < machines; ++m) {
    UnaryResource& r = model.unary_resources[static_cast<size_t>(m)];
    r.name = "m" + std::to_string(m);
    r.setup_matrix.assign(static_cast<size_t>(classes), std::vector<Time>(static_cast<size_t>(classes)));
    for (int a = 0; a < classes; ++a) {
      for (int b = 0; b < classes; ++b) {
        r.setup_matrix[static_cast<size_t>(a)][static_cast<size_t>(b)] =
            std::abs(place[static_cast<size_t>(a)] - place[static_cast<size_t>(b)]);
      }
    }
  }
  const int jobs = static_cast<int>(prng.UniformInt(4, 9));
  for (int j = 0; j < jobs; ++j) {
    const int ops = static_cast<int>(prng.UniformInt(1, 3));
    ActivityId previous = -1;
    for (int o = 0; o < ops; ++o) {
      const ActivityId a = model.AddActivity("j" + std::to_string(j) + "." + std::to_string(o),
                                             prng.UniformInt(1, 9));
      UnaryResource& r = model.unary_resources[static_cast<size_t>(prng.UniformInt(0, machines - 1))];
      r.activities.push_back(a);
      r.setup_class.push_back(static_cast<int>(prng.UniformInt(0, classes - 1)));
      if (previous < 0) {
        model.AddPrecedence(kOrigin, StartOf(a), prng.UniformInt(0, 15));
      } else if (prng.Bernoulli(0.2)) {
        model.AddConstraint(EndOf(previous), StartOf(a), 0, prng.UniformInt(20, 60));
      } else {
        model.AddPrecedence(EndOf(previous), StartOf(a));
      }
      previous = a;
    }
  }
  model.horizon = 400;
  return model;
}

// ESTA's choice written as a full scan over CalcResourceConflicts: the first conflict of
// least rank (a single feasible ordering first, then the least of each conflict's
// largest slack), resolved by its feasible ordering of most slack that posts. Returns
// the precedences posted, in order; `solved` says whether it levelled every conflict.
std::vector<Precedence> RunFullScanEsta(PartialOrderSchedule& pos, bool* solved) {
  auto slack = [&](const Precedence& p) { return pos.ub(p.to) - pos.lb(p.from) - p.lag; };
  std::vector<Precedence> posted;
  for (;;) {
    const std::vector<ResourceConflict> conflicts = CalcResourceConflicts(pos, McsSampling::kLinear);
    if (conflicts.empty()) {
      *solved = true;
      return posted;
    }
    size_t chosen = 0;
    Time chosen_rank = 0;
    for (size_t c = 0; c < conflicts.size(); ++c) {
      Time best = std::numeric_limits<Time>::min();
      int feasible = 0;
      for (const Precedence& p : conflicts[c].options) {
        best = std::max(best, slack(p));
        feasible += slack(p) >= 0;
      }
      const Time rank = feasible == 1 ? std::numeric_limits<Time>::min() : best;
      if (c == 0 || rank < chosen_rank) {
        chosen = c;
        chosen_rank = rank;
      }
    }
    std::vector<std::pair<Time, size_t>> ranked;
    const std::vector<Precedence>& options = conflicts[chosen].options;
    for (size_t o = 0; o < options.size(); ++o) {
      if (slack(options[o]) >= 0) ranked.push_back({-slack(options[o]), o});
    }
    std::sort(ranked.begin(), ranked.end());
    bool any = false;
    for (const auto& [negative_slack, o] : ranked) {
      if (!pos.Post(options[o])) continue;
      posted.push_back(options[o]);
      any = true;
      break;
    }
    if (!any) {
      *solved = false;
      return posted;
    }
  }
}

// RunEsta and RunFullScanEsta on `model`: the same precedences in the same order, and
// the same outcome. Adds the precedences posted to `steps`; true when it levelled.
bool ExpectPassPostsWhatAFullScanChooses(const Model& model, uint64_t seed, int64_t& steps) {
  StatusOr<PartialOrderSchedule> made = PartialOrderSchedule::Make(model);
  if (!made.ok()) return false;
  PartialOrderSchedule reference = *made;
  PartialOrderSchedule pass = *made;
  bool solved = false;
  const std::vector<Precedence> expected = RunFullScanEsta(reference, &solved);
  const EstaResult result = RunEsta(pass, EstaOptions(), nullptr);
  EXPECT_EQ(result.solved, solved) << "seed " << seed << ": " << result.dead_end;
  const std::vector<Precedence> got = pass.AllPosted();
  EXPECT_EQ(got.size(), expected.size()) << "seed " << seed;
  for (size_t k = 0; k < std::min(got.size(), expected.size()); ++k) {
    EXPECT_EQ(got[k].from, expected[k].from) << "seed " << seed << ", precedence " << k;
    EXPECT_EQ(got[k].to, expected[k].to) << "seed " << seed << ", precedence " << k;
    EXPECT_EQ(got[k].lag, expected[k].lag) << "seed " << seed << ", precedence " << k;
  }
  steps += static_cast<int64_t>(got.size());
  if (solved) {
    EXPECT_TRUE(ValidateSchedule(model, pass.EarliestSchedule()).valid) << "seed " << seed;
  }
  return solved;
}

// The pass keeps each unary resource's conflicts from step to step instead of scanning
// them all; it must post exactly what a full scan chooses, in the same order.
TEST(EstaProperty, PassPostsWhatAFullScanChooses) {
  int dead_ends = 0;
  int64_t steps = 0;
  for (uint64_t seed = 1; seed <= 300; ++seed) {
    dead_ends += !ExpectPassPostsWhatAFullScanChooses(MakeRandomSetupShop(seed), seed, steps);
  }
  // The family reaches both outcomes and takes real steps.
  EXPECT_GT(dead_ends, 0);
  EXPECT_LT(dead_ends, 300);
  EXPECT_GT(steps, 1000);
}

// The pass ranks each Minimal Critical Set from its members' bounds and lays out the
// options of the ones it keeps only; the full scan ranks every listed set's options.
TEST(EstaProperty, PassPostsWhatAFullScanChoosesOnProfiles) {
  int64_t steps = 0;
  int solved = 0;
  for (uint64_t seed = 1; seed <= 300; ++seed) {
    solved += ExpectPassPostsWhatAFullScanChooses(MakeRandomProfile(seed), seed, steps);
  }
  // Without maximal lags every profile levels; the family takes real steps (2295).
  EXPECT_EQ(solved, 300);
  EXPECT_GT(steps, 2000);
}

// The default pass and one with `reference` options, each on a copy of `pos`: the same
// outcome, and the same precedences in the same order. Returns the default pass's result.
EstaResult ExpectSamePass(const PartialOrderSchedule& pos, const EstaOptions& reference, const std::string& label) {
  PartialOrderSchedule got_pos = pos;
  PartialOrderSchedule expected_pos = pos;
  const EstaResult a = RunEsta(got_pos, EstaOptions(), nullptr);
  const EstaResult b = RunEsta(expected_pos, reference, nullptr);
  EXPECT_EQ(a.solved, b.solved) << label;
  EXPECT_EQ(a.dead_end, b.dead_end) << label;
  const std::vector<Precedence> got = got_pos.AllPosted();
  const std::vector<Precedence> expected = expected_pos.AllPosted();
  const auto differs = std::mismatch(got.begin(), got.end(), expected.begin(), expected.end());
  EXPECT_TRUE(differs.first == got.end() && differs.second == expected.end())
      << label << ": precedence " << (differs.first - got.begin()) << " differs (" << got.size() << " against "
      << expected.size() << " posted)";
  return a;
}

// The rover's capacity in the robot family below: 1-4, or as many holders as jobs or
// one fewer (where CalcCapacityMayBind clears the capacity, or just cannot).
enum class FamilyCapacity { kSmall, kNearJobs };
struct FamilyCounts {
  int64_t steps = 0;
  int solved = 0;
  int dead_ends = 0;
};

// Random one-rover robot problems (3-12 jobs, 1-4 operations, half with energy), each
// levelled at its own horizon and at 9/10 of the makespan a reference pass reaches
// (where orderings are forced and passes dead-end): the default pass and one with
// `reference` options must post the same precedences, in the same order, with the
// same outcome.
FamilyCounts ExpectDefaultPassPostsWhatReferencePosts(const EstaOptions& reference,
                                                      FamilyCapacity capacity = FamilyCapacity::kSmall) {
  FamilyCounts counts;
  for (uint64_t seed = 1; seed <= 150; ++seed) {
    Prng prng(Prng::DeriveSeed(seed, 19));
    fleet_test::RandomFleetOptions options;
    options.energy = prng.Bernoulli(0.5);
    const int jobs = static_cast<int>(prng.UniformInt(3, 12));
    RobotProblem problem = fleet_test::MakeRandomProblem(seed, 1, jobs, static_cast<int>(prng.UniformInt(1, 4)), options);
    problem.rovers[0].capacity = capacity == FamilyCapacity::kSmall ? static_cast<int>(prng.UniformInt(1, 4))
                                                                    : jobs - static_cast<int>(seed % 2);
    const StatusOr<RobotModel> robot = CompileRobotProblem(problem);
    if (!robot.ok()) {
      ADD_FAILURE() << robot.status().message();
      return counts;
    }
    if (capacity == FamilyCapacity::kNearJobs) {
      // Each job's legs follow each other: a holder per job is never short.
      EXPECT_EQ(CalcCapacityMayBind(robot->model), std::vector<bool>{seed % 2 == 1}) << "seed " << seed;
    }
    const StatusOr<PartialOrderSchedule> made = PartialOrderSchedule::Make(robot->model);
    if (!made.ok()) {
      ADD_FAILURE() << made.status().message();
      return counts;
    }
    for (bool tight : {false, true}) {
      PartialOrderSchedule pos = *made;
      if (tight) {
        PartialOrderSchedule first = *made;
        if (!RunEsta(first, reference, nullptr).solved) continue;
        if (!pos.TightenHorizon(first.CalcMakespan() * 9 / 10)) continue;
      }
      const EstaResult a =
          ExpectSamePass(pos, reference, "seed " + std::to_string(seed) + (tight ? ", tight" : ""));
      if (::testing::Test::HasFailure()) return counts;
      counts.steps += a.steps;
      counts.solved += a.solved;
      counts.dead_ends += !a.solved;
    }
  }
  return counts;
}

// The family takes real steps and reaches both outcomes (measured with capacities
// 1-4: 36965 precedences, 144 levelled, 149 dead ends).
void ExpectRealFamily(const FamilyCounts& counts, int64_t least_steps = 30000) {
  EXPECT_GT(counts.steps, least_steps);
  EXPECT_GT(counts.solved, 120);
  EXPECT_GT(counts.dead_ends, 100);
}

// Random profiles (MakeRandomProfile, seeds 1-300), each changed by `vary(model, prng)`
// (a generator of its own for each seed, from `stream`), through the default pass and
// one with `reference` options (ExpectSamePass). Returns the precedences posted.
template <typename Vary>
int64_t ExpectSameProfilePasses(const EstaOptions& reference, uint64_t stream, Vary vary) {
  int64_t steps = 0;
  for (uint64_t seed = 1; seed <= 300; ++seed) {
    Model model = MakeRandomProfile(seed);
    Prng prng(Prng::DeriveSeed(seed, stream));
    vary(model, prng);
    const StatusOr<PartialOrderSchedule> made = PartialOrderSchedule::Make(model);
    if (!made.ok()) continue;
    steps += ExpectSamePass(*made, reference, "profile seed " + std::to_string(seed)).steps;
  }
  return steps;
}

// The pass keeps each cumulative profile's peaks from step to step and sweeps again
// only from where a use moved (EstaOptions::reuse_sweeps); sweeping every profile from
// scratch at every step must post the same precedences, in the same order. Robot models
// exercise both rankings that reuse a sweep: the most urgent conflict and the lookahead's
// probe for a set with no feasible ordering after each arm ordering.
TEST(EstaProperty, ReusedSweepsPostWhatSweepsFromScratchPost) {
  EstaOptions from_scratch;
  from_scratch.reuse_sweeps = false;
  // A sweep that resumes after a use's end moved, as if only its start counted, fails it.
  ExpectRealFamily(ExpectDefaultPassPostsWhatReferencePosts(from_scratch));
  // Uses that hold nothing (no amount, or no length) are in the sweep's orders but
  // never in a peak: random profiles with one of each on every resource (a sweep that
  // lost the holding uses before the earliest move fails here, at seed 1).
  const int64_t profile_steps = ExpectSameProfilePasses(from_scratch, 31, [](Model& model, Prng& prng) {
    const ActivityId instant = model.AddActivity("instant", 0);
    model.AddPrecedence(kOrigin, StartOf(instant), prng.UniformInt(0, 8));
    for (CumulativeResource& r : model.cumulative_resources) {
      r.uses.push_back({StartOf(instant), EndOf(instant), 1, ""});
      const ActivityId a = static_cast<ActivityId>(prng.UniformInt(0, static_cast<int64_t>(model.activities.size()) - 2));
      r.uses.push_back({StartOf(a), EndOf(a), 0, ""});
    }
  });
  EXPECT_GT(profile_steps, 2000);  // measured: 2295
}

// Steps with a capacity conflict skip the unary rows when no unary ordering can be
// forced, and stop the capacity sweep at its first conflict when no capacity conflict
// can be forced either (EstaOptions::skip_unforced_rows); ranking every row and
// sweeping every profile at every step must post the same precedences, in the same
// order. Either check taken as always false fails it.
TEST(EstaProperty, SkippedRowsPostWhatRankedRowsPost) {
  EstaOptions every_row;
  every_row.skip_unforced_rows = false;
  ExpectRealFamily(ExpectDefaultPassPostsWhatReferencePosts(every_row));
  // In robot models a capacity conflict can be forced only where an arm ordering can
  // (the legs begin and end at arm activities), so profiles with deadlines beside a
  // free unary resource check the capacity side: random profiles of capacity 2-5 whose
  // activities must end by a deadline, and a machine of two activities free until the
  // horizon (the capacity check taken as always false fails here, at seed 7).
  const int64_t profile_steps = ExpectSameProfilePasses(every_row, 29, [](Model& model, Prng& prng) {
    for (ActivityId a = 0; a < static_cast<ActivityId>(model.activities.size()); ++a) {
      model.AddConstraint(kOrigin, EndOf(a), 0, model.activities[static_cast<size_t>(a)].duration + prng.UniformInt(4, 16));
    }
    for (CumulativeResource& r : model.cumulative_resources) r.capacity = std::max<int64_t>(r.capacity, 2);
    UnaryResource machine{"m", {}, {}, {}, {}};
    for (int k = 0; k < 2; ++k) machine.activities.push_back(model.AddActivity("m" + std::to_string(k), 3));
    model.unary_resources.push_back(machine);
    model.horizon = 400;
  });
  EXPECT_GT(profile_steps, 1000);  // measured: 1455
}

// A rover with as many holders as jobs never fills them (CalcCapacityMayBind), so the
// pass does not sweep its capacity (EstaOptions::skip_unbinding_resources); sweeping it
// at every step must post the same precedences, in the same order. With one holder
// fewer the capacity binds: a proof claimed there would skip its conflicts.
TEST(EstaProperty, UnbindingCapacityPostsWhatSweptCapacityPosts) {
  EstaOptions swept;
  swept.skip_unbinding_resources = false;
  // Measured: 68019 precedences, 152 levelled, 147 dead ends.
  ExpectRealFamily(ExpectDefaultPassPostsWhatReferencePosts(swept, FamilyCapacity::kNearJobs), 50000);
}

// The proof follows the model's own orderings, either way a constraint states them,
// and sums the largest amount of each chain.
TEST(EstaCapacity, UsesInChainsNeverBind) {
  Model model;
  const ActivityId a = model.AddActivity("a", 5);
  const ActivityId b = model.AddActivity("b", 5);
  const ActivityId c = model.AddActivity("c", 5);
  model.cumulative_resources.push_back({"r", 1, {{StartOf(a), EndOf(a), 1, ""}, {StartOf(b), EndOf(b), 1, ""}}});
  EXPECT_EQ(CalcCapacityMayBind(model), std::vector<bool>{true});  // a and b may overlap
  model.AddPrecedence(EndOf(a), StartOf(b), 0);
  EXPECT_EQ(CalcCapacityMayBind(model), std::vector<bool>{false});
  // c after b through a maximum lag (b ends at most 0 after c starts), with 2 units:
  // one chain of largest amount 2.
  model.cumulative_resources[0].uses.push_back({StartOf(c), EndOf(c), 2, ""});
  model.AddConstraint(StartOf(c), EndOf(b), -kNoBound, 0);
  EXPECT_EQ(CalcCapacityMayBind(model), std::vector<bool>{true});
  model.cumulative_resources[0].capacity = 2;
  EXPECT_EQ(CalcCapacityMayBind(model), std::vector<bool>{false});
  // A negative minimum lag does not order: c may start before b ends.
  model.constraints.back() = {EndOf(b), StartOf(c), -1, kNoBound};
  EXPECT_EQ(CalcCapacityMayBind(model), std::vector<bool>{true});
}

// The step limit stops a pass and says so.
TEST(EstaLimits, StepLimitStopsThePass) {
  const Model model = MakePoolModel(1, {1, 1, 1, 1}, 2);
  PartialOrderSchedule pos = MakeSchedule(model);
  EstaOptions options;
  options.max_steps = 1;
  const EstaResult result = RunEsta(pos, options, nullptr);
  EXPECT_FALSE(result.solved);
  EXPECT_EQ(result.steps, 1);
  EXPECT_EQ(result.dead_end, "the step limit of one pass was reached");
}

}  // namespace
}  // namespace roverloop::core
