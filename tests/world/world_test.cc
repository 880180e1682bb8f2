#include "world/world.h"

#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "proto/scenario_loader.h"

namespace roverloop::world {
namespace {

using proto::ActionReport;
using proto::Command;

constexpr char kFlat[] = R"pb(
  name: "flat"
  seed: 7
  sites { name: "a" x: 0 y: 0 }
  sites { name: "b" x: 20 y: 0 }
  sites { name: "c" x: 0 y: 10 }
  sites { name: "lab" x: 10 y: 0 }
  facilities { name: "f" site: "lab" }
  jobs {
    name: "j"
    origin: "a"
    operations { facility: "f" processing_time: 30 }
    destination: "b"
  }
  jobs { name: "k" origin: "a" destination: "b" }
  rovers {
    name: "r"
    depot: "a"
    speed: 1
    load_duration: 5
    unload_duration: 4
    capacity: 1
    energy_per_load: 10
    energy_per_unload: 5
    energy_per_metre: 2
    battery_capacity: 1000
    charge_rate: 0
  }
)pb";

proto::Scenario Parse(const std::string& text) {
  auto s = proto::ParseScenarioText(text, "test");
  EXPECT_TRUE(s.ok()) << s.status().message();
  EXPECT_TRUE(proto::ValidateScenario(*s).ok()) << proto::ValidateScenario(*s).message();
  return *s;
}

proto::Scenario Flat() { return Parse(kFlat); }

Command MakeCommand(Command::Kind kind, const std::string& location, const std::string& job = "") {
  Command c;
  c.set_kind(kind);
  c.set_rover("r");
  c.set_location(location);
  c.set_job(job);
  return c;
}

// Runs a world the way the SPA loop does and keeps every report of rover 0.
class Driver {
 public:
  explicit Driver(World& world) : world_(world) {}

  void Do(const Command& c) { ASSERT_TRUE(world_.Apply(c).ok()); }

  // Advances until rover 0 reports `kind` (returned), or `limit` time units pass.
  ActionReport Until(ActionReport::Kind kind, core::Time limit = 10000) {
    const core::Time end = world_.time() + limit;
    for (;;) {
      const proto::Observation o = world_.Observe(0);
      last_ = o;
      for (const ActionReport& r : o.reports()) log_.push_back(r);
      for (size_t i = seen_; i < log_.size(); ++i) {
        if (log_[i].kind() == kind) {
          seen_ = i + 1;
          return log_[i];
        }
      }
      seen_ = log_.size();
      if (world_.time() >= end) {
        ADD_FAILURE() << "no " << ActionReport::Kind_Name(kind) << " by time " << end;
        return ActionReport();
      }
      const core::Time step =
          world_.driving(0) ? 1 : std::min(world_.NextChange(), end) - world_.time();
      world_.Advance(std::max<core::Time>(step, 1));
    }
  }

  const proto::Observation& last() const { return last_; }
  const std::vector<ActionReport>& log() const { return log_; }

