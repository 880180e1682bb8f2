#include "cli/robot_report.h"

#include <algorithm>
#include <cstdio>
#include <numeric>
#include <sstream>

namespace roverloop::cli {

using core::ActivityId;
using core::RobotActivity;
using core::RobotActivityKind;

nlohmann::ordered_json ActivityJson(const core::RobotProblem& problem, const core::RobotModel& robot,
                                    ActivityId a, core::Time start) {
  const RobotActivity& info = robot.activities[static_cast<size_t>(a)];
  nlohmann::ordered_json out;
  out["name"] = robot.model.activities[static_cast<size_t>(a)].name;
  out["job"] = problem.jobs[static_cast<size_t>(info.job)].name;
  out["kind"] = core::RobotActivityKindName(info.kind);
  out["location"] = problem.sites[static_cast<size_t>(info.site)].name;
  out["facility"] = info.facility >= 0
                        ? nlohmann::ordered_json(problem.facilities[static_cast<size_t>(info.facility)].name)
                        : nlohmann::ordered_json();
  out["rover"] = info.rover >= 0 ? nlohmann::ordered_json(problem.rovers[static_cast<size_t>(info.rover)].name)
                                 : nlohmann::ordered_json();
  out["start"] = start;
  out["end"] = start + robot.model.activities[static_cast<size_t>(a)].duration;
  return out;
}

namespace {

std::vector<ActivityId> ByStart(const core::Schedule& schedule) {
  std::vector<ActivityId> order(schedule.start.size());
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](ActivityId a, ActivityId b) {
    return schedule.start[static_cast<size_t>(a)] < schedule.start[static_cast<size_t>(b)];
  });
  return order;
}

// The lowest level among `levels` (the initial level when lower) and when.
std::pair<int64_t, core::Time> CalcLowest(const core::Reservoir& battery,
                                          const std::vector<core::ReservoirLevel>& levels) {
  std::pair<int64_t, core::Time> lowest{battery.initial, 0};
  for (const core::ReservoirLevel& level : levels) {
    if (level.level < lowest.first) lowest = {level.level, level.time};
  }
  return lowest;
}

}  // namespace

nlohmann::ordered_json ActivitiesJson(const core::RobotProblem& problem, const core::RobotModel& robot,
                                      const core::Schedule& schedule) {
  nlohmann::ordered_json out = nlohmann::ordered_json::array();
  for (ActivityId a : ByStart(schedule)) {
    out.push_back(ActivityJson(problem, robot, a, schedule.start[static_cast<size_t>(a)]));
  }
  return out;
}

nlohmann::ordered_json BatteryJson(const core::RobotProblem& problem, const core::RobotModel& robot,
                                   const core::Schedule& schedule) {
  nlohmann::ordered_json out = nlohmann::ordered_json::array();
  for (size_t r = 0; r < problem.rovers.size(); ++r) {
    const core::Reservoir& battery = robot.model.reservoirs[static_cast<size_t>(robot.battery[r])];
    nlohmann::ordered_json entry;
    entry["rover"] = problem.rovers[r].name;
    entry["initial"] = battery.initial;
    entry["floor"] = battery.floor;
    entry["ceiling"] = battery.ceiling;
    entry["charge_rate"] = battery.production_per_unit;
    nlohmann::ordered_json levels = nlohmann::ordered_json::array();
    const std::vector<core::ReservoirLevel> computed = core::CalcReservoirLevels(robot.model, battery, schedule);
    for (const core::ReservoirLevel& level : computed) {
      levels.push_back({{"time", level.time}, {"level", level.level}, {"after", level.after}});
    }
    const auto [lowest, lowest_at] = CalcLowest(battery, computed);
    entry["lowest"] = {{"level", lowest}, {"time", lowest_at}};
    entry["levels"] = std::move(levels);
    out.push_back(std::move(entry));
  }
  return out;
}

