#pragma once
// Small random fleets for the fleet solver and fleet bound tests: sites in a 30 x 30
// square, rovers each at its own depot. Header-only test code.

#include <cstdint>
#include <string>

#include "core/random.h"
#include "core/robot_problem.h"
#include "tests/core/exact_robot_search.h"

namespace roverloop::core::fleet_test {

// A rover with arm times 2, capacity 1 and a battery that never binds.
inline RoverSpec MakeRover(const std::string& name, int depot) {
  RoverSpec rover;
  rover.name = name;
  rover.depot = depot;
  rover.load_duration = 2;
  rover.unload_duration = 2;
  rover.capacity = 1;
  rover.battery_capacity = 100;
  rover.usage_threshold = 1.0;
  rover.initial_level = 100;
  return rover;
}

struct RandomFleetOptions {
  // Each job is released at 0, or (with probability 0.3) at a draw in [0, 20].
  bool releases = false;
  // Rovers spend energy (loads, unloads, 0.5 a metre) from a battery of 60 that must
  // recharge, and carry 1 or 2 items.
  bool energy = false;
};

// `rovers` rovers at depots 0..rovers-1, then `facilities` sites each with a facility,
// then 2 more sites; `jobs` jobs of 1-2 operations between random sites. The same seed
// and options give the same problem.
inline RobotProblem MakeRandomProblem(uint64_t seed, int rovers, int jobs, int facilities,
                                      RandomFleetOptions options = {}) {
  Prng prng(seed);
  RobotProblem problem;
  problem.name = "random-" + std::to_string(seed);
  const int sites = rovers + facilities + 2;
  for (int s = 0; s < sites; ++s) {
    problem.sites.push_back({"s" + std::to_string(s), static_cast<double>(prng.UniformInt(0, 30)),
                             static_cast<double>(prng.UniformInt(0, 30))});
  }
  for (int f = 0; f < facilities; ++f) problem.facilities.push_back({"f" + std::to_string(f), rovers + f});
  for (int j = 0; j < jobs; ++j) {
    RobotJob job;
    job.name = "j" + std::to_string(j);
    job.origin = static_cast<int>(prng.UniformInt(0, sites - 1));
    job.destination = static_cast<int>(prng.UniformInt(0, sites - 1));
    if (options.releases) job.release = prng.Bernoulli(0.3) ? prng.UniformInt(0, 20) : 0;
    const int first = static_cast<int>(prng.UniformInt(0, facilities - 1));
    job.operations.push_back({first, prng.UniformInt(5, 25)});
    if (facilities > 1 && prng.Bernoulli(0.5)) {
      job.operations.push_back({(first + 1) % facilities, prng.UniformInt(5, 25)});
    }
    problem.jobs.push_back(job);
  }
  for (int r = 0; r < rovers; ++r) {
    RoverSpec rover = MakeRover("r" + std::to_string(r), r);
    if (options.energy) {
      rover.energy_per_load = rover.energy_per_unload = 10;
      rover.battery_capacity = 60;
      rover.initial_level = 60;
      rover.usage_threshold = 0.9;
      rover.charge_rate = 1;
      rover.capacity = static_cast<int>(prng.UniformInt(1, 2));
      rover.energy_per_metre = 0.5;
    }
    problem.rovers.push_back(rover);
  }
  exact::FillTravel(problem);
  return problem;
}

}  // namespace roverloop::core::fleet_test
