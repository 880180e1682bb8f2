// The execution monitor (agents/execution_monitor.h) on the one-job mission of
// mission_fixture.h: reports become facts and deviations, events become longer
// durations, waits and ghost activities, and MakeModel turns them into constraints.

#include "agents/execution_monitor.h"

#include "agents/rescheduling_manager.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <string>
#include <vector>

#include "core/solver.h"
#include "core/validator.h"
#include "tests/agents/fake_functional_layer.h"
#include "tests/agents/mission_fixture.h"

namespace roverloop::agents {
namespace {

proto::ActionReport Report(proto::ActionReport::Kind kind, core::Time time, const proto::ActivityRef& ref) {
  proto::ActionReport r;
  r.set_kind(kind);
  r.set_time(time);
  r.set_job(ref.job());
  *r.mutable_activity() = ref;
  return r;
}

bool Contains(const std::vector<std::string>& lines, const std::string& line) {
  return std::find(lines.begin(), lines.end(), line) != lines.end();
}

// Whether `model` fixes or bounds `point` from the origin: lo <= t(point) (and = hi).
bool HasOriginBound(const core::Model& model, core::PointId point, core::Time lo, bool fixed) {
  for (const core::TemporalConstraint& c : model.constraints) {
    if (c.from == core::kOrigin && c.to == point && c.lo == lo && (c.hi == lo) == fixed) return true;
  }
  return false;
}

TEST(ExecutionMonitorTest, ReportsBecomeFactsAndDeviationsFromThePlan) {
  const RockMission m;
  ExecutionMonitor monitor(m.catalog, "r1");
  proto::Observation o;
  o.set_time(13);
  *o.add_reports() = Report(proto::ActionReport::LOAD_STARTED, 11, Ref("rock", proto::ActivityRef::LOAD, 0));
  *o.add_reports() = Report(proto::ActionReport::LOAD_DONE, 13, Ref("rock", proto::ActivityRef::LOAD, 0));
  const SenseResult sensed = monitor.Sense(o, m.robot.model, m.Plan());
  const ActivityFacts& f = monitor.facts(m.L0());
  EXPECT_TRUE(f.started && f.done);
  EXPECT_EQ(f.start, 11);
  EXPECT_EQ(f.end, 13);
  EXPECT_TRUE(Contains(sensed.deviations, "rock.L0 started at 11 instead of 10")) << sensed.deviations.size();
  EXPECT_TRUE(Contains(sensed.deviations, "rock.L0 ended at 13 instead of 12"));
  EXPECT_TRUE(sensed.events.empty());
  EXPECT_FALSE(monitor.AllDone());
}

TEST(ExecutionMonitorTest, ACompletionWithoutItsStartStartedNoLaterThanPlanned) {
  const RockMission m;
  ExecutionMonitor monitor(m.catalog, "r1");
  proto::Observation o;
  o.set_time(30);
  // A process named by its job and facility only.
  proto::ActionReport done;
  done.set_kind(proto::ActionReport::PROCESS_DONE);
  done.set_time(30);
  done.set_job("rock");
  done.set_facility("lab");
  *o.add_reports() = done;
  monitor.Sense(o, m.robot.model, m.Plan());
  EXPECT_TRUE(monitor.facts(m.P1()).done);
  EXPECT_EQ(monitor.facts(m.P1()).start, 19) << "min(report time, planned start)";
  EXPECT_EQ(monitor.facts(m.P1()).end, 30);
}

TEST(ExecutionMonitorTest, ReportsOfOthersAreCountedAndIgnored) {
  const RockMission m;
  ExecutionMonitor monitor(m.catalog, "r1");
  proto::Observation o;
  o.set_time(5);
  *o.add_reports() = Report(proto::ActionReport::LOAD_DONE, 5, Ref("dust", proto::ActivityRef::LOAD, 0));
  *o.add_reports() = Report(proto::ActionReport::LOAD_DONE, 5, Ref("rock", proto::ActivityRef::LOAD, 7));
  proto::ActionReport arrived;
  arrived.set_kind(proto::ActionReport::ARRIVED);  // not an activity's report: not counted
  *o.add_reports() = arrived;
  const SenseResult sensed = monitor.Sense(o, m.robot.model, m.Plan());
  EXPECT_EQ(monitor.unmatched_reports(), 2);
  for (core::ActivityId a = 0; a < m.catalog.num_activities(); ++a) EXPECT_FALSE(monitor.facts(a).started);
  EXPECT_TRUE(sensed.deviations.empty());
}

TEST(ExecutionMonitorTest, LateStartsAndOverrunsAreDeviations) {
  const RockMission m;
  ExecutionMonitor monitor(m.catalog, "r1");
  proto::Observation o;
  o.set_time(11);
  const SenseResult late = monitor.Sense(o, m.robot.model, m.Plan());
  EXPECT_TRUE(Contains(late.deviations, "rock.L0 not started at 11 (planned 10)"));
  o.set_time(15);
  *o.add_reports() = Report(proto::ActionReport::LOAD_STARTED, 11, Ref("rock", proto::ActivityRef::LOAD, 0));
  const SenseResult overrun = monitor.Sense(o, m.robot.model, m.Plan());
  EXPECT_TRUE(Contains(overrun.deviations, "rock.L0 still running at 15 (planned end 12)"));
}

TEST(ExecutionMonitorTest, DurationChangesAndDelaysLengthenWhatIsNotDone) {
  const RockMission m;
  ExecutionMonitor monitor(m.catalog, "r1");
  proto::Observation o;
  o.set_time(1);
  *o.add_events() = DurationChange(1, Ref("rock", proto::ActivityRef::PROCESS, 1), 4);
  proto::Event delay;
  delay.set_time(1);
  *delay.mutable_activity_delay()->mutable_activity() = Ref("rock", proto::ActivityRef::UNLOAD, 1);
  delay.mutable_activity_delay()->set_amount(3);
  *o.add_events() = delay;
  *o.add_events() = DurationChange(1, Ref("dust", proto::ActivityRef::PROCESS, 1), 4);  // not ours
  const SenseResult sensed = monitor.Sense(o, m.robot.model, m.Plan());
  ASSERT_EQ(sensed.events.size(), 2u);
  EXPECT_EQ(sensed.events[0], "duration change of rock.P1 (+4)");
  EXPECT_EQ(sensed.events[1], "activity delay of rock.U1 (+3)");
  EXPECT_EQ(monitor.facts(m.P1()).duration, 10);
  EXPECT_EQ(monitor.facts(m.U1()).wait, 3);
  EXPECT_EQ(monitor.facts(m.U1()).duration, 5) << "a delayed unload holds the arm while it waits";
  const core::Model model = monitor.MakeModel(1, -1);
  EXPECT_EQ(model.activities[static_cast<size_t>(m.P1())].duration, 10);
  EXPECT_EQ(model.activities[static_cast<size_t>(m.U1())].duration, 5);
}

TEST(ExecutionMonitorTest, BreakdownsBecomeOneGhostPerOutageOnTheFacility) {
  const RockMission m;
  ExecutionMonitor monitor(m.catalog, "r1");
  proto::Observation o;
  o.set_time(2);
  *o.add_events() = Breakdown(2, "lab", 20, 30);
  *o.add_events() = Breakdown(2, "lab", 30, 35);   // touches the first: widens it
  *o.add_events() = Breakdown(2, "nowhere", 0, 9);  // no such facility
  const SenseResult sensed = monitor.Sense(o, m.robot.model, m.Plan());
  EXPECT_EQ(sensed.events.size(), 2u);
  ASSERT_EQ(monitor.ghosts().size(), 1u);
  const GhostActivity& ghost = monitor.ghosts()[0];
  EXPECT_EQ(ghost.kind, GhostActivity::Kind::kFacility);
  EXPECT_EQ(ghost.from, 20);
  EXPECT_EQ(ghost.to, 35);
  const core::Model model = monitor.MakeModel(2, -1);
  const core::ActivityId id = m.catalog.num_activities();  // ghosts come after the mission
  ASSERT_EQ(model.activities.size(), static_cast<size_t>(id) + 1);
  EXPECT_EQ(model.activities[static_cast<size_t>(id)].name, std::string(kGhostPrefix) + ghost.name);
  EXPECT_EQ(model.activities[static_cast<size_t>(id)].duration, 15);
  EXPECT_TRUE(HasOriginBound(model, core::StartOf(id), 20, true));
  const std::vector<core::ActivityId>& lab = model.unary_resources[0].activities;
  EXPECT_NE(std::find(lab.begin(), lab.end(), id), lab.end()) << "the ghost holds the facility";
}

TEST(ExecutionMonitorTest, CapacityAndEnergyLossesOfThisRoverOnly) {
  const RockMission m;
  ExecutionMonitor monitor(m.catalog, "r1");
  proto::Observation o;
  o.set_time(3);
  proto::Event other;
  other.set_time(3);
  other.mutable_capacity_loss()->set_rover("r2");
  other.mutable_capacity_loss()->set_amount(1);
  other.mutable_capacity_loss()->set_to(10);
  *o.add_events() = other;
  proto::Event capacity = other;
  capacity.mutable_capacity_loss()->set_rover("r1");
  capacity.mutable_capacity_loss()->set_from(4);
  *o.add_events() = capacity;
  proto::Event energy;
  energy.set_time(3);
  energy.mutable_energy_loss()->set_rover("r1");
  energy.mutable_energy_loss()->set_amount(30);
  *o.add_events() = energy;
  const SenseResult sensed = monitor.Sense(o, m.robot.model, m.Plan());
  ASSERT_EQ(sensed.events.size(), 2u);
  EXPECT_EQ(sensed.events[0], "capacity loss of 1 over [4, 10)");
  EXPECT_EQ(sensed.events[1], "energy loss of 30 at 3");
  ASSERT_EQ(monitor.ghosts().size(), 2u);
  EXPECT_EQ(monitor.ghosts()[0].kind, GhostActivity::Kind::kCapacity);
  EXPECT_EQ(monitor.ghosts()[1].kind, GhostActivity::Kind::kEnergy);
  EXPECT_EQ(monitor.ghosts()[1].from, 3);
  EXPECT_EQ(monitor.ghosts()[1].amount, 30);
}

// A loss below the floor: the deficit is consumed once recharged, and no arm activity
// not started yet may start before then.
TEST(ExecutionMonitorTest, ASplitEnergyGhostHoldsBackTheArmUntilRecharged) {
  const RockMission m;
  ExecutionMonitor monitor(m.catalog, "r1");
  monitor.AddEnergyGhost(5, 30, "loss");
  monitor.SplitEnergyGhost(0, 50, 40);  // more than the loss: capped at the amount
  EXPECT_EQ(monitor.ghosts()[0].deficit, 30);
  EXPECT_EQ(monitor.ghosts()[0].to, 40);
  const core::Model model = monitor.MakeModel(5, -1);
  EXPECT_TRUE(HasOriginBound(model, core::StartOf(m.L0()), 40, false));
  EXPECT_TRUE(HasOriginBound(model, core::StartOf(m.P1()), 5, false)) << "a process is not the arm's";
  const auto& consumptions = model.reservoirs[0].consumptions;
  ASSERT_FALSE(consumptions.empty());
  EXPECT_EQ(consumptions[0].amount, 30);
  EXPECT_EQ(consumptions[0].at, core::EndOf(m.catalog.num_activities()));
}

TEST(ExecutionMonitorTest, MakeModelFixesThePastAndReleasesTheRestAtNow) {
  const RockMission m;
  ExecutionMonitor monitor(m.catalog, "r1");
  proto::Observation o;
  o.set_time(12);
  *o.add_reports() = Report(proto::ActionReport::LOAD_STARTED, 10, Ref("rock", proto::ActivityRef::LOAD, 0));
  *o.add_reports() = Report(proto::ActionReport::LOAD_DONE, 12, Ref("rock", proto::ActivityRef::LOAD, 0));
  *o.add_reports() = Report(proto::ActionReport::UNLOAD_STARTED, 12, Ref("rock", proto::ActivityRef::UNLOAD, 1));
  monitor.Sense(o, m.robot.model, m.Plan());
  const core::Model model = monitor.MakeModel(20, -1);
  EXPECT_TRUE(HasOriginBound(model, core::StartOf(m.L0()), 10, true));
  EXPECT_TRUE(HasOriginBound(model, core::StartOf(m.U1()), 12, true));
  EXPECT_EQ(model.activities[static_cast<size_t>(m.L0())].duration, 2);
  EXPECT_EQ(model.activities[static_cast<size_t>(m.U1())].duration, 8) << "running: lasts at least until now";
  EXPECT_TRUE(HasOriginBound(model, core::StartOf(m.L1()), 20, false));
  EXPECT_TRUE(HasOriginBound(model, core::StartOf(m.Uend()), 20, false));
}

TEST(ExecutionMonitorTest, AReservationIsAGhostOnTheFacilityAndItsProcessFollowsTheUnload) {
  const RockMission m;
  ExecutionMonitor monitor(m.catalog, "r1");
  monitor.AddReservation(0, 30, 40, "r2's reservation");
  ASSERT_EQ(monitor.ghosts().size(), 1u);
  EXPECT_EQ(monitor.ghosts()[0].kind, GhostActivity::Kind::kReservation);
  const core::Model model = monitor.MakeModel(0, -1);
  const core::ActivityId id = m.catalog.num_activities();
  const std::vector<core::ActivityId>& lab = model.unary_resources[0].activities;
  EXPECT_NE(std::find(lab.begin(), lab.end(), id), lab.end());
  bool pinned = false;
  for (const core::TemporalConstraint& c : model.constraints) {
    pinned |= c.from == core::EndOf(m.U1()) && c.to == core::StartOf(m.P1()) && c.lo == 0 && c.hi == 0;
  }
  EXPECT_TRUE(pinned) << "P1 starts as U1 ends: no item waits at a reserved facility";
}

// Reports that L0 and U1 ran as planned and P1 started at 19 on the lab (planned end 25).
proto::Observation ProcessStarted(core::Time now) {
  proto::Observation o;
  o.set_time(now);
  *o.add_reports() = Report(proto::ActionReport::LOAD_STARTED, 10, Ref("rock", proto::ActivityRef::LOAD, 0));
  *o.add_reports() = Report(proto::ActionReport::LOAD_DONE, 12, Ref("rock", proto::ActivityRef::LOAD, 0));
  *o.add_reports() = Report(proto::ActionReport::UNLOAD_STARTED, 17, Ref("rock", proto::ActivityRef::UNLOAD, 1));
  *o.add_reports() = Report(proto::ActionReport::UNLOAD_DONE, 19, Ref("rock", proto::ActivityRef::UNLOAD, 1));
  *o.add_reports() = Report(proto::ActionReport::PROCESS_STARTED, 19, Ref("rock", proto::ActivityRef::PROCESS, 1));
  return o;
}

// Where MakeModel holds ghost g on the lab: [from, to), or {-1, -1} when it is not on it.
std::pair<core::Time, core::Time> HeldOnTheLab(const RockMission& m, const core::Model& model, size_t g) {
  const core::ActivityId id = m.catalog.num_activities() + static_cast<core::ActivityId>(g);
  const std::vector<core::ActivityId>& lab = model.unary_resources[0].activities;
  if (std::find(lab.begin(), lab.end(), id) == lab.end()) return {-1, -1};
  for (const core::TemporalConstraint& c : model.constraints) {
    if (c.from == core::kOrigin && c.to == core::StartOf(id) && c.lo == c.hi) {
      return {c.lo, c.lo + model.activities[static_cast<size_t>(id)].duration};
    }
  }
  return {-1, -1};
}

bool Schedulable(const core::Model& model, int mission_activities) {
  ReschedulingOptions options;
  options.plan_max_fail = 5;
  options.plan_max_iterations = 20;
  return ReschedulingManager(options, mission_activities).Plan(model).ok();
}

// The fleet fault campaign's failure (shared, 4 rovers, seed 1, central): a reservation
// that began as this rover's process was to end, which a breakdown then paused past it.
// It overlaps the paused process, so it is stale; held, fixed against a fixed process,
// no schedule could exist ("no schedule repairs breakdown of facility 'lab2'").
TEST(ExecutionMonitorTest, AReservationThatARunningProcessPausedByABreakdownOverlapsIsStale) {
  const RockMission m;
  ExecutionMonitor monitor(m.catalog, "r1");
  monitor.AddReservation(0, 25, 35, "r2's reservation");
  proto::Observation o = ProcessStarted(22);
  *o.add_events() = Breakdown(22, "lab", 22, 27);
  monitor.Sense(o, m.robot.model, m.Plan());
  const core::Model model = monitor.MakeModel(22, -1);
  EXPECT_EQ(model.activities[static_cast<size_t>(m.P1())].duration, 11) << "6, paused 5 by the breakdown";
  EXPECT_EQ(HeldOnTheLab(m, model, 0), std::make_pair(core::Time{-1}, core::Time{-1})) << "stale: not held";
  EXPECT_TRUE(Schedulable(model, m.catalog.num_activities()));
}

// A reservation that a breakdown pauses into the time of a process of this rover that has
// started since yields to it: that item is at the facility.
TEST(ExecutionMonitorTest, AReservationPushedOntoAStartedProcessStartsAsItEnds) {
  const RockMission m;
  ExecutionMonitor monitor(m.catalog, "r1");
  monitor.AddReservation(0, 14, 18, "r2's reservation");
  proto::Observation o = ProcessStarted(20);
  *o.add_events() = Breakdown(20, "lab", 15, 17);
  monitor.Sense(o, m.robot.model, m.Plan());
  const core::Model model = monitor.MakeModel(20, -1);
  // Paused by the breakdown it would run over [14, 20), into P1 from 19; after P1 (to 25).
  EXPECT_EQ(HeldOnTheLab(m, model, 0), std::make_pair(core::Time{25}, core::Time{29}));
  EXPECT_EQ(HeldOnTheLab(m, model, 1), std::make_pair(core::Time{15}, core::Time{17}))
      << "the block no longer covers the breakdown: the lab holds it itself";
  EXPECT_TRUE(Schedulable(model, m.catalog.num_activities()));
}

}  // namespace
}  // namespace roverloop::agents