 private:
  World& world_;
  std::vector<ActionReport> log_;
  size_t seen_ = 0;
  proto::Observation last_;
};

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

TEST(WorldTest, DrivesStraightInDistanceOverSpeed) {
  World world(Flat(), 1);
  Driver d(world);
  d.Do(MakeCommand(Command::START_MOVING, "b"));
  world.Advance(1);
  EXPECT_TRUE(world.Busy());
  EXPECT_EQ(world.Observe(0).at_site(), "");
  const ActionReport arrived = d.Until(ActionReport::ARRIVED);
  EXPECT_EQ(arrived.site(), "b");
  // 20 m at 1 m per time unit, heading already east: no turn.
  EXPECT_GE(arrived.time(), 20);
  EXPECT_LE(arrived.time(), 21);
  EXPECT_NEAR(arrived.distance_m(), 20.0, 0.05);
  EXPECT_NEAR(arrived.rotation_rad(), 0.0, 1e-6);
  const proto::Observation o = world.Observe(0);
  EXPECT_LE(std::hypot(o.x() - 20.0, o.y()), 0.5);
  EXPECT_EQ(o.at_site(), "b");
  EXPECT_FALSE(world.Busy());
  // The path: from the start, once per time unit, to the arrival.
  const std::vector<PathPoint>& path = world.path(0);
  ASSERT_GE(path.size(), 21u);
  EXPECT_EQ(path.front().time, 0);
  EXPECT_NEAR(path.back().x, 20.0, 0.5);
  for (size_t i = 1; i < path.size(); ++i) EXPECT_EQ(path[i].time, path[i - 1].time + 1);
}

TEST(WorldTest, TurnsThenDrivesAndTheTurnTakesTime) {
  World world(Flat(), 1);
  Driver d(world);
  d.Do(MakeCommand(Command::START_MOVING, "c"));  // 10 m due north: a quarter turn first
  const ActionReport arrived = d.Until(ActionReport::ARRIVED);
  const double turn = std::numbers::pi / 2;  // at 1 rad per time unit
  EXPECT_GE(arrived.time(), static_cast<core::Time>(std::floor(10.0 + turn)));
  EXPECT_LE(arrived.time(), static_cast<core::Time>(std::ceil(10.0 + turn)) + 1);
  EXPECT_NEAR(arrived.rotation_rad(), turn, 0.02);
  EXPECT_NEAR(arrived.distance_m(), 10.0, 0.05);
  EXPECT_NEAR(world.rover_pose(0).heading, turn, 0.02);
}

TEST(WorldTest, FollowsTheWaypointsOfARoute) {
  World world(Flat(), 1);
  Driver d(world);
  // To b (20, 0) by way of (10, 10): two legs of sqrt(200) m, a turn of pi/4 to start
  // and a right angle at the waypoint.
  Command move = MakeCommand(Command::START_MOVING, "b");
  proto::Point* via = move.add_waypoints();
  via->set_x(10);
  via->set_y(10);
  d.Do(move);
  const ActionReport arrived = d.Until(ActionReport::ARRIVED);
  EXPECT_EQ(arrived.site(), "b");
  const double legs = 2 * std::sqrt(200.0);
  EXPECT_NEAR(arrived.distance_m(), legs, 0.05);
  EXPECT_NEAR(arrived.rotation_rad(), std::numbers::pi / 4 + std::numbers::pi / 2, 0.03);
  EXPECT_LE(arrived.time(), static_cast<core::Time>(std::ceil(legs + 3 * std::numbers::pi / 4)) + 1);
  // The path passes the waypoint.
  double closest = 1e9;
  for (const PathPoint& p : world.path(0)) closest = std::min(closest, std::hypot(p.x - 10, p.y - 10));
  EXPECT_LT(closest, 0.6);
  // Energy follows the metres driven: 2 per metre.
  EXPECT_NEAR(static_cast<double>(1000 - world.battery_level(0)), 2 * legs, 2.0);
}

TEST(WorldTest, RefusesARouteAcrossImpassableGroundOrOutOfRange) {
  proto::Scenario cliffs = Flat();
  proto::TerrainZone* zone = cliffs.add_terrain();
  zone->set_name("cliff");
  zone->mutable_rectangle()->set_x_min(14);
  zone->mutable_rectangle()->set_x_max(16);
  zone->mutable_rectangle()->set_y_min(-5);
  zone->mutable_rectangle()->set_y_max(5);
  zone->set_speed_factor(0);
  World world(cliffs, 1);
  Driver d(world);
  d.Do(MakeCommand(Command::START_MOVING, "b"));
  ActionReport refused = d.Until(ActionReport::REFUSED);
  EXPECT_EQ(refused.reason(),
            "r: START_MOVING to 'b': the leg (0.000000, 0.000000) -> (20.000000, 0.000000) crosses "
            "impassable terrain zone 'cliff': route around it");
  EXPECT_FALSE(world.driving(0));
  Command far = MakeCommand(Command::START_MOVING, "b");
  far.add_waypoints()->set_x(2e9);
  d.Do(far);
  refused = d.Until(ActionReport::REFUSED);
  EXPECT_NE(refused.reason().find("waypoints[0] = (2000000000.000000, 0.000000): coordinates must be finite"),
            std::string::npos)
      << refused.reason();
  // Round the cliff it goes.
  Command around = MakeCommand(Command::START_MOVING, "b");
  for (const auto& [x, y] : std::vector<std::pair<double, double>>{{13, 6}, {17, 6}}) {
    proto::Point* p = around.add_waypoints();
    p->set_x(x);
    p->set_y(y);
  }
  d.Do(around);
  EXPECT_EQ(d.Until(ActionReport::ARRIVED).site(), "b");
}

TEST(WorldTest, RuggedTerrainIsSlower) {
  proto::Scenario rugged = Flat();
  proto::TerrainZone* zone = rugged.add_terrain();
  zone->set_name("sand");
  zone->mutable_rectangle()->set_x_min(5);
  zone->mutable_rectangle()->set_x_max(15);
  zone->mutable_rectangle()->set_y_min(-5);
  zone->mutable_rectangle()->set_y_max(5);
  zone->set_speed_factor(0.5);
  World world(rugged, 1);
  ASSERT_EQ(world.terrain().size(), 1u);
  Driver d(world);
  d.Do(MakeCommand(Command::START_MOVING, "b"));
  const ActionReport arrived = d.Until(ActionReport::ARRIVED);
  // 10 m at full speed and 10 m at half speed: 30 time units instead of 20.
  EXPECT_GE(arrived.time(), 30);
  EXPECT_LE(arrived.time(), 31);
  EXPECT_NEAR(arrived.distance_m(), 20.0, 0.05);
}

TEST(WorldTest, BatteryDrainsByDistanceDriven) {
  World world(Flat(), 1);
  Driver d(world);
  d.Do(MakeCommand(Command::START_MOVING, "b"));
  const ActionReport arrived = d.Until(ActionReport::ARRIVED);
  // 2 energy units per metre, whole units only: 1000 - floor(2 * 20) give or take
  // the fraction of a unit still accumulating.
  const int64_t expected = 1000 - static_cast<int64_t>(std::floor(2.0 * arrived.distance_m()));
  EXPECT_NEAR(static_cast<double>(world.battery_level(0)), static_cast<double>(expected), 1.0);
  EXPECT_LE(world.battery_level(0), 961);
  EXPECT_GE(world.battery_level(0), 960);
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

TEST(WorldTest, EmptyBatteryStopsTheRover) {
  proto::Scenario s = Flat();
  s.mutable_rovers(0)->set_energy_per_metre(10);
  s.mutable_rovers(0)->set_initial_level(100);
  s.mutable_rovers(0)->set_energy_per_load(0);
  s.mutable_rovers(0)->set_energy_per_unload(0);
  World world(s, 1);
  Driver d(world);
  d.Do(MakeCommand(Command::START_MOVING, "b"));
  const ActionReport refused = d.Until(ActionReport::REFUSED, 40);
  EXPECT_NE(refused.reason().find("battery empty"), std::string::npos) << refused.reason();
  EXPECT_FALSE(world.driving(0));
  EXPECT_GE(world.battery_level(0), 0);
  EXPECT_NEAR(world.rover_pose(0).x, 10.0, 0.2);  // 100 units buy 10 m
}

TEST(WorldTest, LoadUnloadCycleAndTheFacilityProcessesForItsTime) {
  World world(Flat(), 1);
  Driver d(world);
  d.Do(MakeCommand(Command::START_LOAD, "a", "j"));
  const ActionReport load_started = d.Until(ActionReport::LOAD_STARTED);
  EXPECT_EQ(load_started.time(), 0);
  EXPECT_EQ(load_started.activity().kind(), proto::ActivityRef::LOAD);
  EXPECT_EQ(load_started.activity().index(), 0);
  EXPECT_EQ(world.battery_level(0), 990);  // energy_per_load, at the start
  EXPECT_TRUE(world.Busy());
  EXPECT_EQ(world.NextChange(), 5);
  EXPECT_EQ(d.Until(ActionReport::LOAD_DONE).time(), 5);
  EXPECT_EQ(d.last().carried(), 1);

  d.Do(MakeCommand(Command::START_MOVING, "lab"));
  d.Until(ActionReport::ARRIVED);
  d.Do(MakeCommand(Command::START_UNLOAD, "lab", "j"));
  const ActionReport unload_done = d.Until(ActionReport::UNLOAD_DONE);
  const ActionReport process_started = d.Until(ActionReport::PROCESS_STARTED);
  EXPECT_EQ(process_started.time(), unload_done.time());
  EXPECT_EQ(process_started.facility(), "f");
  EXPECT_EQ(world.Observe(0).facilities(0).processing_job(), "j");

  // The item cannot be loaded back while it is processed.
  d.Do(MakeCommand(Command::START_LOAD, "lab", "j"));
  const ActionReport refused = d.Until(ActionReport::REFUSED);
  EXPECT_EQ(refused.reason(),
            "r: START_LOAD 'j' at 'lab': its item is still being processed by 'f' (30 time "
            "units of work left)");

  const ActionReport process_done = d.Until(ActionReport::PROCESS_DONE);
  EXPECT_EQ(process_done.time() - process_started.time(), 30);
  EXPECT_EQ(process_done.activity().kind(), proto::ActivityRef::PROCESS);
  EXPECT_EQ(process_done.activity().index(), 1);

  d.Do(MakeCommand(Command::START_LOAD, "lab", "j"));
  EXPECT_EQ(d.Until(ActionReport::LOAD_DONE).activity().index(), 1);
  d.Do(MakeCommand(Command::START_MOVING, "b"));
  d.Until(ActionReport::ARRIVED);
  d.Do(MakeCommand(Command::START_UNLOAD, "b", "j"));
  const ActionReport delivered = d.Until(ActionReport::UNLOAD_DONE);
  EXPECT_EQ(delivered.activity().index(), 2);
  EXPECT_EQ(world.completed_jobs(), 1);
  EXPECT_EQ(world.Observe(0).carried(), 0);
  EXPECT_FALSE(world.Busy());
}

TEST(WorldTest, DurationChangesAndDelaysTakeExactlyTheirAmount) {
  World world(Flat(), 1);
  proto::Event longer_load;
  longer_load.mutable_duration_change()->mutable_activity()->set_job("j");
  longer_load.mutable_duration_change()->mutable_activity()->set_kind(proto::ActivityRef::LOAD);
  longer_load.mutable_duration_change()->set_extra(3);
  ASSERT_TRUE(world.Inject(longer_load).ok());
  proto::Event later_load;
  later_load.mutable_activity_delay()->mutable_activity()->set_job("j");
  later_load.mutable_activity_delay()->mutable_activity()->set_kind(proto::ActivityRef::LOAD);
  later_load.mutable_activity_delay()->set_amount(6);
  ASSERT_TRUE(world.Inject(later_load).ok());
  proto::Event longer_process;
  longer_process.set_time(40);  // known while the item is processed
  longer_process.mutable_duration_change()->mutable_activity()->set_job("j");
  longer_process.mutable_duration_change()->mutable_activity()->set_kind(
      proto::ActivityRef::PROCESS);
  longer_process.mutable_duration_change()->mutable_activity()->set_index(1);
  longer_process.mutable_duration_change()->set_extra(7);
  ASSERT_TRUE(world.Inject(longer_process).ok());

  Driver d(world);
  d.Do(MakeCommand(Command::START_LOAD, "a", "j"));
  EXPECT_EQ(d.Until(ActionReport::LOAD_STARTED).time(), 6);
  EXPECT_EQ(d.Until(ActionReport::LOAD_DONE).time(), 6 + 5 + 3);
  d.Do(MakeCommand(Command::START_MOVING, "lab"));
  d.Until(ActionReport::ARRIVED);
  d.Do(MakeCommand(Command::START_UNLOAD, "lab", "j"));
  const core::Time start = d.Until(ActionReport::PROCESS_STARTED).time();
  ASSERT_LT(start, 40);
  EXPECT_EQ(d.Until(ActionReport::PROCESS_DONE).time() - start, 30 + 7);
  for (const ActionReport& r : d.log()) EXPECT_NE(r.kind(), ActionReport::REFUSED) << r.reason();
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

TEST(WorldTest, CapacityLossRefusesALoadWithAReason) {
  World world(Flat(), 1);
  proto::Event loss;
  loss.mutable_capacity_loss()->set_rover("r");
  loss.mutable_capacity_loss()->set_amount(1);
  loss.mutable_capacity_loss()->set_from(0);
  loss.mutable_capacity_loss()->set_to(100);
  ASSERT_TRUE(world.Inject(loss).ok());
  EXPECT_EQ(world.Observe(0).capacity_now(), 0);
  Driver d(world);
  d.Do(MakeCommand(Command::START_LOAD, "a", "j"));
  const ActionReport refused = d.Until(ActionReport::REFUSED);
  EXPECT_EQ(refused.reason(),
            "r: START_LOAD 'j' at 'a': capacity now 0 (1 less 1 lost over [0, 100)), already "
            "carrying 0");
  EXPECT_EQ(refused.job(), "j");
  EXPECT_EQ(world.battery_level(0), 1000);  // nothing consumed
  EXPECT_EQ(world.NextChange(), 100);
  world.Advance(100);
  EXPECT_EQ(world.Observe(0).capacity_now(), 1);
  d.Do(MakeCommand(Command::START_LOAD, "a", "j"));
  EXPECT_EQ(d.Until(ActionReport::LOAD_DONE).time(), 105);
  // Now full: a second item does not fit.
  d.Do(MakeCommand(Command::START_LOAD, "a", "k"));
  EXPECT_NE(d.Until(ActionReport::REFUSED).reason().find("capacity now 1, already carrying 1"),
            std::string::npos);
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

TEST(WorldTest, LunarOxygenBoulderFieldSlowsTheHauler) {
  auto scenario = proto::LoadScenarioFile(std::string(ROVERLOOP_SCENARIOS_DIR) +
                                          "/lunar-oxygen.textproto");
  ASSERT_TRUE(scenario.ok()) << scenario.status().message();
  World world(*scenario, scenario->seed());
  Driver d(world);
  Command go = MakeCommand(Command::START_MOVING, "mine_crater");
  go.set_rover("hauler");
  d.Do(go);
  const ActionReport arrived = d.Until(ActionReport::ARRIVED, 20000);
  const double straight = std::hypot(-340.0, 360.0);
  const double speed = scenario->rovers(0).speed();
  // The last stretch crosses the crater rim (speed factor 0.4, slips).
  EXPECT_GT(static_cast<double>(arrived.time()), straight / speed + 100);
  EXPECT_GE(arrived.distance_m(), straight - 0.5);
  const Pose p = world.rover_pose(0);
  EXPECT_LE(std::hypot(p.x + 340.0, p.y - 360.0), 0.5);
  EXPECT_EQ(world.Observe(0).at_site(), "mine_crater");
}

}  // namespace
}  // namespace roverloop::world
