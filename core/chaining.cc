#include "core/chaining.h"

#include <algorithm>
#include <limits>
#include <map>
#include <queue>
#include <set>
#include <string>
#include <tuple>
#include <utility>

#include "core/validator.h"

namespace roverloop::core {
namespace {

using Clock = std::chrono::steady_clock;
constexpr Time kNever = std::numeric_limits<Time>::max() / 4;

// t(q) >= t(p) + lag: each side of a temporal constraint, read as a minimum lag.
struct Arc {
  PointId p;
  PointId q;
  Time lag;
};

// One cumulative use as seen from one activity: it owns the use's start, its end, or both.
struct UseRole {
  int resource;
  int use;
  bool owns_from;
  bool owns_to;
};

// A consumption of a reservoir by an activity of its transition resource.
struct Draw {
  int reservoir;
  int64_t at_start;
  int64_t at_end;
};

// Where an activity sits on a unary resource.
struct UnarySlot {
  int resource;
  int setup_class;
};

// Eligible activities that are picked alike: on one resource with setups and of one
// class (the nearest-feasible rule compares classes), or on none; opening a use of one
// cumulative resource, or not (an open use that does not fit is skipped as a whole).
struct Group {
  int setup_resource;
  int setup_class;
  int opens;
  std::priority_queue<std::pair<Time, ActivityId>, std::vector<std::pair<Time, ActivityId>>,
                      std::greater<>>
      heap;
};

class SerialScheduler {
 public:
  SerialScheduler(const Model& model, const ChainingOptions& options)
      : model_(model), options_(options), n_(static_cast<ActivityId>(model.activities.size())) {}

  StatusOr<Schedule> Run() {
    if (Status shape = Prepare(); !shape.ok()) return shape;
    int64_t placements = 0;
    for (ActivityId a = 0; a < n_; ++a) {
      if (waiting_[static_cast<size_t>(a)] == 0) Enqueue(a);
    }
    while (placements < n_) {
      if ((placements & 255) == 0 && options_.deadline != Clock::time_point::max() &&
          Clock::now() >= options_.deadline) {
        return Status::Error("the time limit passed during the serial schedule, after " +
                             std::to_string(placements) + " of " + std::to_string(n_) + " activities");
      }
      const ActivityId a = Pick();
      if (a < 0) {
        return Status::Error("the serial schedule dead-ends after " + std::to_string(placements) + " of " +
                             std::to_string(n_) +
                             " activities: every one left waits for another or for capacity");
      }
      if (Status placed = Place(a); !placed.ok()) return placed;
      ++placements;
    }
    Schedule schedule;
    schedule.start = start_;
    schedule.makespan = CalcMakespan(model_, start_);
    return schedule;
  }

 private:
  Time Duration(ActivityId a) const { return model_.activities[static_cast<size_t>(a)].duration; }
  Time Offset(PointId p) const { return IsStart(p) ? 0 : Duration(ActivityOf(p)); }
  bool Placed(PointId p) const { return p == kOrigin || placed_[static_cast<size_t>(ActivityOf(p))]; }
  Time TimeOf(PointId p) const { return p == kOrigin ? 0 : start_[static_cast<size_t>(ActivityOf(p))] + Offset(p); }
  std::string Name(ActivityId a) const {
    const std::string& name = model_.activities[static_cast<size_t>(a)].name;
    return name.empty() ? "activity " + std::to_string(a) : "'" + name + "'";
  }

