#pragma once
/// A robot schedule in the shape users read: per rover the activities in order, the
/// battery curve, and (for --json) the problem it solves, so that a schedule file can
/// be checked on its own. Shared by `roverloop plan` and the execution report.

#include <string>

#include <nlohmann/json.hpp>

#include "core/robot_model.h"
#include "core/validator.h"

namespace roverloop::cli {

/// One executed or planned robot activity, by its meaning.
nlohmann::ordered_json ActivityJson(const core::RobotProblem& problem, const core::RobotModel& robot,
                                    core::ActivityId a, core::Time start);

/// The activities of `schedule` sorted by start (then id), each as ActivityJson.
nlohmann::ordered_json ActivitiesJson(const core::RobotProblem& problem, const core::RobotModel& robot,
                                      const core::Schedule& schedule);

/// Per rover: floor, ceiling, the level after each change, and the lowest level and when.
nlohmann::ordered_json BatteryJson(const core::RobotProblem& problem, const core::RobotModel& robot,
                                   const core::Schedule& schedule);

/// The problem itself: time unit, sites and positions, per-rover travel matrix, rover
/// and battery parameters, facilities and jobs.
nlohmann::ordered_json ProblemJson(const core::RobotProblem& problem, const std::string& time_unit);

/// The human table of `plan`: per rover its arm activities and the processes, in order,
/// then the makespan and the lowest battery level.
std::string FormatRobotSchedule(const core::RobotProblem& problem, const core::RobotModel& robot,
                                const core::Schedule& schedule);

}  // namespace roverloop::cli
