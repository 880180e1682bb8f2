#include "agents/execution_monitor.h"

#include <algorithm>
#include <limits>
#include <tuple>
#include <utility>

namespace roverloop::agents {
namespace {

using core::ActivityId;
using core::RobotActivityKind;
using core::Time;

std::string Interval(Time from, Time to) {
  return "[" + std::to_string(from) + ", " + std::to_string(to) + ")";
}

struct Placed {
  Time from = 0;
  Time to = 0;
};

/// Where the other rovers' reservations are held on this rover's copy of each facility.
/// Fixed intervals on one facility must not overlap (no precedence could order them), but
/// a breakdown lands on reservations made before it, and reservations collide once their
/// owners fall behind their plans. So, facility by facility and in order of start (then
/// of ghost index), each reservation starts no earlier than the one before it ends (the
/// later one yields, as DESIGN.md's rule says); one that meets a breakdown while running
/// is paused over it (its block covers the breakdown, which the facility then need not
/// hold apart); one that would start during a breakdown, or while a process of this rover
/// that has started there runs (`own`: their intervals [from, to) per facility, paused
/// ones included; that item is at the facility, so the other yields), starts as it ends.
/// `covered[g]` tells that breakdown g lies inside a reservation's block.
std::vector<Placed> PlaceReservations(const std::vector<GhostActivity>& ghosts, const std::vector<bool>& absorbed,
                                      const std::vector<std::vector<Placed>>& own, std::vector<bool>& covered) {
  std::vector<Placed> placed(ghosts.size());
  for (size_t g = 0; g < ghosts.size(); ++g) placed[g] = {ghosts[g].from, ghosts[g].to};
  covered.assign(ghosts.size(), false);
  auto live = [&](size_t g, GhostActivity::Kind kind) {
    return ghosts[g].kind == kind && !absorbed[g] && ghosts[g].to > ghosts[g].from;
  };
  // What a reservation cannot overlap, per facility: the live breakdowns (their ghost
  // index) and this rover's started processes (index -1), in order of start. They are
  // disjoint: a breakdown that meets a started process is absorbed by it.
  struct Obstacle {
    Time from = 0;
    Time to = 0;
    int64_t breakdown = -1;
  };
  std::vector<std::vector<Obstacle>> obstacles(own.size());
  for (size_t f = 0; f < own.size(); ++f) {
    for (const Placed& p : own[f]) obstacles[f].push_back({p.from, p.to, -1});
  }
  std::vector<size_t> reservations;
  for (size_t g = 0; g < ghosts.size(); ++g) {
    if (live(g, GhostActivity::Kind::kReservation)) reservations.push_back(g);
    if (live(g, GhostActivity::Kind::kFacility)) {
      obstacles[static_cast<size_t>(ghosts[g].facility)].push_back(
          {ghosts[g].from, ghosts[g].to, static_cast<int64_t>(g)});
    }
  }
  for (std::vector<Obstacle>& list : obstacles) {
    std::sort(list.begin(), list.end(), [](const Obstacle& a, const Obstacle& b) {
      return std::tuple(a.from, a.breakdown) < std::tuple(b.from, b.breakdown);
    });
  }
  std::sort(reservations.begin(), reservations.end(), [&](size_t a, size_t b) {
    return std::tuple(ghosts[a].facility, ghosts[a].from, a) < std::tuple(ghosts[b].facility, ghosts[b].from, b);
  });
  int facility = -1;
  Time cursor = 0;
  std::vector<size_t> paused_by;  // the breakdowns the current block covers
  for (size_t g : reservations) {
    if (ghosts[g].facility != facility) {
      facility = ghosts[g].facility;
      cursor = std::numeric_limits<Time>::min();
    }
    Placed& p = placed[g];
    const Time length = p.to - p.from;
    p.from = std::max(p.from, cursor);
    p.to = p.from + length;
    paused_by.clear();
    // The obstacles are disjoint and in order of start, and the block only moves later:
    // one pass sees each one it can meet.
    for (const Obstacle& o : obstacles[static_cast<size_t>(facility)]) {
      if (o.to <= p.from || o.from >= p.to) continue;
      if (o.breakdown >= 0 && o.from > p.from) {
        p.to += o.to - o.from;
        paused_by.push_back(static_cast<size_t>(o.breakdown));
      } else {
        p.from = o.to;
        p.to = o.to + length;
        paused_by.clear();
      }
    }
    for (size_t b : paused_by) covered[b] = true;
    cursor = p.to;
  }
  return placed;
}

}  // namespace

ExecutionMonitor::ExecutionMonitor(const ActivityCatalog& catalog, std::string rover_name)
    : catalog_(&catalog), rover_name_(std::move(rover_name)) {
  const core::Model& model = catalog.robot().model;
  facts_.resize(static_cast<size_t>(catalog.num_activities()));
  for (size_t a = 0; a < facts_.size(); ++a) facts_[a].duration = model.activities[a].duration;
}

ActivityId ExecutionMonitor::Resolve(const proto::ActionReport& report) const {
  if (report.has_activity()) {
    if (auto a = catalog_->Find(report.activity())) return *a;
  }
  // A process report may name only its job and facility.
  const bool process = report.kind() == proto::ActionReport::PROCESS_STARTED ||
                       report.kind() == proto::ActionReport::PROCESS_DONE;
  const int job = catalog_->FindJob(report.job());
  const int facility = catalog_->FindFacility(report.facility());
  if (!process || job < 0 || facility < 0) return -1;
  for (ActivityId a : catalog_->robot().job_activities[static_cast<size_t>(job)]) {
    const core::RobotActivity& info = catalog_->robot().activities[static_cast<size_t>(a)];
    if (info.kind == RobotActivityKind::kProcess && info.facility == facility) return a;
  }
  return -1;
}

SenseResult ExecutionMonitor::Sense(const proto::Observation& observation, const core::Model& model,
                                    const core::Schedule& schedule) {
  SenseResult result;
  const Time now = observation.time();
  auto planned_end = [&](ActivityId a) {
    return schedule.start[static_cast<size_t>(a)] + model.activities[static_cast<size_t>(a)].duration;
  };
  for (const proto::ActionReport& report : observation.reports()) {
    const bool starts = report.kind() == proto::ActionReport::LOAD_STARTED ||
                        report.kind() == proto::ActionReport::UNLOAD_STARTED ||
                        report.kind() == proto::ActionReport::PROCESS_STARTED;
    const bool ends = report.kind() == proto::ActionReport::LOAD_DONE ||
                      report.kind() == proto::ActionReport::UNLOAD_DONE ||
                      report.kind() == proto::ActionReport::PROCESS_DONE;
    if (!starts && !ends) continue;
    const ActivityId a = Resolve(report);
    if (a < 0) {
      ++unmatched_reports_;
      continue;
    }
    ActivityFacts& f = facts_[static_cast<size_t>(a)];
    const std::string& name = model.activities[static_cast<size_t>(a)].name;
    if (!f.started) {
      f.started = true;
      // A completion whose start was never reported started no later than planned. A
      // delayed load or unload began its wait at its command.
      const bool arm = catalog_->robot().activities[static_cast<size_t>(a)].kind != RobotActivityKind::kProcess;
      f.start = starts ? report.time() - (arm ? f.wait : 0)
                       : std::min(report.time(), schedule.start[static_cast<size_t>(a)]);
      if (f.start != schedule.start[static_cast<size_t>(a)]) {
        result.deviations.push_back(name + " started at " + std::to_string(f.start) +
                                    " instead of " +
                                    std::to_string(schedule.start[static_cast<size_t>(a)]));
      }
    }
    if (ends && !f.done) {
      f.done = true;
      f.end = std::max(report.time(), f.start);
      if (f.end != planned_end(a)) {
        result.deviations.push_back(name + " ended at " + std::to_string(f.end) + " instead of " +
                                    std::to_string(planned_end(a)));
      }
    }
  }
  for (const proto::Event& event : observation.events()) {
    std::string change = Apply(event);
    if (!change.empty()) result.events.push_back(std::move(change));
  }
  // Late starts and overruns against the current schedule.
  for (ActivityId a = 0; a < static_cast<ActivityId>(facts_.size()); ++a) {
    const ActivityFacts& f = facts_[static_cast<size_t>(a)];
    const std::string& name = model.activities[static_cast<size_t>(a)].name;
    if (!f.started && schedule.start[static_cast<size_t>(a)] < now) {
      result.deviations.push_back(name + " not started at " + std::to_string(now) + " (planned " +
                                  std::to_string(schedule.start[static_cast<size_t>(a)]) + ")");
    } else if (f.started && !f.done && planned_end(a) < now) {
      result.deviations.push_back(name + " still running at " + std::to_string(now) +
                                  " (planned end " + std::to_string(planned_end(a)) + ")");
    }
  }
  return result;
}

std::string ExecutionMonitor::Apply(const proto::Event& event) {
  const core::Model& model = catalog_->robot().model;
  switch (event.kind_case()) {
    case proto::Event::kActivityDelay: {
      const auto a = catalog_->Find(event.activity_delay().activity());
      if (!a || event.activity_delay().amount() <= 0) return "";
      ActivityFacts& f = facts_[static_cast<size_t>(*a)];
      if (f.started) return "";
      // One meaning on both sides (world.h): the wait comes after the moment the
      // activity may start, whatever the schedule said.
      const Time amount = event.activity_delay().amount();
      f.wait += amount;
      if (catalog_->robot().activities[static_cast<size_t>(*a)].kind != RobotActivityKind::kProcess) {
        f.duration += amount;
      }
      return "activity delay of " + model.activities[static_cast<size_t>(*a)].name + " (+" +
             std::to_string(event.activity_delay().amount()) + ")";
    }
    case proto::Event::kDurationChange: {
      const auto a = catalog_->Find(event.duration_change().activity());
      if (!a || event.duration_change().extra() <= 0) return "";
      ActivityFacts& f = facts_[static_cast<size_t>(*a)];
      if (f.done) return "";
      f.duration += event.duration_change().extra();
      return "duration change of " + model.activities[static_cast<size_t>(*a)].name + " (+" +
             std::to_string(event.duration_change().extra()) + ")";
    }
    case proto::Event::kFacilityBreakdown: {
      const proto::FacilityBreakdown& b = event.facility_breakdown();
      const int facility = catalog_->FindFacility(b.facility());
      if (facility < 0 || b.to() <= b.from()) return "";
      const std::string text = "breakdown of facility '" + b.facility() + "' over " + Interval(b.from(), b.to());
      // The facility is down while any breakdown lasts: one that overlaps or touches a
      // known one widens it (two fixed ghosts on one facility could never be ordered).
      // Ghosts keep their indices, so nothing is removed.
      for (GhostActivity& ghost : ghosts_) {
        if (ghost.kind == GhostActivity::Kind::kFacility && ghost.facility == facility &&
            b.from() <= ghost.to && ghost.from <= b.to()) {
          ghost.from = std::min(ghost.from, b.from());
          ghost.to = std::max(ghost.to, b.to());
          return text;
        }
      }
      ghosts_.push_back({GhostActivity::Kind::kFacility, facility, b.from(), b.to(), 0, 0, text});
      return text;
    }
    case proto::Event::kCapacityLoss: {
      const proto::CapacityLoss& c = event.capacity_loss();
      if (c.rover() != rover_name_ || c.amount() <= 0 || c.to() <= c.from()) return "";
      const std::string text = "capacity loss of " + std::to_string(c.amount()) + " over " +
                               Interval(c.from(), c.to());
      ghosts_.push_back({GhostActivity::Kind::kCapacity, -1, c.from(), c.to(), c.amount(), 0, text});
      return text;
    }
    case proto::Event::kEnergyLoss: {
      const proto::EnergyLoss& e = event.energy_loss();
      if (e.rover() != rover_name_ || e.amount() <= 0) return "";
      const std::string text = "energy loss of " + std::to_string(e.amount()) + " at " +
                               std::to_string(event.time());
      AddEnergyGhost(event.time(), e.amount(), text);
      return text;
    }
    case proto::Event::kRoverDisabled:
      // The coordinator takes a disabled rover's jobs away; its plan does not change.
      return "";
    case proto::Event::KIND_NOT_SET:
      return "";
  }
  return "";
}

// A capacity loss of `ghost.amount` over [from, to) is a use of that amount over the
// ghost activity `id`. But the world only refuses a load while the rover carries the
// capacity less the loss or more; it unloads nothing. So when the loss has begun (from
// <= now) with more on board than is left, the ghost gives way to those items: of its
// amount, the excess joins one unit at the end of each of the first unloads that bring
// the load down to what is left (those items first, in job order, before the other
// items on board then), and the rest holds from `from`. No load happens before then
// (the profile is full), and after it the profile admits a load exactly when the world
// does. A loss still to come is the plain use: the plan unloads down to what is left
// before it begins, which the world allows too.
void ExecutionMonitor::AddCapacityLoss(core::Model& model, ActivityId id, Time from, Time now,
                                       const GhostActivity& ghost) const {
  const size_t index = static_cast<size_t>(catalog_->robot().capacity[0]);
  core::CumulativeResource& capacity = model.cumulative_resources[index];
  // The carried legs: the mission's uses, which the ghosts' follow.
  const size_t legs = catalog_->robot().model.cumulative_resources[index].uses.size();
  auto facts_of = [&](core::PointId p) -> const ActivityFacts& { return facts_[static_cast<size_t>(core::ActivityOf(p))]; };
  std::vector<size_t> aboard;  // legs whose item is on board when the loss begins
  int64_t carried = 0;
  if (from <= now) {
    for (size_t u = 0; u < legs; ++u) {
      const core::ResourceUse& leg = capacity.uses[u];
      const bool loaded = leg.from == core::kOrigin || (facts_of(leg.from).started && facts_of(leg.from).start < from);
      const ActivityFacts& unload = facts_of(leg.to);
      if (!loaded || (unload.done && unload.end <= from)) continue;
      aboard.push_back(u);
      carried += leg.amount;
    }
  }
  const int64_t excess = std::clamp<int64_t>(carried + ghost.amount - capacity.capacity, 0, ghost.amount);
  if (ghost.amount > excess) capacity.uses.push_back({core::StartOf(id), core::EndOf(id), ghost.amount - excess, ghost.name});
  if (excess == 0) return;
  // The items unloaded already come first, in the order they were; then job order.
  std::stable_sort(aboard.begin(), aboard.end(), [&](size_t a, size_t b) {
    const ActivityFacts& x = facts_of(capacity.uses[a].to);
    const ActivityFacts& y = facts_of(capacity.uses[b].to);
    if (x.done != y.done) return x.done;
    return x.done && x.end < y.end;
  });
  size_t first = 0;  // aboard[0, first) give the excess way
  for (int64_t given = 0; given < excess && first < aboard.size(); ++first) {
    const int64_t unit = std::min(capacity.uses[aboard[first]].amount, excess - given);
    given += unit;
    capacity.uses.push_back({capacity.uses[aboard[first]].to, core::EndOf(id), unit, ghost.name});
  }
  for (size_t a = 0; a < first; ++a) {
    for (size_t b = first; b < aboard.size(); ++b) {
      model.AddPrecedence(capacity.uses[aboard[a]].to, core::StartOf(core::ActivityOf(capacity.uses[aboard[b]].to)));
    }
  }
}

void ExecutionMonitor::AddEnergyGhost(Time at, int64_t amount, std::string name) {
  ghosts_.push_back({GhostActivity::Kind::kEnergy, -1, at, at, amount, 0, std::move(name)});
}

void ExecutionMonitor::AddReservation(int facility, Time from, Time to, std::string name) {
  ghosts_.push_back({GhostActivity::Kind::kReservation, facility, from, std::max(from, to), 0, 0, std::move(name)});
}

void ExecutionMonitor::MoveReservation(size_t ghost, Time from, Time to, std::string name) {
  GhostActivity& g = ghosts_[ghost];
  if (g.kind != GhostActivity::Kind::kReservation) return;
  g.from = from;
  g.to = std::max(from, to);
  g.name = std::move(name);
}

void ExecutionMonitor::SetItemsNeverWait(bool never) { items_never_wait_ = never; }

void ExecutionMonitor::SetPublishedArrivals(std::vector<Time> from) { published_arrivals_ = std::move(from); }

void ExecutionMonitor::SplitEnergyGhost(size_t ghost, int64_t deficit, Time recharged) {
  GhostActivity& g = ghosts_[ghost];
  if (g.kind != GhostActivity::Kind::kEnergy || deficit <= 0) return;
  g.deficit = std::min(deficit, g.amount);
  g.to = std::max(g.from, recharged);
}

bool ExecutionMonitor::AllDone() const {
  return std::all_of(facts_.begin(), facts_.end(), [](const ActivityFacts& f) { return f.done; });
}

core::Model ExecutionMonitor::MakeModel(Time now, ActivityId committed) const {
  const core::RobotModel& robot = catalog_->robot();
  core::Model model = robot.model;
  const Time horizon = model.horizon;
  const size_t n = facts_.size();
  std::vector<Time> duration(n);
  for (size_t a = 0; a < n; ++a) {
    const ActivityFacts& f = facts_[a];
    duration[a] = f.done ? f.end - f.start : f.duration;
  }
  // A process already running into a breakdown is paused by it: it absorbs the outage,
  // and the ghost is not posted (the facility is held by the process anyway).
  std::vector<bool> absorbed(ghosts_.size(), false);
  auto overlaps = [&](ActivityId a, const GhostActivity& ghost) {
    const ActivityFacts& f = facts_[static_cast<size_t>(a)];
    return f.started && f.start < ghost.to && f.start + duration[static_cast<size_t>(a)] > ghost.from;
  };
  for (size_t g = 0; g < ghosts_.size(); ++g) {
    const GhostActivity& ghost = ghosts_[g];
    if (ghost.kind != GhostActivity::Kind::kFacility) continue;
    for (ActivityId a : model.unary_resources[static_cast<size_t>(ghost.facility)].activities) {
      if (!overlaps(a, ghost)) continue;
      absorbed[g] = true;
      const ActivityFacts& f = facts_[static_cast<size_t>(a)];
      if (!f.done) duration[static_cast<size_t>(a)] += ghost.to - std::max(ghost.from, f.start);
    }
  }
  for (size_t a = 0; a < n; ++a) {
    const ActivityFacts& f = facts_[a];
    if (f.started && !f.done) duration[a] = std::max(duration[a], now - f.start);
    model.activities[a].duration = duration[a];
  }
  // Another rover's reservation that a process of this rover already overlaps, as long
  // as that process really lasts (its pauses and its overrun so far included), is stale
  // (the world ran this one): it is not posted either.
  for (size_t g = 0; g < ghosts_.size(); ++g) {
    const GhostActivity& ghost = ghosts_[g];
    if (ghost.kind != GhostActivity::Kind::kReservation) continue;
    for (ActivityId a : model.unary_resources[static_cast<size_t>(ghost.facility)].activities) {
      if (overlaps(a, ghost)) absorbed[g] = true;
    }
  }
  // This rover's started processes, per facility: the reservations yield to them.
  std::vector<std::vector<Placed>> own(catalog_->problem().facilities.size());
  for (size_t f = 0; f < own.size(); ++f) {
    for (ActivityId a : model.unary_resources[f].activities) {
      const ActivityFacts& facts = facts_[static_cast<size_t>(a)];
      if (facts.started) own[f].push_back({facts.start, facts.start + duration[static_cast<size_t>(a)]});
    }
  }

  // No arm activity starts before the battery has recharged the deficit of a loss.
  Time recharged = 0;
  std::vector<bool> covered;
  const std::vector<Placed> placed = PlaceReservations(ghosts_, absorbed, own, covered);
  // The energy ghosts' consumptions, listed before the mission's: the world applies a
  // loss before the commands of the same cycle, and the resource levelling blames the
  // later entry of a tie, which must be an arm activity it can delay (a loss is fixed).
  std::vector<core::ReservoirConsumption> ghost_consumptions;
  for (size_t g = 0; g < ghosts_.size(); ++g) {
    // Ghost g is always activity n + g, so that kept precedences keep their meaning;
    // an absorbed or empty one holds no resource.
    const GhostActivity& ghost = ghosts_[g];
    const Time from = std::min(placed[g].from, horizon);
    const Time to = std::max(from, std::min(placed[g].to, horizon));
    const ActivityId id = model.AddActivity(kGhostPrefix + ghost.name, to - from);
    model.AddConstraint(core::kOrigin, core::StartOf(id), from, from);
    if (absorbed[g] || (ghost.kind != GhostActivity::Kind::kEnergy && from >= to)) continue;
    switch (ghost.kind) {
      case GhostActivity::Kind::kFacility:
        if (!covered[g]) model.unary_resources[static_cast<size_t>(ghost.facility)].activities.push_back(id);
        break;
      case GhostActivity::Kind::kReservation:
        model.unary_resources[static_cast<size_t>(ghost.facility)].activities.push_back(id);
        break;
      case GhostActivity::Kind::kCapacity:
        AddCapacityLoss(model, id, from, now, ghost);
        break;
      case GhostActivity::Kind::kEnergy: {
        auto& consumptions = ghost_consumptions;
        if (ghost.amount > ghost.deficit) {
          consumptions.push_back({core::StartOf(id), ghost.amount - ghost.deficit, kGhostPrefix + ghost.name});
        }
        if (ghost.deficit > 0) {
          consumptions.push_back({core::EndOf(id), ghost.deficit, kGhostPrefix + ghost.name + " (recharged)"});
          recharged = std::max(recharged, to);
        }
        break;
      }
    }
  }

  auto& consumptions = model.reservoirs[static_cast<size_t>(robot.battery[0])].consumptions;
  consumptions.insert(consumptions.begin(), ghost_consumptions.begin(), ghost_consumptions.end());

  // The dispatcher unloads at a facility only while it is available: each facility with
  // a ghost gets an access resource over that ghost and the unloads still to come there.
  // (They already exclude each other on the arm, so nothing else is constrained.)
  for (size_t f = 0; f < catalog_->problem().facilities.size(); ++f) {
    core::UnaryResource access;
    access.name = "access to facility " + catalog_->problem().facilities[f].name;
    for (size_t g = 0; g < ghosts_.size(); ++g) {
      const ActivityId id = static_cast<ActivityId>(n + g);
      if (ghosts_[g].kind == GhostActivity::Kind::kFacility && ghosts_[g].facility == static_cast<int>(f) &&
          !absorbed[g] && model.activities[static_cast<size_t>(id)].duration > 0) {
        access.activities.push_back(id);
      }
    }
    if (access.activities.empty()) continue;
    for (size_t a = 0; a < n; ++a) {
      const core::RobotActivity& info = robot.activities[a];
      if (info.kind == RobotActivityKind::kUnload && info.facility == static_cast<int>(f) && !facts_[a].started) {
        access.activities.push_back(static_cast<ActivityId>(a));
      }
    }
    model.unary_resources.push_back(std::move(access));
  }

  // No item of this rover waits at a facility another rover has reserved: a process
  // there whose unload has not started begins as the unload ends (a delayed process
  // exactly its delay later: the item waits that long anyway).
  std::vector<bool> reserved(catalog_->problem().facilities.size(), items_never_wait_);
  for (const GhostActivity& ghost : ghosts_) {
    if (ghost.kind == GhostActivity::Kind::kReservation && ghost.to > ghost.from) {
      reserved[static_cast<size_t>(ghost.facility)] = true;
    }
  }
  for (const std::vector<ActivityId>& chain : robot.job_activities) {
    for (size_t k = 1; k < chain.size(); ++k) {
      const core::RobotActivity& info = robot.activities[static_cast<size_t>(chain[k])];
      if (info.kind != RobotActivityKind::kProcess || info.facility < 0 || !reserved[static_cast<size_t>(info.facility)] ||
          facts_[static_cast<size_t>(chain[k - 1])].started) {
        continue;
      }
      const Time wait = facts_[static_cast<size_t>(chain[k])].wait;
      model.AddConstraint(core::EndOf(chain[k - 1]), core::StartOf(chain[k]), wait, wait);
    }
  }
  // An item does not reach a facility before the arrival this rover published there.
  for (const std::vector<ActivityId>& chain : robot.job_activities) {
    for (size_t k = 1; k < chain.size(); ++k) {
      const size_t process = static_cast<size_t>(chain[k]);
      const size_t unload = static_cast<size_t>(chain[k - 1]);
      if (process >= published_arrivals_.size() || published_arrivals_[process] < 0 || facts_[unload].started) continue;
      model.AddPrecedence(core::kOrigin, core::EndOf(chain[k - 1]), published_arrivals_[process]);
    }
  }

  for (size_t a = 0; a < n; ++a) {
    const ActivityFacts& f = facts_[a];
    const core::PointId start = core::StartOf(static_cast<ActivityId>(a));
    if (f.started) {
      model.AddConstraint(core::kOrigin, start, f.start, f.start);
    } else {
      const bool arm = robot.activities[a].kind != RobotActivityKind::kProcess;
      const Time release = std::max({now, arm ? recharged : Time{0}});
      if (release > 0) model.AddPrecedence(core::kOrigin, start, release);
      if (!arm && f.wait > 0) {
        // P_i waits after U_i, its predecessor in the job's chain.
        const auto& chain = robot.job_activities[static_cast<size_t>(robot.activities[a].job)];
        for (size_t k = 1; k < chain.size(); ++k) {
          if (chain[k] == static_cast<ActivityId>(a)) {
            model.AddPrecedence(core::EndOf(chain[k - 1]), start, f.wait);
          }
        }
      }
    }
  }
  // The rover is already on its way to `committed`: it is the next arm activity.
  if (committed >= 0 && !facts_[static_cast<size_t>(committed)].started) {
    const core::UnaryResource& arm = model.unary_resources[static_cast<size_t>(robot.arm[0])];
    size_t c = 0;
    while (c < arm.activities.size() && arm.activities[c] != committed) ++c;
    for (size_t y = 0; y < arm.activities.size() && c < arm.activities.size(); ++y) {
      const ActivityId other = arm.activities[y];
      if (other == committed || facts_[static_cast<size_t>(other)].started) continue;
      const Time setup = arm.setup_matrix[static_cast<size_t>(arm.setup_class[c])]
                                         [static_cast<size_t>(arm.setup_class[y])];
      model.AddPrecedence(core::EndOf(committed), core::StartOf(other), setup);
    }
  }
  return model;
}

}  // namespace roverloop::agents