  Status Prepare() {
    const size_t n = static_cast<size_t>(n_);
    horizon_ = CalcHorizon(model_);
    placed_.assign(n, 0);
    start_.assign(n, 0);
    waiting_.assign(n, 0);
    in_.assign(n, {});
    out_.assign(n, {});
    for (const TemporalConstraint& c : model_.constraints) {
      if (c.lo > -kNoBound) AddArc({c.from, c.to, c.lo});
      if (c.hi < kNoBound) AddArc({c.to, c.from, -c.hi});
    }
    for (const Arc& arc : arcs_) {
      if (arc.p != kOrigin && arc.q != kOrigin && ActivityOf(arc.p) != ActivityOf(arc.q) && arc.lag >= 0) {
        ++waiting_[static_cast<size_t>(ActivityOf(arc.q))];
      }
    }

    unary_.resize(model_.unary_resources.size());
    slots_.assign(n, {});
    for (size_t r = 0; r < model_.unary_resources.size(); ++r) {
      const UnaryResource& u = model_.unary_resources[r];
      for (size_t i = 0; i < u.activities.size(); ++i) {
        slots_[static_cast<size_t>(u.activities[i])].push_back(
            {static_cast<int>(r), u.has_setups() ? u.setup_class[i] : 0});
      }
    }

    roles_.assign(n, {});
    profiles_.resize(model_.cumulative_resources.size());
    for (size_t r = 0; r < model_.cumulative_resources.size(); ++r) {
      const CumulativeResource& cum = model_.cumulative_resources[r];
      int64_t from_origin = 0;
      for (size_t k = 0; k < cum.uses.size(); ++k) {
        const ResourceUse& use = cum.uses[k];
        if (use.amount <= 0 || use.from == use.to) continue;
        if (use.from == kOrigin) {
          if (use.to != kOrigin) from_origin += use.amount;  // open from time 0
        } else {
          roles_[static_cast<size_t>(ActivityOf(use.from))].push_back(
              {static_cast<int>(r), static_cast<int>(k), true, use.to != kOrigin && ActivityOf(use.to) == ActivityOf(use.from)});
        }
        if (use.to != kOrigin && (use.from == kOrigin || ActivityOf(use.to) != ActivityOf(use.from))) {
          roles_[static_cast<size_t>(ActivityOf(use.to))].push_back({static_cast<int>(r), static_cast<int>(k), false, true});
        }
      }
      profiles_[r][0] = from_origin;
    }
    for (ActivityId a = 0; a < n_; ++a) {
      std::vector<int> seen;
      for (const UseRole& role : roles_[static_cast<size_t>(a)]) {
        if (!role.owns_from) continue;
        if (std::find(seen.begin(), seen.end(), role.resource) != seen.end()) {
          return Status::Error("chaining: " + Name(a) + " has two uses of cumulative '" +
                               model_.cumulative_resources[static_cast<size_t>(role.resource)].name +
                               "' (the serial schedule places one use per activity and resource)");
        }
        seen.push_back(role.resource);
      }
    }

    draws_.assign(n, {});
    reservoirs_.resize(model_.reservoirs.size());
    for (size_t v = 0; v < model_.reservoirs.size(); ++v) {
      const Reservoir& res = model_.reservoirs[v];
      ReservoirState& state = reservoirs_[v];
      state.level = res.initial;
      const std::string where = "chaining: reservoir '" + res.name + "'";
      if (res.consumptions.empty() && res.transition_resource < 0) continue;
      if (res.transition_resource < 0 ||
          static_cast<size_t>(res.transition_resource) >= model_.unary_resources.size() ||
          !model_.unary_resources[static_cast<size_t>(res.transition_resource)].has_setups()) {
        return Status::Error(where + " has no transition resource with setups (the serial schedule handles "
                                     "reservoirs spent by one unary resource's activities)");
      }
      const UnaryResource& u = model_.unary_resources[static_cast<size_t>(res.transition_resource)];
      unary_[static_cast<size_t>(res.transition_resource)].append_only = true;
      unary_[static_cast<size_t>(res.transition_resource)].reservoirs.push_back(static_cast<int>(v));
      std::vector<int64_t> at_start(n, 0), at_end(n, 0);
      std::vector<uint8_t> on(n, 0);
      for (ActivityId a : u.activities) on[static_cast<size_t>(a)] = 1;
      for (const ReservoirConsumption& c : res.consumptions) {
        if (c.at == kOrigin || !on[static_cast<size_t>(ActivityOf(c.at))] || c.amount < 0) {
          return Status::Error(where + ": consumption '" + c.name +
                               "' is not a non-negative amount at an activity of '" + u.name +
                               "' (what the serial schedule handles)");
        }
        (IsStart(c.at) ? at_start : at_end)[static_cast<size_t>(ActivityOf(c.at))] += c.amount;
      }
      for (ActivityId a : u.activities) {
        draws_[static_cast<size_t>(a)].push_back(
            {static_cast<int>(v), at_start[static_cast<size_t>(a)], at_end[static_cast<size_t>(a)]});
      }
      for (const auto& row : res.transition_energy) {
        for (int64_t e : row) {
          if (e < 0) return Status::Error(where + ": a negative transition energy (the serial schedule needs >= 0)");
        }
      }
      state.unplaced_of_class.assign(u.setup_matrix.size(), 0);
      for (int c : u.setup_class) {
        if (c >= 0 && static_cast<size_t>(c) < state.unplaced_of_class.size()) ++state.unplaced_of_class[static_cast<size_t>(c)];
      }
      state.unplaced = static_cast<int64_t>(u.activities.size());
    }
    return Status();
  }

