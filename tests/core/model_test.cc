// The scheduling model (core/model.h): the numbering of time points, the builders, the
// horizon no schedule needs to exceed, and the makespan of a set of starts.

#include "core/model.h"

#include <gtest/gtest.h>

#include <vector>

namespace roverloop::core {
namespace {

TEST(ModelPoints, EveryActivityOwnsTwoPointsAfterTheOrigin) {
  EXPECT_EQ(StartOf(0), 1);
  EXPECT_EQ(EndOf(0), 2);
  EXPECT_EQ(StartOf(7), 15);
  EXPECT_EQ(EndOf(7), 16);
  for (ActivityId a = 0; a < 50; ++a) {
    EXPECT_EQ(ActivityOf(StartOf(a)), a);
    EXPECT_EQ(ActivityOf(EndOf(a)), a);
    EXPECT_TRUE(IsStart(StartOf(a)));
    EXPECT_FALSE(IsStart(EndOf(a)));
  }
  EXPECT_FALSE(IsStart(kOrigin));
}

TEST(ModelBuilders, AddActivityAndConstraints) {
  Model model;
  EXPECT_EQ(model.num_points(), 1);
  EXPECT_EQ(model.AddActivity("a", 3), 0);
  EXPECT_EQ(model.AddActivity("b", 0), 1);
  EXPECT_EQ(model.num_points(), 5);
  EXPECT_EQ(model.activities[1].name, "b");
  model.AddPrecedence(EndOf(0), StartOf(1), 2);
  model.AddConstraint(kOrigin, StartOf(0), 4, 9);
  ASSERT_EQ(model.constraints.size(), 2u);
  EXPECT_EQ(model.constraints[0].from, EndOf(0));
  EXPECT_EQ(model.constraints[0].to, StartOf(1));
  EXPECT_EQ(model.constraints[0].lo, 2);
  EXPECT_EQ(model.constraints[0].hi, kNoBound) << "a precedence has no upper bound";
  EXPECT_EQ(model.constraints[1].lo, 4);
  EXPECT_EQ(model.constraints[1].hi, 9);
  UnaryResource plain{"m", {0, 1}, {}, {}, {}};
  EXPECT_FALSE(plain.has_setups());
  UnaryResource with_setups{"s", {0, 1}, {0, 1}, {{0, 2}, {2, 0}}, {}};
  EXPECT_TRUE(with_setups.has_setups());
}

// Durations 3 + 4 + 5, positive lags 2 (a negative lag and a missing lower bound add
// nothing), and on the unary resource of two activities a largest setup of 6 (an
// initial setup of 6 too) counts twice: 12 + 2 + 12 = 26.
TEST(CalcHorizonTest, SumsDurationsPositiveLagsAndTheLargestSetups) {
  Model model;
  const ActivityId a = model.AddActivity("a", 3);
  const ActivityId b = model.AddActivity("b", 4);
  model.AddActivity("c", 5);
  model.AddPrecedence(EndOf(a), StartOf(b), 2);
  model.AddConstraint(StartOf(b), StartOf(a), -7, 10);
  model.AddConstraint(StartOf(a), EndOf(b), -kNoBound, 30);
  EXPECT_EQ(CalcHorizon(model), 3 + 4 + 5 + 2);
  model.unary_resources.push_back({"m", {a, b}, {0, 1}, {{0, 6}, {1, 0}}, {6, 0}});
  EXPECT_EQ(CalcHorizon(model), 14 + 2 * 6);
}

TEST(CalcHorizonTest, AStatedHorizonWinsAndAnEmptyModelGetsOne) {
  Model model;
  EXPECT_EQ(CalcHorizon(model), 1) << "never 0: every point lies in [0, horizon]";
  model.AddActivity("a", 0);
  EXPECT_EQ(CalcHorizon(model), 1);
  model.AddActivity("b", 40);
  model.horizon = 15;
  EXPECT_EQ(CalcHorizon(model), 15);
}

TEST(CalcMakespanTest, TheLatestEnd) {
  Model model;
  model.AddActivity("a", 5);
  model.AddActivity("b", 2);
  model.AddActivity("c", 0);
  EXPECT_EQ(CalcMakespan(model, {0, 10, 3}), 12);
  EXPECT_EQ(CalcMakespan(model, {9, 0, 3}), 14);
  EXPECT_EQ(CalcMakespan(model, {0, 0, 20}), 20) << "a zero-length activity ends where it starts";
  EXPECT_EQ(CalcMakespan(model, {}), 0);
  EXPECT_EQ(CalcMakespan(model, {1}), 6) << "only the activities that have a start";
  EXPECT_EQ(CalcMakespan(Model(), {4, 5}), 0);
}

}  // namespace
}  // namespace roverloop::core
