#include "proto/scenario_loader.h"

#include <google/protobuf/io/tokenizer.h>
#include <google/protobuf/text_format.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <system_error>
#include <map>
#include <unordered_map>
#include <sstream>
#include <vector>

namespace roverloop::proto {
namespace {

constexpr double kPi = 3.14159265358979323846;

// Keeps the parser's errors as "source:line:column: message" (1-based) instead of
// letting protobuf log them.
class ParseErrorCollector : public google::protobuf::io::ErrorCollector {
 public:
  explicit ParseErrorCollector(const std::string& source_name) : source_name_(source_name) {}

  void AddError(int line, google::protobuf::io::ColumnNumber column,
                const std::string& message) override {
    Add(line, column, message);
  }
  void AddWarning(int line, google::protobuf::io::ColumnNumber column,
                  const std::string& message) override {
    Add(line, column, "warning: " + message);
  }

  // All the errors, one per line; `fallback` when the parser gave none.
  std::string Text(const std::string& fallback) const {
    if (messages_.empty()) return source_name_ + ": " + fallback;
    std::string text;
    for (const std::string& message : messages_) {
      if (!text.empty()) text += '\n';
      text += message;
    }
    return text;
  }

 private:
  void Add(int line, int column, const std::string& message) {
    // The parser passes -1 when it has no position (e.g. at the end of the input).
    if (line < 0) {
      messages_.push_back(source_name_ + ": " + message);
    } else {
      messages_.push_back(source_name_ + ":" + std::to_string(line + 1) + ":" +
                          std::to_string(column + 1) + ": " + message);
    }
  }