  void AddArc(const Arc& arc) {
    const int k = static_cast<int>(arcs_.size());
    arcs_.push_back(arc);
    if (arc.q != kOrigin) in_[static_cast<size_t>(ActivityOf(arc.q))].push_back(k);
    if (arc.p != kOrigin) out_[static_cast<size_t>(ActivityOf(arc.p))].push_back(k);
  }

  // The least start that the placed points' minimum lags allow.
  Time EarliestStart(ActivityId a) const {
    Time t = 0;
    for (int k : in_[static_cast<size_t>(a)]) {
      const Arc& arc = arcs_[static_cast<size_t>(k)];
      if (Placed(arc.p) && (arc.p == kOrigin || ActivityOf(arc.p) != a)) t = std::max(t, TimeOf(arc.p) + arc.lag - Offset(arc.q));
    }
    return t;
  }

  // The greatest start that the placed points' maximum lags and the horizon allow.
  Time LatestStart(ActivityId a) const {
    Time t = horizon_ - Duration(a);
    for (int k : out_[static_cast<size_t>(a)]) {
      const Arc& arc = arcs_[static_cast<size_t>(k)];
      if (Placed(arc.q) && (arc.q == kOrigin || ActivityOf(arc.q) != a)) t = std::min(t, TimeOf(arc.q) - arc.lag - Offset(arc.p));
    }
    return t;
  }

  // --- unary resources: a sequence by (start, end, id), with each activity's class.
  struct UnaryState {
    std::set<std::tuple<Time, Time, ActivityId, int>> sequence;
    bool append_only = false;
    std::vector<int> reservoirs;  // the reservoirs whose transitions it pays
  };
  Time Setup(int r, int from, int to) const {
    const UnaryResource& u = model_.unary_resources[static_cast<size_t>(r)];
    return u.has_setups() ? u.setup_matrix[static_cast<size_t>(from)][static_cast<size_t>(to)] : 0;
  }
  Time InitialSetup(int r, int c) const {
    const UnaryResource& u = model_.unary_resources[static_cast<size_t>(r)];
    return u.has_setups() && !u.initial_setup.empty() ? u.initial_setup[static_cast<size_t>(c)] : 0;
  }
  // When an activity of class `c` appended to resource r could start at the earliest.
  Time AppendTime(int r, int c) const {
    const auto& sequence = unary_[static_cast<size_t>(r)].sequence;
    if (sequence.empty()) return InitialSetup(r, c);
    const auto& [s, e, id, last_class] = *sequence.rbegin();
    return std::max(InitialSetup(r, c), e + Setup(r, last_class, c));
  }
  Time UnaryEarliest(const UnarySlot& slot, Time duration, Time t) const {
    const UnaryState& state = unary_[static_cast<size_t>(slot.resource)];
    const Time least = std::max(t, InitialSetup(slot.resource, slot.setup_class));
    if (state.sequence.empty()) return least;
    if (state.append_only) return std::max(least, AppendTime(slot.resource, slot.setup_class));
    // The gaps from the one holding t on: after x (the last to start by t), before y.
    auto y = state.sequence.upper_bound({t, kNever, std::numeric_limits<ActivityId>::max(), 0});
    const std::tuple<Time, Time, ActivityId, int>* x = y == state.sequence.begin() ? nullptr : &*std::prev(y);
    for (int scanned = 0;; ++scanned) {
      const Time s = x == nullptr ? least : std::max(least, std::get<1>(*x) + Setup(slot.resource, std::get<3>(*x), slot.setup_class));
      if (y == state.sequence.end()) return s;
      if (s + duration + Setup(slot.resource, slot.setup_class, std::get<3>(*y)) <= std::get<0>(*y)) return s;
      if (scanned + 1 >= options_.max_gap_scan) return std::max(least, AppendTime(slot.resource, slot.setup_class));
      x = &*y;
      ++y;
    }
  }

