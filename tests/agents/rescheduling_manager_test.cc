// The re-scheduling manager (agents/rescheduling_manager.h) on a hand model: two
// activities on one machine, then a fixed ghost that takes the machine away. A change
// the kept precedences absorb needs no repair; a conflict is repaired, locally or
// globally; a temporal inconsistency is an error.

#include "agents/rescheduling_manager.h"

#include <gtest/gtest.h>

#include <vector>

namespace roverloop::agents {
namespace {

using core::ActivityId;
using core::EndOf;
using core::kOrigin;
using core::StartOf;

// a (3) and b (4) on machine m, b after a by precedence.
core::Model TwoOnAMachine() {
  core::Model model;
  const ActivityId a = model.AddActivity("a", 3);
  const ActivityId b = model.AddActivity("b", 4);
  model.AddPrecedence(EndOf(a), StartOf(b));
  model.unary_resources.push_back({"m", {a, b}, {}, {}, {}});
  model.horizon = 100;
  return model;
}

// The same with a ghost fixed at [0, 20) on m: a and b can only run after it.
core::Model WithGhost() {
  core::Model model = TwoOnAMachine();
  const ActivityId ghost = model.AddActivity("ghost: breakdown", 20);
  model.AddConstraint(kOrigin, StartOf(ghost), 0, 0);
  model.unary_resources[0].activities.push_back(ghost);
  return model;
}

ReschedulingOptions Small(RepairStrategy strategy) {
  ReschedulingOptions options;
  options.strategy = strategy;
  options.plan_max_fail = 5;
  options.repair_max_fail = 5;
  options.repair_max_iterations = 20;
  return options;
}

TEST(ReschedulingManagerTest, PlansAndAbsorbsALongerDurationByPropagation) {
  ReschedulingManager manager(Small(RepairStrategy::kLocal), 2);
  ASSERT_TRUE(manager.Plan(TwoOnAMachine()).ok());
  EXPECT_EQ(manager.schedule().start, (std::vector<core::Time>{0, 3}));
  EXPECT_EQ(manager.mission_makespan(), 7);
  EXPECT_FALSE(manager.kept().empty());
  core::Model longer = TwoOnAMachine();
  longer.activities[0].duration = 5;
  const core::StatusOr<bool> absorbed = manager.Propagate(longer);
  ASSERT_TRUE(absorbed.ok());
  EXPECT_TRUE(*absorbed);
  EXPECT_EQ(manager.schedule().start, (std::vector<core::Time>{0, 5}));
  EXPECT_EQ(manager.mission_makespan(), 9);
}

TEST(ReschedulingManagerTest, AGhostOnTheMachineCallsForARepair) {
  for (RepairStrategy strategy : {RepairStrategy::kLocal, RepairStrategy::kGlobal}) {
    ReschedulingManager manager(Small(strategy), 2);
    ASSERT_TRUE(manager.Plan(TwoOnAMachine()).ok());
    const core::StatusOr<bool> absorbed = manager.Propagate(WithGhost());
    ASSERT_TRUE(absorbed.ok());
    EXPECT_FALSE(*absorbed) << "the ghost overlaps a and b";
    EXPECT_EQ(manager.schedule().start.size(), 2u) << "unchanged until repaired";
    const std::vector<RepairOutcome> repairs = manager.Repair(WithGhost(), 0, "breakdown of m");
    ASSERT_EQ(repairs.size(), 1u);
    const proto::RepairRecord& r = repairs[0].record;
    EXPECT_EQ(r.strategy(),
              strategy == RepairStrategy::kGlobal ? proto::RepairRecord::GLOBAL : proto::RepairRecord::LOCAL);
    EXPECT_EQ(r.cause(), "breakdown of m");
    EXPECT_TRUE(r.succeeded()) << r.failure();
    EXPECT_EQ(r.makespan_before(), 7);
    EXPECT_EQ(r.makespan_after(), 27) << "a [20, 23), b [23, 27): the ghost is not the mission's";
    EXPECT_EQ(manager.mission_makespan(), 27);
    EXPECT_EQ(manager.schedule().start[2], 0) << "the ghost stays where it is fixed";
  }
}

TEST(ReschedulingManagerTest, ATemporalInconsistencyIsAnError) {
  ReschedulingManager manager(Small(RepairStrategy::kLocal), 2);
  ASSERT_TRUE(manager.Plan(TwoOnAMachine()).ok());
  core::Model impossible = TwoOnAMachine();
  impossible.AddConstraint(kOrigin, StartOf(1), 0, 1);  // b by 1, but a takes 3 first
  EXPECT_FALSE(manager.Propagate(impossible).ok());
  ReschedulingManager fresh(Small(RepairStrategy::kLocal), 2);
  EXPECT_FALSE(fresh.Plan(impossible).ok());
}

}  // namespace
}  // namespace roverloop::agents
