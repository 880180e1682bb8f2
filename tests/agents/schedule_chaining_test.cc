// Chaining (core/chaining.h, MakeChainPrecedences): the precedences recovered from a schedule hold
// on it and, posted, leave no unary or cumulative conflict.

#include "core/chaining.h"

#include <gtest/gtest.h>

#include <vector>

#include "core/esta.h"
#include "core/partial_order_schedule.h"
#include "core/solver.h"
#include "tests/agents/mission_fixture.h"

namespace roverloop::agents {
namespace {

TEST(ScheduleChainingTest, ChainsHoldOnTheScheduleAndOrderTheArm) {
  const RockMission m;
  const core::SolveResult solved = core::Solve(m.robot.model, core::SolverOptions());
  ASSERT_TRUE(solved.found);
  const std::vector<core::Precedence> chains = core::MakeChainPrecedences(m.robot.model, solved.schedule);
  auto time_of = [&](core::PointId p) {
    const core::ActivityId a = core::ActivityOf(p);
    return solved.schedule.start[static_cast<size_t>(a)] +
           (core::IsStart(p) ? 0 : m.robot.model.activities[static_cast<size_t>(a)].duration);
  };
  for (const core::Precedence& c : chains) EXPECT_GE(time_of(c.to) - time_of(c.from), c.lag);
  // The arm's 4 activities give 3 links, L0 -> U1 -> L1 -> Uend, with the travel as setup.
  int arm_links = 0;
  for (const core::Precedence& c : chains) {
    if (c.from == core::EndOf(m.L0()) && c.to == core::StartOf(m.U1())) {
      ++arm_links;
      EXPECT_EQ(c.lag, 5) << "mine to lab";
    }
    if (c.from == core::EndOf(m.L1()) && c.to == core::StartOf(m.Uend())) {
      ++arm_links;
      EXPECT_EQ(c.lag, 10) << "lab to store";
    }
  }
  EXPECT_EQ(arm_links, 2);
  core::PartialOrderSchedule pos = core::PartialOrderSchedule::Make(m.robot.model).value();
  for (const core::Precedence& c : chains) ASSERT_TRUE(pos.Post(c));
  for (const core::ResourceConflict& conflict : core::CalcResourceConflicts(pos, core::McsSampling::kLinear)) {
    EXPECT_EQ(conflict.resource.rfind("battery", 0), 0u) << conflict.resource;
  }
}

// Two uses of a capacity-1 resource overlap in no schedule: the chain puts the later
// after the earlier; a unary resource orders by start with the setup as lag.
TEST(ScheduleChainingTest, AHandModelOfOneUnaryAndOneCumulativeResource) {
  core::Model model;
  const core::ActivityId a = model.AddActivity("a", 3);
  const core::ActivityId b = model.AddActivity("b", 2);
  const core::ActivityId c = model.AddActivity("c", 4);
  model.unary_resources.push_back({"m", {a, b}, {0, 1}, {{0, 2}, {2, 0}}, {}});
  model.cumulative_resources.push_back(
      {"k", 1, {{core::StartOf(b), core::EndOf(b), 1, ""}, {core::StartOf(c), core::EndOf(c), 1, ""}}});
  core::Schedule schedule;
  schedule.start = {5, 0, 2};  // b [0, 2), c [2, 6), a [5, 8)
  const std::vector<core::Precedence> chains = core::MakeChainPrecedences(model, schedule);
  bool b_then_a = false, b_then_c = false;
  for (const core::Precedence& p : chains) {
    b_then_a |= p.from == core::EndOf(b) && p.to == core::StartOf(a) && p.lag == 2;
    b_then_c |= p.from == core::EndOf(b) && p.to == core::StartOf(c) && p.lag == 0;
    EXPECT_FALSE(p.from == core::EndOf(a) && p.to == core::StartOf(b)) << "against the schedule";
  }
  EXPECT_TRUE(b_then_a) << "b starts first on m; setup 2 from b's class to a's";
  EXPECT_TRUE(b_then_c);
}

}  // namespace
}  // namespace roverloop::agents