  // --- cumulative resources: a step profile, level[t] holding from t to the next key.
  using Profile = std::map<Time, int64_t>;
  // The earliest b >= begin such that the profile plus `amount` fits the capacity over
  // [b, b + length), or [b, end) when `end` is given; kNever when it never does.
  static Time FindWindow(const Profile& profile, Time begin, Time length, Time end, int64_t room) {
    auto it = std::prev(profile.upper_bound(begin));
    Time b = begin;
    while (true) {
      const Time window_end = end != kNever ? end : length == kNever ? kNever : b + length;
      if (b >= window_end) return b;
      bool fits = true;
      for (auto jt = it; jt != profile.end() && jt->first < window_end; ++jt) {
        if (jt->second <= room) continue;
        const auto next = std::next(jt);
        if (next == profile.end()) return kNever;
        b = next->first;
        it = next;
        fits = false;
        break;
      }
      if (fits) return b;
    }
  }
  static void AddToProfile(Profile& profile, Time begin, Time end, int64_t delta) {
    auto split = [&](Time t) {
      auto it = std::prev(profile.upper_bound(t));
      return it->first == t ? it : profile.emplace_hint(std::next(it), t, it->second);
    };
    auto it = split(begin);
    const auto stop = end == kNever ? profile.end() : split(end);
    for (; it != stop; ++it) it->second += delta;
  }
  // Is the open use of `a` on `role`'s resource out of room at every time (it waits
  // for some use to end)?
  bool OpenUseBlocked(ActivityId a, int resource) const {
    for (const UseRole& role : roles_[static_cast<size_t>(a)]) {
      if (role.resource != resource || !role.owns_from || role.owns_to) continue;
      const ResourceUse& use = model_.cumulative_resources[static_cast<size_t>(resource)].uses[static_cast<size_t>(role.use)];
      if (use.to == kOrigin || Placed(use.to)) continue;
      const Profile& profile = profiles_[static_cast<size_t>(resource)];
      return profile.rbegin()->second + use.amount >
             model_.cumulative_resources[static_cast<size_t>(resource)].capacity;
    }
    return false;
  }
  // The cumulative resource on which `a` opens a use that stays open once it is placed.
  int OpenedResource(ActivityId a) const {
    for (const UseRole& role : roles_[static_cast<size_t>(a)]) {
      if (!role.owns_from || role.owns_to) continue;
      const ResourceUse& use = model_.cumulative_resources[static_cast<size_t>(role.resource)].uses[static_cast<size_t>(role.use)];
      if (use.to != kOrigin) return role.resource;
    }
    return -1;
  }
  Time CumulativeEarliest(const UseRole& role, Time t) const {
    const CumulativeResource& cum = model_.cumulative_resources[static_cast<size_t>(role.resource)];
    const ResourceUse& use = cum.uses[static_cast<size_t>(role.use)];
    const Time from_offset = Offset(use.from);
    const Profile& profile = profiles_[static_cast<size_t>(role.resource)];
    const int64_t room = cum.capacity - use.amount;
    Time b = kNever;
    if (role.owns_to) {
      const Time length = Offset(use.to) - from_offset;
      if (length <= 0) return t;
      b = FindWindow(profile, t + from_offset, length, kNever, room);
    } else if (use.to == kOrigin) {
      return t;
    } else if (Placed(use.to)) {
      b = FindWindow(profile, t + from_offset, 0, std::max(TimeOf(use.to), t + from_offset), room);
    } else {
      b = FindWindow(profile, t + from_offset, kNever, kNever, room);
    }
    return b == kNever ? kNever : b - from_offset;
  }