nlohmann::ordered_json ProblemJson(const core::RobotProblem& problem, const std::string& time_unit) {
  nlohmann::ordered_json out;
  out["name"] = problem.name;
  out["time_unit"] = time_unit;
  for (const core::Site& site : problem.sites) {
    out["sites"].push_back({{"name", site.name}, {"x", site.x}, {"y", site.y}});
  }
  for (const core::RobotFacility& f : problem.facilities) {
    out["facilities"].push_back({{"name", f.name}, {"site", problem.sites[static_cast<size_t>(f.site)].name}});
  }
  for (const core::RobotJob& job : problem.jobs) {
    nlohmann::ordered_json j;
    j["name"] = job.name;
    j["origin"] = problem.sites[static_cast<size_t>(job.origin)].name;
    for (const core::RobotOperation& op : job.operations) {
      j["operations"].push_back({{"facility", problem.facilities[static_cast<size_t>(op.facility)].name},
                                 {"processing_time", op.processing}});
    }
    j["destination"] = problem.sites[static_cast<size_t>(job.destination)].name;
    out["jobs"].push_back(std::move(j));
  }
  for (size_t r = 0; r < problem.rovers.size(); ++r) {
    const core::RoverSpec& rover = problem.rovers[r];
    nlohmann::ordered_json j;
    j["name"] = rover.name;
    j["depot"] = problem.sites[static_cast<size_t>(rover.depot)].name;
    j["speed"] = rover.speed;
    j["load_duration"] = rover.load_duration;
    j["unload_duration"] = rover.unload_duration;
    j["capacity"] = rover.capacity;
    j["energy_per_load"] = rover.energy_per_load;
    j["energy_per_unload"] = rover.energy_per_unload;
    j["energy_per_metre"] = rover.energy_per_metre;
    j["battery_capacity"] = rover.battery_capacity;
    j["usage_threshold"] = rover.usage_threshold;
    j["battery_floor"] = rover.floor();
    j["initial_level"] = rover.initial_level;
    j["charge_rate"] = rover.charge_rate;
    j["travel"] = problem.travel[r];
    j["transport_energy"] = problem.transport_energy[r];
    out["rovers"].push_back(std::move(j));
  }
  return out;
}

std::string FormatRobotSchedule(const core::RobotProblem& problem, const core::RobotModel& robot,
                                const core::Schedule& schedule) {
  std::ostringstream out;
  const std::vector<ActivityId> order = ByStart(schedule);
  char line[160];
  for (size_t r = 0; r < problem.rovers.size(); ++r) {
    out << "rover " << problem.rovers[r].name << "\n";
    std::snprintf(line, sizeof line, "  %-8s %-12s %-16s %-16s %8s %8s\n", "kind", "job", "location",
                  "facility", "start", "end");
    out << line;
    for (ActivityId a : order) {
      const RobotActivity& info = robot.activities[static_cast<size_t>(a)];
      // The processes of this rover's jobs are listed with it.
      const bool mine = info.rover == static_cast<int>(r) ||
                        (info.kind == RobotActivityKind::kProcess &&
                         robot.activities[static_cast<size_t>(robot.job_activities[static_cast<size_t>(info.job)][0])].rover ==
                             static_cast<int>(r));
      if (!mine) continue;
      const core::Time start = schedule.start[static_cast<size_t>(a)];
      std::snprintf(line, sizeof line, "  %-8s %-12s %-16s %-16s %8lld %8lld\n",
                    core::RobotActivityKindName(info.kind), problem.jobs[static_cast<size_t>(info.job)].name.c_str(),
                    problem.sites[static_cast<size_t>(info.site)].name.c_str(),
                    info.facility >= 0 ? problem.facilities[static_cast<size_t>(info.facility)].name.c_str() : "-",
                    static_cast<long long>(start),
                    static_cast<long long>(start + robot.model.activities[static_cast<size_t>(a)].duration));
      out << line;
    }
    const core::Reservoir& battery = robot.model.reservoirs[static_cast<size_t>(robot.battery[r])];
    const auto [lowest, lowest_at] =
        CalcLowest(battery, core::CalcReservoirLevels(robot.model, battery, schedule));
    out << "  lowest battery " << lowest << " at t=" << lowest_at << " (floor " << battery.floor
        << ", capacity " << battery.ceiling << ")\n";
  }
  return out.str();
}

}  // namespace roverloop::cli
