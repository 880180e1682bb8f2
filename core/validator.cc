#include "core/validator.h"

#include <algorithm>
#include <cstdint>
#include <numeric>
#include <string>
#include <tuple>
#include <utility>

namespace roverloop::core {
namespace {

// Checks one model against one schedule; every finding goes to `report_`.
class ScheduleChecker {
 public:
  ScheduleChecker(const Model& model, const Schedule& schedule)
      : model_(model), start_(schedule.start) {}

  // False (and a violation) when the schedule cannot be checked at all.
  bool CheckShape() {
    if (start_.size() != model_.activities.size()) {
      Add("schedule", "schedule: " + std::to_string(start_.size()) + " start times for " +
                          std::to_string(model_.activities.size()) + " activities");
      return false;
    }
    // Keeps all later arithmetic on times far from overflow.
    bool ok = true;
    for (size_t a = 0; a < start_.size(); ++a) {
      if (start_[a] < -kNoBound || start_[a] > kNoBound) {
        Add("schedule", "schedule: " + Name(static_cast<ActivityId>(a)) + " starts at " +
                            std::to_string(start_[a]) + ", outside [-" + std::to_string(kNoBound) +
                            ", " + std::to_string(kNoBound) + "]");
        ok = false;
      }
    }
    return ok;
  }

  void CheckHorizon() {
    for (size_t i = 0; i < start_.size(); ++i) {
      const ActivityId a = static_cast<ActivityId>(i);
      if (Start(a) < 0) {
        Add("horizon", "horizon: " + Name(a) + " starts at " + std::to_string(Start(a)) + " < 0");
      } else if (model_.horizon > 0 && End(a) > model_.horizon) {
        Add("horizon", "horizon: " + Name(a) + " " + Interval(a) + " ends after the horizon " +
                           std::to_string(model_.horizon));
      }
    }
  }

  void CheckTemporal() {
    for (size_t i = 0; i < model_.constraints.size(); ++i) {
      const TemporalConstraint& c = model_.constraints[i];
      const std::string constraint = "temporal[" + std::to_string(i) + "]";
      if (!PointExists(c.from) || !PointExists(c.to)) {
        Add("model", "model: " + constraint + " refers to point " +
                         std::to_string(PointExists(c.from) ? c.to : c.from) +
                         ", which does not exist");
        continue;
      }
      const bool has_lo = c.lo > -kNoBound;
      const bool has_hi = c.hi < kNoBound;
      const Time d = TimeOf(c.to) - TimeOf(c.from);
      if ((has_lo && d < c.lo) || (has_hi && d > c.hi)) {
        std::string text = "temporal: ";
        if (has_lo) text += std::to_string(c.lo) + " <= ";
        text += "t(" + PointName(model_, c.to) + ") - t(" + PointName(model_, c.from) + ")";
        if (has_hi) text += " <= " + std::to_string(c.hi);
        Add(constraint, text + " violated: " + std::to_string(d));
      }
    }
  }

  void CheckUnary() {
    for (const UnaryResource& r : model_.unary_resources) {
      const std::string constraint = "unary '" + r.name + "'";
      if (!ActivitiesExist(constraint, r.activities)) continue;
      const size_t n = r.activities.size();
      // Every pair that overlaps, found from each activity in order of start among the
      // ones that start before it ends (O(n log n) plus the overlaps, not all n^2
      // pairs), reported in list order of the pair as an all-pairs loop would.
      std::vector<size_t> by_start(n);
      std::iota(by_start.begin(), by_start.end(), size_t{0});
      std::sort(by_start.begin(), by_start.end(), [&](size_t i, size_t j) {
        return std::make_pair(Start(r.activities[i]), i) < std::make_pair(Start(r.activities[j]), j);
      });
      std::vector<std::pair<size_t, size_t>> overlapping;
      for (size_t k = 0; k < n; ++k) {
        const ActivityId x = r.activities[by_start[k]];
        for (size_t l = k + 1; l < n && Start(r.activities[by_start[l]]) < End(x); ++l) {
          if (Overlap(x, r.activities[by_start[l]])) {
            overlapping.push_back(std::minmax(by_start[k], by_start[l]));
          }
        }
      }
      std::sort(overlapping.begin(), overlapping.end());
      for (const auto& [i, j] : overlapping) {
        ActivityId x = r.activities[i];
        ActivityId y = r.activities[j];
        if (std::make_pair(Start(y), y) < std::make_pair(Start(x), x)) std::swap(x, y);
        Add(constraint, constraint + ": " + Name(x) + " " + Interval(x) + " overlaps " + Name(y) + " " +
                            Interval(y));
      }
      if (r.has_setups() && SetupsWellFormed(constraint, r)) CheckSetups(constraint, r);
    }
  }