  // --- reservoirs: the level just after the last placed activity of the transition
  // resource ended, before the transition out of it (charged when the next is placed).
  struct ReservoirState {
    Time time = 0;
    int64_t level = 0;
    std::vector<int64_t> unplaced_of_class;
    int64_t unplaced = 0;
  };
  int64_t Produce(const Reservoir& res, int64_t level, Time from, Time to) const {
    if (res.production_per_unit <= 0 || to <= from || level >= res.ceiling) return level;
    const int64_t room = res.ceiling - level;
    return to - from >= (room + res.production_per_unit - 1) / res.production_per_unit
               ? res.ceiling
               : level + res.production_per_unit * (to - from);
  }
  int64_t Transition(const Reservoir& res, int from_class, int to_class) const {
    const size_t f = static_cast<size_t>(from_class), t = static_cast<size_t>(to_class);
    return f < res.transition_energy.size() && t < res.transition_energy[f].size() ? res.transition_energy[f][t] : 0;
  }
  // The level at the transition resource's last end after the transition into class
  // `c` (the first transition: at time 0, from `initial`).
  int64_t LevelAfterTransition(int v, int c) const {
    const Reservoir& res = model_.reservoirs[static_cast<size_t>(v)];
    const ReservoirState& state = reservoirs_[static_cast<size_t>(v)];
    const auto& sequence = unary_[static_cast<size_t>(res.transition_resource)].sequence;
    if (sequence.empty()) {
      const int64_t initial = static_cast<size_t>(c) < res.initial_transition.size() ? res.initial_transition[static_cast<size_t>(c)] : 0;
      return state.level - initial;
    }
    return state.level - Transition(res, std::get<3>(*sequence.rbegin()), c);
  }
  // The dearest transition out of class `c` into one still to place after `a`.
  int64_t Reserve(int v, int c) const {
    const Reservoir& res = model_.reservoirs[static_cast<size_t>(v)];
    const ReservoirState& state = reservoirs_[static_cast<size_t>(v)];
    if (state.unplaced <= 1) return 0;
    int64_t most = 0;
    for (size_t k = 0; k < state.unplaced_of_class.size(); ++k) {
      const int64_t left = state.unplaced_of_class[k] - (static_cast<int>(k) == c ? 1 : 0);
      if (left > 0) most = std::max(most, Transition(res, c, static_cast<int>(k)));
    }
    return most;
  }
  Time ReservoirEarliest(ActivityId a, const Draw& draw, int c, Time t) const {
    const Reservoir& res = model_.reservoirs[static_cast<size_t>(draw.reservoir)];
    const ReservoirState& state = reservoirs_[static_cast<size_t>(draw.reservoir)];
    const int64_t level = LevelAfterTransition(draw.reservoir, c);
    if (level < res.floor) return kNever;
    // After its end draw the level must still cover the dearest transition to come;
    // what it charges while it runs counts, up to the ceiling.
    const int64_t target = res.floor + draw.at_end + Reserve(draw.reservoir, c);
    const Time duration = Duration(a);
    const int64_t rate = res.production_per_unit;
    int64_t least_after_start = target;
    if (target <= res.ceiling && rate > 0 && duration > 0) {
      const int64_t produced = duration >= (std::max<int64_t>(target, 0) + rate - 1) / rate ? target : rate * duration;
      least_after_start = std::max(res.floor, target - produced);
    }
    least_after_start = std::max(least_after_start, res.floor);
    const int64_t need = least_after_start + draw.at_start;
    if (level >= need) return t;
    if (rate <= 0 || need > res.ceiling) return kNever;
    // Wait at the resource's last end to recharge.
    const Time wait = (need - level + rate - 1) / rate;
    return std::max(t, state.time + wait);
  }
  void CommitReservoir(ActivityId a, const Draw& draw, int c) {
    const Reservoir& res = model_.reservoirs[static_cast<size_t>(draw.reservoir)];
    ReservoirState& state = reservoirs_[static_cast<size_t>(draw.reservoir)];
    const Time s = start_[static_cast<size_t>(a)];
    int64_t level = LevelAfterTransition(draw.reservoir, c);
    level = Produce(res, level, state.time, s) - draw.at_start;
    level = Produce(res, level, s, s + Duration(a)) - draw.at_end;
    state.level = level;
    state.time = s + Duration(a);
    if (c >= 0 && static_cast<size_t>(c) < state.unplaced_of_class.size()) --state.unplaced_of_class[static_cast<size_t>(c)];
    --state.unplaced;
  }

  // --- picking: the least (earliest start, id), on a resource with setups counted
  // from its last activity (the nearest feasible).
  void Enqueue(ActivityId a) {
    int setup_resource = -1, setup_class = -1;
    for (const UnarySlot& slot : slots_[static_cast<size_t>(a)]) {
      if (model_.unary_resources[static_cast<size_t>(slot.resource)].has_setups()) {
        setup_resource = slot.resource;
        setup_class = slot.setup_class;
        break;
      }
    }
    const int opens = OpenedResource(a);
    const auto key = std::make_tuple(setup_resource, setup_class, opens);
    auto [it, added] = group_of_.try_emplace(key, static_cast<int>(groups_.size()));
    if (added) groups_.push_back({setup_resource, setup_class, opens, {}});
    groups_[static_cast<size_t>(it->second)].heap.push({EarliestStart(a), a});
  }
  ActivityId Pick() {
    int best = -1;
    std::pair<Time, ActivityId> best_key{kNever, 0};
    for (size_t g = 0; g < groups_.size(); ++g) {
      const Group& group = groups_[g];
      if (group.heap.empty()) continue;
      const auto [est, a] = group.heap.top();
      if (group.opens >= 0 && OpenUseBlocked(a, group.opens)) continue;
      const Time key = group.setup_resource < 0 ? est : std::max(est, AppendTime(group.setup_resource, group.setup_class));
      if (best < 0 || std::make_pair(key, a) < best_key) {
        best = static_cast<int>(g);
        best_key = {key, a};
      }
    }
    if (best < 0) return -1;
    groups_[static_cast<size_t>(best)].heap.pop();
    return best_key.second;
  }

