// The world as a whole (world/world.cc): its state at time 0, charging, events that
// become known and take effect, what it refuses, its options, its state hash, two
// rovers sharing a facility, jumping the clock, and a manual tour of lab-single. The
// drive and the arm have test files of their own (world_drive_test, world_arm_test).
#include "world/world.h"

#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "proto/scenario_loader.h"
#include "tests/world/world_fixture.h"

namespace roverloop::world {
namespace {

using namespace world_test;  // NOLINT(build/namespaces): the shared fixture
using proto::ActionReport;
using proto::Command;

TEST(WorldTest, StartsAtDepotAtRest) {
  World world(Flat(), 1);
  const proto::Observation o = world.Observe(0);
  EXPECT_EQ(o.time(), 0);
  EXPECT_EQ(o.rover(), "r");
  EXPECT_DOUBLE_EQ(o.x(), 0.0);
  EXPECT_DOUBLE_EQ(o.y(), 0.0);
  EXPECT_EQ(o.at_site(), "a");
  EXPECT_EQ(o.battery_level(), 1000);
  EXPECT_EQ(o.carried(), 0);
  EXPECT_EQ(o.capacity_now(), 1);
  ASSERT_EQ(o.facilities_size(), 1);
  EXPECT_TRUE(o.facilities(0).available());
  EXPECT_FALSE(world.Busy());
  EXPECT_EQ(world.NextChange(), kNever);
  EXPECT_EQ(world.sites().size(), 4u);
  EXPECT_EQ(world.rover_names(), std::vector<std::string>{"r"});
}

TEST(WorldTest, BatteryChargesUpToItsCapacityNeverAbove) {
  proto::Scenario s = Flat();
  s.mutable_rovers(0)->set_charge_rate(3);
  s.mutable_rovers(0)->set_initial_level(900);
  World world(s, 1);
  world.Advance(10);
  EXPECT_EQ(world.battery_level(0), 930);
  world.Advance(23);
  EXPECT_EQ(world.battery_level(0), 999);
  world.Advance(1);
  EXPECT_EQ(world.battery_level(0), 1000);
  world.Advance(1000);
  EXPECT_EQ(world.battery_level(0), 1000);
  EXPECT_EQ(world.time(), 1034);
}

TEST(WorldTest, EventsBecomeKnownAtTheirTimeAndAreObservedOnce) {
  World world(Flat(), 1);
  proto::Event loss;
  loss.set_time(5);
  loss.mutable_energy_loss()->set_rover("r");
  loss.mutable_energy_loss()->set_amount(150);
  ASSERT_TRUE(world.Inject(loss).ok());
  EXPECT_EQ(world.NextChange(), 5);
  world.Advance(4);
  EXPECT_EQ(world.battery_level(0), 1000);
  EXPECT_EQ(world.Observe(0).events_size(), 0);
  world.Advance(1);
  EXPECT_EQ(world.battery_level(0), 850);
  const proto::Observation o = world.Observe(0);
  ASSERT_EQ(o.events_size(), 1);
  EXPECT_EQ(o.events(0).energy_loss().amount(), 150);
  EXPECT_EQ(world.Observe(0).events_size(), 0);
  // A loss larger than the level empties the battery, no further.
  loss.set_time(0);
  loss.mutable_energy_loss()->set_amount(5000);
  ASSERT_TRUE(world.Inject(loss).ok());
  EXPECT_EQ(world.battery_level(0), 0);
}

TEST(WorldTest, BreakdownPausesProcessingAndDelaysItsStart) {
  World world(Flat(), 1);
  Driver d(world);
  d.Do(MakeCommand(Command::START_LOAD, "a", "j"));
  d.Until(ActionReport::LOAD_DONE);
  d.Do(MakeCommand(Command::START_MOVING, "lab"));
  d.Until(ActionReport::ARRIVED);
  d.Do(MakeCommand(Command::START_UNLOAD, "lab", "j"));
  const core::Time start = d.Until(ActionReport::PROCESS_STARTED).time();
  proto::Event breakdown;
  breakdown.set_time(start + 5);
  breakdown.mutable_facility_breakdown()->set_facility("f");
  breakdown.mutable_facility_breakdown()->set_from(start + 10);
  breakdown.mutable_facility_breakdown()->set_to(start + 25);
  ASSERT_TRUE(world.Inject(breakdown).ok());
  world.Advance(12);
  EXPECT_FALSE(world.Observe(0).facilities(0).available());
  EXPECT_EQ(world.Observe(0).facilities(0).processing_job(), "j");
  EXPECT_EQ(d.Until(ActionReport::PROCESS_DONE).time(), start + 30 + 15);

  // A second breakdown over the hand-over: the process waits for the repair.
  World other(Flat(), 1);
  Driver e(other);
  breakdown.set_time(0);
  breakdown.mutable_facility_breakdown()->set_from(0);
  breakdown.mutable_facility_breakdown()->set_to(100);
  ASSERT_TRUE(other.Inject(breakdown).ok());
  e.Do(MakeCommand(Command::START_LOAD, "a", "j"));
  e.Until(ActionReport::LOAD_DONE);
  e.Do(MakeCommand(Command::START_MOVING, "lab"));
  e.Until(ActionReport::ARRIVED);
  e.Do(MakeCommand(Command::START_UNLOAD, "lab", "j"));
  e.Until(ActionReport::UNLOAD_DONE);
  EXPECT_TRUE(other.Busy());
  EXPECT_EQ(e.Until(ActionReport::PROCESS_STARTED).time(), 100);
  EXPECT_EQ(e.Until(ActionReport::PROCESS_DONE).time(), 130);
}

TEST(WorldTest, RefusesWhatCannotBeDoneAndNeverCrashes) {
  World world(Flat(), 1);
  Driver d(world);
  auto reason = [&](const Command& c) {
    d.Do(c);
    return d.Until(ActionReport::REFUSED).reason();
  };
  EXPECT_EQ(reason(MakeCommand(Command::START_LOAD, "b", "j")),
            "r: START_LOAD 'j' at 'b': the rover is 20.000000 m from it (tolerance 0.500000 m): "
            "drive there first");
  EXPECT_EQ(reason(MakeCommand(Command::START_LOAD, "a", "nope")),
            "r: START_LOAD 'nope' at 'a': job = 'nope': no such job");
  EXPECT_EQ(reason(MakeCommand(Command::START_MOVING, "mars")),
            "r: START_MOVING to 'mars': location = 'mars': no such site");
  EXPECT_EQ(reason(MakeCommand(Command::START_UNLOAD, "a", "j")),
            "r: START_UNLOAD 'j' at 'a': its item is not on board: it lies at 'a'");
  EXPECT_NE(reason(MakeCommand(Command::COMMAND_KIND_UNSPECIFIED, "a")).find("not a command"),
            std::string::npos);

  d.Do(MakeCommand(Command::START_LOAD, "a", "j"));
  EXPECT_EQ(reason(MakeCommand(Command::START_MOVING, "b")),
            "r: START_MOVING to 'b': the arm is busy loading 'j': wait for its DONE report");
  d.Until(ActionReport::LOAD_DONE);
  EXPECT_EQ(reason(MakeCommand(Command::START_UNLOAD, "a", "j")),
            "r: START_UNLOAD 'j' at 'a': its next operation is on 'f' at 'lab'");
  d.Do(MakeCommand(Command::START_MOVING, "b"));
  world.Advance(1);
  EXPECT_EQ(reason(MakeCommand(Command::START_UNLOAD, "b", "j")),
            "r: START_UNLOAD 'j' at 'b': the rover is driving to 'b': wait for ARRIVED or send "
            "END_MOVING first");
  d.Do(MakeCommand(Command::END_MOVING, ""));
  EXPECT_FALSE(world.driving(0));
  EXPECT_FALSE(world.Busy());

  Command stranger = MakeCommand(Command::START_MOVING, "b");
  stranger.set_rover("ghost");
  const core::Status status = world.Apply(stranger);
  EXPECT_EQ(status.message(), "Apply: command.rover = 'ghost': no such rover (rovers are: r)");
  proto::Event bad;
  bad.mutable_energy_loss()->set_rover("ghost");
  EXPECT_EQ(world.Inject(bad).message(),
            "Inject: event at time 0: energy_loss.rover = 'ghost': no such rover");

}

// Create checks its options; the scenario was validated once, before (Simulation::Create
// through MakeRobotProblem), and is not validated again.
TEST(WorldTest, CreateRefusesBadOptions) {
  WorldOptions options;
  options.arrival_tolerance_m = 0;
  auto created = World::Create(Flat(), 1, options);
  ASSERT_FALSE(created.ok());
  EXPECT_EQ(created.status().message(), "WorldOptions.arrival_tolerance_m = 0.000000: must be > 0");
  options = {};
  options.substeps_per_time_unit = 0;
  created = World::Create(Flat(), 1, options);
  ASSERT_FALSE(created.ok());
  EXPECT_EQ(created.status().message(), "WorldOptions.substeps_per_time_unit = 0: must be >= 1");
  EXPECT_TRUE(World::Create(Flat(), 1).ok());
}

proto::Scenario Slippery() {
  proto::Scenario s = Flat();
  proto::TerrainZone* zone = s.add_terrain();
  zone->set_name("scree");
  proto::Polygon* poly = zone->mutable_polygon();
  for (auto [x, y] : {std::pair{-5.0, -5.0}, {25.0, -5.0}, {25.0, 15.0}, {-5.0, 15.0}}) {
    proto::Point* p = poly->add_vertices();
    p->set_x(x);
    p->set_y(y);
  }
  zone->set_speed_factor(0.8);
  zone->set_slip_probability(0.5);
  zone->set_slip_size_m(0.3);
  return s;
}

uint64_t RunTour(const proto::Scenario& s, uint64_t seed, core::Time* end = nullptr) {
  World world(s, seed);
  Driver d(world);
  for (const char* site : {"b", "c", "lab", "a"}) {
    d.Do(MakeCommand(Command::START_MOVING, site));
    d.Until(ActionReport::ARRIVED);
  }
  d.Do(MakeCommand(Command::START_LOAD, "a", "j"));
  d.Until(ActionReport::LOAD_DONE);
  world.Advance(17);
  if (end != nullptr) *end = world.time();
  return world.StateHash();
}

TEST(WorldTest, SameSeedSameStateHashOtherSeedDiffers) {
  core::Time end1 = 0, end2 = 0;
  const uint64_t h1 = RunTour(Slippery(), 42, &end1);
  const uint64_t h2 = RunTour(Slippery(), 42, &end2);
  EXPECT_EQ(h1, h2);
  EXPECT_EQ(end1, end2);
  EXPECT_NE(RunTour(Slippery(), 43), h1);
  // Slips make the tour slower than on the same ground without them.
  proto::Scenario no_slip = Slippery();
  no_slip.mutable_terrain(0)->set_slip_probability(0.0);
  core::Time end_no_slip = 0;
  RunTour(no_slip, 42, &end_no_slip);
  EXPECT_GT(end1, end_no_slip);
}

// A fixed run's state hash, as Box2D's own tests pin theirs: a change of it is a
// change of the simulation's behaviour (or of the Box2D build), to be made on purpose.
TEST(WorldTest, SlipperyTourHasItsKnownStateHash) {
  EXPECT_EQ(RunTour(Slippery(), 42), 15754255848277140665ULL);
}

TEST(WorldTest, TwoRoversShareADepotAndAFacility) {
  proto::Scenario s = Flat();
  *s.add_rovers() = s.rovers(0);
  s.mutable_rovers(1)->set_name("q");
  s.mutable_rovers(1)->set_speed(2);
  World world(s, 1);
  ASSERT_EQ(world.rover_count(), 2);
  EXPECT_EQ(world.FindRover("q"), 1);
  Command go = MakeCommand(Command::START_MOVING, "b");
  ASSERT_TRUE(world.Apply(go).ok());
  go.set_rover("q");
  ASSERT_TRUE(world.Apply(go).ok());
  for (int t = 0; t < 25; ++t) world.Advance(1);
  // Their bodies overlap at the depot and on the way: they do not collide.
  for (int r = 0; r < 2; ++r) {
    const proto::Observation o = world.Observe(r);
    EXPECT_EQ(o.at_site(), "b") << o.rover();
    ASSERT_EQ(o.reports_size(), 2);
    EXPECT_EQ(o.reports(1).kind(), ActionReport::ARRIVED);
    EXPECT_NEAR(static_cast<double>(o.reports(1).time()), r == 0 ? 20.0 : 10.0, 1.0);
  }
  // A rover loads only what lies where it stands.
  Command q = MakeCommand(Command::START_LOAD, "b", "j");
  q.set_rover("q");
  ASSERT_TRUE(world.Apply(q).ok());
  EXPECT_EQ(world.Observe(1).reports(0).reason(), "q: START_LOAD 'j' at 'b': its item lies at 'a'");
  // q takes j to the facility; r hears of the processing too (facilities are shared).
  for (auto [kind, site] : {std::pair{Command::START_MOVING, "a"}, {Command::START_LOAD, "a"},
                            {Command::START_MOVING, "lab"}, {Command::START_UNLOAD, "lab"}}) {
    q = MakeCommand(kind, site, kind == Command::START_MOVING ? "" : "j");
    q.set_rover("q");
    ASSERT_TRUE(world.Apply(q).ok());
    for (int t = 0; t < 15; ++t) world.Advance(1);
  }
  std::vector<ActionReport::Kind> heard_by_r;
  const proto::Observation r_senses = world.Observe(0);
  for (const ActionReport& report : r_senses.reports()) heard_by_r.push_back(report.kind());
  EXPECT_EQ(heard_by_r, std::vector<ActionReport::Kind>{ActionReport::PROCESS_STARTED});
  EXPECT_EQ(world.Observe(1).facilities(0).processing_job(), "j");
}

TEST(WorldTest, JumpingTheClockEqualsSteppingIt) {
  proto::Scenario s = Flat();
  s.mutable_rovers(0)->set_charge_rate(1);
  s.mutable_rovers(0)->set_initial_level(500);
  proto::Event breakdown;
  breakdown.set_time(3);
  breakdown.mutable_facility_breakdown()->set_facility("f");
  breakdown.mutable_facility_breakdown()->set_from(40);
  breakdown.mutable_facility_breakdown()->set_to(55);
  *s.add_events() = breakdown;
  World jump(s, 1), step(s, 1);
  for (World* w : {&jump, &step}) {
    Driver d(*w);
    d.Do(MakeCommand(Command::START_LOAD, "a", "j"));
    d.Until(ActionReport::LOAD_DONE);
    d.Do(MakeCommand(Command::START_MOVING, "lab"));
    d.Until(ActionReport::ARRIVED);
    d.Do(MakeCommand(Command::START_UNLOAD, "lab", "j"));
  }
  jump.Advance(400);
  for (int i = 0; i < 400; ++i) step.Advance(1);
  EXPECT_EQ(jump.time(), step.time());
  EXPECT_EQ(jump.battery_level(0), step.battery_level(0));
  EXPECT_EQ(jump.StateHash(), step.StateHash());
  EXPECT_FALSE(jump.Busy());
}

TEST(WorldTest, LabSingleManualTour) {
  auto scenario = proto::LoadScenarioFile(std::string(ROVERLOOP_SCENARIOS_DIR) +
                                          "/lab-single.textproto");
  ASSERT_TRUE(scenario.ok()) << scenario.status().message();
  auto events = proto::LoadEventScriptFile(std::string(ROVERLOOP_SCENARIOS_DIR) +
                                           "/lab-single-events.textproto");
  ASSERT_TRUE(events.ok()) << events.status().message();
  auto created = World::Create(*scenario, scenario->seed());
  ASSERT_TRUE(created.ok()) << created.status().message();
  World& world = **created;
  for (const proto::Event& e : events->events()) ASSERT_TRUE(world.Inject(e).ok());
  Driver d(world);
  auto cmd = [](Command::Kind kind, const std::string& site, const std::string& job = "") {
    Command c = MakeCommand(kind, site, job);
    c.set_rover("robot");
    return c;
  };

  d.Do(cmd(Command::START_MOVING, "intake"));
  d.Until(ActionReport::ARRIVED);
  d.Do(cmd(Command::START_LOAD, "intake", "sample1"));
  // The scripted delay of sample1's first load: 30 time units.
  const core::Time asked = world.time();
  EXPECT_EQ(d.Until(ActionReport::LOAD_STARTED).time(), asked + 30);
  d.Until(ActionReport::LOAD_DONE);
  d.Do(cmd(Command::START_LOAD, "intake", "sample2"));
  d.Until(ActionReport::LOAD_DONE);
  d.Do(cmd(Command::START_LOAD, "intake", "sample3"));
  EXPECT_NE(d.Until(ActionReport::REFUSED).reason().find("capacity now 2, already carrying 2"),
            std::string::npos);
  EXPECT_EQ(d.last().carried(), 2);

  d.Do(cmd(Command::START_MOVING, "bench_spin"));
  d.Until(ActionReport::ARRIVED);
  d.Do(cmd(Command::START_UNLOAD, "bench_spin", "sample1"));  // centrifuge, 40
  d.Until(ActionReport::UNLOAD_DONE);
  d.Do(cmd(Command::START_MOVING, "bench_spec"));
  d.Until(ActionReport::ARRIVED);
  d.Do(cmd(Command::START_UNLOAD, "bench_spec", "sample2"));  // spectrometer, 45 + 25
  d.Until(ActionReport::UNLOAD_DONE);

  // Then every other site in turn; each arrival within tolerance.
  for (const char* site : {"bench_micro", "bench_xrd", "archive", "bench_oven", "dock"}) {
    d.Do(cmd(Command::START_MOVING, site));
    const ActionReport arrived = d.Until(ActionReport::ARRIVED);
    EXPECT_EQ(arrived.site(), site);
    EXPECT_EQ(world.Observe(0).at_site(), site);
    EXPECT_GT(world.battery_level(0), 0);
  }
  // Every process done by now; the scripted events were all observed.
  int started = 0, done = 0;
  for (const ActionReport& r : d.log()) {
    started += r.kind() == ActionReport::PROCESS_STARTED;
    done += r.kind() == ActionReport::PROCESS_DONE;
  }
  EXPECT_EQ(started, 2);
  EXPECT_EQ(done, 2);
  EXPECT_GT(world.path(0).size(), 100u);
  EXPECT_LE(world.battery_level(0), 1600);
}

}  // namespace
}  // namespace roverloop::world
