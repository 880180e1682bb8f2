#include "core/energy_bounds.h"

#include <algorithm>
#include <limits>

#include "core/check.h"

namespace roverloop::core {
namespace {

constexpr int64_t kSaturated = std::numeric_limits<int64_t>::max();

int64_t SaturatingAdd(int64_t a, int64_t b) {
  int64_t sum = 0;
  return __builtin_add_overflow(a, b, &sum) ? kSaturated : sum;
}
int64_t SaturatingMul(int64_t a, int64_t b) {
  int64_t product = 0;
  return __builtin_mul_overflow(a, b, &product) ? kSaturated : product;
}

// The weight of a minimum spanning tree (Prim, dense) over `nodes` and a root, with
// `cost[i][j]` between sites and `root_cost[i]` from the root to site i.
int64_t CalcSpanningTreeWeight(const std::vector<int>& nodes,
                               const std::vector<std::vector<int64_t>>& cost,
                               const std::vector<int64_t>& root_cost) {
  std::vector<int64_t> best(nodes.size());
  std::vector<bool> in_tree(nodes.size(), false);
  for (size_t k = 0; k < nodes.size(); ++k) best[k] = root_cost[static_cast<size_t>(nodes[k])];
  int64_t weight = 0;
  for (size_t step = 0; step < nodes.size(); ++step) {
    size_t next = nodes.size();
    for (size_t k = 0; k < nodes.size(); ++k) {
      if (!in_tree[k] && (next == nodes.size() || best[k] < best[next])) next = k;
    }
    in_tree[next] = true;
    weight = SaturatingAdd(weight, best[next]);
    for (size_t k = 0; k < nodes.size(); ++k) {
      if (in_tree[k]) continue;
      best[k] =
          std::min(best[k], cost[static_cast<size_t>(nodes[next])][static_cast<size_t>(nodes[k])]);
    }
  }
  return weight;
}

}  // namespace

bool MissionEnergyBounds::must_wait_to_recharge() const {
  const int64_t available =
      SaturatingAdd(fleet_initial_usable, SaturatingMul(fleet_charge_rate, serial_makespan));
  return available != kSaturated && min_fleet_energy > available;
}

bool MissionEnergyBounds::never_waits_to_recharge() const {
  for (size_t r = 0; r < max_rover_energy.size(); ++r) {
    if (rover_initial_usable[r] < max_rover_energy[r]) return false;
  }
  return true;
}

MissionEnergyBounds CalcMissionEnergyBounds(const RobotProblem& problem) {
  ROVERLOOP_CHECK(!problem.rovers.empty());
  ROVERLOOP_CHECK(problem.travel.size() == problem.rovers.size());
  ROVERLOOP_CHECK(problem.transport_energy.size() == problem.rovers.size());
  MissionEnergyBounds bounds;
  const size_t n = problem.sites.size();

  // The serial schedule of rover 0: the arm waits out every travel and processing.
  const RoverSpec& first = problem.rovers[0];
  const auto& travel = problem.travel[0];
  size_t at = static_cast<size_t>(first.depot);
  Time t = 0;
  for (const RobotJob& job : problem.jobs) {
    t += travel[at][static_cast<size_t>(job.origin)] + first.load_duration;
    at = static_cast<size_t>(job.origin);
    for (const RobotOperation& operation : job.operations) {
      const size_t site =
          static_cast<size_t>(problem.facilities[static_cast<size_t>(operation.facility)].site);
      t += travel[at][site] + first.unload_duration + operation.processing + first.load_duration;
      at = site;
    }
    t += travel[at][static_cast<size_t>(job.destination)] + first.unload_duration;
    at = static_cast<size_t>(job.destination);
  }
  bounds.serial_makespan = t;

  // Loads and unloads at the cheapest rover's price.
  int64_t cheapest_load = kSaturated;
  int64_t cheapest_unload = kSaturated;
  for (const RoverSpec& rover : problem.rovers) {
    cheapest_load = std::min(cheapest_load, rover.energy_per_load);
    cheapest_unload = std::min(cheapest_unload, rover.energy_per_unload);
  }
  int64_t arm_activities = 0;  // loads plus unloads
  int64_t arm_energy = 0;
  std::vector<bool> required(n, false);
  for (const RobotJob& job : problem.jobs) {
    const int64_t count = static_cast<int64_t>(job.operations.size()) + 1;
    arm_activities = SaturatingAdd(arm_activities, 2 * count);
    arm_energy = SaturatingAdd(arm_energy,
                               SaturatingMul(count, SaturatingAdd(cheapest_load, cheapest_unload)));
    required[static_cast<size_t>(job.origin)] = true;
    required[static_cast<size_t>(job.destination)] = true;
    for (const RobotOperation& operation : job.operations) {
      required[static_cast<size_t>(
          problem.facilities[static_cast<size_t>(operation.facility)].site)] = true;
    }
  }

  // Cheapest trip energies, closed under shortest paths.
  std::vector<std::vector<int64_t>> cost(n, std::vector<int64_t>(n, kSaturated));
  for (const auto& energy : problem.transport_energy) {
    for (size_t i = 0; i < n; ++i) {
      for (size_t j = 0; j < n; ++j) cost[i][j] = std::min(cost[i][j], energy[i][j]);
    }
  }
  for (size_t k = 0; k < n; ++k) {
    for (size_t i = 0; i < n; ++i) {
      for (size_t j = 0; j < n; ++j)
        cost[i][j] = std::min(cost[i][j], SaturatingAdd(cost[i][k], cost[k][j]));
    }
  }
  std::vector<int64_t> root_cost(n, kSaturated);
  for (const RoverSpec& rover : problem.rovers) {
    for (size_t i = 0; i < n; ++i)
      root_cost[i] = std::min(root_cost[i], cost[static_cast<size_t>(rover.depot)][i]);
  }
  std::vector<int> nodes;
  for (size_t i = 0; i < n; ++i) {
    if (required[i]) nodes.push_back(static_cast<int>(i));
  }
  bounds.min_fleet_energy =
      SaturatingAdd(arm_energy, CalcSpanningTreeWeight(nodes, cost, root_cost));

  for (size_t r = 0; r < problem.rovers.size(); ++r) {
    const RoverSpec& rover = problem.rovers[r];
    int64_t dearest_trip = 0;
    for (const auto& row : problem.transport_energy[r])
      dearest_trip = std::max(dearest_trip, *std::max_element(row.begin(), row.end()));
    const int64_t per_activity =
        SaturatingAdd(dearest_trip, std::max(rover.energy_per_load, rover.energy_per_unload));
    bounds.max_rover_energy.push_back(SaturatingMul(arm_activities, per_activity));
    const int64_t usable = rover.initial_level - rover.floor();
    bounds.rover_initial_usable.push_back(usable);
    bounds.fleet_initial_usable = SaturatingAdd(bounds.fleet_initial_usable, usable);
    bounds.fleet_charge_rate = SaturatingAdd(bounds.fleet_charge_rate, rover.charge_rate);
  }
  return bounds;
}

}  // namespace roverloop::core
