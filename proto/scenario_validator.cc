#include "proto/scenario_validator.h"

#include <cmath>
#include <string>
#include <string_view>
#include <vector>

#include "core/robot_problem.h"
#include "core/terrain_routes.h"
#include "proto/event_validator.h"
#include "proto/scenario_loader.h"
#include "proto/validation_rules.h"

namespace roverloop::proto {
namespace {

using validation::CheckCoordinate;
using validation::CheckInRange;
using validation::CheckNonNegative;
using validation::CheckPositive;
using validation::CheckTime;
using validation::ErrorList;
using validation::Names;
using validation::Num;
using validation::Quote;

constexpr int kMaxTriangleMessages = 5;
constexpr double kPi = 3.14159265358979323846;

// One element of a repeated field, for messages: "rovers[0] 'r1'" once it has a name,
// "rovers[0]" before.
struct Where {
  std::string_view list;
  int index = 0;
  std::string_view name;

  std::string Self() const {
    std::string text = std::string(list) + "[" + Num(index) + "]";
    if (!name.empty()) text += " " + Quote(name);
    return text;
  }
  // The path of one of its fields: "rovers[0] 'r1': speed" or "rovers[0].speed".
  std::string Field(std::string_view field) const {
    if (name.empty()) return std::string(list) + "[" + Num(index) + "]." + std::string(field);
    return Self() + ": " + std::string(field);
  }
};


void ValidateSites(const Scenario& scenario, ErrorList& errors) {
  if (scenario.sites_size() == 0) errors.Add("sites is empty: a scenario needs at least one site");
  for (int i = 0; i < scenario.sites_size(); ++i) {
    const Site& site = scenario.sites(i);
    const Where where{"sites", i, site.name()};
    CheckCoordinate(where.Field("x"), site.x(), errors);
    CheckCoordinate(where.Field("y"), site.y(), errors);
  }
}

void ValidateTerrain(const Scenario& scenario, ErrorList& errors) {
  for (int i = 0; i < scenario.terrain_size(); ++i) {
    const TerrainZone& zone = scenario.terrain(i);
    const Where where{"terrain", i, zone.name()};
    switch (zone.region_case()) {
      case TerrainZone::kRectangle: {
        const Rectangle& r = zone.rectangle();
        bool finite = true;
        finite &= CheckCoordinate(where.Field("rectangle.x_min"), r.x_min(), errors);
        finite &= CheckCoordinate(where.Field("rectangle.y_min"), r.y_min(), errors);
        finite &= CheckCoordinate(where.Field("rectangle.x_max"), r.x_max(), errors);
        finite &= CheckCoordinate(where.Field("rectangle.y_max"), r.y_max(), errors);
        if (finite && !(r.x_min() < r.x_max())) {
          errors.Add(where.Field("rectangle") + ": x_min = " + Num(r.x_min()) +
                     " >= x_max = " + Num(r.x_max()) + ": must be x_min < x_max");
        }
        if (finite && !(r.y_min() < r.y_max())) {
          errors.Add(where.Field("rectangle") + ": y_min = " + Num(r.y_min()) +
                     " >= y_max = " + Num(r.y_max()) + ": must be y_min < y_max");
        }
        break;
      }
      case TerrainZone::kPolygon: {
        const Polygon& polygon = zone.polygon();
        if (polygon.vertices_size() < 3) {
          errors.Add(where.Field("polygon") + " has " + Num(polygon.vertices_size()) +
                     " vertices: a polygon needs at least 3");
          break;
        }
        bool finite = true;
        for (int k = 0; k < polygon.vertices_size(); ++k) {
          const std::string vertex = "polygon.vertices[" + Num(k) + "]";
          finite &= CheckCoordinate(where.Field(vertex + ".x"), polygon.vertices(k).x(), errors);
          finite &= CheckCoordinate(where.Field(vertex + ".y"), polygon.vertices(k).y(), errors);
        }
        if (!finite) break;
        // Shoelace formula: twice the signed area.
        double twice_area = 0.0;
        for (int k = 0; k < polygon.vertices_size(); ++k) {
          const Point& a = polygon.vertices(k);
          const Point& b = polygon.vertices((k + 1) % polygon.vertices_size());
          twice_area += a.x() * b.y() - b.x() * a.y();
        }
        if (twice_area == 0.0) {
          errors.Add(where.Field("polygon") +
                     " has zero area: its vertices must not all lie on one line");
          break;
        }
        std::vector<core::Vec2> vertices;
        for (const Point& p : polygon.vertices()) vertices.emplace_back(p.x(), p.y());
        if (const auto crossing = core::FindSelfIntersection(vertices)) {
          const int n = polygon.vertices_size();
          auto edge = [&](int e) {
            return "vertices[" + Num(e) + "] -> vertices[" + Num((e + 1) % n) + "]";
          };
          errors.Add(where.Field("polygon") + " crosses itself: edge " + edge(crossing->first) +
                     " meets edge " + edge(crossing->second) +
                     ": a zone must be a simple polygon; reorder or remove vertices");
        }
        break;
      }
      case TerrainZone::REGION_NOT_SET:
        errors.Add(where.Self() + " has no region: set rectangle or polygon");
        break;
    }
    if (!(zone.speed_factor() >= 0.0 && zone.speed_factor() <= 1.0)) {
      errors.Add(where.Field("speed_factor") + " = " + Num(zone.speed_factor()) +
                 ": must be in [0, 1] (the share of nominal speed kept inside the zone; 0 is "
                 "impassable)");
    }
    if (!(zone.slip_probability() >= 0.0 && zone.slip_probability() <= 1.0)) {
      errors.Add(where.Field("slip_probability") + " = " + Num(zone.slip_probability()) +
                 ": must be in [0, 1]");
    }
    CheckNonNegative(where.Field("slip_size_m"), zone.slip_size_m(), errors);
  }
}

// The terrain as the planner routes over it (run on an otherwise valid scenario): no
// site on impassable ground, no straight-line planning across impassable ground, trips
// within kMaxTravelTime, and every site reachable from every rover's depot.
void ValidateRoutes(const Scenario& scenario, ErrorList& errors) {
  const core::Ground ground = MakeGround(scenario);
  std::vector<core::Vec2> sites;
  for (const Site& site : scenario.sites()) sites.emplace_back(site.x(), site.y());
  std::string impassable;
  for (int z = 0; z < scenario.terrain_size(); ++z) {
    if (scenario.terrain(z).speed_factor() > 0.0) continue;
    impassable = Where{"terrain", z, scenario.terrain(z).name()}.Self();
    for (int i = 0; i < scenario.sites_size(); ++i) {
      if (core::CalcInsidePolygon(ground.zones()[static_cast<size_t>(z)].vertices, sites[static_cast<size_t>(i)])) {
        errors.Add(Where{"sites", i, scenario.sites(i).name()}.Self() + " lies inside " + impassable +
                   ", which is impassable (speed_factor 0): move the site or the zone");
      }
    }
  }
  if (!impassable.empty() && !PlansRoutes(scenario)) {
    errors.Add("planning.travel = STRAIGHT_LINE with " + impassable +
               " impassable (speed_factor 0): straight trips could cross it; plan ROUTES");
  }
  if (!errors.empty() || !PlansRoutes(scenario)) return;
  double longest = 0.0;
  for (const core::Vec2& a : sites) {
    for (const core::Vec2& b : sites) longest = std::max(longest, (a - b).norm());
  }
  std::map<double, int> speeds;  // each speed once, with its first rover
  for (int r = 0; r < scenario.rovers_size(); ++r) speeds.try_emplace(scenario.rovers(r).speed(), r);
  for (const auto& [speed, r] : speeds) {
    const Rover& rover = scenario.rovers(r);
    const Where where{"rovers", r, rover.name()};
    bool slow = false;
    for (int z = 0; z < scenario.terrain_size(); ++z) {
      const TerrainZone& zone = scenario.terrain(z);
      const double progress = speed * zone.speed_factor() - zone.slip_probability() * zone.slip_size_m();
      if (zone.speed_factor() > 0.0 && progress > 0.0 &&
          !(2 * longest / progress <= static_cast<double>(kMaxTravelTime))) {
        errors.Add(where.Self() + ": speed " + Num(speed) + " in " +
                   Where{"terrain", z, zone.name()}.Self() +
                   " makes trips take more than 1e9 time units, the limit per trip: raise speed "
                   "or speed_factor");
        slow = true;
      }
    }
    if (slow) continue;
    int depot = 0;
    for (int i = 0; i < scenario.sites_size(); ++i) {
      if (scenario.sites(i).name() == rover.depot()) depot = i;
    }
    const std::vector<bool> reached = core::CalcReachable(ground, sites, depot, core::DriveSpec{speed});
    for (int i = 0; i < scenario.sites_size(); ++i) {
      if (reached[static_cast<size_t>(i)]) continue;
      errors.Add(Where{"sites", i, scenario.sites(i).name()}.Self() +
                 " cannot be reached from the depot " + Quote(rover.depot()) + " of " + where.Self() +
                 ": impassable ground (speed_factor 0, or slips that undo speed x speed_factor) "
                 "closes it off; open a way or move the site");
    }
  }
}

void ValidateFacilities(const Scenario& scenario, const Names& names, ErrorList& errors) {
  for (int i = 0; i < scenario.facilities_size(); ++i) {
    const Facility& facility = scenario.facilities(i);
    const Where where{"facilities", i, facility.name()};
    names.sites.Resolve(where.Field("site"), facility.site(), errors);
  }
}

// Jobs are most of a large scenario (100,000 in a generated one): a field's path is
// spelled out only when the field is wrong.
void ValidateJobs(const Scenario& scenario, const Names& names, ErrorList& errors) {
  // Per facility, the job's first operation on it (-1: none yet); `visited` resets it.
  std::vector<int> first_operation_on(static_cast<size_t>(scenario.facilities_size()), -1);
  std::vector<int> visited;
  for (int i = 0; i < scenario.jobs_size(); ++i) {
    const Job& job = scenario.jobs(i);
    const Where where{"jobs", i, job.name()};
    visited.clear();
    if (names.sites.Find(job.origin()) < 0) names.sites.Resolve(where.Field("origin"), job.origin(), errors);
    if (names.sites.Find(job.destination()) < 0) {
      names.sites.Resolve(where.Field("destination"), job.destination(), errors);
    }
    for (int k = 0; k < job.operations_size(); ++k) {
      const Operation& operation = job.operations(k);
      const std::string path = "operations[" + Num(k) + "]";
      if (operation.processing_time() < 0 || operation.processing_time() > kMaxScenarioTime) {
        CheckTime(where.Field(path + ".processing_time"), operation.processing_time(), errors);
      }
      const int facility = names.facilities.Find(operation.facility());
      if (facility < 0) {
        names.facilities.Resolve(where.Field(path + ".facility"), operation.facility(), errors);
        continue;
      }
      int& first = first_operation_on[static_cast<size_t>(facility)];
      visited.push_back(facility);
      if (first >= 0) {
        errors.Add(where.Self() + " visits facility " + Quote(operation.facility()) +
                   " twice (operations[" + Num(first) + "] and " + path +
                   "): a job's operations are on distinct facilities");
      } else {
        first = k;
      }
    }
    for (const int facility : visited) first_operation_on[static_cast<size_t>(facility)] = -1;
  }
}

double Distance(const Site& a, const Site& b) { return std::hypot(a.x() - b.x(), a.y() - b.y()); }

// The rover's battery as core sees it (to share core's floor()).
core::RoverSpec BatteryOf(const Rover& rover) {
  core::RoverSpec spec;
  spec.battery_capacity = rover.battery_capacity();
  spec.usage_threshold = rover.has_usage_threshold() ? rover.usage_threshold() : 1.0;
  spec.initial_level = rover.has_initial_level() ? rover.initial_level() : rover.battery_capacity();
  return spec;
}

// Returns, per rover, whether its numbers are all valid (later rules build on them).
std::vector<bool> ValidateRovers(const Scenario& scenario, const Names& names, ErrorList& errors) {
  if (scenario.rovers_size() == 0)
    errors.Add("rovers is empty: a scenario needs at least one rover");
  // The longest straight-line trip bounds every rover's travel time and trip energy.
  double longest = 0.0;
  int longest_from = 0;
  int longest_to = 0;
  // Sites with bad coordinates have their own errors; they bound nothing.
  const auto placed = [&scenario](int i) {
    const Site& site = scenario.sites(i);
    return std::isfinite(site.x()) && std::isfinite(site.y()) &&
           std::fabs(site.x()) <= kMaxCoordinate && std::fabs(site.y()) <= kMaxCoordinate;
  };
  for (int a = 0; a < scenario.sites_size(); ++a) {
    for (int b = a + 1; b < scenario.sites_size(); ++b) {
      if (!placed(a) || !placed(b)) continue;
      const double d = Distance(scenario.sites(a), scenario.sites(b));
      if (d > longest) {
        longest = d;
        longest_from = a;
        longest_to = b;
      }
    }
  }
  const std::string longest_trip =
      scenario.sites_size() < 2
          ? ""
          : "the trip from " + Quote(scenario.sites(longest_from).name()) + " to " +
                Quote(scenario.sites(longest_to).name()) + " (" + Num(longest) + " m)";

  std::vector<bool> valid(static_cast<size_t>(scenario.rovers_size()), false);
  for (int i = 0; i < scenario.rovers_size(); ++i) {
    const Rover& rover = scenario.rovers(i);
    const Where where{"rovers", i, rover.name()};
    bool ok = names.sites.Resolve(where.Field("depot"), rover.depot(), errors) >= 0;
    const bool speed_ok = CheckPositive(where.Field("speed"), rover.speed(), errors);
    ok &= speed_ok;
    // The half turn before each drive (proto/scenario_loader.h: TurnRateOf), time units.
    double turn = kPi;
    bool turn_ok = true;
    if (rover.has_turn_rate()) {
      turn_ok = CheckPositive(where.Field("turn_rate"), rover.turn_rate(), errors);
      if (turn_ok) turn = kPi / rover.turn_rate();
      if (turn_ok && !(turn <= static_cast<double>(kMaxTravelTime))) {
        errors.Add(where.Field("turn_rate") + " = " + Num(rover.turn_rate()) + " makes a half turn take " +
                   Num(std::ceil(turn)) + " time units, above the limit of 1e9 per trip: raise turn_rate");
        turn_ok = false;
      }
      ok &= turn_ok;
    }
    ok &= CheckTime(where.Field("load_duration"), rover.load_duration(), errors);
    ok &= CheckTime(where.Field("unload_duration"), rover.unload_duration(), errors);
    ok &= CheckInRange(where.Field("capacity"), rover.capacity(), 1, 1'000'000,
                       "items carried at once", errors);
    const bool battery_ok = CheckInRange(where.Field("battery_capacity"), rover.battery_capacity(),
                                         0, kMaxBatteryCapacity, "energy units", errors);
    ok &= battery_ok;
    const bool load_ok = CheckInRange(where.Field("energy_per_load"), rover.energy_per_load(), 0,
                                      kMaxBatteryCapacity, "energy units", errors);
    const bool unload_ok = CheckInRange(where.Field("energy_per_unload"), rover.energy_per_unload(),
                                        0, kMaxBatteryCapacity, "energy units", errors);
    const bool metre_ok =
        CheckNonNegative(where.Field("energy_per_metre"), rover.energy_per_metre(), errors);
    ok &= load_ok && unload_ok && metre_ok;
    ok &= CheckInRange(where.Field("charge_rate"), rover.charge_rate(), 0, kMaxBatteryCapacity,
                       "energy units per time unit", errors);
    bool threshold_ok = true;
    if (rover.has_usage_threshold() &&
        !(rover.usage_threshold() > 0.0 && rover.usage_threshold() <= 1.0)) {
      errors.Add(
          where.Field("usage_threshold") + " = " + Num(rover.usage_threshold()) +
          ": must be in (0, 1] (the share of the battery that may be used; leave it unset for 1)");
      threshold_ok = false;
    }
    ok &= threshold_ok;

    if (battery_ok && threshold_ok) {
      const core::RoverSpec battery = BatteryOf(rover);
      const int64_t floor = battery.floor();
      const int64_t usable = battery.battery_capacity - floor;
      const std::string usable_text = "usable battery " + Num(usable) + " (battery_capacity " +
                                      Num(battery.battery_capacity) + " - floor " + Num(floor) +
                                      ")";
      if (rover.has_initial_level()) {
        if (rover.initial_level() > rover.battery_capacity()) {
          errors.Add(where.Field("initial_level") + " = " + Num(rover.initial_level()) +
                     " > battery_capacity = " + Num(rover.battery_capacity()) +
                     ": a battery cannot hold more than its capacity; lower initial_level or leave "
                     "it unset (full)");
          ok = false;
        } else if (rover.initial_level() < floor) {
          errors.Add(where.Field("initial_level") + " = " + Num(rover.initial_level()) +
                     " < floor = " + Num(floor) +
                     " (battery_capacity * (1 - usage_threshold)): the level may never be below "
                     "the floor; raise initial_level or usage_threshold");
          ok = false;
        }
      }
      // The level never exceeds the capacity, so no wait makes a larger consumption fit.
      if (load_ok && rover.energy_per_load() > usable) {
        errors.Add(where.Field("energy_per_load") + " = " + Num(rover.energy_per_load()) + " > " +
                   usable_text +
                   ": no load could ever start; lower energy_per_load or raise battery_capacity or "
                   "usage_threshold");
        ok = false;
      }
      if (unload_ok && rover.energy_per_unload() > usable) {
        errors.Add(
            where.Field("energy_per_unload") + " = " + Num(rover.energy_per_unload()) + " > " +
            usable_text +
            ": no unload could ever start; lower energy_per_unload or raise battery_capacity or "
            "usage_threshold");
        ok = false;
      }
    }
    // Planned travel is ceil(distance / speed + half turn): bounded here, it cannot
    // overflow when the loader rounds it to whole time units.
    if (!scenario.has_travel() && speed_ok && turn_ok &&
        !(longest / rover.speed() + turn <= static_cast<double>(kMaxTravelTime))) {
      errors.Add(where.Field("speed") + " = " + Num(rover.speed()) + " makes " + longest_trip +
                 " take more than 1e9 time units, the limit per trip (turn included): raise speed");
      ok = false;
    }
    if (metre_ok && longest * rover.energy_per_metre() > static_cast<double>(kMaxBatteryCapacity)) {
      errors.Add(where.Field("energy_per_metre") + " = " + Num(rover.energy_per_metre()) +
                 " makes " + longest_trip +
                 " cost more than 1e15 energy units: lower energy_per_metre");
      ok = false;
    }
    valid[static_cast<size_t>(i)] = ok;
  }
  return valid;
}

// A rover that never charges must do all of a job's loads and unloads on its initial
// charge; a job that no rover can do that way is infeasible.
void ValidateJobEnergy(const Scenario& scenario, const std::vector<bool>& rover_valid,
                       ErrorList& errors) {
  for (int r = 0; r < scenario.rovers_size(); ++r) {
    if (!rover_valid[static_cast<size_t>(r)]) return;
  }
  if (scenario.rovers_size() == 0) return;
  for (int j = 0; j < scenario.jobs_size(); ++j) {
    const Job& job = scenario.jobs(j);
    const int64_t count = job.operations_size() + 1;
    std::string reasons;
    bool some_rover_can = false;
    for (const Rover& rover : scenario.rovers()) {
      const core::RoverSpec battery = BatteryOf(rover);
      const int64_t can_use = battery.initial_level - battery.floor();
      // Doubles: the exact sum may exceed int64 before it is compared.
      const double need =
          static_cast<double>(count) * (static_cast<double>(rover.energy_per_load()) +
                                        static_cast<double>(rover.energy_per_unload()));
      if (rover.charge_rate() > 0 || need <= static_cast<double>(can_use)) {
        some_rover_can = true;
        break;
      }
      if (!reasons.empty()) reasons += "; ";
      reasons += "rover " + Quote(rover.name()) + " needs " + Num(count) + " * " +
                 Num(rover.energy_per_load()) + " + " + Num(count) + " * " +
                 Num(rover.energy_per_unload()) + " = " +
                 (need < 9e18 ? Num(static_cast<int64_t>(need)) : Num(need)) +
                 " energy units but can use only initial_level " + Num(battery.initial_level) +
                 " - floor " + Num(battery.floor()) + " = " + Num(can_use) +
                 ", and charge_rate = 0";
    }
    if (some_rover_can) continue;
    errors.Add(Where{"jobs", j, job.name()}.Self() + ": no rover can do its " + Num(count) +
               " loads and " + Num(count) + " unloads without recharging: " + reasons +
               ": lower the load/unload energies, raise battery_capacity or usage_threshold, or "
               "give a rover a "
               "charge_rate");
  }
}

void ValidateTravel(const Scenario& scenario, const Names& names, ErrorList& errors) {
  if (!scenario.has_travel()) return;
  const TravelMatrix& travel = scenario.travel();
  const int n = scenario.sites_size();
  bool square = true;
  // Column order: every site once.
  std::vector<int> column_site;  // column -> site index
  std::map<std::string, int> column_of;
  for (int c = 0; c < travel.sites_size(); ++c) {
    const std::string path = "travel.sites[" + Num(c) + "]";
    const int site = names.sites.Resolve(path, travel.sites(c), errors);
    if (site < 0) {
      square = false;
      continue;
    }
    const auto [it, inserted] = column_of.emplace(travel.sites(c), c);
    if (!inserted) {
      errors.Add(path + " = " + Quote(travel.sites(c)) + ": already travel.sites[" +
                 Num(it->second) + "]: list every site exactly once");
      square = false;
    }
    column_site.push_back(site);
  }
  for (const Site& site : scenario.sites()) {
    if (!site.name().empty() && column_of.count(site.name()) == 0) {
      errors.Add("travel.sites lacks site " + Quote(site.name()) +
                 ": list every site exactly once (" + Num(travel.sites_size()) + " names for " +
                 Num(n) + " sites)");
      square = false;
    }
  }
  // One row per site, one time per column.
  std::map<std::string, int> row_of;
  for (int r = 0; r < travel.rows_size(); ++r) {
    const TravelRow& row = travel.rows(r);
    const std::string path = "travel.rows[" + Num(r) + "]";
    if (names.sites.Resolve(path + ".from", row.from(), errors) < 0) {
      square = false;
      continue;
    }
    const auto [it, inserted] = row_of.emplace(row.from(), r);
    if (!inserted) {
      errors.Add(path + ".from = " + Quote(row.from()) + ": already travel.rows[" +
                 Num(it->second) + "].from: give one row per site");
      square = false;
    }
    if (row.times_size() != travel.sites_size()) {
      errors.Add(path + " " + Quote(row.from()) + " has " + Num(row.times_size()) +
                 " times but travel.sites has " + Num(travel.sites_size()) +
                 " columns: give one time per column");
      square = false;
    }
  }
  for (const Site& site : scenario.sites()) {
    if (!site.name().empty() && row_of.count(site.name()) == 0) {
      errors.Add("travel.rows lacks a row from site " + Quote(site.name()) +
                 ": give one row per site (" + Num(travel.rows_size()) + " rows for " + Num(n) +
                 " sites)");
      square = false;
    }
  }
  if (!square || static_cast<int>(column_site.size()) != n) return;

  // t[a][b] in scenario site order; names for messages.
  std::vector<std::vector<int64_t>> t(static_cast<size_t>(n),
                                      std::vector<int64_t>(static_cast<size_t>(n), 0));
  for (int a = 0; a < n; ++a) {
    const TravelRow& row = travel.rows(row_of.at(scenario.sites(a).name()));
    for (int c = 0; c < n; ++c) {
      t[static_cast<size_t>(a)][static_cast<size_t>(column_site[static_cast<size_t>(c)])] =
          row.times(c);
    }
  }
  auto cell = [&](int a, int b) {
    return "travel[" + Quote(scenario.sites(a).name()) + "][" + Quote(scenario.sites(b).name()) +
           "]";
  };
  bool values_ok = true;
  for (int a = 0; a < n; ++a) {
    for (int b = 0; b < n; ++b) {
      const int64_t value = t[static_cast<size_t>(a)][static_cast<size_t>(b)];
      if (a == b && value != 0) {
        errors.Add(cell(a, b) + " = " + Num(value) +
                   ": must be 0 (a site is no distance from itself)");
        values_ok = false;
      } else if (!CheckTime(cell(a, b), value, errors)) {
        values_ok = false;
      }
    }
  }
  if (!values_ok) return;
  int violations = 0;
  for (int a = 0; a < n; ++a) {
    for (int b = 0; b < n; ++b) {
      for (int c = 0; c < n; ++c) {
        if (a == b || b == c || a == c) continue;
        const int64_t direct = t[static_cast<size_t>(a)][static_cast<size_t>(c)];
        const int64_t first = t[static_cast<size_t>(a)][static_cast<size_t>(b)];
        const int64_t second = t[static_cast<size_t>(b)][static_cast<size_t>(c)];
        if (direct <= first + second) continue;
        if (++violations <= kMaxTriangleMessages) {
          errors.Add(cell(a, c) + " = " + Num(direct) + " > " + cell(a, b) + " + " + cell(b, c) +
                     " = " + Num(first) + " + " + Num(second) +
                     ": the travel matrix must satisfy the triangle inequality");
        }
      }
    }
  }
  if (violations > kMaxTriangleMessages) {
    errors.Add("... and " + Num(violations - kMaxTriangleMessages) +
               " more triangle inequality violations in travel");
  }
}

// The counts that size the robot problem's matrices; false when one is over its limit.
bool ValidateSizes(const Scenario& scenario, ErrorList& errors) {
  const int64_t sites = scenario.sites_size();
  const int64_t rovers = scenario.rovers_size();
  bool ok = true;
  if (sites > kMaxSites) {
    errors.Add("sites has " + Num(sites) + " entries: at most " + Num(kMaxSites) +
               " (each rover gets sites x sites travel and energy matrices); merge sites or "
               "split the scenario");
    ok = false;
  }
  if (rovers > kMaxRovers) {
    errors.Add("rovers has " + Num(rovers) + " entries: at most " + Num(kMaxRovers) +
               "; split the scenario");
    ok = false;
  }
  if (scenario.jobs_size() > kMaxJobs) {
    errors.Add("jobs has " + Num(scenario.jobs_size()) + " entries: at most " + Num(kMaxJobs) +
               " (planning takes about 1 KB per activity); split the scenario");
    ok = false;
  }
  int64_t operations = 0;
  for (const Job& job : scenario.jobs()) operations += job.operations_size();
  if (operations > kMaxOperations) {
    errors.Add("jobs have " + Num(operations) + " operations in all: at most " + Num(kMaxOperations) +
               " (planning takes about 1 KB per activity); split the scenario");
    ok = false;
  }
  if (ok && rovers * sites * sites > kMaxTravelEntries) {
    errors.Add(Num(rovers) + " rovers x " + Num(sites) + " x " + Num(sites) + " sites = " +
               Num(rovers * sites * sites) + " travel matrix entries: at most " +
               Num(kMaxTravelEntries) + "; use fewer rovers or sites");
    ok = false;
  }
  return ok;
}

}  // namespace

core::Status ValidateScenario(const Scenario& scenario) {
  ErrorList errors;
  if (!ValidateSizes(scenario, errors)) return errors.ToStatus();
  const Names names = validation::CollectNames(scenario, errors);
  ValidateSites(scenario, errors);
  ValidateTerrain(scenario, errors);
  ValidateFacilities(scenario, names, errors);
  ValidateJobs(scenario, names, errors);
  const std::vector<bool> rover_valid = ValidateRovers(scenario, names, errors);
  ValidateJobEnergy(scenario, rover_valid, errors);
  ValidateTravel(scenario, names, errors);
  validation::ValidateEvents(scenario.events(),
                             scenario.has_random_events() ? &scenario.random_events() : nullptr,
                             scenario, names, errors);
  if (scenario.has_planning()) {
    CheckInRange("planning.max_fail", scenario.planning().max_fail(), 0, 1'000'000'000,
                 "iterations", errors);
    CheckNonNegative("planning.time_limit_s", scenario.planning().time_limit_s(), errors);
    const double q = scenario.planning().slip_quantile();
    if (!(q == 0.0 || (q >= 0.5 && q < 1.0))) {
      errors.Add("planning.slip_quantile = " + Num(q) +
                 ": must be 0 (plan the expected slips) or in [0.5, 1) (a quantile)");
    }
  }
  if (errors.empty()) ValidateRoutes(scenario, errors);
  return errors.ToStatus();
}

}  // namespace roverloop::proto
