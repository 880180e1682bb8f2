#pragma once
// A one-job mission small enough to check by hand, for the tests of one part of the
// agent (dispatcher, execution monitor). Sites depot (0, 0), mine (10, 0), lab (10, 5),
// store (0, 5); facility "lab" at the lab; job "rock" from the mine through the lab (6
// time units) to the store; rover "r1" at 1 m per time unit, loads and unloads of 2,
// no energy costs. Activities L0, U1, P1, L1, Uend; the earliest plan: drive 10, L0
// [10, 12), drive 5, U1 [17, 19), P1 [19, 25), L1 [25, 27), drive 10, Uend [37, 39).

#include <cmath>
#include <vector>

#include "agents/activity_catalog.h"
#include "core/robot_model.h"
#include "core/robot_problem.h"

namespace roverloop::agents {

inline core::RobotProblem MakeRockProblem() {
  core::RobotProblem p;
  p.name = "rock";
  p.sites = {{"depot", 0, 0}, {"mine", 10, 0}, {"lab", 10, 5}, {"store", 0, 5}};
  p.facilities = {{"lab", 2}};
  p.jobs = {{"rock", 1, {{0, 6}}, 3}};
  core::RoverSpec rover;
  rover.name = "r1";
  rover.load_duration = 2;
  rover.unload_duration = 2;
  rover.battery_capacity = 100;
  rover.initial_level = 100;
  p.rovers = {rover};
  const size_t n = p.sites.size();
  p.travel.assign(1, std::vector<std::vector<core::Time>>(n, std::vector<core::Time>(n, 0)));
  p.transport_energy = p.travel;
  for (size_t i = 0; i < n; ++i) {
    for (size_t j = 0; j < n; ++j) {
      p.travel[0][i][j] = static_cast<core::Time>(
          std::ceil(std::hypot(p.sites[i].x - p.sites[j].x, p.sites[i].y - p.sites[j].y)));
    }
  }
  return p;
}

// The problem, its compiled model and the catalog over both, kept together.
struct RockMission {
  core::RobotProblem problem = MakeRockProblem();
  core::RobotModel robot = core::CompileRobotProblem(problem).value();
  ActivityCatalog catalog{problem, robot};
  // The chain of job "rock": L0, U1, P1, L1, Uend.
  core::ActivityId L0() const { return robot.job_activities[0][0]; }
  core::ActivityId U1() const { return robot.job_activities[0][1]; }
  core::ActivityId P1() const { return robot.job_activities[0][2]; }
  core::ActivityId L1() const { return robot.job_activities[0][3]; }
  core::ActivityId Uend() const { return robot.job_activities[0][4]; }
  // The earliest plan of the file comment.
  core::Schedule Plan() const {
    core::Schedule s;
    s.start.assign(robot.activities.size(), 0);
    s.start[static_cast<size_t>(L0())] = 10;
    s.start[static_cast<size_t>(U1())] = 17;
    s.start[static_cast<size_t>(P1())] = 19;
    s.start[static_cast<size_t>(L1())] = 25;
    s.start[static_cast<size_t>(Uend())] = 37;
    s.makespan = 39;
    return s;
  }
};

}  // namespace roverloop::agents
