#pragma once
/// The execution monitor of the SPA loop (DESIGN.md, "The SPA loop"; seed paper,
/// sec. 4): it reads what the rover reports and the exogenous events it is told of,
/// keeps the facts (actual starts and ends, longer durations, postponed starts, ghost
/// activities for resources that become unavailable) and builds from them the agent's
/// current temporal model:
///  - an executed activity's start is fixed at its actual time, and its duration is
///    what it really took once it is done;
///  - an activity not started yet gets start >= max(now, its postponed start);
///  - a running activity lasts at least until now (end >= now while not done); a
///    duration change adds its extra time;
///  - a facility breakdown [t1, t2) is a ghost activity fixed at [t1, t2) on the
///    facility's unary resource; a process that already runs into it is paused by it
///    instead (its duration grows by the outage and the ghost is not posted);
///    while a breakdown lasts, the rover does not unload there either (an access
///    resource over the ghost and the facility's unloads still to come);
///  - another rover's facility reservation [t1, t2) (DESIGN.md, "Shared facilities")
///    is a ghost activity fixed at [t1, t2) on the facility's unary resource; the
///    agent's own processes there that are not under way yet then start as their
///    unloads end (no item waits at a facility another rover has reserved, so the
///    world, which processes items in arrival order, runs them as planned); one that
///    a process of this rover already overlaps, as long as that process really runs
///    (its pauses and overrun included), is stale and not held; one that a breakdown
///    or another reservation pushes onto such a process starts as it ends (that item
///    is at the facility);
///  - once a fleet rover has published its reservations, none of its items reaches a
///    facility before the arrival published there (SetPublishedArrivals);
///  - a capacity loss is a ghost use of the rover's carrying capacity over [t1, t2);
///  - an energy loss (or a sensed battery below the predicted level) is a ghost
///    consumption of the battery at a zero-length ghost activity fixed at its time;
///    when it takes the battery below its floor, the ghost lasts until the battery has
///    recharged the deficit, which it consumes at its end, and every arm activity not
///    started yet waits for that end (SplitEnergyGhost).
/// Ghost intervals are clipped to the model's horizon.

#include <cstdint>
#include <string>
#include <vector>

#include "agents/activity_catalog.h"
#include "core/model.h"
#include "proto/spa.pb.h"

namespace roverloop::agents {

/// Ghost activities, and their capacity uses and battery consumptions, are named with
/// this prefix and the event's description.
inline constexpr const char* kGhostPrefix = "ghost: ";

/// What the monitor knows of one activity of the mission.
struct ActivityFacts {
  bool started = false;
  bool done = false;
  /// Actual times, valid once started / done.
  core::Time start = 0;
  core::Time end = 0;
  /// The planned duration plus every duration change known so far.
  core::Time duration = 0;
  /// Activity delays known before it started, time units: how long it waits once it
  /// may start (world.h): a load or unload after its START command, a process after
  /// its unload ends. A delayed load or unload holds the arm while it waits: the
  /// model counts the wait in its duration and its start is the command's time (the
  /// world's LOAD_STARTED / UNLOAD_STARTED comes `wait` later); a delayed process
  /// starts at least `wait` after its unload.
  core::Time wait = 0;
};

/// A resource made unavailable by an exogenous event: a ghost activity of the model.
struct GhostActivity {
  enum class Kind { kFacility, kCapacity, kEnergy, kReservation };
  Kind kind = Kind::kFacility;
  /// For kFacility and kReservation: the facility index.
  int facility = -1;
  /// The interval [from, to) (from == to for an energy consumption).
  core::Time from = 0;
  core::Time to = 0;
  /// Units of capacity, or energy units.
  int64_t amount = 0;
  /// For kEnergy: the part of `amount` that would take the battery below its floor
  /// (0: none). It is consumed at `to`, once the battery has recharged it, and no arm
  /// activity starts before then: the floor is a planning rule the past cannot obey.
  int64_t deficit = 0;
  std::string name;
};

/// What one observation told the monitor.
struct SenseResult {
  /// Deviations of the execution from the current schedule (actual times that differ,
  /// late starts, overruns), in words. Propagation absorbs them unless they make a
  /// resource conflict.
  std::vector<std::string> deviations;
  /// Exogenous events that changed the model, in words; each calls for a repair.
  std::vector<std::string> events;
};

/// Monitors one rover's activities. Rover index 0 of the catalog's robot model is the
/// agent's rover (the agent compiles its own jobs for it alone).
class ExecutionMonitor {
 public:
  /// `catalog` must outlive the monitor; `rover_name` selects the capacity and energy
  /// events meant for this rover.
  ExecutionMonitor(const ActivityCatalog& catalog, std::string rover_name);

