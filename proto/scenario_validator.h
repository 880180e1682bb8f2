#pragma once
/// Semantic validation of scenario files (proto/scenario.proto): every rule a parsed
/// Scenario or EventScript must satisfy before anything is built from it. The model
/// is CP-SAT's ValidateCpModel: each error names the field path, the value and the
/// rule, and says what to fix, e.g.
///   rovers[0] 'r1': speed = -1: must be > 0
///   jobs[3] 'j4': operations[2].facility = 'lab9': no such facility (facilities are: lab1, lab2)
/// Entities are named by index and, once they have a name, by name. Event scripts are
/// validated apart, by ValidateEventScript (proto/event_validator.h).

#include <cstdint>

#include "core/status.h"
#include "proto/scenario.pb.h"

namespace roverloop::proto {

/// Largest time value a scenario may hold (durations, processing times, event times,
/// travel times), time units. Keeps every sum the scheduler forms far from overflow.
inline constexpr int64_t kMaxScenarioTime = 1'000'000'000'000;  // 1e12
/// Longest single trip a rover may need, half turn included, time units: the world
/// simulates every trip, so a rover that would turn or drive for longer (a turn rate of
/// 1e-9 turns for 3e9 units) is refused, and travel times stay far from overflow.
inline constexpr int64_t kMaxTravelTime = 1'000'000'000;  // 1e9
/// Largest battery capacity, energy units.
inline constexpr int64_t kMaxBatteryCapacity = 1'000'000'000'000'000;  // 1e15
/// Largest |coordinate| of a site or a terrain vertex, metres.
inline constexpr double kMaxCoordinate = 1e9;
/// Most sites a scenario may have: the robot problem holds, per rover, a travel and an
/// energy matrix of sites x sites entries, closed under shortest paths in sites^3 steps.
inline constexpr int kMaxSites = 2000;
/// Most rovers a scenario may have (also the generator's limit).
inline constexpr int kMaxRovers = 100;
/// Most entries rovers x sites x sites of those matrices (2 GB for the two of 8 bytes).
inline constexpr int64_t kMaxTravelEntries = 125'000'000;
/// Most jobs, and most operations of all jobs together, a scenario may have (also the
/// generator's limits): planning takes about 1 KB per activity (a job has two arm
/// activities plus three per operation); `plan` on 100,000 generated jobs of 3 or 4
/// operations peaks at 1.3 GB, and these limits keep a plan within about 2 GB.
inline constexpr int kMaxJobs = 100'000;
inline constexpr int64_t kMaxOperations = 500'000;

/// Checks every semantic rule of `scenario` and returns ok, or an error listing all
/// the broken rules, one per line (at most about 50; a last line counts the rest).
/// The rules, by part:
/// - sizes, checked first (over a limit, nothing else is checked, as the other rules
///   take sites x sites steps): at most kMaxSites sites, kMaxRovers rovers,
///   kMaxTravelEntries rovers x sites x sites, kMaxJobs jobs and kMaxOperations
///   operations.
/// - sites: at least one; unique non-empty names; finite coordinates within
///   +-kMaxCoordinate.
/// - terrain: unique non-empty names; one region (rectangle with min < max, or polygon
///   of >= 3 finite vertices and non-zero area); speed_factor in (0, 1];
///   slip_probability in [0, 1]; slip_size_m >= 0.
/// - facilities: unique non-empty names; an existing site.
/// - jobs: unique non-empty names; existing origin and destination sites; operations
///   on existing, distinct facilities with processing_time in [0, kMaxScenarioTime].
/// - rovers: at least one; unique non-empty names; an existing depot; speed > 0;
///   durations in [0, kMaxScenarioTime]; capacity >= 1; energies >= 0;
///   battery_capacity in [0, kMaxBatteryCapacity]; usage_threshold in (0, 1];
///   initial_level in [floor, battery_capacity]; charge_rate >= 0; a single load or
///   unload within the usable battery (battery_capacity - floor); turn_rate > 0 with a
///   half turn (pi / turn_rate) within kMaxTravelTime and, without an explicit travel
///   matrix, the longest straight-line trip plus that turn within kMaxTravelTime. When a rover never charges (charge_rate = 0), each job's
///   loads and unloads alone, (ops+1) * energy_per_load + (ops+1) * energy_per_unload,
///   must fit in what it can use (initial_level - floor); a job no rover can serve is
///   an error. (With charging, a rover can wait between two consumptions, so only a
///   single consumption above the usable battery is infeasible.)
/// - travel (when present): square over all sites (every site once in `sites`, one
///   row per site, one time per column); times in [0, kMaxScenarioTime]; zero
///   diagonal; triangle inequality.
/// - events and random_events: as in ValidateEventScript (proto/event_validator.h).
/// - planning: max_fail >= 0; time_limit_s >= 0 and finite.
core::Status ValidateScenario(const Scenario& scenario);

}  // namespace roverloop::proto
