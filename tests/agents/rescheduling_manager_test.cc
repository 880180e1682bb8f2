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

// The kept precedences are reposted all at once; when the new facts contradict one,
// they are reposted one by one and only that one is dropped, for ESTA to re-level.
core::Model ThreeOnAMachine(bool b_started) {
  core::Model model;
  const ActivityId a = model.AddActivity("a", 3);
  const ActivityId b = model.AddActivity("b", 4);
  const ActivityId c = model.AddActivity("c", 2);
  if (b_started) {
    model.AddConstraint(kOrigin, StartOf(b), 0, 0);
  } else {
    model.AddPrecedence(kOrigin, StartOf(b), 2);  // b cannot go first: a, b, then c
    model.AddPrecedence(kOrigin, StartOf(c), 8);
  }
  model.unary_resources.push_back({"m", {a, b, c}, {}, {}, {}});
  model.horizon = 100;
  return model;
}

TEST(ReschedulingManagerTest, AKeptPrecedenceTheFactsContradictIsDropped) {
  ReschedulingManager manager(Small(RepairStrategy::kLocal), 3);
  ASSERT_TRUE(manager.Plan(ThreeOnAMachine(false)).ok());
  ASSERT_EQ(manager.schedule().start, (std::vector<core::Time>{0, 3, 8}));
  // Now b has started at 0 after all: "a before b" cannot hold, "b before c" still does.
  const std::vector<RepairOutcome> repairs = manager.Repair(ThreeOnAMachine(true), 0, "b started early");
  ASSERT_EQ(repairs.size(), 1u);
  EXPECT_TRUE(repairs[0].record.succeeded()) << repairs[0].record.failure();
  const std::vector<core::Time>& start = manager.schedule().start;
  EXPECT_EQ(start[1], 0);
  EXPECT_GE(start[0], 4) << "a after b on m";
  EXPECT_GE(start[2], 4) << "c still after b";
  bool a_before_b = false;
  bool b_before_c = false;
  for (const core::Precedence& p : manager.kept()) {
    a_before_b = a_before_b || (p.from == EndOf(0) && p.to == StartOf(1));
    b_before_c = b_before_c || (p.from == EndOf(1) && p.to == StartOf(2));
  }
  EXPECT_FALSE(a_before_b);
  EXPECT_TRUE(b_before_c) << "the kept precedence the facts leave standing stays";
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
