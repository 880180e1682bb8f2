#pragma once
/// The simulation host (DESIGN.md, "The SPA loop", "Many rovers"): it owns the world
/// and the clock, reaches one agent per rover through an AgentLink (in this process,
/// on a thread pool or over TCP: the same messages), injects the exogenous events, and
/// records every plan, observation, command, event, repair and link event as the run's
/// trace.
///
/// Before the run, the first plans: the rovers plan one after another, each around the
/// facility reservations of those before it, then improvement rounds move the rover
/// whose plan ends last forward in that order while that shortens the fleet's makespan
/// (see Run(); README, "--dispatch").
///
/// Conservative lockstep: each cycle the host observes every rover, sends the
/// observation to each agent that has news (reports, events, a changed facility or
/// load, or a time it asked to be woken at), waits for every answer, and only then
/// applies the commands, in rover order. So nothing depends on which agent answers
/// first, and a run gives the same trace in every layout. The clock advances in fixed
/// integer steps; when no rover drives and no command was just issued, it jumps to the
/// next time anything can change. A run is a function of (scenario, options) and of
/// the link events (losses and rejoins) that happened: those are traced, so a replay
/// reproduces them.

#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "coordinator/agent_link.h"
#include "coordinator/goal_dispatch.h"
#include "coordinator/trace.h"
#include "core/robot_problem.h"
#include "proto/link.pb.h"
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
  /// How the jobs are dealt to the rovers (goal_dispatch.h); traced in the header.
  Dispatch dispatch = proto::TraceHeader::AUCTION;
  proto::RepairRecord::Strategy strategy = proto::RepairRecord::LOCAL;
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
  /// Link events to reproduce at their cycles (a replay's, from the trace) instead of
  /// watching the links for them.
  std::vector<proto::LinkEvent> link_events;
  /// When only lost rovers' jobs are left, wait this long (wall milliseconds) for one
  /// of their agents to join again before the run ends without them.
  int64_t rejoin_wait_ms = 0;
  std::function<void(const RunProgress&)> progress;
  /// Deal the jobs and plan, then stop (no event, no execution): `plan --dispatch`.
  bool plan_only = false;
};

/// What became of one job.
struct JobOutcome {
  std::string job;
  bool delivered = false;
  /// The rover it was last given to.
  std::string rover;
  /// Why it was not delivered (empty when it was).
  std::string why;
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
  /// Per rover, in rover order: the agent's execution report, as it sent it at the end
  /// (a lost agent's holds its rover's name and says it was lost).
  std::vector<proto::AgentReport> reports;
  /// Per job, in scenario order.
  std::vector<JobOutcome> jobs;
  /// Every injected event (the given ones and the campaigns' draws), in time order.
  std::vector<proto::Event> events;
  /// Link traffic: requests sent and answers received, and their bytes (frames).
  int64_t messages = 0;
  int64_t message_bytes = 0;
  /// Observations sent (one per agent with news per cycle).
  int64_t observations = 0;
  /// Auction rounds held (at the start and for jobs given back) and bids computed.
  int auction_rounds = 0;
  int64_t bids = 0;
  /// The first plans' improvement rounds tried and kept, and the plans they made
  /// (Simulation::Run).
  int first_plan_rounds = 0;
  int first_plan_rounds_kept = 0;
  int64_t first_plans_in_rounds = 0;
  /// Per rover, in rover order: the jobs dealt to it at the start.
  std::vector<std::vector<std::string>> dealt;
  /// Rovers disabled for good during the run.
  int rovers_disabled = 0;
  /// Agents lost and rejoined during the run.
  int agents_lost = 0;
  int agents_rejoined = 0;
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

/// The Welcome of rover `rover` (an index of the scenario's rovers) for a run of
/// `scenario` with `options`: all an agent needs, in whatever process it runs.
proto::Welcome MakeWelcome(const proto::Scenario& scenario, const RunOptions& options, int rover);

class Simulation {
 public:
  /// A run of `scenario` (valid, as the loader returns it). Errors: the robot problem
  /// cannot be made; a bad step. Events naming what does not exist fail Run().
  static core::StatusOr<std::unique_ptr<Simulation>> Create(const proto::Scenario& scenario,
                                                            RunOptions options);

  /// Runs the mission to its end (all jobs delivered, a failure, or max_time) with the
  /// agents `agents` connects; every record goes to `sink` (may be empty) and into
  /// the hash. Call once.
  RunResult Run(const RecordSink& sink, AgentConnector& agents);
  /// As Run(sink, agents) with every agent in this process, on this thread.
  RunResult Run(const RecordSink& sink);

  const world::World& world() const { return *world_; }
  const core::RobotProblem& problem() const { return problem_; }
  const proto::Scenario& scenario() const { return scenario_; }
  const RunOptions& options() const { return options_; }

 private:
  Simulation() = default;

  proto::Scenario scenario_;
  RunOptions options_;
  core::RobotProblem problem_;
  std::unique_ptr<world::World> world_;
};

/// The header record of a run of `scenario` with `options`.
proto::TraceRecord MakeHeader(const proto::Scenario& scenario, const RunOptions& options);

/// The options a trace was recorded with (seed, strategy, step, every event it
/// injected, campaigns already drawn, and its link events), from its header, event and
/// link records.
RunOptions OptionsOfTrace(const std::vector<proto::TraceRecord>& records);

}  // namespace roverloop::coordinator
