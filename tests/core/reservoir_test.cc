// Recharge waits (core/reservoir.h): the ones recovered from a schedule hold on it, and
// every schedule that keeps its consumption order and the battery's floor satisfies them
// (checked against the validator's own level walk, CalcReservoirLevels).

#include "core/reservoir.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <string>
#include <vector>

#include "core/random.h"
#include "core/validator.h"

namespace roverloop::core {
namespace {

bool Holds(const Model& model, const Schedule& schedule, const Precedence& p) {
  return PointTime(model, schedule, p.to) - PointTime(model, schedule, p.from) >= p.lag;
}

bool KeepsTheFloor(const Model& model, const Schedule& schedule) {
  for (const Reservoir& r : model.reservoirs) {
    for (const ReservoirLevel& level : CalcReservoirLevels(model, r, schedule)) {
      if (level.level < r.floor) return false;
    }
  }
  return true;
}

// Five loads of 15 on a battery of 30 with its floor at 10, charged 1 a unit of time:
// a at 0 (15 left), b at 10 (10: 10 recharged since the origin, as needed), c at 25
// (10), d at 45 (full again at 40, 15 left), e at 55 (10: 10 recharged since d).
TEST(ReservoirWaits, AHandInstance) {
  Model model;
  for (const char* name : {"a", "b", "c", "d", "e"}) model.AddActivity(name, 1);
  Reservoir battery{"battery", 30, 10, 30, 1, {}, -1, {}, {}};
  for (ActivityId a = 0; a < 5; ++a) battery.consumptions.push_back({StartOf(a), 15, ""});
  model.reservoirs.push_back(battery);
  Schedule schedule;
  schedule.start = {0, 10, 25, 45, 55};
  ASSERT_TRUE(KeepsTheFloor(model, schedule));
  const std::vector<Precedence> waits = MakeReservoirPrecedences(model, schedule);
  ASSERT_EQ(waits.size(), 3u);
  EXPECT_EQ(waits[0].from, kOrigin);
  EXPECT_EQ(waits[0].to, StartOf(1));
  EXPECT_EQ(waits[0].lag, 10) << "30 used against the 20 above the floor: 10 to recharge";
  EXPECT_EQ(waits[1].from, kOrigin);
  EXPECT_EQ(waits[1].to, StartOf(2));
  EXPECT_EQ(waits[1].lag, 25);
  EXPECT_EQ(waits[2].from, StartOf(3)) << "full again just before d";
  EXPECT_EQ(waits[2].to, StartOf(4));
  EXPECT_EQ(waits[2].lag, 10);
  // One unit earlier, e would take the battery below its floor.
  schedule.start[4] = 54;
  EXPECT_FALSE(KeepsTheFloor(model, schedule));
  EXPECT_FALSE(Holds(model, schedule, waits[2]));
}

// An arm of n activities that pays its transports from the battery (by setup class) and
// loads and unloads that consume at their starts.
Model RandomArmModel(Prng& prng, int n) {
  Model model;
  const int classes = 3;
  UnaryResource arm;
  arm.name = "arm";
  arm.setup_matrix.assign(classes, std::vector<Time>(classes, 0));
  Reservoir battery;
  battery.name = "battery";
  battery.ceiling = prng.UniformInt(30, 60);
  battery.initial = prng.UniformInt(battery.ceiling / 2, battery.ceiling);
  battery.floor = prng.UniformInt(0, 10);
  battery.production_per_unit = prng.UniformInt(1, 2);
  battery.transition_resource = 0;
  battery.transition_energy.assign(classes, std::vector<int64_t>(classes, 0));
  for (int x = 0; x < classes; ++x) {
    battery.initial_transition.push_back(prng.UniformInt(0, 10));
    for (int y = 0; y < classes; ++y) battery.transition_energy[static_cast<size_t>(x)][static_cast<size_t>(y)] = prng.UniformInt(0, 20);
  }
  for (int i = 0; i < n; ++i) {
    const ActivityId a = model.AddActivity("a" + std::to_string(i), prng.UniformInt(1, 5));
    arm.activities.push_back(a);
    arm.setup_class.push_back(static_cast<int>(prng.UniformInt(0, classes - 1)));
    if (prng.UniformInt(0, 1) == 1) battery.consumptions.push_back({StartOf(a), prng.UniformInt(1, 12), ""});
  }
  model.unary_resources.push_back(arm);
  model.reservoirs.push_back(battery);
  return model;
}

// The arm's activities in `order`, one after the other with random gaps up to `gap`.
Schedule RandomSchedule(const Model& model, const std::vector<int>& order, Time gap, Prng& prng) {
  Schedule schedule;
  schedule.start.assign(model.activities.size(), 0);
  Time t = 0;
  for (int a : order) {
    t += prng.UniformInt(1, gap);  // strictly after the last end: the order is the same
    schedule.start[static_cast<size_t>(a)] = t;
    t += model.activities[static_cast<size_t>(a)].duration;
  }
  return schedule;
}

TEST(ReservoirWaits, HoldOnTheScheduleAndOnEveryOtherThatKeepsItsOrderAndTheFloor) {
  Prng prng(Prng::SeedFor(11, "reservoir-waits"));
  int instances = 0, waits_seen = 0, others_valid = 0, others_invalid = 0;
  for (int trial = 0; trial < 400; ++trial) {
    const Model model = RandomArmModel(prng, static_cast<int>(prng.UniformInt(2, 9)));
    std::vector<int> order(model.activities.size());
    for (size_t i = 0; i < order.size(); ++i) order[i] = static_cast<int>(i);
    for (size_t i = order.size(); i > 1; --i) {
      std::swap(order[i - 1], order[static_cast<size_t>(prng.UniformInt(0, static_cast<int64_t>(i) - 1))]);
    }
    const Schedule schedule = RandomSchedule(model, order, 30, prng);
    if (!KeepsTheFloor(model, schedule)) continue;
    ++instances;
    const std::vector<Precedence> waits = MakeReservoirPrecedences(model, schedule);
    waits_seen += static_cast<int>(waits.size());
    for (const Precedence& w : waits) {
      ASSERT_TRUE(Holds(model, schedule, w)) << "trial " << trial;
      EXPECT_GT(w.lag, 0);
    }
    for (int other = 0; other < 20; ++other) {
      const Schedule b = RandomSchedule(model, order, prng.UniformInt(3, 30), prng);
      if (!KeepsTheFloor(model, b)) {
        ++others_invalid;
        continue;
      }
      ++others_valid;
      for (const Precedence& w : waits) ASSERT_TRUE(Holds(model, b, w)) << "trial " << trial << ", other " << other;
    }
  }
  // The family exercises what it claims: schedules that recharge, and others of the same
  // order on both sides of the floor (measured: 361 instances, 244 waits, 5935 and 1285
  // others; with the level at a full base taken 2 below the ceiling, trial 16 fails).
  EXPECT_GT(instances, 300);
  EXPECT_GT(waits_seen, 200);
  EXPECT_GT(others_valid, 4000);
  EXPECT_GT(others_invalid, 1000);
}

}  // namespace
}  // namespace roverloop::core