  /// Records the reports and events of `observation`. `model` and `schedule` are the
  /// agent's current ones (what the deviations are measured against). Reports and
  /// events that name nothing of this agent are ignored; they never fail.
  SenseResult Sense(const proto::Observation& observation, const core::Model& model,
                    const core::Schedule& schedule);

  /// Adds a ghost consumption of `amount` energy units at time `at` (battery
  /// resynchronisation).
  void AddEnergyGhost(core::Time at, int64_t amount, std::string name);

  /// Holds another rover's reservation of facility `facility` over [from, to) (a fixed
  /// ghost; the ghosts keep their indices, so a reservation that changes keeps its
  /// ghost, made empty when withdrawn).
  void AddReservation(int facility, core::Time from, core::Time to, std::string name);
  /// Moves reservation ghost `ghost` (an index into ghosts()) to [from, to) (empty:
  /// withdrawn) and renames it.
  void MoveReservation(size_t ghost, core::Time from, core::Time to, std::string name);

  /// With `never`, no item of this rover waits at any facility, as at one another rover
  /// has reserved (RoverAgent::Plan, when a plan would process items out of their
  /// arrival order, which the world does not).
  void SetItemsNeverWait(bool never);

  /// This rover's facility reservations as it last published them (DESIGN.md, "Shared
  /// facilities"): `from[a]`, for process `a`, is the published arrival of its item at
  /// its facility (the end of the unload that brings it; -1: none). From then on that
  /// unload, until it starts, does not end before: the rovers that hold this rover's
  /// reservations planned around them, so the time before may be theirs. (A rover told
  /// to hold fewer reservations, after another yielded to it, otherwise slid its items
  /// into the time the yielder's repair had moved to, which a yield does not publish.)
  void SetPublishedArrivals(std::vector<core::Time> from);

  /// Splits energy ghost `ghost` (an index into ghosts()): `deficit` (0 < deficit <=
  /// amount) of it is consumed at `recharged` (>= its time) instead, and no arm
  /// activity starts before `recharged`. The agent calls it when the loss takes the
  /// predicted level below the floor.
  void SplitEnergyGhost(size_t ghost, int64_t deficit, core::Time recharged);

  /// The temporal model of the mission as known at `now` (see the file comment).
  /// `committed`, when >= 0, is the not-yet-started arm activity the rover is already
  /// heading for: every other unstarted arm activity then comes after it.
  core::Model MakeModel(core::Time now, core::ActivityId committed) const;

  const ActivityFacts& facts(core::ActivityId a) const { return facts_[static_cast<size_t>(a)]; }
  const std::vector<GhostActivity>& ghosts() const { return ghosts_; }
  /// True when every activity of the mission is done.
  bool AllDone() const;
  /// Reports that could not be matched to an activity of this agent.
  int64_t unmatched_reports() const { return unmatched_reports_; }

 private:
  /// The activity a report is about, or -1.
  core::ActivityId Resolve(const proto::ActionReport& report) const;
  /// Applies one event; returns its description when it changed the model, else "".
  std::string Apply(const proto::Event& event);
  /// Adds capacity-loss ghost `ghost` (activity `id`, from `from`) to `model` (MakeModel
  /// at `now`).
  void AddCapacityLoss(core::Model& model, core::ActivityId id, core::Time from, core::Time now,
                       const GhostActivity& ghost) const;

  const ActivityCatalog* catalog_;
  std::string rover_name_;
  std::vector<ActivityFacts> facts_;
  std::vector<GhostActivity> ghosts_;
  /// Per activity, the published arrival (SetPublishedArrivals), or empty.
  std::vector<core::Time> published_arrivals_;
  bool items_never_wait_ = false;
  int64_t unmatched_reports_ = 0;
};

}  // namespace roverloop::agents
