#pragma once
/// One rover's Sense-Plan-Act loop (DESIGN.md, "The SPA loop"; seed paper, sec. 4). The
/// agent plans its jobs with the core scheduler, and at each execution cycle senses an
/// Observation (ExecutionMonitor), propagates or repairs its schedule
/// (ReschedulingManager) and emits Commands (Dispatcher). It sees the world only
/// through those messages. A temporal inconsistency, a schedule that cannot be
/// repaired, or the mission passing its horizon stops the mission: failed() is true
/// and failure() says why.
///
/// Everything is a function of (problem, rover, jobs, options, observations): limits
/// are deterministic work, and the wall clock is read only to report repair latencies.

#include <cstdint>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "agents/activity_catalog.h"
#include "agents/dispatcher.h"
#include "agents/execution_monitor.h"
#include "agents/execution_report.h"
#include "agents/rescheduling_manager.h"
#include "core/robot_model.h"
#include "core/robot_problem.h"
#include "core/status.h"
#include "proto/link.pb.h"
#include "proto/spa.pb.h"

namespace roverloop::agents {

/// How an agent plans and repairs: the rescheduling manager's deterministic limits
/// (whose `seed` is here the run's seed: the agent derives its manager's stream as
/// Prng::SeedFor(seed, "agent/" + rover name)), and the monitor's battery check.
struct AgentOptions : ReschedulingOptions {
  /// Compare the sensed battery level with the predicted one while the rover stands at
  /// a site, and add a ghost consumption for any shortfall.
  bool resynchronise_battery = true;
};

/// One rover's agent.
class RoverAgent {
 public:
  /// The agent of rover `rover` of `problem`, serving the jobs whose indices are in
  /// `jobs` (empty: every job). The problem is copied. Errors: a rover or job that does
  /// not exist, a repeated job (core::MakeRoverProblem), or a problem that does not
  /// compile (core::CompileRobotProblem).
  static core::StatusOr<std::unique_ptr<RoverAgent>> Create(const core::RobotProblem& problem,
                                                            int rover, AgentOptions options,
                                                            std::vector<int> jobs = {});
  RoverAgent(const RoverAgent&) = delete;
  RoverAgent& operator=(const RoverAgent&) = delete;

  /// Holds the other rovers' facility reservations (DESIGN.md, "Shared facilities") as
  /// fixed ghosts on the agent's copy of each facility (ExecutionMonitor::AddReservation),
  /// replacing those it held: the ghosts of a facility keep their indices, moved to the
  /// new intervals, and withdrawn ones are made empty. Before Plan() they shape the
  /// plan; after it, the next Cycle() propagates them (and repairs when they conflict
  /// with the schedule). `shift` is added to their times (a resumed agent's clock).
  /// Reservations of this rover, of unknown facilities or over by time 0 are skipped.
  /// Returns true when a ghost changed.
  bool HoldReservations(const std::vector<proto::FacilityReservation>& others, core::Time shift = 0);

  /// Makes the initial schedule with core::Solve; `hint` (planned starts of the
  /// mission's activities, e.g. the rover's part of a joint plan) is kept instead when
  /// it covers every activity, satisfies the model and is no longer
  /// (ReschedulingManager::Plan). Errors: a second call, or no schedule (the solver's
  /// reason).
  core::Status Plan(const std::vector<proto::PlannedActivity>& hint = {});

  /// This rover's facility reservations under the current schedule: per process, from
  /// the end of the unload that brings the item to the end of the process (the time
  /// the item holds the facility), in activity order.
  std::vector<proto::FacilityReservation> CalcReservations() const;

  /// The reservations of CalcReservations() have just been published to the other
  /// rovers: from now on none of this rover's items reaches its facility before the
  /// arrival published there (ExecutionMonitor::SetPublishedArrivals).
  void MarkPublished();

  /// One execution cycle at `observation.time()`: sense (the reservations it carries
  /// too, see HoldReservations), repair if needed, act. Returns
  /// the commands to send (none once done or failed, or before a successful Plan()).
  /// Observations are expected in increasing time, one per cycle.
  std::vector<proto::Command> Cycle(const proto::Observation& observation);

  /// The earliest time after `now` at which the agent wants to observe even if nothing
  /// is reported: the scheduled start of an activity not started yet, or the expected
  /// end of one that runs (to notice an overrun). -1 when there is none, or once done
  /// or failed. Between such times an agent with no news has nothing to do.
  core::Time CalcNextWake(core::Time now) const;

