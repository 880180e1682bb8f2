#pragma once
/// Generated scenario families: reproducible random instances of the robot problem,
/// with a battery that is either tight or loose, in one of two shapes:
///  - laboratory: the paper's laboratory scenario (a depot, an initial and a final
///    storage, laboratories; jobs carried from the first storage through a few
///    laboratories to the second);
///  - shared: a fleet whose rovers really share the facilities: each rover has a home
///    (its depot beside a storage) on a ring round the map, the laboratories lie in the
///    middle, and every job crosses the map from one home's storage to the opposite one,
///    with more jobs than laboratories and every laboratory on the route of jobs from
///    at least two homes.

#include <cstdint>
#include <vector>

#include "core/status.h"
#include "proto/scenario.pb.h"

namespace roverloop::proto {

/// How the battery compares with what the mission needs (see core::MissionEnergyBounds).
enum class BatteryRegime {
  /// Some rover must wait to recharge during the mission: no schedule reaches the
  /// battery-free serial makespan (core::MissionEnergyBounds::must_wait_to_recharge), yet
  /// every single load, unload and trip fits in the usable battery, so the mission is
  /// feasible by waiting.
  kTight,
  /// No rover ever has to wait: each starts with more usable energy than it could spend
  /// in any schedule (core::MissionEnergyBounds::never_waits_to_recharge).
  kLoose,
};

/// The shape of a family (see the file comment).
enum class ScenarioFamily { kLaboratory, kShared };

/// The parameters of a family; one seed is one instance.
struct GeneratorOptions {
  /// Number of jobs, in [1, kMaxJobs] (100,000), with jobs x max_operations at most
  /// kMaxOperations (500,000; proto/scenario_validator.h).
  int jobs = 6;
  /// Number of laboratories (facilities, each on its own site), in [1, 1000].
  int facilities = 4;
  /// Items each rover carries at once, in [1, 1000].
  int capacity = 2;
  BatteryRegime battery = BatteryRegime::kTight;
  /// Seeds the instance (and becomes Scenario.seed).
  uint64_t seed = 1;
  /// Operations per job, drawn uniformly in [min_operations, max_operations];
  /// 0 <= min_operations <= max_operations <= facilities.
  int min_operations = 3;
  int max_operations = 4;
  /// Number of identical rovers, in [1, 100]; a tight battery needs jobs >= rovers.
  int rovers = 1;
  /// kShared needs jobs >= 2 x facilities and min_operations >= 1.
  ScenarioFamily family = ScenarioFamily::kLaboratory;
  /// Rugged terrain zones, in [0, 50]: rectangles of 20..60 m in the square, speed
  /// factor 0.3..0.7, slip probability 0.02..0.08, slips of 0.3..0.6 m (drawn after
  /// everything else, so 0 gives the family without terrain).
  int rugged_zones = 0;
};

/// "laboratory" or "shared".
const char* ScenarioFamilyName(ScenarioFamily family);

/// The home (index into the storages `home1..homeH`) each job of a kShared scenario
/// starts from, by job: the home whose storage is its origin. The rover `rR` lives at
/// home (R - 1) mod H; H = max(2, rovers). Empty for another family.
std::vector<int> CalcJobHomes(const Scenario& scenario);

/// Returns ok, or an error naming each option that is out of range and why.
core::Status ValidateGeneratorOptions(const GeneratorOptions& options);

/// A scenario of the family `options` describes; the same options give the same
/// scenario (and the same ScenarioToText) on every platform: integers are drawn from
/// std::mt19937_64 through our own helper, never through std:: distributions.
/// Layout: sites `depot`, `store_in`, `store_out` and `bay1..bayF` at integer
/// positions in a 200 m square, facility `labK` at `bayK`; job `jN` goes from
/// `store_in` through distinct laboratories (20..120 s each) to `store_out`; rovers
/// `r1..rR` start at `depot`, drive 1 m/s, take 10 s per load and unload, and charge 1
/// energy unit per second. Energies and the battery are sized for the regime.
/// Shared layout: H = max(2, rovers) homes at equal angles on a circle of radius 90 m
/// round the centre (100, 100) of the square, each a storage `homeK` and, for the
/// rovers living there, depots `depotR` 8 m further out; laboratories `labK` at
/// `bayK`, drawn in the disc of radius 50 m round the centre; job `jN` from a home's
/// storage to the storage of the opposite home (K + H/2), through distinct
/// laboratories; each laboratory is an operation of two jobs of different homes, the
/// rest is drawn. Rovers, times and energies as above.
/// The result passes ValidateScenario. Precondition: ValidateGeneratorOptions(options)
/// is ok (checked; callers validate user input first).
Scenario MakeGeneratedScenario(const GeneratorOptions& options);

}  // namespace roverloop::proto
