#include "proto/scenario_generator.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <string>
#include <utility>
#include <vector>

#include "core/check.h"
#include "core/energy_bounds.h"
#include "proto/scenario_loader.h"

namespace roverloop::proto {
namespace {

constexpr int kMaxFacilities = 1000;
constexpr int kMaxCapacity = 1000;
constexpr int64_t kSquareSide = 200;  // metres
// Energy of one load or unload per unit of energy scale: more than any trip in the
// square costs (283 m at 1 unit per metre), so arm work dominates and a tight battery
// exists for every job count >= rover count.
constexpr int64_t kArmEnergy = 300;

// A uniform integer in [lo, hi] by rejection, the same on every standard library.
int64_t DrawInt(std::mt19937_64& generator, int64_t lo, int64_t hi) {
  ROVERLOOP_CHECK(lo <= hi);
  const uint64_t span = static_cast<uint64_t>(hi) - static_cast<uint64_t>(lo) + 1;
  constexpr uint64_t kMax = std::numeric_limits<uint64_t>::max();
  if (span == 0) return static_cast<int64_t>(generator());  // the whole 64-bit range
  // Accept only draws below the largest multiple of span, so every value is as likely.
  const uint64_t remainder = (kMax % span + 1) % span;
  uint64_t draw = generator();
  while (draw > kMax - remainder) draw = generator();
  return static_cast<int64_t>(static_cast<uint64_t>(lo) + draw % span);
}

void CheckOption(std::string_view field, int value, int lo, int hi, std::string& errors) {
  if (value >= lo && value <= hi) return;
  if (!errors.empty()) errors += '\n';
  errors += std::string(field) + " = " + std::to_string(value) + ": must be in [" +
            std::to_string(lo) + ", " + std::to_string(hi) + "]";
}

const char* RegimeName(BatteryRegime regime) {
  return regime == BatteryRegime::kTight ? "tight" : "loose";
}

// Sets every rover's energies (`scale` energy units per metre, kArmEnergy * scale per
// load and unload) and a battery of capacity 4k with usage threshold 0.75, so the
// floor is exactly k and the usable energy 3k.
void SetEnergy(Scenario& scenario, int64_t scale, int64_t k) {
  for (Rover& rover : *scenario.mutable_rovers()) {
    rover.set_energy_per_load(kArmEnergy * scale);
    rover.set_energy_per_unload(kArmEnergy * scale);
    rover.set_energy_per_metre(static_cast<double>(scale));
    rover.set_battery_capacity(4 * k);
    rover.set_usage_threshold(0.75);
  }
}

core::MissionEnergyBounds BoundsOf(const Scenario& scenario) {
  core::StatusOr<core::RobotProblem> problem = MakeRobotProblem(scenario);
  ROVERLOOP_CHECK(problem.ok());
  return core::CalcMissionEnergyBounds(*problem);
}

}  // namespace

core::Status ValidateGeneratorOptions(const GeneratorOptions& options) {
  std::string errors;
  CheckOption("jobs", options.jobs, 1, kMaxJobs, errors);
  if (options.jobs > kMaxJobs) errors += " (the most a scenario may have: planning takes about 1 KB per activity)";
  CheckOption("facilities", options.facilities, 1, kMaxFacilities, errors);
  CheckOption("capacity", options.capacity, 1, kMaxCapacity, errors);
  CheckOption("rovers", options.rovers, 1, kMaxRovers, errors);
  CheckOption("min_operations", options.min_operations, 0, kMaxFacilities, errors);
  CheckOption("rugged_zones", options.rugged_zones, 0, 50, errors);
  const auto add = [&errors](const std::string& message) {
    if (!errors.empty()) errors += '\n';
    errors += message;
  };
  if (options.max_operations < options.min_operations) {
    add("max_operations = " + std::to_string(options.max_operations) + " < min_operations = " +
        std::to_string(options.min_operations) + ": the range of operations per job is empty");
  } else if (options.max_operations > options.facilities) {
    add("max_operations = " + std::to_string(options.max_operations) + " > facilities = " +
        std::to_string(options.facilities) + ": a job's operations are on distinct facilities");
  }
  if (options.jobs <= kMaxJobs && int64_t{options.jobs} * options.max_operations > kMaxOperations) {
    add("jobs x max_operations = " + std::to_string(options.jobs) + " x " + std::to_string(options.max_operations) +
        " = " + std::to_string(int64_t{options.jobs} * options.max_operations) + ": at most " +
        std::to_string(kMaxOperations) + " operations in all (a scenario's limit); lower jobs or max_operations");
  }
  if (options.family == ScenarioFamily::kShared) {
    if (options.jobs < 2 * options.facilities) {
      add("jobs = " + std::to_string(options.jobs) + " < 2 x facilities = " + std::to_string(2 * options.facilities) +
          ": the shared family puts every laboratory on the route of two jobs from different homes");
    }
    if (options.min_operations < 1) {
      add("min_operations = " + std::to_string(options.min_operations) +
          ": the shared family needs at least one operation per job");
    }
  }
  if (options.battery == BatteryRegime::kTight && options.jobs < options.rovers) {
    add("jobs = " + std::to_string(options.jobs) + " < rovers = " + std::to_string(options.rovers) +
        ": a tight battery needs at least one job per rover (idle rovers' batteries would cover "
        "the mission)");
  }
  return errors.empty() ? core::Status() : core::Status::Error(errors);
}

namespace {

void AddLaboratoryLayoutAndJobs(const GeneratorOptions& options, std::mt19937_64& generator, Scenario& scenario) {
  const auto add_site = [&](const std::string& name, Site::Kind kind) {
    Site* site = scenario.add_sites();
    site->set_name(name);
    site->set_kind(kind);
    site->set_x(static_cast<double>(DrawInt(generator, 0, kSquareSide)));
    site->set_y(static_cast<double>(DrawInt(generator, 0, kSquareSide)));
  };
  add_site("depot", Site::DEPOT);
  add_site("store_in", Site::STORAGE);
  add_site("store_out", Site::STORAGE);
  for (int f = 1; f <= options.facilities; ++f) {
    add_site("bay" + std::to_string(f), Site::FACILITY);
    Facility* facility = scenario.add_facilities();
    facility->set_name("lab" + std::to_string(f));
    facility->set_site("bay" + std::to_string(f));
  }

  std::vector<int> order(static_cast<size_t>(options.facilities));
  for (int j = 1; j <= options.jobs; ++j) {
    Job* job = scenario.add_jobs();
    job->set_name("j" + std::to_string(j));
    job->set_origin("store_in");
    job->set_destination("store_out");
    const int64_t count = DrawInt(generator, options.min_operations, options.max_operations);
    // Partial Fisher-Yates shuffle: `count` distinct facilities in random order.
    for (size_t f = 0; f < order.size(); ++f) order[f] = static_cast<int>(f);
    for (int64_t k = 0; k < count; ++k) {
      const int64_t pick = DrawInt(generator, k, options.facilities - 1);
      std::swap(order[static_cast<size_t>(k)], order[static_cast<size_t>(pick)]);
      Operation* operation = job->add_operations();
      operation->set_facility(scenario.facilities(order[static_cast<size_t>(k)]).name());
      operation->set_processing_time(DrawInt(generator, 20, 120));
    }
  }
}

int SharedHomes(int rovers) { return std::max(2, rovers); }

void AddSharedLayoutAndJobs(const GeneratorOptions& options, std::mt19937_64& generator, Scenario& scenario) {
  constexpr double kPi = 3.14159265358979323846;
  constexpr double kCentre = kSquareSide / 2.0;
  const int homes = SharedHomes(options.rovers);
  // Positions rounded to whole metres, so that the text is the same everywhere.
  auto on_ring = [&](int home, double radius, double* x, double* y) {
    const double angle = 2.0 * kPi * home / homes;
    *x = std::round(kCentre + radius * std::cos(angle));
    *y = std::round(kCentre + radius * std::sin(angle));
  };
  for (int h = 0; h < homes; ++h) {
    Site* site = scenario.add_sites();
    site->set_name("home" + std::to_string(h + 1));
    site->set_kind(Site::STORAGE);
    double x = 0, y = 0;
    on_ring(h, 90.0, &x, &y);
    site->set_x(x);
    site->set_y(y);
  }
  for (int r = 0; r < options.rovers; ++r) {
    Site* site = scenario.add_sites();
    site->set_name("depot" + std::to_string(r + 1));
    site->set_kind(Site::DEPOT);
    double x = 0, y = 0;
    // Rovers sharing a home park side by side, 8 m further out.
    on_ring(r % homes, 98.0 + 2.0 * (r / homes), &x, &y);
    site->set_x(x);
    site->set_y(y);
  }
  for (int f = 1; f <= options.facilities; ++f) {
    Site* site = scenario.add_sites();
    site->set_name("bay" + std::to_string(f));
    site->set_kind(Site::FACILITY);
    // Uniform in the disc of radius 50 round the centre, by rejection on whole metres.
    int64_t dx = 0, dy = 0;
    do {
      dx = DrawInt(generator, -50, 50);
      dy = DrawInt(generator, -50, 50);
    } while (dx * dx + dy * dy > 50 * 50);
    site->set_x(kCentre + static_cast<double>(dx));
    site->set_y(kCentre + static_cast<double>(dy));
    Facility* facility = scenario.add_facilities();
    facility->set_name("lab" + std::to_string(f));
    facility->set_site("bay" + std::to_string(f));
  }

  // Jobs 2f and 2f + 1 (before the shuffle) both visit laboratory f, from two different
  // homes; the rest is drawn.
  const int jobs = options.jobs;
  std::vector<int> home(static_cast<size_t>(jobs));
  for (int j = 0; j < jobs; ++j) {
    home[static_cast<size_t>(j)] =
        j % 2 == 1 && j < 2 * options.facilities
            ? static_cast<int>((home[static_cast<size_t>(j - 1)] + DrawInt(generator, 1, homes - 1)) % homes)
            : static_cast<int>(DrawInt(generator, 0, homes - 1));
  }
  std::vector<int> order(static_cast<size_t>(jobs));
  for (int j = 0; j < jobs; ++j) order[static_cast<size_t>(j)] = j;
  for (int j = jobs - 1; j > 0; --j) std::swap(order[static_cast<size_t>(j)], order[static_cast<size_t>(DrawInt(generator, 0, j))]);
  std::vector<int> labs(static_cast<size_t>(options.facilities));
  for (int n = 0; n < jobs; ++n) {
    const int j = order[static_cast<size_t>(n)];
    Job* job = scenario.add_jobs();
    job->set_name("j" + std::to_string(n + 1));
    const int from = home[static_cast<size_t>(j)];
    job->set_origin("home" + std::to_string(from + 1));
    job->set_destination("home" + std::to_string((from + homes / 2) % homes + 1));
    const int64_t count = DrawInt(generator, options.min_operations, options.max_operations);
    for (size_t f = 0; f < labs.size(); ++f) labs[f] = static_cast<int>(f);
    // The forced laboratory first, then distinct others (partial Fisher-Yates).
    int64_t k = 0;
    if (j < 2 * options.facilities) {
      std::swap(labs[0], labs[static_cast<size_t>(j / 2)]);
      k = 1;
    }
    for (; k < count; ++k) {
      const int64_t pick = DrawInt(generator, k, options.facilities - 1);
      std::swap(labs[static_cast<size_t>(k)], labs[static_cast<size_t>(pick)]);
    }
    // The operations in a random order, so the forced laboratory is not always first.
    for (int64_t a = count - 1; a > 0; --a) {
      std::swap(labs[static_cast<size_t>(a)], labs[static_cast<size_t>(DrawInt(generator, 0, a))]);
    }
    for (int64_t a = 0; a < count; ++a) {
      Operation* operation = job->add_operations();
      operation->set_facility(scenario.facilities(labs[static_cast<size_t>(a)]).name());
      operation->set_processing_time(DrawInt(generator, 20, 120));
    }
  }
}

// Sizes the batteries for the regime (see the header).
void SetBattery(const GeneratorOptions& options, Scenario& scenario) {
  const int64_t rovers = options.rovers;
  if (options.battery == BatteryRegime::kLoose) {
    // Measure with an ample battery, then keep just more than the worst case.
    SetEnergy(scenario, 1, kMaxBatteryCapacity / 4);
    const core::MissionEnergyBounds bounds = BoundsOf(scenario);
    int64_t need = 0;
    for (int64_t energy : bounds.max_rover_energy) need = std::max(need, energy);
    SetEnergy(scenario, 1, std::max<int64_t>(1, (need + 2) / 3));
    return;
  }
  // Tight: find an energy scale at which a usable battery 3k exists with
  //   3k >= every single load, unload and trip (feasible by waiting) and
  //   rovers * (3k + charge_rate * serial_makespan) < min_fleet_energy (must wait).
  // The arm energy grows with the scale, serial_makespan does not, and jobs >= rovers
  // keeps the second side ahead of the first, so doubling the scale ends.
  for (int64_t scale = 1;; scale *= 2) {
    ROVERLOOP_CHECK(scale < (int64_t{1} << 40));
    SetEnergy(scenario, scale, kMaxBatteryCapacity / 4);
    const core::StatusOr<core::RobotProblem> problem = MakeRobotProblem(scenario);
    ROVERLOOP_CHECK(problem.ok());
    const core::MissionEnergyBounds bounds = core::CalcMissionEnergyBounds(*problem);
    int64_t single = kArmEnergy * scale;
    for (const auto& row : problem->transport_energy[0]) {
      for (int64_t energy : row) single = std::max(single, energy);
    }
    const int64_t k_min = (single + 2) / 3;
    const int64_t spare =
        bounds.min_fleet_energy - rovers * bounds.serial_makespan - 1;  // charge_rate 1
    const int64_t k_max = spare < 0 ? -1 : spare / rovers / 3;
    if (k_min <= k_max) {
      SetEnergy(scenario, scale, k_min + (k_max - k_min) / 2);
      return;
    }
  }
}

}  // namespace

Scenario MakeGeneratedScenario(const GeneratorOptions& options) {
  ROVERLOOP_CHECK(ValidateGeneratorOptions(options).ok());
  std::mt19937_64 generator(options.seed);
  Scenario scenario;
  const bool shared = options.family == ScenarioFamily::kShared;
  scenario.set_name(std::string("generated-") + (shared ? "shared-" : "") + RegimeName(options.battery) + "-j" +
                    std::to_string(options.jobs) + "-f" + std::to_string(options.facilities) +
                    "-c" + std::to_string(options.capacity) + "-o" +
                    std::to_string(options.min_operations) + "to" +
                    std::to_string(options.max_operations) + "-r" + std::to_string(options.rovers) +
                    "-seed" + std::to_string(options.seed));
  scenario.set_description(std::string("Generated ") + ScenarioFamilyName(options.family) + " family, " +
                           RegimeName(options.battery) + " battery (proto/scenario_generator.h).");
  scenario.set_time_unit("s");
  scenario.set_seed(options.seed);

  if (shared) {
    AddSharedLayoutAndJobs(options, generator, scenario);
  } else {
    AddLaboratoryLayoutAndJobs(options, generator, scenario);
  }

  for (int z = 1; z <= options.rugged_zones; ++z) {
    TerrainZone* zone = scenario.add_terrain();
    zone->set_name("rugged" + std::to_string(z));
    const int64_t w = DrawInt(generator, 20, 60), h = DrawInt(generator, 20, 60);
    const int64_t x = DrawInt(generator, 0, kSquareSide - w), y = DrawInt(generator, 0, kSquareSide - h);
    zone->mutable_rectangle()->set_x_min(static_cast<double>(x));
    zone->mutable_rectangle()->set_y_min(static_cast<double>(y));
    zone->mutable_rectangle()->set_x_max(static_cast<double>(x + w));
    zone->mutable_rectangle()->set_y_max(static_cast<double>(y + h));
    zone->set_speed_factor(static_cast<double>(DrawInt(generator, 3, 7)) / 10);
    zone->set_slip_probability(static_cast<double>(DrawInt(generator, 2, 8)) / 100);
    zone->set_slip_size_m(static_cast<double>(DrawInt(generator, 3, 6)) / 10);
  }
  for (int r = 1; r <= options.rovers; ++r) {
    Rover* rover = scenario.add_rovers();
    rover->set_name("r" + std::to_string(r));
    rover->set_depot(shared ? "depot" + std::to_string(r) : "depot");
    rover->set_speed(1.0);
    rover->set_load_duration(10);
    rover->set_unload_duration(10);
    rover->set_capacity(options.capacity);
    rover->set_charge_rate(1);
  }
  SetBattery(options, scenario);
  return scenario;
}


const char* ScenarioFamilyName(ScenarioFamily family) {
  return family == ScenarioFamily::kShared ? "shared" : "laboratory";
}

std::vector<int> CalcJobHomes(const Scenario& scenario) {
  std::vector<int> out;
  for (const Job& job : scenario.jobs()) {
    if (job.origin().rfind("home", 0) != 0) return {};
    out.push_back(std::stoi(job.origin().substr(4)) - 1);
  }
  return out;
}

}  // namespace roverloop::proto
