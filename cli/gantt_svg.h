#pragma once
/// A robot schedule as an SVG Gantt chart, readable at a glance. Per rover: its arm
/// (loads and unloads as bars in the job's colour, the trips between them as thin grey
/// bars, so waits show as gaps), the items it carries (a step curve against its
/// capacity C) and its battery (the exact level: linear charge at charge_rate, flat at
/// the ceiling, a drop at each consumption; floor and ceiling as lines). Then one row
/// per facility with its processes. A time axis with ticks, one colour per job and a
/// legend. Shared by `roverloop plan --gantt` and the execution report.

#include <optional>
#include <string>
#include <vector>

#include "core/model.h"
#include "core/robot_model.h"
#include "proto/link.pb.h"

namespace roverloop::cli {

/// One rover's part of a run, rebuilt from its agent's report: its own problem (its
/// jobs, itself alone) compiled as the agent compiled it, and the planned (initial plan)
/// and executed (actual, or still scheduled) schedules, indexed like that model. What
/// the Gantt of a run draws, in gantt.svg and in viewer.html.
struct RoverRun {
  core::RobotProblem problem;
  core::RobotModel robot;
  core::Schedule planned;
  core::Schedule executed;
  /// Per activity of robot.model, its index in the agent's report; -1 for one the report
  /// does not hold (of a job this rover took over part-done, or never reached); such an
  /// activity has start -1 in both schedules and is not drawn.
  std::vector<int> reported;
};

/// The RoverRun of rover `rover` (an index of `problem`'s rovers) from its agent's
/// `report`, its activities matched by ActivityRef; none when the report names no job or
/// an activity the compiled model does not have.
std::optional<RoverRun> MakeRoverRun(const core::RobotProblem& problem, int rover, const proto::AgentReport& report);

/// The SVG document of `planned` (a schedule of `robot`, compiled from `problem`).
/// With `executed`, each row shows the planned bars and curves faded (hollow bars,
/// dashed curves) and the executed ones solid on top. An executed activity with a
/// negative start has not run: its bar is not drawn, its leg holds nothing in the load
/// curve, and the executed battery curve is drawn only when every activity has run.
/// `title` heads the chart (the problem's name when empty). Precondition: both
/// schedules have one start per activity of robot.model.
std::string MakeGanttSvg(const core::RobotProblem& problem, const core::RobotModel& robot,
                         const core::Schedule& planned, const core::Schedule* executed = nullptr,
                         const std::string& title = "");

}  // namespace roverloop::cli
