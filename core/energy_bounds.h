#pragma once
/// Bounds on the energy a robot mission needs (DESIGN.md, "The robot problem"), to
/// tell whether a battery makes rovers wait to recharge. Used to build the tight and
/// loose generated families and to check the reference scenarios.

#include <cstdint>
#include <vector>

#include "core/robot_problem.h"

namespace roverloop::core {

/// Energy bounds of a mission, in energy units (time in time units). Sums saturate at
/// INT64_MAX instead of overflowing.
struct MissionEnergyBounds {
  /// Makespan of the serial schedule by rover 0 (each job in file order, one at a
  /// time, ignoring the battery): an upper bound on the battery-free optimum.
  Time serial_makespan = 0;
  /// A lower bound on the energy all rovers together spend in any schedule: every
  /// load and unload at the cheapest rover's price, plus a minimum spanning tree over
  /// the sites that must be visited (depots merged into one root) in the shortest-path
  /// closure of the cheapest transport energies (every route visits those sites, and a
  /// route through them costs at least such a tree).
  int64_t min_fleet_energy = 0;
  /// Sum over rovers of initial_level - floor.
  int64_t fleet_initial_usable = 0;
  /// Sum over rovers of charge_rate.
  int64_t fleet_charge_rate = 0;
  /// Per rover, an upper bound on the energy it can spend in any schedule: one trip
  /// before each load or unload of every job, each at most its dearest trip, plus the
  /// dearer of a load and an unload.
  std::vector<int64_t> max_rover_energy;
  /// Per rover, initial_level - floor.
  std::vector<int64_t> rover_initial_usable;

  /// True when no schedule is as short as serial_makespan unless rovers wait for
  /// charge: min_fleet_energy > fleet_initial_usable + fleet_charge_rate *
  /// serial_makespan. Then the battery lengthens the optimal mission: some rover must
  /// wait to recharge.
  bool must_wait_to_recharge() const;
  /// True when every rover starts with at least max_rover_energy usable: no schedule
  /// ever waits for charge.
  bool never_waits_to_recharge() const;
};

/// The bounds of `problem` (a problem MakeRobotProblem built; at least one rover).
MissionEnergyBounds CalcMissionEnergyBounds(const RobotProblem& problem);

}  // namespace roverloop::core