  std::string source_name_;
  std::vector<std::string> messages_;
};

template <typename Message>
core::StatusOr<Message> ParseText(const std::string& text, const std::string& source_name) {
  Message message;
  ParseErrorCollector collector(source_name);
  google::protobuf::TextFormat::Parser parser;
  parser.RecordErrorsTo(&collector);
  if (!parser.ParseFromString(text, &message)) {
    return core::Status::Error(
        collector.Text("not a valid " + message.GetDescriptor()->full_name() + " text"));
  }
  return message;
}

// Reads at most kMaxScenarioFileBytes: /dev/zero or an endless pipe is refused, not
// read until memory runs out.
core::StatusOr<std::string> ReadFile(const std::string& path) {
  std::error_code error;
  if (std::filesystem::is_directory(path, error)) {
    return core::Status::Error("'" + path + "' is a directory, expected a file");
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) return core::Status::Error(path + ": cannot open the file for reading");
  const std::string too_long = path + ": longer than " + std::to_string(kMaxScenarioFileBytes) +
                               " bytes: not a scenario file (or split it)";
  std::string contents;
  // A regular file is read in one piece into a string of its size (growing the string
  // chunk by chunk copied a 30 MB scenario several times); a pipe or a device in chunks.
  const std::uintmax_t size = std::filesystem::is_regular_file(path, error)
                                  ? std::filesystem::file_size(path, error)
                                  : 0;
  if (!error && size > static_cast<std::uintmax_t>(kMaxScenarioFileBytes)) {
    return core::Status::Error(too_long);
  }
  if (!error && size > 0) {
    contents.resize(static_cast<size_t>(size));
    in.read(contents.data(), static_cast<std::streamsize>(size));
    contents.resize(static_cast<size_t>(in.gcount()));
  }
  char buffer[1 << 16];
  while (in.read(buffer, sizeof buffer) || in.gcount() > 0) {
    contents.append(buffer, static_cast<size_t>(in.gcount()));
    if (static_cast<int64_t>(contents.size()) > kMaxScenarioFileBytes) {
      return core::Status::Error(too_long);
    }
  }
  if (in.bad()) return core::Status::Error(path + ": error while reading the file");
  return contents;
}

// ceil(value), forgiving a relative 1e-9 of floating-point noise above an integer.
int64_t CeilTolerant(double value) {
  const double rounded = std::ceil(value - 1e-9 * std::max(1.0, std::fabs(value)));
  return static_cast<int64_t>(std::max(0.0, rounded));
}

}  // namespace

core::StatusOr<Scenario> ParseScenarioText(const std::string& text,
                                           const std::string& source_name) {
  return ParseText<Scenario>(text, source_name);
}

core::StatusOr<Scenario> LoadScenarioFile(const std::string& path) {
  core::StatusOr<std::string> text = ReadFile(path);
  if (!text.ok()) return text.status();
  return ParseScenarioText(*text, path);
}

core::StatusOr<EventScript> ParseEventScriptText(const std::string& text,
                                                 const std::string& source_name) {
  return ParseText<EventScript>(text, source_name);
}

core::StatusOr<EventScript> LoadEventScriptFile(const std::string& path) {
  core::StatusOr<std::string> text = ReadFile(path);
  if (!text.ok()) return text.status();
  return ParseEventScriptText(*text, path);
}

std::string ScenarioToText(const Scenario& scenario) {
  std::string text;
  google::protobuf::TextFormat::Printer printer;
  printer.PrintToString(scenario, &text);
  return text;
}

std::string TimeUnitOf(const Scenario& scenario) {
  return scenario.time_unit().empty() ? "s" : scenario.time_unit();
}

double TurnRateOf(const Rover& rover) { return rover.has_turn_rate() ? rover.turn_rate() : 1.0; }

core::Ground MakeGround(const Scenario& scenario) {
  std::vector<core::GroundZone> zones;
  for (const TerrainZone& in : scenario.terrain()) {
    core::GroundZone& zone = zones.emplace_back();
    zone.name = in.name();
    if (in.has_rectangle()) {
      const Rectangle& r = in.rectangle();
      zone.vertices = {{r.x_min(), r.y_min()}, {r.x_max(), r.y_min()},
                       {r.x_max(), r.y_max()}, {r.x_min(), r.y_max()}};
    } else {
      for (const Point& p : in.polygon().vertices()) zone.vertices.emplace_back(p.x(), p.y());
    }
    zone.speed_factor = in.speed_factor();
    zone.slip_probability = in.slip_probability();
    zone.slip_size_m = in.slip_size_m();
  }
  return core::Ground(std::move(zones));
}

bool PlansRoutes(const Scenario& scenario) {
  switch (scenario.planning().travel()) {
    case Planning::STRAIGHT_LINE:
      return false;
    case Planning::ROUTES:
      return true;
    default:
      return scenario.terrain_size() > 0;
  }
}

core::StatusOr<core::RobotProblem> MakeRobotProblem(const Scenario& scenario) {
  if (core::Status status = ValidateScenario(scenario); !status.ok()) return status;

  core::RobotProblem problem;
  problem.name = scenario.name();
  std::unordered_map<std::string, int> site_index;
  std::unordered_map<std::string, int> facility_index;
  problem.sites.reserve(static_cast<size_t>(scenario.sites_size()));
  problem.facilities.reserve(static_cast<size_t>(scenario.facilities_size()));
  problem.jobs.reserve(static_cast<size_t>(scenario.jobs_size()));
  for (const Site& site : scenario.sites()) {
    site_index[site.name()] = static_cast<int>(problem.sites.size());
    problem.sites.push_back({site.name(), site.x(), site.y()});
  }
  for (const Facility& facility : scenario.facilities()) {
    facility_index[facility.name()] = static_cast<int>(problem.facilities.size());
    problem.facilities.push_back({facility.name(), site_index.at(facility.site())});
  }
  for (const Job& job : scenario.jobs()) {
    core::RobotJob robot_job;
    robot_job.name = job.name();
    robot_job.origin = site_index.at(job.origin());
    robot_job.destination = site_index.at(job.destination());
    robot_job.operations.reserve(static_cast<size_t>(job.operations_size()));
    for (const Operation& operation : job.operations()) {
      robot_job.operations.push_back(
          {facility_index.at(operation.facility()), operation.processing_time()});
    }
    problem.jobs.push_back(std::move(robot_job));
  }

  const size_t n = problem.sites.size();
  std::vector<std::vector<double>> distance(n, std::vector<double>(n, 0.0));
  for (size_t i = 0; i < n; ++i) {
    for (size_t j = 0; j < n; ++j) {
      distance[i][j] = std::hypot(problem.sites[i].x - problem.sites[j].x,
                                  problem.sites[i].y - problem.sites[j].y);
    }
  }
  // The explicit matrix in site order (validation made it square over all sites).
  std::vector<std::vector<core::Time>> explicit_travel;
  if (scenario.has_travel()) {
    explicit_travel.assign(n, std::vector<core::Time>(n, 0));
    std::map<std::string, int> column_site;
    for (int c = 0; c < scenario.travel().sites_size(); ++c) {
      column_site[scenario.travel().sites(c)] = site_index.at(scenario.travel().sites(c));
    }
    for (const TravelRow& row : scenario.travel().rows()) {
      const size_t from = static_cast<size_t>(site_index.at(row.from()));
      for (int c = 0; c < row.times_size(); ++c) {
        explicit_travel[from][static_cast<size_t>(column_site.at(scenario.travel().sites(c)))] =
            row.times(c);
      }
    }
  }

  const bool routes = PlansRoutes(scenario);
  const core::Ground ground = routes ? MakeGround(scenario) : core::Ground();
  std::vector<core::Vec2> site_points;
  for (const core::Site& site : problem.sites) site_points.emplace_back(site.x, site.y);
  const double z = scenario.planning().slip_quantile() > 0
                       ? core::CalcNormalQuantile(scenario.planning().slip_quantile())
                       : 0.0;
  // Rovers of one speed share their routes.
  std::map<double, std::vector<std::vector<core::Route>>> routes_by_speed;

  for (const Rover& rover : scenario.rovers()) {
    core::RoverSpec spec;
    spec.name = rover.name();
    spec.depot = site_index.at(rover.depot());
    spec.speed = rover.speed();
    spec.load_duration = rover.load_duration();
    spec.unload_duration = rover.unload_duration();
    spec.capacity = rover.capacity();
    spec.energy_per_load = rover.energy_per_load();
    spec.energy_per_unload = rover.energy_per_unload();
    spec.energy_per_metre = rover.energy_per_metre();
    spec.battery_capacity = rover.battery_capacity();
    spec.usage_threshold = rover.has_usage_threshold() ? rover.usage_threshold() : 1.0;
    spec.initial_level =
        rover.has_initial_level() ? rover.initial_level() : rover.battery_capacity();
    spec.charge_rate = rover.charge_rate();
    problem.rovers.push_back(spec);

    // The functional layer turns in place towards the next point, at most half a
    // circle, then drives straight: travel times are an upper bound of that (in
    // expectation on rugged ground), so a rover without trouble arrives in time and
    // waits for its start.
    const double turn_rate = TurnRateOf(rover);
    std::vector<std::vector<core::Time>> travel(n, std::vector<core::Time>(n, 0));
    std::vector<std::vector<int64_t>> energy(n, std::vector<int64_t>(n, 0));
    std::vector<std::vector<core::Route>> rover_routes;
    if (routes) {
      auto [it, inserted] = routes_by_speed.try_emplace(spec.speed);
      if (inserted) it->second = core::CalcRoutes(ground, site_points, core::DriveSpec{spec.speed});
      rover_routes = it->second;
    }
    for (size_t i = 0; i < n; ++i) {
      for (size_t j = 0; j < n; ++j) {
        if (i == j) continue;
        if (!routes) {
          travel[i][j] = CeilTolerant(distance[i][j] / spec.speed + kPi / turn_rate);
          energy[i][j] = CeilTolerant(distance[i][j] * spec.energy_per_metre);
          continue;
        }
        // Validation made every site reachable from every other.
        const core::Route& route = rover_routes[i][j];
        travel[i][j] = CeilTolerant(route.drive_time + z * std::sqrt(route.drive_time_variance) +
                                    (kPi + route.turn_rad) / turn_rate);
        energy[i][j] = CeilTolerant(
            (route.length_m + route.slip_m + z * std::sqrt(route.slip_m_variance)) *
            spec.energy_per_metre);
      }
    }
    if (!explicit_travel.empty()) {
      travel = explicit_travel;
    } else {
      // Rounding up each trip on its own can break the triangle inequality (by
      // floating-point noise on straight lines; by the turn allowance and the margins
      // on routes); closing under shortest paths (Floyd-Warshall) restores it, and the
      // trip via k becomes the route.
      for (size_t k = 0; k < n; ++k) {
        for (size_t i = 0; i < n; ++i) {
          for (size_t j = 0; j < n; ++j) {
            if (travel[i][k] + travel[k][j] >= travel[i][j]) continue;
            travel[i][j] = travel[i][k] + travel[k][j];
            if (!routes) continue;
            energy[i][j] = energy[i][k] + energy[k][j];
            std::vector<core::Vec2> points = {site_points[i]};
            for (const core::Route* leg : {&rover_routes[i][k], &rover_routes[k][j]}) {
              points.insert(points.end(), leg->via.begin(), leg->via.end());
              points.push_back(site_points[leg == &rover_routes[i][k] ? k : j]);
            }
            rover_routes[i][j] = core::CalcPolylineRoute(ground, points, core::DriveSpec{spec.speed});
          }
        }
      }
    }
    problem.travel.push_back(std::move(travel));
    problem.transport_energy.push_back(std::move(energy));
    if (routes) problem.routes.push_back(std::move(rover_routes));
  }
  return problem;
}

}  // namespace roverloop::proto
