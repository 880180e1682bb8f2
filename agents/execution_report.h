#pragma once
/// The execution report of one rover's mission (DESIGN.md, "The SPA loop"): planned
/// and actual times of every activity, the exogenous events seen, every repair and its
/// cost. Wall latencies of repairs are kept here for reports only; they never enter a
/// message or the trace.

#include <cstdint>
#include <string>
#include <vector>

#include "core/model.h"
#include "proto/spa.pb.h"

namespace roverloop::agents {

/// One activity of the mission: where the initial plan put it and what happened.
struct ActivityExecution {
  /// The model's name, e.g. "sample2.L1".
  std::string name;
  proto::ActivityRef ref;
  /// Times in the initial plan (RoverAgent::Plan), time units.
  core::Time planned_start = 0;
  core::Time planned_end = 0;
  /// Sensed times; -1 until the activity started / ended.
  core::Time actual_start = -1;
  core::Time actual_end = -1;
};

/// Everything a rover's mission did, in simulated time units.
struct ExecutionReport {
  std::string rover;
  /// Indexed like the agent's robot model activities.
  std::vector<ActivityExecution> activities;
  /// Every exogenous event the agent was told of, in order of arrival.
  std::vector<proto::Event> events;
  /// Every repair, in order.
  std::vector<proto::RepairRecord> repairs;
  /// Wall seconds of each repair (steady clock), parallel to `repairs`. For reports only.
  std::vector<double> repair_wall_seconds;
  /// Cycles whose deviations were absorbed by propagation alone (no resource conflict,
  /// so no repair).
  int64_t propagations = 0;
  /// Makespan of the initial plan, and the latest actual end (0 until something ends).
  core::Time planned_makespan = 0;
  core::Time actual_makespan = 0;
  /// All jobs delivered.
  bool done = false;
  /// The mission stopped: `failure` says why.
  bool failed = false;
  std::string failure;

  /// Number of repairs that found a schedule.
  int CountSucceededRepairs() const;
  /// A readable multi-line summary: one line per activity, event and repair.
  std::string ToText() const;
};

}  // namespace roverloop::agents
