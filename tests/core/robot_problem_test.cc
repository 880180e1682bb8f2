// The robot problem as data (core/robot_problem.h): a battery's floor from its usage
// threshold, and the problem of one rover alone (MakeRoverProblem).

#include "core/robot_problem.h"

#include <gtest/gtest.h>

#include <vector>

namespace roverloop::core {
namespace {

TEST(RoverSpecFloor, CeilingOfTheUnusableShare) {
  RoverSpec rover;
  rover.battery_capacity = 1600;
  rover.usage_threshold = 0.8;  // 1600 x 0.2 = 320.00000000000006 in doubles
  EXPECT_EQ(rover.floor(), 320) << "rounding noise does not lift the floor by one";
  rover.usage_threshold = 1.0;
  EXPECT_EQ(rover.floor(), 0);
  rover.battery_capacity = 10;
  rover.usage_threshold = 0.75;  // 2.5
  EXPECT_EQ(rover.floor(), 3);
  rover.usage_threshold = 0.01;  // 9.9
  EXPECT_EQ(rover.floor(), 10);
}

// Three sites, three jobs, two rovers whose matrices differ (rover r's times are
// (r + 1) x distance index, its energies 10 x that).
RobotProblem TwoRovers(bool routes) {
  RobotProblem p;
  p.name = "pair";
  p.sites = {{"depot", 0, 0}, {"lab", 10, 0}, {"store", 20, 0}};
  p.facilities = {{"oven", 1}};
  for (const char* name : {"j0", "j1", "j2"}) p.jobs.push_back({name, 0, {{0, 5}}, 2});
  for (int r = 0; r < 2; ++r) {
    RoverSpec rover;
    rover.name = r == 0 ? "ant" : "bee";
    rover.capacity = r + 1;
    p.rovers.push_back(rover);
    std::vector<std::vector<Time>> travel(3, std::vector<Time>(3));
    std::vector<std::vector<int64_t>> energy(3, std::vector<int64_t>(3));
    for (int i = 0; i < 3; ++i) {
      for (int j = 0; j < 3; ++j) {
        travel[i][j] = (r + 1) * (i > j ? i - j : j - i);
        energy[i][j] = 10 * travel[i][j];
      }
    }
    p.travel.push_back(travel);
    p.transport_energy.push_back(energy);
    if (routes) {
      std::vector<std::vector<Route>> rover_routes(3, std::vector<Route>(3));
      rover_routes[0][2].length_m = 20.0 + r;
      p.routes.push_back(rover_routes);
    }
  }
  return p;
}

TEST(MakeRoverProblemTest, OneRoverItsMatricesAndTheChosenJobsInOrder) {
  const RobotProblem all = TwoRovers(true);
  const StatusOr<RobotProblem> bee = MakeRoverProblem(all, 1, {2, 0});
  ASSERT_TRUE(bee.ok()) << bee.status().message();
  EXPECT_EQ(bee->name, "pair");
  EXPECT_EQ(bee->sites.size(), 3u);
  EXPECT_EQ(bee->facilities.size(), 1u);
  ASSERT_EQ(bee->rovers.size(), 1u);
  EXPECT_EQ(bee->rovers[0].name, "bee");
  EXPECT_EQ(bee->rovers[0].capacity, 2);
  ASSERT_EQ(bee->jobs.size(), 2u);
  EXPECT_EQ(bee->jobs[0].name, "j2");
  EXPECT_EQ(bee->jobs[1].name, "j0");
  ASSERT_EQ(bee->travel.size(), 1u);
  EXPECT_EQ(bee->travel[0][0][2], 4);
  EXPECT_EQ(bee->transport_energy[0][0][2], 40);
  ASSERT_EQ(bee->routes.size(), 1u);
  EXPECT_EQ(bee->routes[0][0][2].length_m, 21.0);
}

TEST(MakeRoverProblemTest, NoJobsGivenMeansEveryJobAndNoRoutesStayNone) {
  const StatusOr<RobotProblem> ant = MakeRoverProblem(TwoRovers(false), 0, {});
  ASSERT_TRUE(ant.ok()) << ant.status().message();
  ASSERT_EQ(ant->jobs.size(), 3u);
  EXPECT_EQ(ant->jobs[1].name, "j1");
  EXPECT_EQ(ant->travel[0][0][2], 2);
  EXPECT_TRUE(ant->routes.empty());
}

TEST(MakeRoverProblemTest, RefusesWhatDoesNotExistWithTheRule) {
  const RobotProblem all = TwoRovers(false);
  EXPECT_EQ(MakeRoverProblem(all, 2, {}).status().message(),
            "rover = 2: must be in [0, 2) with a travel and energy matrix per rover");
  EXPECT_EQ(MakeRoverProblem(all, -1, {}).status().message(),
            "rover = -1: must be in [0, 2) with a travel and energy matrix per rover");
  EXPECT_EQ(MakeRoverProblem(all, 0, {1, 3}).status().message(),
            "jobs[1] = 3: must be a distinct job index in [0, 3)");
  EXPECT_EQ(MakeRoverProblem(all, 0, {1, 1}).status().message(),
            "jobs[1] = 1: must be a distinct job index in [0, 3)");
  RobotProblem short_matrices = all;
  short_matrices.transport_energy.pop_back();
  EXPECT_FALSE(MakeRoverProblem(short_matrices, 0, {}).ok()) << "an energy matrix per rover";
  RobotProblem short_routes = TwoRovers(true);
  short_routes.routes.pop_back();
  EXPECT_FALSE(MakeRoverProblem(short_routes, 0, {}).ok()) << "routes for every rover or none";
}

}  // namespace
}  // namespace roverloop::core
