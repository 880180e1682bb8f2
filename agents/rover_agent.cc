#include "agents/rover_agent.h"

#include <algorithm>
#include <limits>
#include <map>
#include <optional>
#include <set>

#include "core/random.h"
#include "core/validator.h"

namespace roverloop::agents {
namespace {

using core::Time;

// At most a few descriptions, then how many more: causes stay readable.
std::string Join(const std::vector<std::string>& parts) {
  constexpr size_t kShown = 3;
  std::string out;
  for (size_t i = 0; i < parts.size() && i < kShown; ++i) out += (i > 0 ? "; " : "") + parts[i];
  if (parts.size() > kShown) out += "; and " + std::to_string(parts.size() - kShown) + " more";
  return out;
}

}  // namespace

core::StatusOr<std::unique_ptr<RoverAgent>> RoverAgent::Create(const core::RobotProblem& problem,
                                                               int rover, AgentOptions options,
                                                               std::vector<int> jobs) {
  core::StatusOr<core::RobotProblem> own = core::MakeRoverProblem(problem, rover, jobs);
  if (!own.ok()) return own.status();
  core::StatusOr<core::RobotModel> compiled = core::CompileRobotProblem(*own);
  if (!compiled.ok()) return compiled.status();
  std::vector<int> global_jobs;
  for (size_t j = 0; j < own->jobs.size(); ++j) {
    global_jobs.push_back(jobs.empty() ? static_cast<int>(j) : jobs[j]);
  }
  return std::unique_ptr<RoverAgent>(new RoverAgent(options, rover, std::move(global_jobs),
                                                    std::move(own).value(),
                                                    std::move(compiled).value()));
}

RoverAgent::RoverAgent(AgentOptions options, int rover, std::vector<int> jobs,
                       core::RobotProblem problem, core::RobotModel robot)
    : options_(options),
      rover_name_(problem.rovers[0].name),
      rover_index_(rover),
      jobs_(std::move(jobs)),
      problem_(std::move(problem)),
      robot_(std::move(robot)) {
  model_ = robot_.model;
  mission_horizon_ = robot_.model.horizon;
  catalog_ = std::make_unique<ActivityCatalog>(problem_, robot_);
  monitor_ = std::make_unique<ExecutionMonitor>(*catalog_, rover_name_);
  ReschedulingOptions manager = options_;
  // The agent's stream is named after its rover: it does not move when rovers are
  // added, reordered or run elsewhere.
  manager.seed = core::Prng::SeedFor(options_.seed, "agent/" + rover_name_);
  manager_ = std::make_unique<ReschedulingManager>(manager, catalog_->num_activities());
  report_.rover = rover_name_;
  dispatcher_ = std::make_unique<Dispatcher>(*catalog_, *monitor_, rover_name_);
}

bool RoverAgent::HoldReservations(const std::vector<proto::FacilityReservation>& others, Time shift) {
  // Per facility, the union of the intervals: one rover's items queued at a facility
  // hold it over overlapping intervals, and two fixed ghosts that overlap could never
  // be ordered on it.
  std::map<int, std::vector<std::pair<Time, Time>>> held;
  for (const proto::FacilityReservation& r : others) {
    if (r.rover() == rover_name_) continue;
    const int facility = catalog_->FindFacility(r.facility());
    const Time from = std::max<Time>(0, r.from() + shift);
    const Time to = r.to() + shift;
    if (facility >= 0 && to > from) held[facility].emplace_back(from, to);
  }
  for (auto& [facility, intervals] : held) {
    std::sort(intervals.begin(), intervals.end());
    std::vector<std::pair<Time, Time>> merged;
    for (const auto& interval : intervals) {
      if (!merged.empty() && interval.first < merged.back().second) {
        merged.back().second = std::max(merged.back().second, interval.second);
      } else {
        merged.push_back(interval);
      }
    }
    intervals = std::move(merged);
  }
  // The facility's ghosts in order take its intervals in order; the rest are withdrawn.
  bool changed = false;
  std::map<int, size_t> used;
  auto name_of = [&](int facility, Time from, Time to) {
    return "reservation of " + problem_.facilities[static_cast<size_t>(facility)].name + " over [" +
           std::to_string(from) + ", " + std::to_string(to) + ") by another rover";
  };
  for (size_t g = 0; g < monitor_->ghosts().size(); ++g) {
    const GhostActivity& ghost = monitor_->ghosts()[g];
    if (ghost.kind != GhostActivity::Kind::kReservation) continue;
    const std::vector<std::pair<Time, Time>>& intervals = held[ghost.facility];
    const size_t k = used[ghost.facility]++;
    const std::pair<Time, Time> now = k < intervals.size() ? intervals[k] : std::pair<Time, Time>{0, 0};
    if (ghost.from == now.first && ghost.to == now.second) continue;
    monitor_->MoveReservation(g, now.first, now.second,
                              k < intervals.size() ? name_of(ghost.facility, now.first, now.second)
                                                   : "withdrawn reservation");
    changed = true;
  }
  for (const auto& [facility, intervals] : held) {
    for (size_t k = used[facility]; k < intervals.size(); ++k) {
      monitor_->AddReservation(facility, intervals[k].first, intervals[k].second,
                               name_of(facility, intervals[k].first, intervals[k].second));
      changed = true;
    }
  }
  if (!changed) return false;
  // The mission may have to wait for every reservation: its horizon runs on past the
  // last one by what it needs alone (ghosts are clipped to the horizon).
  Time last = 0;
  for (const GhostActivity& ghost : monitor_->ghosts()) last = std::max(last, ghost.to);
  robot_.model.horizon = std::max(robot_.model.horizon, last + mission_horizon_);
  if (!planned_) model_ = monitor_->MakeModel(0, -1);
  return true;
}

std::vector<std::pair<core::ActivityId, core::ActivityId>> RoverAgent::FacilityVisits() const {
  std::vector<std::pair<core::ActivityId, core::ActivityId>> out;
  for (const std::vector<core::ActivityId>& chain : robot_.job_activities) {
    for (size_t k = 1; k < chain.size(); ++k) {
      const core::RobotActivity& info = robot_.activities[static_cast<size_t>(chain[k])];
      if (info.kind == core::RobotActivityKind::kProcess && info.facility >= 0) out.emplace_back(chain[k - 1], chain[k]);
    }
  }
  return out;
}

Time RoverAgent::ArrivalOf(const core::Schedule& schedule, core::ActivityId unload) const {
  return schedule.start[static_cast<size_t>(unload)] + model_.activities[static_cast<size_t>(unload)].duration;
}

bool RoverAgent::ProcessesInArrivalOrder(const core::Schedule& schedule) const {
  const std::vector<std::pair<core::ActivityId, core::ActivityId>> visits = FacilityVisits();
  auto arrival = [&](core::ActivityId unload) { return ArrivalOf(schedule, unload); };
  for (const auto& [unload_a, a] : visits) {
    for (const auto& [unload_b, b] : visits) {
      if (robot_.activities[static_cast<size_t>(a)].facility != robot_.activities[static_cast<size_t>(b)].facility) continue;
      if (arrival(unload_a) < arrival(unload_b) && schedule.start[static_cast<size_t>(a)] > schedule.start[static_cast<size_t>(b)]) {
        return false;
      }
    }
  }
  return true;
}

std::vector<proto::FacilityReservation> RoverAgent::CalcReservations() const {
  std::vector<proto::FacilityReservation> out;
  if (!planned_) return out;
  const core::Schedule& current = schedule();
  for (const auto& [unload, process] : FacilityVisits()) {
    const core::RobotActivity& info = robot_.activities[static_cast<size_t>(process)];
    const proto::ActivityRef ref = catalog_->RefOf(process);
    proto::FacilityReservation& r = out.emplace_back();
    r.set_facility(problem_.facilities[static_cast<size_t>(info.facility)].name);
    r.set_rover(rover_name_);
    r.set_job(ref.job());
    r.set_operation(ref.index());
    r.set_from(ArrivalOf(current, unload));
    r.set_to(current.start[static_cast<size_t>(process)] + model_.activities[static_cast<size_t>(process)].duration);
  }
  return out;
}

void RoverAgent::MarkPublished() {
  if (!planned_) return;
  const core::Schedule& current = schedule();
  std::vector<Time> arrivals(static_cast<size_t>(catalog_->num_activities()), -1);
  for (const auto& [unload, process] : FacilityVisits()) {
    arrivals[static_cast<size_t>(process)] = ArrivalOf(current, unload);
  }
  monitor_->SetPublishedArrivals(std::move(arrivals));
}

core::Status RoverAgent::Plan(const std::vector<proto::PlannedActivity>& hint) {
  if (planned_) return core::Status::Error("Plan() was already called: the agent plans once");
  // The hint as a schedule of model_: the ghosts where they are fixed.
  std::optional<core::Schedule> hinted;
  if (!hint.empty()) {
    hinted.emplace();
    hinted->start.assign(model_.activities.size(), -1);
    for (const proto::PlannedActivity& planned : hint) {
      const std::optional<core::ActivityId> a = catalog_->Find(planned.activity());
      if (a) hinted->start[static_cast<size_t>(*a)] = planned.start();
    }
    for (size_t g = 0; g < monitor_->ghosts().size(); ++g) {
      hinted->start[static_cast<size_t>(catalog_->num_activities()) + g] =
          std::min(monitor_->ghosts()[g].from, model_.horizon);
    }
    if (std::find(hinted->start.begin(), hinted->start.end(), -1) != hinted->start.end()) {
      hinted.reset();
    } else {
      hinted->makespan = core::CalcMakespan(model_, hinted->start);
    }
  }
  core::Status planned = manager_->Plan(model_, hinted ? &*hinted : nullptr);
  if (!planned.ok()) return planned;
  // A facility processes its items in arrival order (DESIGN.md, "Many rovers"): a plan
  // in which one item waits there while a later one is processed would not run as
  // planned. Then no item waits at any facility, and the plan is made again.
  if (!ProcessesInArrivalOrder(manager_->schedule())) {
    monitor_->SetItemsNeverWait(true);
    model_ = monitor_->MakeModel(0, -1);
    planned = manager_->Plan(model_, nullptr);
    if (!planned.ok()) return planned;
  }
  planned_ = true;
  const core::Schedule& schedule = manager_->schedule();
  report_.activities.clear();
  for (core::ActivityId a = 0; a < catalog_->num_activities(); ++a) {
    ActivityExecution& e = report_.activities.emplace_back();
    e.name = model_.activities[static_cast<size_t>(a)].name;
    e.ref = catalog_->RefOf(a);
    e.planned_start = schedule.start[static_cast<size_t>(a)];
    e.planned_end = e.planned_start + model_.activities[static_cast<size_t>(a)].duration;
  }
  report_.planned_makespan = manager_->mission_makespan();
  return core::Status();
}

void RoverAgent::Fail(Time now, const std::string& why) {
  report_.failed = true;
  report_.failure = "mission failed at time " + std::to_string(now) + ": " + why;
}

bool RoverAgent::Reschedule(Time now, const std::string& event_cause, const std::string& deviation) {
  core::Model model = monitor_->MakeModel(now, dispatcher_->committed());
  std::string cause = event_cause;
  if (cause.empty()) {
    core::StatusOr<bool> propagated = manager_->Propagate(model);
    if (!propagated.ok()) {
      Fail(now, "temporal inconsistency after " + deviation + ": " + propagated.status().message());
      return false;
    }
    if (*propagated) {
      model_ = std::move(model);
      ++report_.propagations;
      return true;
    }
    cause = "resource conflict after " + deviation;
  }
  bool succeeded = false;
  std::string failure;
  for (RepairOutcome& outcome : manager_->Repair(model, now, cause)) {
    outcome.record.set_rover(rover_name_);
    succeeded = outcome.record.succeeded();
    failure = outcome.record.failure();
    report_.repairs.push_back(std::move(outcome.record));
    report_.repair_wall_seconds.push_back(outcome.wall_seconds);
  }
  if (!succeeded) {
    Fail(now, "no schedule repairs " + cause + ": " + failure);
    return false;
  }
  model_ = std::move(model);
  return true;
}

int64_t RoverAgent::CalcPredictedBattery(Time now) const {
  const core::Reservoir& battery = model_.reservoirs[static_cast<size_t>(robot_.battery[0])];
  // The predicted level just before the commands of this cycle: every consumption
  // before now, and those at now that the world has already applied: the ghosts, and
  // the arm activities that started at now (a delayed start begins inside the world's
  // step, so this observation already shows its energy spent). A transport leaving at
  // now has not driven yet.
  std::set<std::string> applied_now;
  for (core::ActivityId a = 0; a < catalog_->num_activities(); ++a) {
    const ActivityFacts& f = monitor_->facts(a);
    if (f.started && f.start == now) applied_now.insert(model_.activities[static_cast<size_t>(a)].name);
  }
  // Entries at now are skipped, not stopped at, when not applied: a consumption listed
  // before a ghost at the same time must not hide it.
  Time last = 0;
  int64_t level = battery.initial;
  int64_t applied_at_now = 0;
  int64_t previous = -1;  // the level after the previous entry at now, once charged
  const std::string prefix = kGhostPrefix;
  for (const core::ReservoirLevel& entry : core::CalcReservoirLevels(model_, battery, schedule())) {
    if (entry.time > now) break;
    if (entry.time < now) {
      last = entry.time;
      level = entry.level;
      continue;
    }
    if (previous < 0) previous = std::min(battery.ceiling, level + battery.production_per_unit * (now - last));
    if (entry.after.rfind(prefix, 0) == 0 || applied_now.contains(entry.after)) {
      applied_at_now += previous - entry.level;
    }
    previous = entry.level;
  }
  // The deficit of a loss is consumed, in the model, only once recharged; the world
  // has lost it already.
  int64_t pending_deficit = 0;
  for (const GhostActivity& ghost : monitor_->ghosts()) {
    if (ghost.deficit > 0 && ghost.from <= now && now < ghost.to) pending_deficit += ghost.deficit;
  }
  return std::min(battery.ceiling, level + battery.production_per_unit * (now - last)) - applied_at_now -
         pending_deficit;
}

void RoverAgent::BoundEnergyGhosts(size_t first, Time now) {
  const core::Reservoir& battery = model_.reservoirs[static_cast<size_t>(robot_.battery[0])];
  if (battery.production_per_unit <= 0) return;  // nothing recharges: the repair says so
  // The transport leaving at the end of an arm activity running at now (or ending at
  // now) is consumed at a fixed time the rover cannot wait past: the deficit must leave
  // room for it. Its energy depends on the next arm activity: the committed one when
  // known, else the largest from here to any arm activity not started yet.
  int64_t outgoing = 0;
  if (battery.transition_resource >= 0) {
    const core::UnaryResource& arm = model_.unary_resources[static_cast<size_t>(battery.transition_resource)];
    core::ActivityId committed = dispatcher_->committed();
    if (committed >= 0 && monitor_->facts(committed).started) committed = -1;
    for (size_t i = 0; i < arm.activities.size(); ++i) {
      const ActivityFacts& x = monitor_->facts(arm.activities[i]);
      if (!x.started || (x.done && x.end < now)) continue;
      const size_t cx = static_cast<size_t>(arm.setup_class[i]);
      for (size_t j = 0; j < arm.activities.size(); ++j) {
        const core::ActivityId y = arm.activities[j];
        if (monitor_->facts(y).started || (committed >= 0 && y != committed)) continue;
        const size_t cy = static_cast<size_t>(arm.setup_class[j]);
        if (cx < battery.transition_energy.size() && cy < battery.transition_energy[cx].size()) {
          outgoing = std::max(outgoing, battery.transition_energy[cx][cy]);
        }
      }
    }
  }
  // model_ does not hold ghosts from `first` on yet: each lowers the level in turn. The
  // predicted level already counts the deficits still pending, so the battery recharges
  // this one after them: it is recharged when the level is back at the floor.
  int64_t level = CalcPredictedBattery(now) - outgoing;
  for (size_t g = first; g < monitor_->ghosts().size(); ++g) {
    const GhostActivity& ghost = monitor_->ghosts()[g];
    if (ghost.kind != GhostActivity::Kind::kEnergy) continue;
    level -= ghost.amount;
    const int64_t missing = battery.floor - level;
    const int64_t deficit = std::min(ghost.amount, missing);
    if (deficit <= 0) continue;
    const Time lag = (missing + battery.production_per_unit - 1) / battery.production_per_unit;
    monitor_->SplitEnergyGhost(g, deficit, std::max(ghost.from, now) + lag);
  }
}

bool RoverAgent::ResynchroniseBattery(const proto::Observation& observation) {
  const Time now = observation.time();
  if (!options_.resynchronise_battery || observation.at_site().empty()) return false;
  const int64_t predicted = CalcPredictedBattery(now);
  if (observation.battery_level() >= predicted) return false;
  const size_t first = monitor_->ghosts().size();
  monitor_->AddEnergyGhost(now, predicted - observation.battery_level(),
                           "battery resynchronisation: sensed " +
                               std::to_string(observation.battery_level()) + ", predicted " +
                               std::to_string(predicted));
  BoundEnergyGhosts(first, now);
  return true;
}

void RoverAgent::UpdateActuals() {
  for (core::ActivityId a = 0; a < catalog_->num_activities(); ++a) {
    const ActivityFacts& f = monitor_->facts(a);
    ActivityExecution& e = report_.activities[static_cast<size_t>(a)];
    e.actual_start = f.started ? f.start : -1;
    e.actual_end = f.done ? f.end : -1;
    if (f.done) report_.actual_makespan = std::max(report_.actual_makespan, f.end);
  }
}

std::vector<proto::Command> RoverAgent::Cycle(const proto::Observation& observation) {
  if (!planned_ || report_.failed || report_.done) return {};
  const Time now = observation.time();
  last_time_ = now;
  for (const proto::Event& event : observation.events()) report_.events.push_back(event);
  // Other rovers' reservations changed: a deviation like any other (a repair when
  // the schedule now conflicts with them).
  const bool moved = observation.has_reservations() &&
                     HoldReservations({observation.reservations().reservations().begin(),
                                       observation.reservations().reservations().end()});
  const size_t ghosts_before = monitor_->ghosts().size();
  SenseResult sensed = monitor_->Sense(observation, model_, schedule());
  if (moved) sensed.deviations.push_back("the other rovers' facility reservations changed");
  BoundEnergyGhosts(ghosts_before, now);
  UpdateActuals();
  if (!sensed.events.empty() || !sensed.deviations.empty()) {
    if (!Reschedule(now, Join(sensed.events), Join(sensed.deviations))) return {};
  }
  if (ResynchroniseBattery(observation)) {
    const std::string cause = monitor_->ghosts().back().name;
    if (!Reschedule(now, "", cause)) return {};
  }
  std::vector<proto::Command> commands = dispatcher_->Dispatch(observation, schedule());
  if (monitor_->AllDone() && dispatcher_->AllEnded()) {
    report_.done = true;
    return commands;
  }
  if (now >= model_.horizon) {
    Fail(now, "the mission reached its horizon " + std::to_string(model_.horizon) +
                  " with jobs still to deliver");
    return {};
  }
  return commands;
}

core::Time RoverAgent::CalcNextWake(Time now) const {
  if (!planned_ || report_.done || report_.failed) return -1;
  const core::Schedule& current = schedule();
  Time next = std::numeric_limits<Time>::max();
  for (core::ActivityId a = 0; a < catalog_->num_activities(); ++a) {
    const ActivityFacts& f = monitor_->facts(a);
    const size_t i = static_cast<size_t>(a);
    if (!f.started && i < current.start.size() && current.start[i] > now) next = std::min(next, current.start[i]);
    if (f.started && !f.done && f.start + f.duration > now) next = std::min(next, f.start + f.duration);
  }
  return next == std::numeric_limits<Time>::max() ? -1 : next;
}

core::Model RoverAgent::MakeExecutedModel() const {
  return monitor_->MakeModel(last_time_, -1);
}

core::Schedule RoverAgent::MakeExecutedSchedule() const {
  const core::Model model = MakeExecutedModel();
  core::Schedule executed;
  executed.start.assign(model.activities.size(), 0);
  const core::Schedule& current = schedule();
  for (size_t a = 0; a < executed.start.size(); ++a) {
    if (a < static_cast<size_t>(catalog_->num_activities()) &&
        monitor_->facts(static_cast<core::ActivityId>(a)).started) {
      executed.start[a] = monitor_->facts(static_cast<core::ActivityId>(a)).start;
    } else if (a < current.start.size()) {
      executed.start[a] = current.start[a];
    } else {
      // A ghost the schedule has not seen yet: it is fixed at its time.
      const GhostActivity& ghost = monitor_->ghosts()[a - static_cast<size_t>(catalog_->num_activities())];
      executed.start[a] = std::min(ghost.from, model.horizon);
    }
  }
  executed.makespan = core::CalcMakespan(model, executed.start);
  return executed;
}

}  // namespace roverloop::agents