  void CheckCumulative() {
    for (const CumulativeResource& r : model_.cumulative_resources) {
      const std::string constraint = "cumulative '" + r.name + "'";
      bool ok = true;
      for (const ResourceUse& use : r.uses) {
        if (!PointExists(use.from) || !PointExists(use.to)) {
          Add("model", "model: " + constraint + " has a use of point " +
                           std::to_string(PointExists(use.from) ? use.to : use.from) +
                           ", which does not exist");
          ok = false;
        }
      }
      if (!ok) continue;
      // The level only rises where a use begins: check it at every such time, by a
      // sweep over the uses in order of their begins and of their ends.
      std::vector<size_t> begins, ends;
      for (size_t u = 0; u < r.uses.size(); ++u) {
        if (TimeOf(r.uses[u].from) < TimeOf(r.uses[u].to)) {
          begins.push_back(u);
          ends.push_back(u);
        }
      }
      std::sort(begins.begin(), begins.end(),
                [&](size_t a, size_t b) { return TimeOf(r.uses[a].from) < TimeOf(r.uses[b].from); });
      std::sort(ends.begin(), ends.end(),
                [&](size_t a, size_t b) { return TimeOf(r.uses[a].to) < TimeOf(r.uses[b].to); });
      int64_t demand = 0;
      size_t ended = 0;
      for (size_t k = 0; k < begins.size();) {
        const Time t = TimeOf(r.uses[begins[k]].from);
        for (; k < begins.size() && TimeOf(r.uses[begins[k]].from) == t; ++k) demand += r.uses[begins[k]].amount;
        for (; ended < ends.size() && TimeOf(r.uses[ends[ended]].to) <= t; ++ended) demand -= r.uses[ends[ended]].amount;
        if (demand <= r.capacity) continue;
        std::string holders;
        for (const ResourceUse& use : r.uses) {
          if (TimeOf(use.from) <= t && t < TimeOf(use.to)) holders += (holders.empty() ? "" : ", ") + UseName(use);
        }
        Add(constraint, constraint + " at t=" + std::to_string(t) + ": demand " + std::to_string(demand) +
                            " > capacity " + std::to_string(r.capacity) + " (" + holders + ")");
      }
    }
  }

  void CheckReservoirs() {
    for (const Reservoir& r : model_.reservoirs) {
      const std::string constraint = "reservoir '" + r.name + "'";
      bool ok = true;
      for (const ReservoirConsumption& c : r.consumptions) {
        if (!PointExists(c.at)) {
          Add("model", "model: " + constraint + " has a consumption at point " +
                           std::to_string(c.at) + ", which does not exist");
          ok = false;
        }
      }
      if (!ok) continue;
      if (r.transition_resource >= 0) {
        if (static_cast<size_t>(r.transition_resource) >= model_.unary_resources.size()) {
          Add("model", "model: " + constraint + " pays the transitions of unary resource " +
                           std::to_string(r.transition_resource) + ", which does not exist");
          continue;
        }
        const UnaryResource& u = model_.unary_resources[static_cast<size_t>(r.transition_resource)];
        if (!ActivitiesExist(constraint, u.activities)) continue;
        if (!u.has_setups() || !SetupsWellFormed(constraint, u)) continue;
      }
      for (const ReservoirLevel& level : CalcReservoirLevels(model_, r, Schedule{start_, 0})) {
        if (level.level < r.floor) {
          Add(constraint, constraint + " at t=" + std::to_string(level.time) + " after '" +
                              level.after + "': level " + std::to_string(level.level) +
                              " < floor " + std::to_string(r.floor));
        }
      }
    }
  }

  // Returns the recomputed makespan; a different claimed one is a violation.
  Time CheckMakespan(Time claimed) {
    const Time makespan = CalcMakespan(model_, start_);
    if (claimed != makespan) {
      std::string last;
      for (size_t a = 0; a < start_.size(); ++a) {
        if (End(static_cast<ActivityId>(a)) == makespan) {
          last = " (" + Name(static_cast<ActivityId>(a)) + ")";
          break;
        }
      }
      Add("makespan", "makespan: the schedule says " + std::to_string(claimed) +
                          ", but the latest end is " + std::to_string(makespan) + last);
    }
    return makespan;
  }

  std::vector<Violation> TakeViolations() { return std::move(violations_); }

 private:
  void Add(std::string constraint, std::string message) {
    violations_.push_back({std::move(constraint), std::move(message)});
  }