namespace roverloop::agents {
namespace {

// Three copies of the rock job (a, b, c) for a rover of capacity 2: a and b are loaded
// by t = 20, when one holder jams over [20, 100). The world then refuses every load
// until the rover carries nothing more than the one holder left, and unloads nothing.
TEST(ExecutionMonitorTest, ACapacityLossGivesWayToWhatIsOnBoard) {
  core::RobotProblem problem = MakeRockProblem();
  problem.jobs = {{"a", 1, {{0, 6}}, 3}, {"b", 1, {{0, 6}}, 3}, {"c", 1, {{0, 6}}, 3}};
  problem.rovers[0].capacity = 2;
  const core::RobotModel robot = core::CompileRobotProblem(problem).value();
  const ActivityCatalog catalog(problem, robot);
  ExecutionMonitor monitor(catalog, "r1");
  proto::Observation o;
  o.set_time(20);
  *o.add_reports() = Report(proto::ActionReport::LOAD_STARTED, 10, Ref("a", proto::ActivityRef::LOAD, 0));
  *o.add_reports() = Report(proto::ActionReport::LOAD_DONE, 12, Ref("a", proto::ActivityRef::LOAD, 0));
  *o.add_reports() = Report(proto::ActionReport::LOAD_STARTED, 12, Ref("b", proto::ActivityRef::LOAD, 0));
  *o.add_reports() = Report(proto::ActionReport::LOAD_DONE, 14, Ref("b", proto::ActivityRef::LOAD, 0));
  proto::Event loss;
  loss.set_time(20);
  loss.mutable_capacity_loss()->set_rover("r1");
  loss.mutable_capacity_loss()->set_amount(1);
  loss.mutable_capacity_loss()->set_from(20);
  loss.mutable_capacity_loss()->set_to(100);
  *o.add_events() = loss;
  core::Schedule plan;
  plan.start.assign(robot.activities.size(), 0);
  const SenseResult sensed = monitor.Sense(o, robot.model, plan);
  ASSERT_EQ(sensed.events.size(), 1u);
  const core::Model model = monitor.MakeModel(20, -1);
  // The loss holds nothing from 20 (both items on board fill what is left); its one
  // unit joins at the end of a's unload, which comes before b's.
  const core::ActivityId unload_a = robot.job_activities[0][1], unload_b = robot.job_activities[1][1];
  const core::ActivityId load_c = robot.job_activities[2][0];
  const core::ActivityId ghost = static_cast<core::ActivityId>(robot.activities.size());
  const core::CumulativeResource& capacity = model.cumulative_resources[static_cast<size_t>(robot.capacity[0])];
  int from_unload = 0, from_start = 0;
  for (const core::ResourceUse& use : capacity.uses) {
    if (use.to != core::EndOf(ghost)) continue;
    from_unload += use.from == core::EndOf(unload_a) && use.amount == 1;
    from_start += use.from == core::StartOf(ghost);
  }
  EXPECT_EQ(from_unload, 1);
  EXPECT_EQ(from_start, 0);
  bool a_first = false;
  for (const core::TemporalConstraint& c : model.constraints) {
    a_first = a_first || (c.from == core::EndOf(unload_a) && c.to == core::StartOf(unload_b) && c.lo == 0);
  }
  EXPECT_TRUE(a_first);
  // A schedule exists; in it c is loaded only once b is unloaded or the loss is over.
  core::SolverOptions options;
  options.iflat.max_fail = 50;
  const core::SolveResult solved = core::Solve(model, options);
  ASSERT_TRUE(solved.found) << solved.message;
  EXPECT_TRUE(core::ValidateSchedule(model, solved.schedule).valid);
  const core::Time b_unloaded = solved.schedule.start[static_cast<size_t>(unload_b)] +
                                model.activities[static_cast<size_t>(unload_b)].duration;
  EXPECT_GE(solved.schedule.start[static_cast<size_t>(load_c)], std::min<core::Time>(b_unloaded, 100));
}

}  // namespace
}  // namespace roverloop::agents
