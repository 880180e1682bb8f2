#include "core/tabu_search.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

#include "core/benchmark_readers.h"
#include "core/model.h"
#include "core/random.h"
#include "core/validator.h"

namespace roverloop::core {
namespace {

// A random job shop: every job visits every machine once in a random order, with
// durations in [1, max_duration]. With setups, the operations get a random class of
// `num_classes`, the classes lie at random points of a line and the setup between two
// classes is their distance (so the triangle inequality holds), the initial setup of a
// class its distance from a random origin.
Model MakeRandomJobShop(Prng& prng, int jobs, int machines, Time max_duration, bool setups,
                        int num_classes = 3) {
  JobShopInstance instance;
  instance.name = "random";
  instance.num_machines = machines;
  if (setups) {
    std::vector<Time> place(static_cast<size_t>(num_classes));
    for (Time& x : place) x = prng.UniformInt(0, 8);
    const Time origin = prng.UniformInt(0, 8);
    instance.setup_matrix.assign(place.size(), std::vector<Time>(place.size(), 0));
    for (size_t f = 0; f < place.size(); ++f) {
      for (size_t g = 0; g < place.size(); ++g) {
        instance.setup_matrix[f][g] = std::abs(place[f] - place[g]);
      }
      instance.initial_setup.push_back(std::abs(place[f] - origin));
    }
  }
  for (int j = 0; j < jobs; ++j) {
    std::vector<int> route(static_cast<size_t>(machines));
    for (int m = 0; m < machines; ++m) route[m] = m;
    for (int m = machines - 1; m > 0; --m) {
      std::swap(route[m], route[static_cast<size_t>(prng.UniformInt(0, m))]);
    }
    std::vector<JobShopOperation> job;
    for (int m : route) {
      JobShopOperation op;
      op.machine = m;
      op.duration = prng.UniformInt(1, max_duration);
      op.setup_family = setups ? static_cast<int>(prng.UniformInt(0, num_classes - 1)) : -1;
      job.push_back(op);
    }
    instance.jobs.push_back(job);
  }
  return MakeJobShopModel(instance);
}

// The largest setup time and initial setup of `model` (0 without setups).
Time MaxSetup(const Model& model) {
  Time largest = 0;
  for (const UnaryResource& r : model.unary_resources) {
    for (const std::vector<Time>& row : r.setup_matrix) {
      for (Time s : row) largest = std::max(largest, s);
    }
    for (Time s : r.initial_setup) largest = std::max(largest, s);
  }
  return largest;
}

// A poor but valid schedule: the activities one after another in id order (a
// topological order of the lags in every model built here), `gap` apart, the first
// at `gap`. Valid when gap >= every setup, initial setup and lag.
Schedule MakeSerialSchedule(const Model& model, Time gap) {
  Schedule schedule;
  Time t = gap;
  for (const Activity& a : model.activities) {
    schedule.start.push_back(t);
    t += a.duration + gap;
  }
  schedule.makespan = CalcMakespan(model, schedule.start);
  return schedule;
}

// The earliest-start makespan of the given machine sequences of a model whose lags are
// all end-to-start (a job shop), or -1 when the sequences make a cycle. By relaxation
// of every arc until nothing changes (Bellman-Ford), independent of the search.
Time CalcSequenceMakespan(const Model& model, const std::vector<std::vector<ActivityId>>& seqs) {
  const size_t n = model.activities.size();
  std::vector<Time> start(n, 0);
  for (size_t r = 0; r < seqs.size(); ++r) {
    const UnaryResource& resource = model.unary_resources[r];
    if (!resource.has_setups() || resource.initial_setup.empty()) continue;
    for (size_t i = 0; i < resource.activities.size(); ++i) {
      const ActivityId a = resource.activities[i];
      start[a] = std::max(start[a], resource.initial_setup[resource.setup_class[i]]);
    }
  }
  auto class_of = [&](size_t r, ActivityId a) {
    const UnaryResource& resource = model.unary_resources[r];
    const auto it = std::find(resource.activities.begin(), resource.activities.end(), a);
    return resource.setup_class[static_cast<size_t>(it - resource.activities.begin())];
  };
  for (size_t round = 0; round <= n + 1; ++round) {
    bool changed = false;
    for (const TemporalConstraint& c : model.constraints) {
      const ActivityId a = ActivityOf(c.from);
      const ActivityId b = ActivityOf(c.to);
      const Time need = start[a] + model.activities[a].duration + c.lo;
      if (start[b] < need) {
        start[b] = need;
        changed = true;
      }
    }
    for (size_t r = 0; r < seqs.size(); ++r) {
      const UnaryResource& resource = model.unary_resources[r];
      for (size_t i = 1; i < seqs[r].size(); ++i) {
        const ActivityId x = seqs[r][i - 1];
        const ActivityId y = seqs[r][i];
        Time setup = 0;
        if (resource.has_setups()) {
          setup = resource.setup_matrix[class_of(r, x)][class_of(r, y)];
        }
        const Time need = start[x] + model.activities[x].duration + setup;
        if (start[y] < need) {
          start[y] = need;
          changed = true;
        }
      }
    }
    if (!changed) return CalcMakespan(model, start);
  }
  return -1;
}

// The optimal makespan of a small job shop, by trying every permutation of every machine.
Time CalcOptimumByBruteForce(const Model& model) {
  std::vector<std::vector<ActivityId>> seqs;
  for (const UnaryResource& r : model.unary_resources) {
    std::vector<ActivityId> seq = r.activities;
    std::sort(seq.begin(), seq.end());
    seqs.push_back(seq);
  }
  Time best = -1;
  // An odometer over the machines' permutations.
  while (true) {
    const Time makespan = CalcSequenceMakespan(model, seqs);
    if (makespan >= 0 && (best < 0 || makespan < best)) best = makespan;
    size_t r = 0;
    while (r < seqs.size() && !std::next_permutation(seqs[r].begin(), seqs[r].end())) ++r;
    if (r == seqs.size()) break;
  }
  return best;
}

void ExpectValid(const Model& model, const Schedule& schedule) {
  const ValidationReport report = ValidateSchedule(model, schedule);
  EXPECT_TRUE(report.valid) << (report.violations.empty() ? std::string()
                                                          : report.violations[0].message);
  EXPECT_EQ(report.makespan, schedule.makespan);
}

TEST(TabuSearchIsSequencingModelTest, AcceptsJobShopsWithAndWithoutSetups) {
  Prng prng(7);
  EXPECT_TRUE(IsSequencingModel(MakeRandomJobShop(prng, 4, 3, 9, false)));
  EXPECT_TRUE(IsSequencingModel(MakeRandomJobShop(prng, 4, 3, 9, true)));
  EXPECT_TRUE(IsSequencingModel(Model{}));
}

TEST(TabuSearchIsSequencingModelTest, AcceptsMinimumLagsBetweenAnyPoints) {
  Model model;
  const ActivityId a = model.AddActivity("a", 3);
  const ActivityId b = model.AddActivity("b", 5);
  model.AddPrecedence(StartOf(a), StartOf(b), 1);
  model.AddPrecedence(EndOf(a), EndOf(b), 0);
  model.AddPrecedence(kOrigin, StartOf(a), 2);
  model.AddPrecedence(StartOf(a), EndOf(a), 3);  // implied by the duration
  model.unary_resources.push_back({"m", {a, b}, {}, {}, {}});
  EXPECT_TRUE(IsSequencingModel(model));
}

TEST(TabuSearchIsSequencingModelTest, RejectsWhatItCannotSequence) {
  Prng prng(8);
  const Model base = MakeRandomJobShop(prng, 3, 3, 9, false);
  {
    Model model = base;
    CumulativeResource crane;
    crane.name = "crane";
    crane.uses.push_back({StartOf(0), EndOf(0), 1, ""});
    model.cumulative_resources.push_back(crane);
    EXPECT_FALSE(IsSequencingModel(model)) << "cumulative resource";
  }
  {
    Model model = base;
    Reservoir battery;
    battery.name = "battery";
    model.reservoirs.push_back(battery);
    EXPECT_FALSE(IsSequencingModel(model)) << "reservoir";
  }
  {
    Model model = base;
    model.AddConstraint(StartOf(0), StartOf(1), 0, 10);
    EXPECT_FALSE(IsSequencingModel(model)) << "maximum lag";
  }
  {
    Model model = base;
    model.AddPrecedence(StartOf(0), StartOf(4), -1);
    EXPECT_FALSE(IsSequencingModel(model)) << "negative lag";
  }
  {
    Model model = base;
    model.AddPrecedence(EndOf(2), StartOf(0), 0);  // closes the cycle of job 0
    EXPECT_FALSE(IsSequencingModel(model)) << "cyclic lags";
  }
  {
    Model model = base;
    model.AddPrecedence(StartOf(0), EndOf(0), 10);  // more than the duration 1..9
    EXPECT_FALSE(IsSequencingModel(model)) << "lag onto itself beyond the duration";
  }
  {
    Model model = base;
    model.AddPrecedence(StartOf(0), kOrigin, 0);
    EXPECT_FALSE(IsSequencingModel(model)) << "lag into the origin";
  }
  {
    Model model = base;
    model.unary_resources[1].activities.push_back(model.unary_resources[0].activities[0]);
    EXPECT_FALSE(IsSequencingModel(model)) << "activity on two resources";
  }
  {
    Model model = MakeRandomJobShop(prng, 3, 3, 9, true);
    model.unary_resources[0].setup_class[0] = 7;
    EXPECT_FALSE(IsSequencingModel(model)) << "setup class out of range";
  }
}

TEST(TabuSearchTest, ReachesTheBruteForceOptimumOfTinyJobShops) {
  for (int instance = 0; instance < 24; ++instance) {
    Prng prng(Prng::DeriveSeed(100, static_cast<uint64_t>(instance)));
    const bool setups = instance % 2 == 1;
    const int jobs = instance < 12 ? 3 : 4;
    const Model model = MakeRandomJobShop(prng, jobs, 3, 9, setups, 2);
    const Time optimum = CalcOptimumByBruteForce(model);
    const Schedule initial = MakeSerialSchedule(model, MaxSetup(model));
    TabuSearchOptions options;
    options.seed = static_cast<uint64_t>(instance);
    options.max_iterations = 20000;
    const TabuSearchResult result = RunTabuSearch(model, initial, options);
    EXPECT_EQ(result.schedule.makespan, optimum)
        << "instance " << instance << " (" << jobs << "x3" << (setups ? ", setups" : "") << ")";
    ExpectValid(model, result.schedule);
  }
}

TEST(TabuSearchTest, ReturnsValidSchedulesNoWorseThanTheInitialOne) {
  for (int instance = 0; instance < 60; ++instance) {
    Prng prng(Prng::DeriveSeed(200, static_cast<uint64_t>(instance)));
    const int jobs = static_cast<int>(prng.UniformInt(1, 8));
    const int machines = static_cast<int>(prng.UniformInt(1, 6));
    Model model = MakeRandomJobShop(prng, jobs, machines, 20, instance % 3 == 0, 4);
    // Extra lags between any points, forward in id order so that they stay acyclic.
    const int n = static_cast<int>(model.activities.size());
    for (int k = 0; k < n / 2; ++k) {
      const ActivityId a = static_cast<ActivityId>(prng.UniformInt(0, n - 1));
      const ActivityId b = static_cast<ActivityId>(prng.UniformInt(0, n - 1));
      if (a >= b) continue;
      const PointId from = prng.Bernoulli(0.5) ? StartOf(a) : EndOf(a);
      const PointId to = prng.Bernoulli(0.5) ? StartOf(b) : EndOf(b);
      model.AddPrecedence(from, to, prng.UniformInt(0, 10));
    }
    if (prng.Bernoulli(0.3)) model.AddPrecedence(kOrigin, StartOf(0), prng.UniformInt(0, 15));
    ASSERT_TRUE(IsSequencingModel(model));
    const Schedule initial = MakeSerialSchedule(model, std::max<Time>(15, MaxSetup(model)));
    ASSERT_TRUE(ValidateSchedule(model, initial).valid);
    TabuSearchOptions options;
    options.seed = static_cast<uint64_t>(instance);
    options.max_iterations = 3000;
    const TabuSearchResult result = RunTabuSearch(model, initial, options);
    ExpectValid(model, result.schedule);
    EXPECT_LE(result.schedule.makespan, initial.makespan);
    EXPECT_LE(result.iteration_of_best, result.iterations);
  }
}

TEST(TabuSearchTest, SameSeedSameResult) {
  Prng prng(300);
  const Model model = MakeRandomJobShop(prng, 10, 6, 30, true);
  const Schedule initial = MakeSerialSchedule(model, MaxSetup(model));
  TabuSearchOptions options;
  options.seed = 5;
  options.max_iterations = 5000;
  const TabuSearchResult first = RunTabuSearch(model, initial, options);
  const TabuSearchResult second = RunTabuSearch(model, initial, options);
  EXPECT_EQ(first.schedule.start, second.schedule.start);
  EXPECT_EQ(first.schedule.makespan, second.schedule.makespan);
  EXPECT_EQ(first.iterations, second.iterations);
  EXPECT_EQ(first.iteration_of_best, second.iteration_of_best);
  EXPECT_EQ(first.iterations, 5000);
}

TEST(TabuSearchTest, StopsAtTheTargetAndAtTheStallLimit) {
  Prng prng(400);
  const Model model = MakeRandomJobShop(prng, 8, 5, 30, false);
  const Schedule initial = MakeSerialSchedule(model, 0);
  TabuSearchOptions options;
  options.target_makespan = initial.makespan - 1;
  const TabuSearchResult reached = RunTabuSearch(model, initial, options);
  EXPECT_LE(reached.schedule.makespan, options.target_makespan);
  EXPECT_EQ(reached.iterations, reached.iteration_of_best);

  options.target_makespan = 0;
  options.max_stall = 200;
  const TabuSearchResult stalled = RunTabuSearch(model, initial, options);
  EXPECT_EQ(stalled.iterations, stalled.iteration_of_best + 200);
}

TEST(TabuSearchTest, KeepsAnOptimalSchedule) {
  // One job: the critical path is the job, no move exists and nothing changes.
  Prng prng(500);
  const Model model = MakeRandomJobShop(prng, 1, 4, 10, false);
  const Schedule initial = MakeSerialSchedule(model, 0);
  const TabuSearchResult result = RunTabuSearch(model, initial, TabuSearchOptions{});
  EXPECT_EQ(result.iterations, 0);
  EXPECT_EQ(result.schedule.start, initial.start);
}

// ft06 and ft10 of the OR-Library, from the poor schedule that runs the jobs one after
// another (ROVERLOOP_BENCHMARKS_DIR/jsp).
StatusOr<Model> LoadJobShop(const std::string& name) {
  const std::string path = std::string(ROVERLOOP_BENCHMARKS_DIR) + "/jsp/instances/" + name;
  if (!std::filesystem::exists(path)) return Status::Error("missing " + path);
  StatusOr<JobShopInstance> instance = ReadJobShop(path);
  if (!instance.ok()) return instance.status();
  return MakeJobShopModel(*instance);
}

TEST(TabuSearchBenchmarkTest, Ft06ReachesTheOptimumFromJobsInSequence) {
  StatusOr<Model> model = LoadJobShop("ft06");
  if (!model.ok()) GTEST_SKIP() << model.status().message();
  const Schedule initial = MakeSerialSchedule(*model, 0);
  TabuSearchOptions options;
  options.max_iterations = 20000;
  options.target_makespan = 55;
  const TabuSearchResult result = RunTabuSearch(*model, initial, options);
  EXPECT_EQ(result.schedule.makespan, 55);
  ExpectValid(*model, result.schedule);
}

TEST(TabuSearchBenchmarkTest, Ft10ReachesWithinTwoPercentOfTheOptimum) {
  StatusOr<Model> model = LoadJobShop("ft10");
  if (!model.ok()) GTEST_SKIP() << model.status().message();
  const Schedule initial = MakeSerialSchedule(*model, 0);
  TabuSearchOptions options;
  options.max_iterations = 100000;
  options.target_makespan = 951;
  const TabuSearchResult result = RunTabuSearch(*model, initial, options);
  EXPECT_LE(result.schedule.makespan, 951);
  ExpectValid(*model, result.schedule);
}

}  // namespace
}  // namespace roverloop::core