  Status Place(ActivityId a) {
    const size_t i = static_cast<size_t>(a);
    const Time latest = LatestStart(a);
    Time t = EarliestStart(a);
    // Each resource moves the start to its own earliest fit at or after t; the start
    // only grows, and settles when no resource moves it.
    for (int round = 0;; ++round) {
      const Time before = t;
      for (const UnarySlot& slot : slots_[i]) t = std::max(t, UnaryEarliest(slot, Duration(a), t));
      for (const UseRole& role : roles_[i]) {
        if (role.owns_from && t < kNever) t = std::max(t, CumulativeEarliest(role, t));
      }
      for (const Draw& draw : draws_[i]) {
        if (t < kNever) t = std::max(t, ReservoirEarliest(a, draw, ClassOn(a, draw.reservoir), t));
      }
      if (t >= kNever || t > latest) {
        return Status::Error("the serial schedule cannot place " + Name(a) +
                             (t >= kNever ? ": no time fits its resources"
                                          : " by its latest start " + std::to_string(latest) +
                                                " (a maximum time lag or the horizon)"));
      }
      if (t == before) break;
      if (round > 1000) return Status::Error("the serial schedule does not settle on a start for " + Name(a));
    }
    start_[i] = t;
    // Reservoir states read the sequence before it grows.
    for (const Draw& draw : draws_[i]) CommitReservoir(a, draw, ClassOn(a, draw.reservoir));
    placed_[i] = 1;
    for (const UnarySlot& slot : slots_[i]) {
      unary_[static_cast<size_t>(slot.resource)].sequence.insert({t, t + Duration(a), a, slot.setup_class});
    }
    for (const UseRole& role : roles_[i]) {
      const ResourceUse& use = model_.cumulative_resources[static_cast<size_t>(role.resource)].uses[static_cast<size_t>(role.use)];
      Profile& profile = profiles_[static_cast<size_t>(role.resource)];
      const Time from = TimeOf(use.from);
      if (role.owns_from && role.owns_to) {
        if (TimeOf(use.to) > from) AddToProfile(profile, from, TimeOf(use.to), use.amount);
      } else if (role.owns_from) {
        if (use.to == kOrigin) continue;
        if (!Placed(use.to)) {
          AddToProfile(profile, from, kNever, use.amount);
        } else if (TimeOf(use.to) > from) {
          AddToProfile(profile, from, TimeOf(use.to), use.amount);
        }
      } else if (Placed(use.from)) {
        // Closes an open use: it held its units from its start on.
        AddToProfile(profile, std::max(from, TimeOf(use.to)), kNever, -use.amount);
      }
    }
    for (int k : out_[i]) {
      const Arc& arc = arcs_[static_cast<size_t>(k)];
      if (arc.q == kOrigin || ActivityOf(arc.q) == a || arc.lag < 0) continue;
      if (--waiting_[static_cast<size_t>(ActivityOf(arc.q))] == 0) Enqueue(ActivityOf(arc.q));
    }
    return Status();
  }
  int ClassOn(ActivityId a, int reservoir) const {
    const int r = model_.reservoirs[static_cast<size_t>(reservoir)].transition_resource;
    for (const UnarySlot& slot : slots_[static_cast<size_t>(a)]) {
      if (slot.resource == r) return slot.setup_class;
    }
    return 0;
  }

