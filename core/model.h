#pragma once
/// The scheduling model every front end compiles into (DESIGN.md, "The scheduling
/// model"): activities with fixed durations over integer time, temporal constraints
/// between their time points, unary resources with optional sequence-dependent
/// setup times, cumulative resources and reservoirs. The objective is the makespan.

#include <cstdint>
#include <string>
#include <vector>

namespace roverloop::core {

/// Integer time, in the units the problem says (seconds by default).
using Time = int64_t;
/// Index of an activity in Model::activities.
using ActivityId = int32_t;
/// A time point of the temporal network. Point 0 is the origin (time 0); activity
/// `a` owns points StartOf(a) and EndOf(a).
using PointId = int32_t;

inline constexpr PointId kOrigin = 0;
inline constexpr PointId StartOf(ActivityId a) { return 1 + 2 * a; }
inline constexpr PointId EndOf(ActivityId a) { return 2 + 2 * a; }
/// The activity that owns point `p` (p != kOrigin).
inline constexpr ActivityId ActivityOf(PointId p) { return (p - 1) / 2; }
inline constexpr bool IsStart(PointId p) { return p != kOrigin && (p - 1) % 2 == 0; }

/// An activity: it runs for exactly `duration` time units from its start.
struct Activity {
  std::string name;
  Time duration = 0;
};

/// `lo <= t(to) - t(from) <= hi`. Use kNoBound for a missing side.
struct TemporalConstraint {
  PointId from = kOrigin;
  PointId to = kOrigin;
  Time lo = 0;
  Time hi = 0;
};
/// A bound that is not there (hi = +kNoBound, lo = -kNoBound).
inline constexpr Time kNoBound = int64_t{1} << 50;

/// A resource of capacity one over `activities`: no two of them overlap. With setup
/// times, between two consecutive activities x then y on the resource
/// `end(x) + setup(x, y) <= start(y)`. Setup times are given by class: activity
/// `activities[i]` has class `setup_class[i]` and `setup(x, y) =
/// setup_matrix[class(x)][class(y)]`. The matrix must satisfy the triangle
/// inequality. `initial_setup[class]`, when present, is the least start of an
/// activity of that class (the setup from the resource's initial state).
struct UnaryResource {
  std::string name;
  std::vector<ActivityId> activities;
  std::vector<int> setup_class;                   // empty: no setup times
  std::vector<std::vector<Time>> setup_matrix;    // [class][class]
  std::vector<Time> initial_setup;                // [class], may be empty

  bool has_setups() const { return !setup_class.empty(); }
};

/// One requirement of a cumulative resource: `amount` units held over
/// [t(from), t(to)). For an activity `a`: from = StartOf(a), to = EndOf(a).
struct ResourceUse {
  PointId from = kOrigin;
  PointId to = kOrigin;
  int64_t amount = 0;
  std::string name;  // for reports; the activity's name when empty
};

/// A resource of capacity `capacity`: at every time, the uses that hold it sum to
/// at most `capacity`.
struct CumulativeResource {
  std::string name;
  int64_t capacity = 1;
  std::vector<ResourceUse> uses;
};

/// An instantaneous consumption of a reservoir at time point `at`.
struct ReservoirConsumption {
  PointId at = kOrigin;
  int64_t amount = 0;
  std::string name;
};

/// A reservoir (the battery): the level starts at `initial`, rises continuously by
/// `production_per_unit` per time unit up to `ceiling` (what would exceed it is
/// lost), and drops by each consumption at its time point. After every consumption
/// the level must be at or above `floor`.
///
/// Besides the fixed `consumptions`, a reservoir may pay for the transitions of a
/// unary resource (the robot's transports): with `transition_resource` = r (an index
/// into Model::unary_resources, -1 for none), between consecutive activities x then y
/// of r, `transition_energy[class(x)][class(y)]` is consumed at end(x) (departure as
/// soon as x ends), and before r's first activity f, `initial_transition[class(f)]` is
/// consumed at time 0. Classes are r's setup classes.
struct Reservoir {
  std::string name;
  int64_t initial = 0;
  int64_t floor = 0;
  int64_t ceiling = 0;
  int64_t production_per_unit = 0;
  std::vector<ReservoirConsumption> consumptions;
  int transition_resource = -1;
  std::vector<std::vector<int64_t>> transition_energy;  // [class][class]
  std::vector<int64_t> initial_transition;              // [class]
};

/// A whole scheduling problem. Front ends (job shop, RCPSP/max, job shop with setup
/// times, the robot problem) fill it; the solver, the validator and the reports read it.
struct Model {
  std::string name;
  std::vector<Activity> activities;
  std::vector<TemporalConstraint> constraints;
  std::vector<UnaryResource> unary_resources;
  std::vector<CumulativeResource> cumulative_resources;
  std::vector<Reservoir> reservoirs;
  /// Every time point lies in [0, horizon]; 0 means "compute one" (CalcHorizon).
  Time horizon = 0;

  /// Appends an activity and returns its id.
  ActivityId AddActivity(std::string activity_name, Time duration) {
    activities.push_back({std::move(activity_name), duration});
    return static_cast<ActivityId>(activities.size() - 1);
  }
  /// lo <= t(to) - t(from) <= hi.
  void AddConstraint(PointId from, PointId to, Time lo, Time hi) {
    constraints.push_back({from, to, lo, hi});
  }
  /// t(to) - t(from) >= lag.
  void AddPrecedence(PointId from, PointId to, Time lag = 0) {
    constraints.push_back({from, to, lag, kNoBound});
  }
  int num_points() const { return 1 + 2 * static_cast<int>(activities.size()); }
};

/// A time for every activity's start. `makespan` is the latest end (0 when empty).
struct Schedule {
  std::vector<Time> start;
  Time makespan = 0;
};

/// The time of point `p` in `schedule` (a start per activity of `model`; the origin at 0).
Time PointTime(const Model& model, const Schedule& schedule, PointId p);

/// A horizon no schedule needs to exceed: the sum of durations, of positive minimum
/// lags and of the largest setups; Model::horizon when it is set.
Time CalcHorizon(const Model& model);

/// The makespan of `start` under `model` (the latest start + duration).
Time CalcMakespan(const Model& model, const std::vector<Time>& start);

}  // namespace roverloop::core
