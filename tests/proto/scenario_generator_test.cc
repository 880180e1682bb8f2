#include "proto/scenario_generator.h"

#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <set>
#include <string>
#include <vector>

#include "core/energy_bounds.h"
#include "proto/scenario_loader.h"
#include "proto/scenario_validator.h"

namespace roverloop::proto {
namespace {

// MakeGeneratedScenario({.seed = 7}) as first drawn (with libstdc++ 12).
constexpr char kPinnedPositions[] =
    "depot(111,66) store_in(105,162) store_out(136,6) bay1(30,199) bay2(30,110) bay3(163,126) "
    "bay4(123,96) ";
constexpr char kPinnedJobs[] =
    "j1: lab2/42 lab1/89 lab3/63; j2: lab1/101 lab2/114 lab4/48; j3: lab3/79 lab4/31 lab2/35 "
    "lab1/39; "
    "j4: lab2/52 lab4/49 lab1/82 lab3/89; j5: lab4/100 lab1/87 lab2/55; j6: lab1/90 lab4/26 "
    "lab3/31 lab2/117; ";

TEST(MakeGeneratedScenarioTest, SameSeedGivesTheSameText) {
  GeneratorOptions options;
  options.seed = 12345;
  const std::string first = ScenarioToText(MakeGeneratedScenario(options));
  EXPECT_EQ(first, ScenarioToText(MakeGeneratedScenario(options)));
  options.seed = 12346;
  EXPECT_NE(first, ScenarioToText(MakeGeneratedScenario(options)));
}

// Pins one instance: the draws must not change across standard libraries or releases
// (a change here changes every generated family; do it on purpose only).
TEST(MakeGeneratedScenarioTest, DrawsArePinned) {
  GeneratorOptions options;
  options.seed = 7;
  const Scenario scenario = MakeGeneratedScenario(options);
  ASSERT_EQ(scenario.sites_size(), 7);
  std::string positions;
  for (const Site& site : scenario.sites()) {
    positions += site.name() + "(" + std::to_string(static_cast<int>(site.x())) + "," +
                 std::to_string(static_cast<int>(site.y())) + ") ";
  }
  std::string jobs;
  for (const Job& job : scenario.jobs()) {
    jobs += job.name() + ":";
    for (const Operation& operation : job.operations()) {
      jobs += " " + operation.facility() + "/" + std::to_string(operation.processing_time());
    }
    jobs += "; ";
  }
  EXPECT_EQ(positions, kPinnedPositions);
  EXPECT_EQ(jobs, kPinnedJobs);
}

// One test over the cross product: every option combination, many seeds.
TEST(MakeGeneratedScenarioTest, ValidTightOrLooseAndMetricForManySeedsAndAllCombos) {
  int instances = 0;
  for (BatteryRegime battery : {BatteryRegime::kTight, BatteryRegime::kLoose}) {
    for (int capacity : {1, 2, 3}) {
      for (auto [min_ops, max_ops] :
           {std::pair{0, 0}, std::pair{1, 2}, std::pair{3, 4}, std::pair{2, 5}}) {
        for (int rovers : {1, 2}) {
          for (int jobs : {2, 7}) {
            for (uint64_t seed = 1; seed <= 6; ++seed) {
              GeneratorOptions options;
              options.battery = battery;
              options.capacity = capacity;
              options.min_operations = min_ops;
              options.max_operations = max_ops;
              options.facilities = 5;
              options.rovers = rovers;
              options.jobs = jobs;
              options.seed = seed * 7919;
              ASSERT_TRUE(ValidateGeneratorOptions(options).ok());
              const Scenario scenario = MakeGeneratedScenario(options);
              SCOPED_TRACE(scenario.name());
              const core::Status valid = ValidateScenario(scenario);
              ASSERT_TRUE(valid.ok()) << valid.message();
              core::StatusOr<core::RobotProblem> problem = MakeRobotProblem(scenario);
              ASSERT_TRUE(problem.ok());
              ASSERT_EQ(problem->jobs.size(), static_cast<size_t>(jobs));
              ASSERT_EQ(problem->rovers.size(), static_cast<size_t>(rovers));
              for (const core::RobotJob& job : problem->jobs) {
                ASSERT_GE(job.operations.size(), static_cast<size_t>(min_ops));
                ASSERT_LE(job.operations.size(), static_cast<size_t>(max_ops));
                std::set<int> facilities;
                for (const core::RobotOperation& operation : job.operations)
                  facilities.insert(operation.facility);
                ASSERT_EQ(facilities.size(), job.operations.size());
              }
              for (const auto& travel : problem->travel) {
                for (size_t a = 0; a < travel.size(); ++a) {
                  for (size_t b = 0; b < travel.size(); ++b) {
                    for (size_t c = 0; c < travel.size(); ++c)
                      ASSERT_LE(travel[a][c], travel[a][b] + travel[b][c]);
                  }
                }
              }
              const core::MissionEnergyBounds bounds = core::CalcMissionEnergyBounds(*problem);
              if (battery == BatteryRegime::kTight) {
                ASSERT_TRUE(bounds.must_wait_to_recharge());
                ASSERT_FALSE(bounds.never_waits_to_recharge());
                // Feasible by waiting: every single consumption fits in the usable battery.
                const core::RoverSpec& rover = problem->rovers[0];
                const int64_t usable = rover.battery_capacity - rover.floor();
                ASSERT_LE(rover.energy_per_load, usable);
                for (const auto& row : problem->transport_energy[0]) {
                  for (int64_t energy : row) ASSERT_LE(energy, usable);
                }
              } else {
                ASSERT_TRUE(bounds.never_waits_to_recharge());
                ASSERT_FALSE(bounds.must_wait_to_recharge());
              }
              ++instances;
            }
          }
        }
      }
    }
  }
  EXPECT_EQ(instances, 2 * 3 * 4 * 2 * 2 * 6);
}

TEST(ValidateGeneratorOptionsTest, NamesEachBadOption) {
  GeneratorOptions options;
  EXPECT_TRUE(ValidateGeneratorOptions(options).ok());
  options.jobs = 0;
  options.capacity = 0;
  options.max_operations = 6;
  EXPECT_EQ(ValidateGeneratorOptions(options).message(),
            "jobs = 0: must be in [1, 100000]\n"
            "capacity = 0: must be in [1, 1000]\n"
            "max_operations = 6 > facilities = 4: a job's operations are on distinct facilities\n"
            "jobs = 0 < rovers = 1: a tight battery needs at least one job per rover (idle rovers' "
            "batteries "
            "would cover the mission)");
  // Above the scenario's limits, the message names them and why.
  options = GeneratorOptions();
  options.jobs = kMaxJobs + 1;
  EXPECT_EQ(ValidateGeneratorOptions(options).message(),
            "jobs = 100001: must be in [1, 100000] (the most a scenario may have: planning takes about 1 KB "
            "per activity)");
  options.jobs = kMaxJobs;
  options.facilities = 10;
  options.max_operations = 6;
  EXPECT_EQ(ValidateGeneratorOptions(options).message(),
            "jobs x max_operations = 100000 x 6 = 600000: at most 500000 operations in all (a scenario's "
            "limit); lower jobs or max_operations");
  options.max_operations = 5;
  EXPECT_TRUE(ValidateGeneratorOptions(options).ok());
  options = GeneratorOptions();
  options.min_operations = 3;
  options.max_operations = 2;
  EXPECT_EQ(ValidateGeneratorOptions(options).message(),
            "max_operations = 2 < min_operations = 3: the range of operations per job is empty");
}

// The shared family: more jobs than laboratories, every laboratory on the route of
// jobs from at least two homes (so rovers working from their own homes meet there),
// jobs that cross the map, valid scenarios, for many sizes and seeds.
TEST(MakeGeneratedScenarioTest, SharedFamilyHasItsStatedProperties) {
  int instances = 0;
  for (BatteryRegime battery : {BatteryRegime::kTight, BatteryRegime::kLoose}) {
    for (int rovers : {1, 2, 3, 5, 8}) {
      for (int facilities : {1, 2, 4}) {
        for (uint64_t seed = 1; seed <= 4; ++seed) {
          GeneratorOptions options;
          options.family = ScenarioFamily::kShared;
          options.battery = battery;
          options.rovers = rovers;
          options.facilities = facilities;
          options.jobs = std::max(2 * facilities, 3 * rovers);
          options.min_operations = 1;
          options.max_operations = std::min(3, facilities);
          options.seed = seed;
          ASSERT_TRUE(ValidateGeneratorOptions(options).ok()) << ValidateGeneratorOptions(options).message();
          const Scenario scenario = MakeGeneratedScenario(options);
          SCOPED_TRACE(scenario.name());
          EXPECT_EQ(ScenarioToText(scenario), ScenarioToText(MakeGeneratedScenario(options)));
          const core::Status valid = ValidateScenario(scenario);
          ASSERT_TRUE(valid.ok()) << valid.message();
          ASSERT_TRUE(MakeRobotProblem(scenario).ok());
          EXPECT_GT(scenario.jobs_size(), scenario.facilities_size());
          const std::vector<int> homes = CalcJobHomes(scenario);
          ASSERT_EQ(homes.size(), static_cast<size_t>(scenario.jobs_size()));
          std::map<std::string, std::set<int>> homes_of_lab;
          std::map<std::string, const Site*> sites;
          for (const Site& site : scenario.sites()) sites[site.name()] = &site;
          for (int j = 0; j < scenario.jobs_size(); ++j) {
            const Job& job = scenario.jobs(j);
            for (const Operation& operation : job.operations()) homes_of_lab[operation.facility()].insert(homes[j]);
            // Across the map: the opposite home is at least 150 m away (H = 3 is the
            // least opposite: 180 sin(60 deg) = 156 m).
            const Site& from = *sites.at(job.origin());
            const Site& to = *sites.at(job.destination());
            EXPECT_GE(std::hypot(from.x() - to.x(), from.y() - to.y()), 150.0) << job.name();
          }
          for (const Facility& facility : scenario.facilities()) {
            EXPECT_GE(homes_of_lab[facility.name()].size(), 2u) << facility.name();
          }
          // Rover rR lives at home (R - 1) mod H: its depot is next to that home.
          const int num_homes = std::max(2, rovers);
          for (int r = 0; r < scenario.rovers_size(); ++r) {
            const Site& depot = *sites.at(scenario.rovers(r).depot());
            const Site& home = *sites.at("home" + std::to_string(r % num_homes + 1));
            EXPECT_LE(std::hypot(depot.x() - home.x(), depot.y() - home.y()), 30.0);
          }
          ++instances;
        }
      }
    }
  }
  EXPECT_EQ(instances, 2 * 5 * 3 * 4);
}

TEST(ValidateGeneratorOptionsTest, SharedFamilyNeedsTwoJobsPerLaboratory) {
  GeneratorOptions options;
  options.family = ScenarioFamily::kShared;
  options.jobs = 7;
  options.facilities = 4;
  options.min_operations = 0;
  options.max_operations = 2;
  EXPECT_EQ(ValidateGeneratorOptions(options).message(),
            "jobs = 7 < 2 x facilities = 8: the shared family puts every laboratory on the route of two jobs "
            "from different homes\n"
            "min_operations = 0: the shared family needs at least one operation per job");
}

}  // namespace
}  // namespace roverloop::proto