  /// All jobs delivered (every load and unload done and acknowledged).
  bool done() const { return report_.done; }
  /// The mission stopped; failure() says why in words.
  bool failed() const { return report_.failed; }
  const std::string& failure() const { return report_.failure; }
  /// Makespan of the initial plan; latest actual end so far (the mission's makespan
  /// once done).
  core::Time planned_makespan() const { return report_.planned_makespan; }
  core::Time actual_makespan() const { return report_.actual_makespan; }

  /// Planned and actual times, events, repairs.
  const ExecutionReport& report() const { return report_; }
  /// The current schedule, indexed like model(): the mission's activities (those of
  /// robot_model()) first, then the ghosts.
  const core::Schedule& schedule() const { return manager_->schedule(); }
  /// The current temporal model (the compiled one plus every fact and ghost).
  const core::Model& model() const { return model_; }
  /// The model of the execution so far: the current model with every fact the monitor
  /// knows at the last cycle (for ValidateSchedule with MakeExecutedSchedule()).
  core::Model MakeExecutedModel() const;
  /// Actual starts of what has started, scheduled starts of the rest and of the ghosts;
  /// `makespan` is that of MakeExecutedModel().
  core::Schedule MakeExecutedSchedule() const;
  /// The agent's compiled problem: its jobs only, its rover alone (core::MakeRoverProblem).
  const core::RobotModel& robot_model() const { return robot_; }
  /// The agent's own problem (its jobs, its rover alone), as compiled.
  const core::RobotProblem& problem() const { return problem_; }
  /// Global index of each of the agent's jobs in the problem it was given.
  const std::vector<int>& jobs() const { return jobs_; }
  const std::string& rover_name() const { return rover_name_; }
  /// The rover's index in the problem the agent was given.
  int rover_index() const { return rover_index_; }

 private:
  /// `problem` is the agent's own problem (its jobs, its rover alone) and `robot` its
  /// compiled model; `rover` and `jobs` are indices in the problem Create was given.
  RoverAgent(AgentOptions options, int rover, std::vector<int> jobs, core::RobotProblem problem,
             core::RobotModel robot);

  /// Rebuilds the model at `now` and propagates, repairing when needed (or when
  /// `event_cause` is not empty). Returns false when the mission failed.
  bool Reschedule(core::Time now, const std::string& event_cause, const std::string& deviation);
  /// Adds a ghost consumption when the sensed battery is below the predicted level.
  /// Returns true when it did.
  bool ResynchroniseBattery(const proto::Observation& observation);
  /// The battery level the current model and schedule predict at `now`, with what the
  /// world has already applied at `now` (ghosts, arm activities started at `now`).
  int64_t CalcPredictedBattery(core::Time now) const;
  /// Splits each energy ghost from index `first` on whose loss takes the predicted
  /// level below the floor (ExecutionMonitor::SplitEnergyGhost).
  void BoundEnergyGhosts(size_t first, core::Time now);
  void Fail(core::Time now, const std::string& why);
  /// Per process on a facility, in activity order: (the unload that brings its item,
  /// the process).
  std::vector<std::pair<core::ActivityId, core::ActivityId>> FacilityVisits() const;
  /// When the item that `unload` brings reaches its facility in `schedule` (the
  /// unload's end): a reservation's start, and the arrival order.
  core::Time ArrivalOf(const core::Schedule& schedule, core::ActivityId unload) const;
  /// True when, at every facility, `schedule` processes this rover's items in the order
  /// they arrive (their unloads end).
  bool ProcessesInArrivalOrder(const core::Schedule& schedule) const;
  void UpdateActuals();

  AgentOptions options_;
  std::string rover_name_;
  int rover_index_ = -1;
  std::vector<int> jobs_;
  core::RobotProblem problem_;
  core::RobotModel robot_;
  core::Model model_;
  std::unique_ptr<ActivityCatalog> catalog_;
  std::unique_ptr<ExecutionMonitor> monitor_;
  std::unique_ptr<Dispatcher> dispatcher_;
  std::unique_ptr<ReschedulingManager> manager_;
  ExecutionReport report_;
  bool planned_ = false;
  /// The compiled model's horizon, before reservations extended it.
  core::Time mission_horizon_ = 0;
  core::Time last_time_ = 0;
};

}  // namespace roverloop::agents
