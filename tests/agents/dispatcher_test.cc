// The dispatcher (agents/dispatcher.h) on the one-job mission of mission_fixture.h,
// cycle by cycle: it drives to the next arm activity, starts it when it is due and its
// preconditions are sensed, acknowledges its end, and tries a refused start again.

#include "agents/dispatcher.h"

#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "agents/execution_monitor.h"
#include "tests/agents/fake_functional_layer.h"
#include "tests/agents/mission_fixture.h"

namespace roverloop::agents {
namespace {

using proto::ActionReport;
using proto::Command;

// The dispatcher and the monitor it reads, fed the same observations.
struct Loop {
  RockMission m;
  ExecutionMonitor monitor{m.catalog, "r1"};
  Dispatcher dispatcher{m.catalog, monitor, "r1"};
  core::Schedule plan = m.Plan();

  std::vector<Command> Cycle(const proto::Observation& o) {
    monitor.Sense(o, m.robot.model, plan);
    return dispatcher.Dispatch(o, plan);
  }
};

proto::Observation At(core::Time time, const std::string& site) {
  proto::Observation o;
  o.set_time(time);
  o.set_rover("r1");
  o.set_at_site(site);
  return o;
}

ActionReport Report(ActionReport::Kind kind, core::Time time, const proto::ActivityRef& ref) {
  ActionReport r;
  r.set_kind(kind);
  r.set_time(time);
  r.set_job(ref.job());
  *r.mutable_activity() = ref;
  return r;
}

// "KIND site [job]" of each command, e.g. "START_LOAD mine rock".
std::vector<std::string> Describe(const std::vector<Command>& commands) {
  std::vector<std::string> out;
  for (const Command& c : commands) {
    out.push_back(Command::Kind_Name(c.kind()) + " " + c.location() + (c.job().empty() ? "" : " " + c.job()));
  }
  return out;
}

using Lines = std::vector<std::string>;

TEST(DispatcherTest, DrivesThenStartsWhenDueThenAcknowledgesTheEnd) {
  Loop loop;
  const std::vector<Command> first = loop.Cycle(At(0, "depot"));
  EXPECT_EQ(Describe(first), Lines{"START_MOVING mine"});
  EXPECT_EQ(first[0].rover(), "r1");
  EXPECT_EQ(first[0].time(), 0);
  EXPECT_EQ(first[0].waypoints_size(), 0) << "straight lines: no routes";
  EXPECT_EQ(loop.dispatcher.committed(), loop.m.L0());
  EXPECT_TRUE(loop.Cycle(At(4, "")).empty()) << "while it drives";
  // Early at the mine: it ends the move and waits for L0's start at 10.
  proto::Observation arrived = At(8, "mine");
  ActionReport report;
  report.set_kind(ActionReport::ARRIVED);
  report.set_site("mine");
  *arrived.add_reports() = report;
  EXPECT_EQ(Describe(loop.Cycle(arrived)), Lines{"END_MOVING mine"});
  EXPECT_TRUE(loop.Cycle(At(9, "mine")).empty());
  const std::vector<Command> load = loop.Cycle(At(10, "mine"));
  ASSERT_EQ(Describe(load), Lines{"START_LOAD mine rock"});
  EXPECT_EQ(load[0].activity().kind(), proto::ActivityRef::LOAD);
  EXPECT_EQ(load[0].activity().index(), 0);
  EXPECT_TRUE(loop.Cycle(At(11, "mine")).empty()) << "the arm is busy";
  // Done: the end is acknowledged, then the drive to the lab follows in the same cycle.
  proto::Observation done = At(12, "mine");
  *done.add_reports() = Report(ActionReport::LOAD_STARTED, 10, Ref("rock", proto::ActivityRef::LOAD, 0));
  *done.add_reports() = Report(ActionReport::LOAD_DONE, 12, Ref("rock", proto::ActivityRef::LOAD, 0));
  EXPECT_EQ(Describe(loop.Cycle(done)), (Lines{"END_LOAD mine rock", "START_MOVING lab"}));
  EXPECT_EQ(loop.dispatcher.committed(), loop.m.U1());
  EXPECT_FALSE(loop.dispatcher.AllEnded());
}

// Past the mine: at the lab, an unload waits for the facility, a load waits for the
// process to be done.
TEST(DispatcherTest, AnUnloadWaitsForTheFacilityAndALoadForTheProcess) {
  Loop loop;
  loop.Cycle(At(0, "depot"));
  proto::Observation at_mine = At(10, "mine");
  ActionReport arrive;
  arrive.set_kind(ActionReport::ARRIVED);
  *at_mine.add_reports() = arrive;
  EXPECT_EQ(Describe(loop.Cycle(at_mine)), (Lines{"END_MOVING mine", "START_LOAD mine rock"}));
  proto::Observation loaded = At(12, "mine");
  *loaded.add_reports() = Report(ActionReport::LOAD_STARTED, 10, Ref("rock", proto::ActivityRef::LOAD, 0));
  *loaded.add_reports() = Report(ActionReport::LOAD_DONE, 12, Ref("rock", proto::ActivityRef::LOAD, 0));
  loop.Cycle(loaded);
  proto::Observation broken = At(17, "lab");
  *broken.add_reports() = arrive;
  proto::FacilityState* lab = broken.add_facilities();
  lab->set_facility("lab");
  lab->set_available(false);
  EXPECT_EQ(Describe(loop.Cycle(broken)), Lines{"END_MOVING lab"}) << "the lab is broken down";
  proto::Observation still = At(18, "lab");
  *still.add_facilities() = *lab;
  EXPECT_TRUE(loop.Cycle(still).empty());
  proto::Observation repaired = At(19, "lab");
  repaired.add_facilities()->set_facility("lab");
  repaired.mutable_facilities(0)->set_available(true);
  EXPECT_EQ(Describe(loop.Cycle(repaired)), Lines{"START_UNLOAD lab rock"});
  proto::Observation unloaded = At(21, "lab");
  *unloaded.add_reports() = Report(ActionReport::UNLOAD_STARTED, 19, Ref("rock", proto::ActivityRef::UNLOAD, 1));
  *unloaded.add_reports() = Report(ActionReport::UNLOAD_DONE, 21, Ref("rock", proto::ActivityRef::UNLOAD, 1));
  EXPECT_EQ(Describe(loop.Cycle(unloaded)), Lines{"END_UNLOAD lab rock"});
  // L1 is due at 25, but the item is still being processed.
  EXPECT_TRUE(loop.Cycle(At(25, "lab")).empty());
  proto::Observation processed = At(27, "lab");
  ActionReport process_done;
  process_done.set_kind(ActionReport::PROCESS_DONE);
  process_done.set_time(27);
  process_done.set_job("rock");
  process_done.set_facility("lab");
  *processed.add_reports() = process_done;
  const std::vector<Command> load = loop.Cycle(processed);
  ASSERT_EQ(Describe(load), Lines{"START_LOAD lab rock"});
  EXPECT_EQ(load[0].activity().index(), 1);
}

TEST(DispatcherTest, ARefusedStartIsTriedAgain) {
  Loop loop;
  loop.Cycle(At(0, "depot"));
  proto::Observation at_mine = At(10, "mine");
  ActionReport arrive;
  arrive.set_kind(ActionReport::ARRIVED);
  *at_mine.add_reports() = arrive;
  loop.Cycle(at_mine);
  proto::Observation refused = At(11, "mine");
  ActionReport no = Report(ActionReport::REFUSED, 11, Ref("rock", proto::ActivityRef::LOAD, 0));
  no.set_reason("capacity now 0");
  *refused.add_reports() = no;
  EXPECT_EQ(Describe(loop.Cycle(refused)), Lines{"START_LOAD mine rock"});
}

TEST(DispatcherTest, ARefusedMoveIsTriedAgain) {
  Loop loop;
  EXPECT_EQ(Describe(loop.Cycle(At(0, "depot"))), Lines{"START_MOVING mine"});
  proto::Observation refused = At(1, "depot");
  ActionReport no;
  no.set_kind(ActionReport::REFUSED);
  no.set_reason("battery empty");
  *refused.add_reports() = no;
  EXPECT_EQ(Describe(loop.Cycle(refused)), Lines{"START_MOVING mine"});
}

TEST(DispatcherTest, EveryEndAcknowledgedIsAllEnded) {
  Loop loop;
  const struct {
    core::Time time;
    const char* site;
    proto::ActivityRef::Kind kind;
    int index;
  } steps[] = {{12, "mine", proto::ActivityRef::LOAD, 0},
               {19, "lab", proto::ActivityRef::UNLOAD, 1},
               {27, "lab", proto::ActivityRef::LOAD, 1},
               {39, "store", proto::ActivityRef::UNLOAD, 2}};
  for (const auto& step : steps) {
    EXPECT_FALSE(loop.dispatcher.AllEnded());
    proto::Observation o = At(step.time, step.site);
    const bool load = step.kind == proto::ActivityRef::LOAD;
    *o.add_reports() = Report(load ? ActionReport::LOAD_DONE : ActionReport::UNLOAD_DONE, step.time,
                              Ref("rock", step.kind, step.index));
    const std::vector<Command> commands = loop.Cycle(o);
    ASSERT_FALSE(commands.empty()) << step.time;
    EXPECT_EQ(commands[0].kind(), load ? Command::END_LOAD : Command::END_UNLOAD);
  }
  EXPECT_TRUE(loop.dispatcher.AllEnded());
}

}  // namespace
}  // namespace roverloop::agents
