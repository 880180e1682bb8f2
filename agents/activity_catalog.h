#pragma once
/// The names an agent shares with the world: jobs, sites and facilities by name, and
/// the ActivityRef of every activity of its compiled robot model (scenario.proto's
/// ActivityRef comment): with n operations, LOAD 0 is L0, LOAD i is L_i, UNLOAD i is
/// U_i, UNLOAD n+1 is U_end, PROCESS i is P_i (i in 1..n).

#include <optional>
#include <string>

#include "core/robot_model.h"
#include "core/robot_problem.h"
#include "proto/scenario.pb.h"

namespace roverloop::agents {

/// Translates between message names and model indices for one agent's problem.
/// Holds references: `problem` and `robot` must outlive it.
class ActivityCatalog {
 public:
  /// `robot` is CompileRobotProblem(problem, ...).
  ActivityCatalog(const core::RobotProblem& problem, const core::RobotModel& robot)
      : problem_(&problem), robot_(&robot) {}

  /// The activity `ref` names, or nullopt when its job is not one of this agent's, its
  /// kind is unspecified or its index is out of range.
  std::optional<core::ActivityId> Find(const proto::ActivityRef& ref) const;
  /// The ActivityRef of activity `a` (a real activity of the robot model).
  proto::ActivityRef RefOf(core::ActivityId a) const;

  /// Index of the job, site or facility with that name; -1 when there is none.
  int FindJob(const std::string& name) const;
  int FindSite(const std::string& name) const;
  int FindFacility(const std::string& name) const;

  const core::RobotProblem& problem() const { return *problem_; }
  const core::RobotModel& robot() const { return *robot_; }
  /// Number of activities of the robot model (the mission's; ghosts come after).
  int num_activities() const { return static_cast<int>(robot_->activities.size()); }

 private:
  const core::RobotProblem* problem_;
  const core::RobotModel* robot_;
};

}  // namespace roverloop::agents
