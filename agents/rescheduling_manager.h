#pragma once
/// The re-scheduling manager of the SPA loop (DESIGN.md, "The SPA loop"; seed paper,
/// sec. 4). It holds the agent's current schedule and the precedences behind it, and
/// when the monitor changes the model it
///  - propagates: rebuilds the partial-order schedule of the new model, re-posts the
///    kept precedences that are still consistent, and keeps the new earliest-start
///    schedule when it has no resource conflict;
///  - repairs, on an exogenous event or a resource conflict: the local strategy keeps
///    those precedences and runs extended ESTA (core::RunEsta) again; the global
///    strategy drops every solver precedence (executed facts are model constraints and
///    stay) and solves again. IFLAT may follow, within a deterministic work budget, and
///    is kept when it shortens the mission. A local repair that dead-ends falls back to
///    a global one.
/// Every limit is deterministic work; wall time is measured for reports only.

#include <cstdint>
#include <string>
#include <vector>

#include "core/model.h"
#include "core/iflat.h"
#include "core/partial_order_schedule.h"
#include "core/solver.h"
#include "core/status.h"
#include "proto/spa.pb.h"

namespace roverloop::agents {

/// How the schedule is repaired after a deviation.
enum class RepairStrategy {
  /// Keep the posted precedences, run extended ESTA again.
  kLocal,
  /// Remove the solver's precedences (not the executed facts), solve again.
  kGlobal,
};

/// "local" or "global".
const char* RepairStrategyName(RepairStrategy strategy);

/// The manager's deterministic limits.
struct ReschedulingOptions {
  RepairStrategy strategy = RepairStrategy::kLocal;
  /// Run IFLAT after each repair (and keep it when it shortens the mission).
  bool iflat_after_repair = false;
  /// IFLAT budget of a repair: stop after this many iterations without improvement,
  /// and after this many in all.
  int64_t repair_max_fail = 50;
  int64_t repair_max_iterations = 500;
  /// Randomized ESTA restarts of a global repair whose first, deterministic pass
  /// dead-ends (core::IflatOptions::initial_attempts): deterministic work, so a repair
  /// that finds nothing fails after a bounded, machine-independent effort.
  int64_t repair_restarts = 300;
  /// The initial plan's IFLAT budget (core::Solve).
  int64_t plan_max_fail = 200;
  int64_t plan_max_iterations = 5000;
  /// The initial plan's first schedule (core::SolverOptions::chaining_above and
  /// first_pass_max_steps): a serial schedule chained into a partial order when a
  /// resource has more than plan_chaining_above activities, or when ESTA's first pass
  /// posts plan_first_pass_max_steps precedences without levelling every conflict.
  /// Work, not wall time, so that a run stays a function of its scenario and seed.
  int64_t plan_chaining_above = core::SolverOptions{}.chaining_above;
  int64_t plan_first_pass_max_steps = 30000;
  /// Seed of every solve; repair number n draws from Prng::SeedFor(seed, "repair/n").
  uint64_t seed = 1;
};

/// The outcome of one repair.
struct RepairOutcome {
  /// The record for the trace (rover left empty: the agent fills it in).
  proto::RepairRecord record;
  /// Wall seconds it took (reporting only).
  double wall_seconds = 0.0;
};

/// Owns one agent's current schedule. The model it is given is only read during the
/// call; the manager keeps no reference to it.
class ReschedulingManager {
 public:
  /// `mission_activities`: how many activities, from id 0, are the mission's own (the
  /// rest are ghosts, left out of the mission makespan).
  ReschedulingManager(ReschedulingOptions options, int mission_activities);

  /// Makes the initial schedule of `model` with core::Solve. Error when no schedule is
  /// found, with the solver's reason.
  /// With `hint` (a schedule of `model`, e.g. the rover's part of a joint plan), the
  /// hint is kept instead when the validator accepts it and its mission makespan is no
  /// more than the solver's (or the solver found none).
  core::Status Plan(const core::Model& model, const core::Schedule* hint = nullptr);

  /// Propagates a changed `model` through the kept precedences. Returns true and takes
  /// the new earliest-start schedule when it has no resource conflict; false (schedule
  /// unchanged) when a repair is needed. Error when the model's temporal constraints
  /// are inconsistent (the mission cannot go on).
  core::StatusOr<bool> Propagate(const core::Model& model);

  /// Repairs the schedule for `model` at time `now`, because of `cause`, with the
  /// configured strategy (a failed local repair is followed by a global one; both are
  /// returned, in order). On success the schedule is replaced.
  std::vector<RepairOutcome> Repair(const core::Model& model, core::Time now, const std::string& cause);

  /// The current schedule (indexed like the last model given).
  const core::Schedule& schedule() const { return schedule_; }
  /// The latest end of the mission's own activities in the current schedule.
  core::Time mission_makespan() const { return CalcMissionMakespan(schedule_); }
  /// The precedences kept for the next propagation.
  const std::vector<core::Precedence>& kept() const { return kept_; }
  /// The latest end of the mission's activities under `schedule` of the last model.
  core::Time CalcMissionMakespan(const core::Schedule& schedule) const;

 private:
  RepairOutcome RepairOnce(const core::Model& model, core::Time now, const std::string& cause,
                           RepairStrategy strategy);
  /// The IFLAT solve used by the global strategy and after repairs.
  core::SolveResult SolveWithBudget(const core::Model& model, bool iflat) const;

  ReschedulingOptions options_;
  int mission_activities_;
  core::Schedule schedule_;
  std::vector<core::Time> durations_;  // of the last model, for makespans
  std::vector<core::Precedence> kept_;
  int64_t repairs_ = 0;
};

}  // namespace roverloop::agents