  const Model& model_;
  const ChainingOptions& options_;
  const ActivityId n_;
  Time horizon_ = 0;
  std::vector<Arc> arcs_;
  std::vector<std::vector<int>> in_;   // arcs into a point of each activity
  std::vector<std::vector<int>> out_;  // arcs out of a point of each activity
  std::vector<int> waiting_;           // unplaced activities that must precede each
  std::vector<uint8_t> placed_;
  std::vector<Time> start_;
  std::vector<std::vector<UnarySlot>> slots_;
  std::vector<UnaryState> unary_;
  std::vector<std::vector<UseRole>> roles_;
  std::vector<Profile> profiles_;
  std::vector<std::vector<Draw>> draws_;
  std::vector<ReservoirState> reservoirs_;
  std::vector<Group> groups_;
  std::map<std::tuple<int, int, int>, int> group_of_;
};

}  // namespace

StatusOr<Schedule> MakeSerialSchedule(const Model& model, const ChainingOptions& options) {
  return SerialScheduler(model, options).Run();
}

std::vector<Precedence> MakeChainPrecedences(const Model& model, const Schedule& schedule) {
  std::vector<Precedence> out;
  for (const UnaryResource& r : model.unary_resources) {
    std::vector<size_t> order(r.activities.size());
    for (size_t i = 0; i < order.size(); ++i) order[i] = i;
    auto key = [&](size_t i) {
      const ActivityId a = r.activities[i];
      const Time start = schedule.start[static_cast<size_t>(a)];
      return std::make_tuple(start, start + model.activities[static_cast<size_t>(a)].duration, a);
    };
    std::sort(order.begin(), order.end(), [&](size_t x, size_t y) { return key(x) < key(y); });
    for (size_t k = 0; k + 1 < order.size(); ++k) {
      const size_t x = order[k], y = order[k + 1];
      const Time setup =
          r.has_setups() ? r.setup_matrix[static_cast<size_t>(r.setup_class[x])][static_cast<size_t>(r.setup_class[y])]
                         : 0;
      out.push_back({EndOf(r.activities[x]), StartOf(r.activities[y]), setup});
    }
  }
  for (const CumulativeResource& r : model.cumulative_resources) {
    std::vector<size_t> order;
    for (size_t u = 0; u < r.uses.size(); ++u) {
      if (r.uses[u].amount > 0) order.push_back(u);
    }
    auto from = [&](size_t u) { return PointTime(model, schedule, r.uses[u].from); };
    auto to = [&](size_t u) { return PointTime(model, schedule, r.uses[u].to); };
    std::sort(order.begin(), order.end(), [&](size_t x, size_t y) {
      return std::make_tuple(from(x), to(x), x) < std::make_tuple(from(y), to(y), y);
    });
    // Chain c's last use, or -1 while it is empty (free from time 0).
    std::vector<int> last(static_cast<size_t>(std::max<int64_t>(r.capacity, 0)), -1);
    for (size_t u : order) {
      for (int64_t taken = 0; taken < r.uses[u].amount; ++taken) {
        // The chain whose last use ended latest, but no later than this start.
        int best = -1;
        Time best_end = -1;
        for (size_t c = 0; c < last.size(); ++c) {
          const Time end = last[c] < 0 ? 0 : to(static_cast<size_t>(last[c]));
          if (end > from(u)) continue;
          if (best < 0 || end > best_end) {
            best = static_cast<int>(c);
            best_end = end;
          }
        }
        if (best < 0) break;  // over capacity here: the schedule is not feasible
        const int previous = last[static_cast<size_t>(best)];
        if (previous >= 0) out.push_back({r.uses[static_cast<size_t>(previous)].to, r.uses[u].from, 0});
        // A use taking several chains must not take the same one twice.
        last[static_cast<size_t>(best)] = static_cast<int>(u);
      }
    }
  }
  return out;
}

namespace {

// Fixes every start at `start`: activity 0 at its time from the origin, each other
// activity a at its offset from activity (a - 1) / kPinFanout, both ways. Propagating
// it moves each bound a few times (once per level of the tree) from any bounds, and
// what is posted while pinned moves nothing. Posting long chains on the empty network
// instead moves the same bounds once per precedence upstream of them: quadratic on one
// resource. A tree, not a star at the origin: retracting an edge searches the lists
// of its two points (TemporalNetwork::Unlink), which stay short.
constexpr size_t kPinFanout = 32;
bool Pin(PartialOrderSchedule& pos, const std::vector<Time>& start) {
  std::vector<Precedence> pins;
  pins.reserve(2 * start.size());
  for (size_t a = 0; a < start.size(); ++a) {
    const PointId parent = a == 0 ? kOrigin : StartOf(static_cast<ActivityId>((a - 1) / kPinFanout));
    const Time offset = start[a] - (a == 0 ? 0 : start[(a - 1) / kPinFanout]);
    pins.push_back({parent, StartOf(static_cast<ActivityId>(a)), offset});
    pins.push_back({StartOf(static_cast<ActivityId>(a)), parent, -offset});
  }
  return pos.PostAll(pins);
}

// `start` with the k-th activity in order of (start, end, id) k units later: along
// every precedence between two activities it then strictly grows, so that retracting
// pins set at it recomputes the bounds (TemporalNetwork::RecomputeAll, in the order of
// the bounds it had, ties by point id) in one sweep; at `start` itself, every
// zero-lag tie whose ids run backward sets off another sweep downstream of it.
std::vector<Time> Stretch(const Model& model, const std::vector<Time>& start) {
  std::vector<ActivityId> order(start.size());
  for (size_t a = 0; a < order.size(); ++a) order[a] = static_cast<ActivityId>(a);
  auto key = [&](ActivityId a) {
    return std::make_tuple(start[static_cast<size_t>(a)], start[static_cast<size_t>(a)] + model.activities[static_cast<size_t>(a)].duration, a);
  };
  std::sort(order.begin(), order.end(), [&](ActivityId x, ActivityId y) { return key(x) < key(y); });
  std::vector<Time> stretched(start.size());
  for (size_t k = 0; k < order.size(); ++k) stretched[static_cast<size_t>(order[k])] = start[static_cast<size_t>(order[k])] + static_cast<Time>(k);
  return stretched;
}

// Posts `precedences` (satisfied by `start`) while pinned, lowers the horizon to
// `horizon` (when > 0) where that moves no bound, then retracts the pins.
bool PostPinned(PartialOrderSchedule& pos, const std::vector<Time>& start, const std::vector<Precedence>& precedences,
                Time horizon) {
  const std::vector<Time> stretched = Stretch(pos.model(), start);
  const bool stretch = horizon <= 0 || CalcMakespan(pos.model(), stretched) <= horizon;
  for (const std::vector<Time>* at : {&stretched, &start}) {
    if (at == &stretched && !stretch) continue;
    const int base = pos.num_posted();
    if (!Pin(pos, *at)) continue;
    std::vector<int> pins(static_cast<size_t>(pos.num_posted() - base));
    for (size_t i = 0; i < pins.size(); ++i) pins[i] = base + static_cast<int>(i);
    const bool posted = pos.PostAll(precedences) && (horizon <= 0 || pos.TightenHorizon(horizon));
    pos.Retract(pins);
    if (posted) return true;
  }
  return false;
}

}  // namespace

Status ChainSchedule(const Schedule& schedule, PartialOrderSchedule& pos, double horizon_margin,
                     Clock::time_point deadline) {
  const Model& model = pos.model();
  auto late = [&] { return deadline != Clock::time_point::max() && Clock::now() >= deadline; };
  const Status no_time = Status::Error("the time limit passed while the serial schedule was chained");
  const Time makespan = CalcMakespan(model, schedule.start);
  if (makespan > pos.network().horizon()) {
    return Status::Error("the serial schedule ends at " + std::to_string(makespan) + ", past the horizon " +
                         std::to_string(pos.network().horizon()));
  }
  // Lowered with the chains: the earliest starts end by `makespan`.
  const Time horizon =
      horizon_margin >= 0.0 ? makespan + static_cast<Time>(horizon_margin * static_cast<double>(makespan)) : 0;
  if (late()) return no_time;
  if (!PostPinned(pos, schedule.start, MakeChainPrecedences(model, schedule), horizon)) {
    return Status::Error("the chains of the serial schedule are inconsistent with the model's constraints");
  }
  if (late()) return no_time;
  bool below = false;
  if (!model.reservoirs.empty()) {
    const Schedule earliest = pos.EarliestSchedule();
    for (const Reservoir& r : model.reservoirs) {
      for (const ReservoirLevel& level : CalcReservoirLevels(model, r, earliest)) below = below || level.level < r.floor;
    }
    if (below) {
      // Every consumption k that would come earlier than in `schedule` waits after the
      // one before it (in the validator's order: by time, fixed consumptions in list
      // order, then transitions in the sequence's order) as long as it does there.
      std::vector<Precedence> waits;
      for (const Reservoir& r : model.reservoirs) {
        struct Event {
          Time time;
          size_t order;
          PointId point;
        };
        std::vector<Event> events;
        for (size_t k = 0; k < r.consumptions.size(); ++k) {
          events.push_back({PointTime(model, schedule, r.consumptions[k].at), k, r.consumptions[k].at});
        }
        if (r.transition_resource >= 0) {
          const UnaryResource& u = model.unary_resources[static_cast<size_t>(r.transition_resource)];
          std::vector<ActivityId> sequence = u.activities;
          auto key = [&](ActivityId a) {
            const Time start = schedule.start[static_cast<size_t>(a)];
            return std::make_tuple(start, start + model.activities[static_cast<size_t>(a)].duration, a);
          };
          std::sort(sequence.begin(), sequence.end(), [&](ActivityId x, ActivityId y) { return key(x) < key(y); });
          for (size_t k = 0; k + 1 < sequence.size(); ++k) {
            events.push_back({PointTime(model, schedule, EndOf(sequence[k])), r.consumptions.size() + k, EndOf(sequence[k])});
          }
        }
        std::sort(events.begin(), events.end(),
                  [](const Event& x, const Event& y) { return std::tie(x.time, x.order) < std::tie(y.time, y.order); });
        PointId previous = kOrigin;
        Time previous_time = 0;
        for (const Event& e : events) {
          if (e.point != previous && PointTime(model, earliest, e.point) < e.time) {
            waits.push_back({previous, e.point, e.time - previous_time});
          }
          previous = e.point;
          previous_time = e.time;
        }
      }
      if (late()) return no_time;
      if (!PostPinned(pos, schedule.start, waits, 0)) {
        return Status::Error("the recharge waits of the serial schedule are inconsistent with the model's constraints");
      }
    }
  }
  return Status();
}

}  // namespace roverloop::core