  bool PointExists(PointId p) const { return p >= 0 && p < model_.num_points(); }
  Time Start(ActivityId a) const { return start_[static_cast<size_t>(a)]; }
  Time End(ActivityId a) const {
    return Start(a) + model_.activities[static_cast<size_t>(a)].duration;
  }
  Time TimeOf(PointId p) const {
    if (p == kOrigin) return 0;
    return IsStart(p) ? Start(ActivityOf(p)) : End(ActivityOf(p));
  }
  std::string Name(ActivityId a) const {
    const std::string& name = model_.activities[static_cast<size_t>(a)].name;
    return name.empty() ? "activity " + std::to_string(a) : name;
  }
  std::string Interval(ActivityId a) const {
    return "[" + std::to_string(Start(a)) + ", " + std::to_string(End(a)) + ")";
  }
  // Half-open intervals intersect (a zero-duration activity strictly inside another
  // overlaps it; two at the same time do not).
  bool Overlap(ActivityId x, ActivityId y) const { return Start(x) < End(y) && Start(y) < End(x); }
  std::string UseName(const ResourceUse& use) const {
    if (!use.name.empty()) return use.name;
    if (use.from != kOrigin && use.to != kOrigin && ActivityOf(use.from) == ActivityOf(use.to)) {
      return Name(ActivityOf(use.from));
    }
    return PointName(model_, use.from) + ".." + PointName(model_, use.to);
  }

  // The level after `duration` time units of production from `level`, capped at the
  // ceiling; a level already above the ceiling stays (it is not drained).

  bool ActivitiesExist(const std::string& constraint, const std::vector<ActivityId>& ids) {
    for (ActivityId a : ids) {
      if (a < 0 || static_cast<size_t>(a) >= model_.activities.size()) {
        Add("model", "model: " + constraint + " lists activity " + std::to_string(a) +
                         ", which does not exist");
        return false;
      }
    }
    return true;
  }

  bool SetupsWellFormed(const std::string& constraint, const UnaryResource& r) {
    const size_t classes = r.setup_matrix.size();
    std::string problem;
    if (r.setup_class.size() != r.activities.size()) {
      problem = std::to_string(r.setup_class.size()) + " setup classes for " +
                std::to_string(r.activities.size()) + " activities";
    } else if (!r.initial_setup.empty() && r.initial_setup.size() != classes) {
      problem = std::to_string(r.initial_setup.size()) + " initial setups for " +
                std::to_string(classes) + " classes";
    }
    for (size_t f = 0; problem.empty() && f < classes; ++f) {
      if (r.setup_matrix[f].size() != classes) {
        problem = "setup matrix row " + std::to_string(f) + " has " +
                  std::to_string(r.setup_matrix[f].size()) + " entries, expected " +
                  std::to_string(classes);
      }
    }
    for (size_t i = 0; problem.empty() && i < r.setup_class.size(); ++i) {
      if (r.setup_class[i] < 0 || static_cast<size_t>(r.setup_class[i]) >= classes) {
        problem = Name(r.activities[i]) + " has setup class " + std::to_string(r.setup_class[i]) +
                  ", outside [0, " + std::to_string(classes) + ")";
      }
    }
    if (problem.empty()) return true;
    Add("model", "model: " + constraint + ": " + problem);
    return false;
  }

  // Sequence-dependent setups between consecutive activities, and the initial setup
  // of every activity. Precondition: SetupsWellFormed.
  void CheckSetups(const std::string& constraint, const UnaryResource& r) {
    std::vector<size_t> order(r.activities.size());
    std::iota(order.begin(), order.end(), size_t{0});
    std::sort(order.begin(), order.end(), [&](size_t i, size_t j) {
      const ActivityId x = r.activities[i];
      const ActivityId y = r.activities[j];
      return std::make_tuple(Start(x), End(x), x) < std::make_tuple(Start(y), End(y), y);
    });
    const std::string where = "setup on '" + r.name + "': ";
    for (size_t k = 0; k + 1 < order.size(); ++k) {
      const ActivityId x = r.activities[order[k]];
      const ActivityId y = r.activities[order[k + 1]];
      if (Overlap(x, y)) continue;  // already reported as an overlap
      const Time setup = r.setup_matrix[static_cast<size_t>(r.setup_class[order[k]])]
                                       [static_cast<size_t>(r.setup_class[order[k + 1]])];
      if (End(x) + setup > Start(y)) {
        Add(constraint, where + Name(x) + " ends " + std::to_string(End(x)) + ", setup " +
                            std::to_string(setup) + ", but " + Name(y) + " starts " +
                            std::to_string(Start(y)));
      }
    }
    if (r.initial_setup.empty()) return;
    for (size_t i = 0; i < r.activities.size(); ++i) {
      const ActivityId a = r.activities[i];
      const int setup_class = r.setup_class[i];
      const Time initial = r.initial_setup[static_cast<size_t>(setup_class)];
      if (Start(a) < initial) {
        Add(constraint, "initial setup on '" + r.name + "': " + Name(a) + " starts " +
                            std::to_string(Start(a)) + ", but its class " +
                            std::to_string(setup_class) + " needs an initial setup of " +
                            std::to_string(initial));
      }
    }
  }

