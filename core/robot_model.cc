#include "core/robot_model.h"

#include <algorithm>

namespace roverloop::core {

const char* RobotActivityKindName(RobotActivityKind kind) {
  switch (kind) {
    case RobotActivityKind::kLoad:
      return "load";
    case RobotActivityKind::kUnload:
      return "unload";
    case RobotActivityKind::kProcess:
      return "process";
  }
  return "?";
}

StatusOr<RobotModel> CompileRobotProblem(const RobotProblem& problem,
                                         const std::vector<int>& job_rover) {
  if (problem.rovers.empty()) return Status::Error("the problem has no rover: add one");
  if (!job_rover.empty() && job_rover.size() != problem.jobs.size()) {
    return Status::Error("job_rover has " + std::to_string(job_rover.size()) +
                         " entries for " + std::to_string(problem.jobs.size()) + " jobs");
  }
  const int num_rovers = static_cast<int>(problem.rovers.size());
  auto rover_of = [&](size_t j) { return job_rover.empty() ? 0 : job_rover[j]; };
  for (size_t j = 0; j < problem.jobs.size(); ++j) {
    if (rover_of(j) < 0 || rover_of(j) >= num_rovers) {
      return Status::Error("job '" + problem.jobs[j].name + "' is assigned to rover " +
                           std::to_string(rover_of(j)) + ", which does not exist");
    }
  }

  RobotModel out;
  Model& model = out.model;
  model.name = problem.name;
  const size_t num_sites = problem.sites.size();
  for (const RobotFacility& f : problem.facilities) {
    model.unary_resources.push_back({"facility " + f.name, {}, {}, {}, {}});
  }
  for (int r = 0; r < num_rovers; ++r) {
    const RoverSpec& rover = problem.rovers[static_cast<size_t>(r)];
    out.arm.push_back(static_cast<int>(model.unary_resources.size()));
    UnaryResource arm;
    arm.name = "arm " + rover.name;
    arm.setup_matrix = problem.travel[static_cast<size_t>(r)];
    arm.initial_setup = problem.travel[static_cast<size_t>(r)][static_cast<size_t>(rover.depot)];
    model.unary_resources.push_back(std::move(arm));
    out.capacity.push_back(static_cast<int>(model.cumulative_resources.size()));
    model.cumulative_resources.push_back({"capacity " + rover.name, rover.capacity, {}});
    out.battery.push_back(static_cast<int>(model.reservoirs.size()));
    Reservoir battery;
    battery.name = "battery " + rover.name;
    battery.initial = rover.initial_level;
    battery.floor = rover.floor();
    battery.ceiling = rover.battery_capacity;
    battery.production_per_unit = rover.charge_rate;
    battery.transition_resource = out.arm.back();
    battery.transition_energy = problem.transport_energy[static_cast<size_t>(r)];
    battery.initial_transition =
        problem.transport_energy[static_cast<size_t>(r)][static_cast<size_t>(rover.depot)];
    model.reservoirs.push_back(std::move(battery));
  }

  Time work = 0;
  Time longest_trip = 0;
  int64_t energy = 0;
  int64_t largest_trip_energy = 0;
  for (int r = 0; r < num_rovers; ++r) {
    for (size_t a = 0; a < num_sites; ++a) {
      for (size_t b = 0; b < num_sites; ++b) {
        longest_trip = std::max(longest_trip, problem.travel[static_cast<size_t>(r)][a][b]);
        largest_trip_energy =
            std::max(largest_trip_energy, problem.transport_energy[static_cast<size_t>(r)][a][b]);
      }
    }
  }
  int64_t slowest_charge = 0;
  for (const RoverSpec& rover : problem.rovers) {
    slowest_charge = slowest_charge == 0 ? rover.charge_rate : std::min(slowest_charge, rover.charge_rate);
  }

  for (size_t j = 0; j < problem.jobs.size(); ++j) {
    const RobotJob& job = problem.jobs[j];
    const int r = rover_of(j);
    const RoverSpec& rover = problem.rovers[static_cast<size_t>(r)];
    UnaryResource& arm = model.unary_resources[static_cast<size_t>(out.arm[static_cast<size_t>(r)])];
    CumulativeResource& capacity =
        model.cumulative_resources[static_cast<size_t>(out.capacity[static_cast<size_t>(r)])];
    Reservoir& battery = model.reservoirs[static_cast<size_t>(out.battery[static_cast<size_t>(r)])];
    auto& chain = out.job_activities.emplace_back();

    auto add_arm = [&](RobotActivityKind kind, int operation, int site, int facility) {
      const bool load = kind == RobotActivityKind::kLoad;
      const std::string name = job.name + (load ? ".L" : ".U") +
                               (operation < 0 ? "0" : operation >= static_cast<int>(job.operations.size())
                                                          ? "end"
                                                          : std::to_string(operation + 1));
      const ActivityId a = model.AddActivity(name, load ? rover.load_duration : rover.unload_duration);
      out.activities.push_back({kind, static_cast<int>(j), operation, site, facility, r});
      arm.activities.push_back(a);
      arm.setup_class.push_back(site);
      battery.consumptions.push_back(
          {StartOf(a), load ? rover.energy_per_load : rover.energy_per_unload, name});
      chain.push_back(a);
      work += model.activities[a].duration;
      energy += load ? rover.energy_per_load : rover.energy_per_unload;
      return a;
    };
    const auto& travel = problem.travel[static_cast<size_t>(r)];
    ActivityId last_load = add_arm(RobotActivityKind::kLoad, -1, job.origin, -1);
    int last_site = job.origin;
    for (size_t i = 0; i < job.operations.size(); ++i) {
      const RobotOperation& op = job.operations[i];
      const int site = problem.facilities[static_cast<size_t>(op.facility)].site;
      const int operation = static_cast<int>(i);
      const ActivityId unload = add_arm(RobotActivityKind::kUnload, operation, site, op.facility);
      model.AddPrecedence(EndOf(last_load), StartOf(unload),
                          travel[static_cast<size_t>(last_site)][static_cast<size_t>(site)]);
      capacity.uses.push_back({StartOf(last_load), EndOf(unload), 1, job.name + " leg " + std::to_string(i)});
      const ActivityId process = model.AddActivity(job.name + ".P" + std::to_string(i + 1), op.processing);
      out.activities.push_back({RobotActivityKind::kProcess, static_cast<int>(j), operation, site, op.facility, -1});
      model.unary_resources[static_cast<size_t>(op.facility)].activities.push_back(process);
      chain.push_back(process);
      work += op.processing;
      model.AddPrecedence(EndOf(unload), StartOf(process));
      last_load = add_arm(RobotActivityKind::kLoad, operation, site, op.facility);
      model.AddPrecedence(EndOf(process), StartOf(last_load));
      last_site = site;
    }
    const int ops = static_cast<int>(job.operations.size());
    const ActivityId drop = add_arm(RobotActivityKind::kUnload, ops, job.destination, -1);
    model.AddPrecedence(EndOf(last_load), StartOf(drop),
                        travel[static_cast<size_t>(last_site)][static_cast<size_t>(job.destination)]);
    capacity.uses.push_back({StartOf(last_load), EndOf(drop), 1, job.name + " leg " + std::to_string(ops)});
  }

  // Enough time for any serial schedule: all work, a longest trip before every arm
  // activity, and a wait to recharge everything that is consumed from empty.
  const Time arm_activities = static_cast<Time>(out.activities.size());
  const int64_t all_energy = energy + (arm_activities + 1) * largest_trip_energy;
  const Time recharge = slowest_charge > 0 ? (all_energy + slowest_charge - 1) / slowest_charge : 0;
  model.horizon = std::max<Time>(1, work + (arm_activities + 1) * longest_trip + recharge);
  return out;
}

}  // namespace roverloop::core
