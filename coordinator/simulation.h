#pragma once
/// The simulation host (DESIGN.md, "The SPA loop"): it owns the world and the clock,
/// runs one agent per rover over an in-process link (AgentLink: observations out,
/// replies in, as bytes), injects the exogenous events, and
/// records every command, observation, event and repair as the run's trace.
///
/// The clock advances in fixed integer steps; when no rover drives and no command was
/// just issued, it jumps to the next time anything can change (an arm action or process
/// ends, an event falls due, an agent's next scheduled start), so waiting to recharge
/// costs no work. A run is a function of (scenario, options): same trace, same hash.

#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "agents/rover_agent.h"
#include "coordinator/inprocess_link.h"
#include "coordinator/trace.h"
#include "core/robot_problem.h"
#include "proto/scenario.pb.h"
#include "world/world.h"

namespace roverloop::coordinator {

/// What the progress callback sees once per cycle (for a live progress line; never
/// traced).
struct RunProgress {
  core::Time time = 0;
  int completed_jobs = 0;
  int total_jobs = 0;
  int repairs = 0;
};

struct RunOptions {
  /// Seed of the world's slips and of the agents' searches.
  uint64_t seed = 1;
  agents::RepairStrategy strategy = agents::RepairStrategy::kLocal;
  /// Run IFLAT within the agents' work budget after each repair.
  bool iflat_after_repair = false;
  /// The clock's step, time units (>= 1).
  core::Time step = 1;
  /// Exogenous events to inject as they are (the scenario's scripted events are not
  /// added by the simulation: the caller gathers them, see GatherEvents).
  std::vector<proto::Event> events;
  /// Random campaigns, drawn once the agents have planned, over [0, planned makespan],
  /// seeded from `seed`; their events join `events` in the trace.
  std::vector<proto::RandomCampaign> campaigns;
  /// Stop with a failure when the mission has not finished by this time (0: ten times
  /// the planned makespan plus 1000).
  core::Time max_time = 0;
  std::function<void(const RunProgress&)> progress;
};

/// The outcome of a run.
struct RunResult {
  bool completed = false;
  bool failed = false;
  std::string failure;
  int completed_jobs = 0;
  int total_jobs = 0;
  core::Time end_time = 0;
  core::Time planned_makespan = 0;
  core::Time actual_makespan = 0;
  int64_t cycles = 0;
  /// Per rover: the lowest battery level sensed and when.
  std::vector<int64_t> lowest_battery;
  std::vector<core::Time> lowest_battery_time;
  /// The trace's hash (16 hex digits) and record count.
  std::string trace_hash;
  int64_t num_records = 0;
  /// True when the record sink asked to stop (replay found a difference).
  bool aborted = false;
};

/// Receives each trace record in order; returning false stops the run.
using RecordSink = std::function<bool(const proto::TraceRecord&)>;

/// Adds to `options` the scenario's scripted events and random campaign, and those of
/// `script` (may be null).
void GatherEvents(const proto::Scenario& scenario, const proto::EventScript* script,
                  RunOptions& options);

class Simulation {
 public:
  /// A run of `scenario` (valid, as the loader returns it). Errors: the robot problem
  /// cannot be made; a bad step. Events naming what does not exist fail Run().
  static core::StatusOr<std::unique_ptr<Simulation>> Create(const proto::Scenario& scenario,
                                                            RunOptions options);

  /// Runs the mission to its end (all jobs delivered, a failure, or max_time); every
  /// record goes to `sink` (may be empty) and into the hash.
  RunResult Run(const RecordSink& sink);

  const world::World& world() const { return *world_; }
  const core::RobotProblem& problem() const { return problem_; }
  int num_agents() const { return static_cast<int>(links_.size()); }
  /// Rover `rover`'s agent, for reports after the run (the loop reaches it only through
  /// its link).
  const agents::RoverAgent& agent(int rover) const { return links_[static_cast<size_t>(rover)]->agent(); }
  const RunOptions& options() const { return options_; }
  /// Every event the run injected (the given ones and the campaigns' draws), in time
  /// order; filled by Run().
  const std::vector<proto::Event>& injected_events() const { return injected_events_; }

 private:
  Simulation() = default;

  proto::Scenario scenario_;
  RunOptions options_;
  core::RobotProblem problem_;
  std::unique_ptr<world::World> world_;
  std::vector<std::unique_ptr<InProcessLink>> links_;
  std::vector<proto::Event> injected_events_;
};

/// The header record of a run of `scenario` with `options`.
proto::TraceRecord MakeHeader(const proto::Scenario& scenario, const RunOptions& options);

/// The options a trace was recorded with (seed, strategy, step, and every event it
/// injected, campaigns already drawn), from its header and event records.
RunOptions OptionsOfTrace(const std::vector<proto::TraceRecord>& records);

}  // namespace roverloop::coordinator