  const Model& model_;
  const std::vector<Time>& start_;
  std::vector<Violation> violations_;
};

}  // namespace

std::string PointName(const Model& model, PointId p) {
  if (p == kOrigin) return "origin";
  if (p < 0 || p >= model.num_points()) return "point " + std::to_string(p);
  const ActivityId a = ActivityOf(p);
  const std::string& name = model.activities[static_cast<size_t>(a)].name;
  return (name.empty() ? "activity " + std::to_string(a) : name) + (IsStart(p) ? ".start" : ".end");
}

std::vector<ReservoirLevel> CalcReservoirLevels(const Model& model, const Reservoir& r,
                                                const Schedule& schedule) {
  auto time_of = [&](PointId p) -> Time {
    if (p == kOrigin) return 0;
    const Time start = schedule.start[static_cast<size_t>(ActivityOf(p))];
    return std::max<Time>(0, IsStart(p) ? start : start + model.activities[static_cast<size_t>(ActivityOf(p))].duration);
  };
  auto name_of = [&](PointId p, const std::string& name) {
    return name.empty() ? PointName(model, p) : name;
  };
  struct Event {
    Time time;
    int64_t amount;
    std::string name;
  };
  std::vector<Event> events;
  for (const ReservoirConsumption& c : r.consumptions) events.push_back({time_of(c.at), c.amount, name_of(c.at, c.name)});
  // The transitions of the paying unary resource, in the order of its activities'
  // starts (a transport leaves when its activity ends).
  if (r.transition_resource >= 0) {
    const UnaryResource& u = model.unary_resources[static_cast<size_t>(r.transition_resource)];
    std::vector<size_t> seq(u.activities.size());
    std::iota(seq.begin(), seq.end(), size_t{0});
    auto start = [&](ActivityId a) { return schedule.start[static_cast<size_t>(a)]; };
    auto end = [&](ActivityId a) { return start(a) + model.activities[static_cast<size_t>(a)].duration; };
    std::sort(seq.begin(), seq.end(), [&](size_t i, size_t j) {
      const ActivityId x = u.activities[i], y = u.activities[j];
      return std::make_tuple(start(x), end(x), x) < std::make_tuple(start(y), end(y), y);
    });
    auto cls = [&](size_t i) { return static_cast<size_t>(u.setup_class[i]); };
    auto activity_name = [&](size_t i) { return model.activities[static_cast<size_t>(u.activities[i])].name; };
    if (!seq.empty() && cls(seq[0]) < r.initial_transition.size()) {
      events.push_back({0, r.initial_transition[cls(seq[0])], "transport to " + activity_name(seq[0])});
    }
    for (size_t k = 0; k + 1 < seq.size(); ++k) {
      const size_t ci = cls(seq[k]), cj = cls(seq[k + 1]);
      const int64_t energy = ci < r.transition_energy.size() && cj < r.transition_energy[ci].size()
                                 ? r.transition_energy[ci][cj]
                                 : 0;
      events.push_back({time_of(EndOf(u.activities[seq[k]])), energy,
                        "transport " + activity_name(seq[k]) + " -> " + activity_name(seq[k + 1])});
    }
  }
  // By time, ties in list order (the order stated in the header).
  std::stable_sort(events.begin(), events.end(),
                   [](const Event& a, const Event& b) { return a.time < b.time; });
  std::vector<ReservoirLevel> levels;
  int64_t level = r.initial;
  Time now = 0;
  for (const Event& e : events) {
    if (r.production_per_unit > 0 && e.time > now && level < r.ceiling) {
      const int64_t room = r.ceiling - level;
      level = e.time - now >= (room + r.production_per_unit - 1) / r.production_per_unit
                  ? r.ceiling
                  : level + r.production_per_unit * (e.time - now);
    }
    now = e.time;
    level -= e.amount;
    levels.push_back({e.time, level, e.name});
  }
  return levels;
}

ValidationReport ValidateSchedule(const Model& model, const Schedule& schedule) {
  ScheduleChecker checker(model, schedule);
  ValidationReport report;
  if (checker.CheckShape()) {
    checker.CheckHorizon();
    checker.CheckTemporal();
    checker.CheckUnary();
    checker.CheckCumulative();
    checker.CheckReservoirs();
    report.makespan = checker.CheckMakespan(schedule.makespan);
  }
  report.violations = checker.TakeViolations();
  report.valid = report.violations.empty();
  return report;
}

}  // namespace roverloop::core
