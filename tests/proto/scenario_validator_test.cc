#include "proto/scenario_validator.h"

#include <gtest/gtest.h>

#include <string>

#include "proto/scenario_loader.h"
#include "tests/proto/base_scenario.h"

namespace roverloop::proto {
namespace {

using validator_test::Base;

std::string Errors(const Scenario& scenario) {
  const core::Status status = ValidateScenario(scenario);
  return status.ok() ? "ok" : status.message();
}

TEST(ValidateScenarioTest, BaseIsValid) { EXPECT_EQ(Errors(Base()), "ok"); }

// A name that is not UTF-8 would make every message that carries it unserialisable (a
// link, the trace, report.json): it is refused up front. Overlong forms and surrogates
// are not UTF-8 either; accented names are.
TEST(ValidateScenarioTest, NamesMustBeUtf8) {
  for (const char* bad : {"r\xff" "1", "r\xc0\xaf", "r\xed\xa0\x80", "r\xe2\x82"}) {
    Scenario scenario = Base();
    scenario.mutable_rovers(0)->set_name(bad);
    EXPECT_NE(Errors(scenario).find("rovers[0].name is not valid UTF-8: names are text; write the name in UTF-8"),
              std::string::npos)
        << Errors(scenario);
  }
  Scenario scenario = Base();
  scenario.mutable_rovers(0)->set_name("r\xc3\xa9\xe2\x82\xac\xf0\x9f\x9a\x80");  // "ré€🚀"
  EXPECT_EQ(Errors(scenario), "ok");
}

TEST(ValidateScenarioTest, NonPositiveSpeed) {
  Scenario scenario = Base();
  scenario.mutable_rovers(0)->set_speed(-1);
  EXPECT_EQ(Errors(scenario), "rovers[0] 'r1': speed = -1: must be > 0 and finite");
}

TEST(ValidateScenarioTest, NonPositiveTurnRate) {
  Scenario scenario = Base();
  scenario.mutable_rovers(0)->set_turn_rate(0);
  EXPECT_EQ(Errors(scenario), "rovers[0] 'r1': turn_rate = 0: must be > 0 and finite");
}

TEST(ValidateScenarioTest, TurnRateTooSmallForAnyTrip) {
  Scenario scenario = Base();
  // A half turn of pi / 1e-9 = 3.1e9 time units: the world would turn for that long.
  scenario.mutable_rovers(0)->set_turn_rate(1e-9);
  EXPECT_EQ(Errors(scenario),
            "rovers[0] 'r1': turn_rate = 1e-09 makes a half turn take 3141592654 time units, above the "
            "limit of 1e9 per trip: raise turn_rate");
  // pi / 1e-300 does not fit in a time at all (it overflowed travel times before).
  scenario.mutable_rovers(0)->set_turn_rate(1e-300);
  EXPECT_EQ(Errors(scenario),
            "rovers[0] 'r1': turn_rate = 1e-300 makes a half turn take 3.141592653589793e+300 time units, "
            "above the limit of 1e9 per trip: raise turn_rate");
  // Just within the limit: pi / 3.2e-9 = 9.8e8.
  scenario.mutable_rovers(0)->set_turn_rate(3.2e-9);
  EXPECT_EQ(Errors(scenario), "ok");
}

TEST(ValidateScenarioTest, SpeedTooSmallForTheLongestTrip) {
  Scenario scenario = Base();
  // The longest trip, depot to b, is 5 m: 5 / 4e-9 = 1.25e9 time units.
  scenario.mutable_rovers(0)->set_speed(4e-9);
  EXPECT_EQ(Errors(scenario),
            "rovers[0] 'r1': speed = 4e-09 makes the trip from 'depot' to 'b' (5 m) take more than 1e9 "
            "time units, the limit per trip (turn included): raise speed");
  // 5 / 6e-9 = 8.3e8 fits; with a half turn of pi / 2e-9 = 1.6e9 added it does not, but
  // that turn is refused on its own first.
  scenario.mutable_rovers(0)->set_speed(6e-9);
  EXPECT_EQ(Errors(scenario), "ok");
  scenario.mutable_rovers(0)->set_turn_rate(1.5e-8);  // half turn 2.1e8: 8.3e8 + 2.1e8 > 1e9
  EXPECT_EQ(Errors(scenario),
            "rovers[0] 'r1': speed = 6e-09 makes the trip from 'depot' to 'b' (5 m) take more than 1e9 "
            "time units, the limit per trip (turn included): raise speed");
}

TEST(ValidateScenarioTest, UnnamedEntitiesArePathedByIndexAlone) {
  Scenario scenario = Base();
  scenario.mutable_rovers(0)->set_name("");
  scenario.mutable_rovers(0)->set_speed(0);
  EXPECT_EQ(Errors(scenario),
            "rovers[0].name is empty: every rover needs a unique name\n"
            "rovers[0].speed = 0: must be > 0 and finite");
}

TEST(ValidateScenarioTest, OperationOnUnknownFacility) {
  Scenario scenario = Base();
  scenario.mutable_jobs(1)->mutable_operations(0)->set_facility("lab9");
  EXPECT_EQ(Errors(scenario),
            "jobs[1] 'j2': operations[0].facility = 'lab9': no such facility (facilities are: "
            "lab1, lab2)");
}

TEST(ValidateScenarioTest, JobVisitsAFacilityTwice) {
  Scenario scenario = Base();
  Operation* again = scenario.mutable_jobs(0)->add_operations();
  again->set_facility("lab1");
  again->set_processing_time(1);
  EXPECT_EQ(Errors(scenario),
            "jobs[0] 'j1' visits facility 'lab1' twice (operations[0] and operations[2]): a job's "
            "operations "
            "are on distinct facilities");
}

// Sizes come first: past kMaxJobs jobs or kMaxOperations operations nothing else is
// checked (and nothing is built), with a message that names the limit.
TEST(ValidateScenarioTest, TooManyJobsOrOperations) {
  Scenario scenario = Base();
  while (scenario.jobs_size() <= kMaxJobs) *scenario.add_jobs() = scenario.jobs(0);
  EXPECT_EQ(Errors(scenario),
            "jobs has 100001 entries: at most 100000 (planning takes about 1 KB per activity); split the "
            "scenario");
  scenario = Base();
  int64_t operations = 0;
  for (const Job& job : scenario.jobs()) operations += job.operations_size();
  Job* job = scenario.mutable_jobs(0);
  while (operations <= kMaxOperations) {
    *job->add_operations() = job->operations(0);
    ++operations;
  }
  EXPECT_EQ(Errors(scenario),
            "jobs have 500001 operations in all: at most 500000 (planning takes about 1 KB per "
            "activity); split the scenario");
  // Jobs each on the same facilities are fine: a facility is visited twice only within a job.
  scenario = Base();
  for (int i = 0; i < 3; ++i) {
    Job* copy = scenario.add_jobs();
    *copy = scenario.jobs(0);
    copy->set_name("copy" + std::to_string(i));
  }
  EXPECT_EQ(Errors(scenario), "ok");
}

TEST(ValidateScenarioTest, DuplicateNames) {
  Scenario scenario = Base(R"pb(
    sites { name: "c" x: 9 y: 9 }
    facilities { name: "lab2" site: "c" }
  )pb");
  EXPECT_EQ(Errors(scenario),
            "sites[4].name = 'c': already the name of sites[3]: names must be unique among sites\n"
            "facilities[2].name = 'lab2': already the name of facilities[1]: names must be unique "
            "among facilities");
}

TEST(ValidateScenarioTest, SiteThatDoesNotExist) {
  Scenario scenario = Base();
  scenario.mutable_jobs(0)->set_destination("nowhere");
  scenario.mutable_facilities(0)->set_site("");
  EXPECT_EQ(Errors(scenario),
            "facilities[0] 'lab1': site is empty: name a site (sites are: depot, a, b, c)\n"
            "jobs[0] 'j1': destination = 'nowhere': no such site (sites are: depot, a, b, c)");
}

TEST(ValidateScenarioTest, UsageThresholdOutsideZeroOne) {
  Scenario scenario = Base();
  scenario.mutable_rovers(0)->set_usage_threshold(1.5);
  EXPECT_EQ(Errors(scenario),
            "rovers[0] 'r1': usage_threshold = 1.5: must be in (0, 1] (the share of the battery "
            "that may be used; "
            "leave it unset for 1)");
  scenario.mutable_rovers(0)->set_usage_threshold(0);
  EXPECT_EQ(Errors(scenario),
            "rovers[0] 'r1': usage_threshold = 0: must be in (0, 1] (the share of the battery that "
            "may be used; "
            "leave it unset for 1)");
}

TEST(ValidateScenarioTest, InitialLevelAboveCapacity) {
  Scenario scenario = Base();
  scenario.mutable_rovers(0)->set_initial_level(120);
  EXPECT_EQ(Errors(scenario),
            "rovers[0] 'r1': initial_level = 120 > battery_capacity = 100: a battery cannot hold "
            "more than its "
            "capacity; lower initial_level or leave it unset (full)");
}

TEST(ValidateScenarioTest, InitialLevelBelowFloor) {
  Scenario scenario = Base();
  scenario.mutable_rovers(0)->set_initial_level(10);
  EXPECT_EQ(Errors(scenario),
            "rovers[0] 'r1': initial_level = 10 < floor = 20 (battery_capacity * (1 - "
            "usage_threshold)): the level "
            "may never be below the floor; raise initial_level or usage_threshold");
}

TEST(ValidateScenarioTest, CapacityBelowOne) {
  Scenario scenario = Base();
  scenario.mutable_rovers(0)->set_capacity(0);
  EXPECT_EQ(Errors(scenario), "rovers[0] 'r1': capacity = 0: must be >= 1 (items carried at once)");
}

TEST(ValidateScenarioTest, NegativeDurations) {
  Scenario scenario = Base();
  scenario.mutable_rovers(0)->set_load_duration(-5);
  scenario.mutable_jobs(0)->mutable_operations(1)->set_processing_time(-3);
  EXPECT_EQ(Errors(scenario),
            "jobs[0] 'j1': operations[1].processing_time = -3: must be >= 0 (time units)\n"
            "rovers[0] 'r1': load_duration = -5: must be >= 0 (time units)");
}

TEST(ValidateScenarioTest, SingleLoadAboveUsableBattery) {
  Scenario scenario = Base();
  scenario.mutable_rovers(0)->set_energy_per_load(90);
  EXPECT_EQ(Errors(scenario),
            "rovers[0] 'r1': energy_per_load = 90 > usable battery 80 (battery_capacity 100 - "
            "floor 20): no load "
            "could ever start; lower energy_per_load or raise battery_capacity or usage_threshold");
}

TEST(ValidateScenarioTest, JobLoadsAndUnloadsExceedBatteryWithoutCharging) {
  Scenario scenario = Base();
  scenario.mutable_rovers(0)->set_charge_rate(0);
  scenario.mutable_rovers(0)->set_energy_per_load(15);
  scenario.mutable_rovers(0)->set_energy_per_unload(12);
  // j1: 3 loads and 3 unloads = 81 > 80; j2: 2 and 2 = 54 fits.
  EXPECT_EQ(Errors(scenario),
            "jobs[0] 'j1': no rover can do its 3 loads and 3 unloads without recharging: rover "
            "'r1' needs 3 * 15 + "
            "3 * 12 = 81 energy units but can use only initial_level 100 - floor 20 = 80, and "
            "charge_rate = 0: "
            "lower the load/unload energies, raise battery_capacity or usage_threshold, or give a "
            "rover a "
            "charge_rate");
  // With charging, the rover waits between consumptions: feasible.
  scenario.mutable_rovers(0)->set_charge_rate(1);
  EXPECT_EQ(Errors(scenario), "ok");
}

TEST(ValidateScenarioTest, NoSitesNoRovers) {
  EXPECT_EQ(Errors(Scenario()),
            "sites is empty: a scenario needs at least one site\n"
            "rovers is empty: a scenario needs at least one rover");
}

TEST(ValidateScenarioTest, ZonePolygonsMustBeSimpleWithThreeVertices) {
  EXPECT_EQ(Errors(Base(R"pb(
    terrain {
      name: "knot"
      polygon {
        vertices { x: 100 y: 100 }
        vertices { x: 120 y: 110 }
        vertices { x: 120 y: 100 }
        vertices { x: 100 y: 104 }
      }
      speed_factor: 0.5
    }
    terrain {
      name: "line"
      polygon {
        vertices { x: 100 y: 100 }
        vertices { x: 110 y: 110 }
      }
      speed_factor: 0.5
    }
  )pb")),
            "terrain[0] 'knot': polygon crosses itself: edge vertices[0] -> vertices[1] meets edge "
            "vertices[2] -> vertices[3]: a zone must be a simple polygon; reorder or remove vertices\n"
            "terrain[1] 'line': polygon has 2 vertices: a polygon needs at least 3");
}

TEST(ValidateScenarioTest, ImpassableGroundHoldsNoSiteAndClosesNoneOff) {
  // Site b (3, 4) stands in a pit.
  EXPECT_EQ(Errors(Base(R"pb(
    terrain { name: "pit" rectangle { x_min: 2.5 y_min: 3.5 x_max: 3.5 y_max: 4.5 } speed_factor: 0 }
  )pb")),
            "sites[2] 'b' lies inside terrain[0] 'pit', which is impassable (speed_factor 0): move the "
            "site or the zone");
  // A ring of cliffs round site c (0, 4).
  const std::string ring = R"pb(
    terrain { name: "n" rectangle { x_min: -1 y_min: 4.8 x_max: 1 y_max: 5 } speed_factor: 0 }
    terrain { name: "s" rectangle { x_min: -1 y_min: 3 x_max: 1 y_max: 3.2 } speed_factor: 0 }
    terrain { name: "w" rectangle { x_min: -1 y_min: 3 x_max: -0.8 y_max: 5 } speed_factor: 0 }
    terrain { name: "e" rectangle { x_min: 0.8 y_min: 3 x_max: 1 y_max: 5 } speed_factor: 0 }
  )pb";
  EXPECT_EQ(Errors(Base(ring)),
            "sites[3] 'c' cannot be reached from the depot 'depot' of rovers[0] 'r1': impassable "
            "ground (speed_factor 0, or slips that undo speed x speed_factor) closes it off; open a "
            "way or move the site");
  // Straight lines would drive into impassable ground.
  EXPECT_EQ(Errors(Base(R"pb(
    terrain { name: "pit" rectangle { x_min: 10 y_min: 10 x_max: 11 y_max: 11 } speed_factor: 0 }
    planning { travel: STRAIGHT_LINE }
  )pb")),
            "planning.travel = STRAIGHT_LINE with terrain[0] 'pit' impassable (speed_factor 0): "
            "straight trips could cross it; plan ROUTES");
  // Slips that undo all the progress of r1 (speed 1 x 0.5 = 0.5 x 1 m) close c off too.
  EXPECT_NE(Errors(Base(R"pb(
    terrain {
      name: "bog"
      rectangle { x_min: -1 y_min: 3 x_max: 1 y_max: 5 }
      speed_factor: 0.5
      slip_probability: 0.5
      slip_size_m: 1
    }
  )pb")).find("sites[3] 'c' cannot be reached"),
            std::string::npos);
}

TEST(ValidateScenarioTest, SlipQuantileIsZeroOrAnUpperQuantile) {
  EXPECT_EQ(Errors(Base("planning { slip_quantile: 0.9 }")), "ok");
  EXPECT_EQ(Errors(Base("planning { slip_quantile: 0.3 }")),
            "planning.slip_quantile = 0.3: must be 0 (plan the expected slips) or in [0.5, 1) (a "
            "quantile)");
}

TEST(ValidateScenarioTest, TerrainZones) {
  Scenario scenario = Base(R"pb(
    terrain {
      name: "rocks"
      rectangle { x_min: 5 y_min: 0 x_max: 1 y_max: 2 }
      speed_factor: -0.5
    }
    terrain {
      name: "flat"
      polygon {
        vertices { x: 0 y: 0 }
        vertices { x: 1 y: 1 }
        vertices { x: 2 y: 2 }
      }
      speed_factor: 0.5
      slip_probability: 2
    }
    terrain { name: "void" speed_factor: 1 slip_size_m: -1 }
  )pb");
  EXPECT_EQ(Errors(scenario),
            "terrain[0] 'rocks': rectangle: x_min = 5 >= x_max = 1: must be x_min < x_max\n"
            "terrain[0] 'rocks': speed_factor = -0.5: must be in [0, 1] (the share of nominal "
            "speed kept inside the zone; 0 is impassable)\n"
            "terrain[1] 'flat': polygon has zero area: its vertices must not all lie on one line\n"
            "terrain[1] 'flat': slip_probability = 2: must be in [0, 1]\n"
            "terrain[2] 'void' has no region: set rectangle or polygon\n"
            "terrain[2] 'void': slip_size_m = -1: must be >= 0 and finite");
}

TEST(ValidateScenarioTest, NonFiniteCoordinate) {
  Scenario scenario = Base();
  scenario.mutable_sites(1)->set_x(std::numeric_limits<double>::infinity());
  EXPECT_EQ(Errors(scenario), "sites[1] 'a': x = inf: must be finite and within +-1e9 m");
}

constexpr char kTravel[] = R"pb(
  travel {
    sites: [ "depot", "a", "b", "c" ]
    rows {
      from: "depot"
      times: [ 0, 3, 5, 4 ]
    }
    rows {
      from: "a"
      times: [ 3, 0, 4, 5 ]
    }
    rows {
      from: "b"
      times: [ 5, 4, 0, 3 ]
    }
    rows {
      from: "c"
      times: [ 4, 5, 3, 0 ]
    }
  }
)pb";

TEST(ValidateScenarioTest, TravelMatrixIsValid) { EXPECT_EQ(Errors(Base(kTravel)), "ok"); }

TEST(ValidateScenarioTest, TravelMatrixBreakingTriangleInequality) {
  Scenario scenario = Base(kTravel);
  // depot -> b direct 20, via a: 3 + 4.
  scenario.mutable_travel()->mutable_rows(0)->set_times(2, 20);
  EXPECT_EQ(Errors(scenario),
            "travel['depot']['b'] = 20 > travel['depot']['a'] + travel['a']['b'] = 3 + 4: the "
            "travel matrix must "
            "satisfy the triangle inequality\n"
            "travel['depot']['b'] = 20 > travel['depot']['c'] + travel['c']['b'] = 4 + 3: the "
            "travel matrix must "
            "satisfy the triangle inequality");
}

TEST(ValidateScenarioTest, TravelMatrixOfTheWrongSize) {
  Scenario scenario = Base(kTravel);
  scenario.mutable_travel()->mutable_rows()->RemoveLast();
  scenario.mutable_travel()->mutable_rows(1)->mutable_times()->RemoveLast();
  EXPECT_EQ(
      Errors(scenario),
      "travel.rows[1] 'a' has 3 times but travel.sites has 4 columns: give one time per column\n"
      "travel.rows lacks a row from site 'c': give one row per site (3 rows for 4 sites)");
  scenario = Base(kTravel);
  scenario.mutable_travel()->mutable_sites()->RemoveLast();
  scenario.mutable_travel()->add_sites("a");
  EXPECT_EQ(Errors(scenario),
            "travel.sites[3] = 'a': already travel.sites[1]: list every site exactly once\n"
            "travel.sites lacks site 'c': list every site exactly once (4 names for 4 sites)");
}

TEST(ValidateScenarioTest, TravelMatrixValues) {
  Scenario scenario = Base(kTravel);
  scenario.mutable_travel()->mutable_rows(1)->set_times(1, 2);
  scenario.mutable_travel()->mutable_rows(2)->set_times(0, -1);
  EXPECT_EQ(Errors(scenario),
            "travel['a']['a'] = 2: must be 0 (a site is no distance from itself)\n"
            "travel['b']['depot'] = -1: must be >= 0 (time units)");
}

TEST(ValidateScenarioTest, PlanningDefaults) {
  Scenario scenario = Base(R"pb(planning { max_fail: -1 time_limit_s: -2 })pb");
  EXPECT_EQ(Errors(scenario),
            "planning.max_fail = -1: must be >= 0 (iterations)\n"
            "planning.time_limit_s = -2: must be >= 0 and finite");
}

TEST(ValidateScenarioTest, ListsEveryError) {
  Scenario scenario = Base();
  scenario.mutable_rovers(0)->set_speed(0);
  scenario.mutable_rovers(0)->set_capacity(0);
  scenario.mutable_rovers(0)->set_charge_rate(-1);
  const std::string errors = Errors(scenario);
  EXPECT_EQ(std::count(errors.begin(), errors.end(), '\n'), 2) << errors;
}

}  // namespace
}  // namespace roverloop::proto
