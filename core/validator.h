#pragma once
/// An independent check of a schedule against its model. It uses neither the
/// temporal network nor the solver: each constraint is checked directly by a simple
/// loop over the start times, so that it can catch the solver's mistakes.
///
/// What is checked, against t(p) = the schedule's time of point p (t(origin) = 0,
/// t(start a) = start[a], t(end a) = start[a] + duration(a)):
///  - the schedule has one start per activity, each in [-kNoBound, kNoBound] (if not,
///    nothing else is checked);
///  - every start and end lies in [0, horizon] (only >= 0 when Model::horizon is 0,
///    since a computed horizon bounds what a solver needs, not what is feasible);
///  - every temporal constraint lo <= t(to) - t(from) <= hi (a side at kNoBound is absent);
///  - unary resources: no two activities overlap ([s, e) intervals; a zero-duration
///    activity strictly inside another overlaps it); with setups, for consecutive
///    activities x, y in order of start (then end, then id) end(x) + setup(x, y) <=
///    start(y) (not re-reported when x and y already overlap), and start(a) >=
///    initial_setup[class(a)] for every activity a (when initial setups are given);
///  - cumulative resources: at every time the uses with t(from) <= time < t(to) sum to
///    at most the capacity (a use with t(to) <= t(from) holds nothing);
///  - reservoirs, exactly: the level is `initial` at time 0 and rises continuously by
///    production_per_unit per time unit, never above `ceiling`. Consumptions are applied
///    in order of time; consumptions at the same time are applied one after the other in
///    their order in Reservoir::consumptions, with no production between them, and the
///    level is checked against `floor` after each one. Consumptions at negative times
///    count as at time 0;
///  - the makespan: recomputed as the latest end; a different Schedule::makespan is a
///    violation.
/// A model that refers to points, activities or setup classes that do not exist
/// gives a "model" violation instead of a crash.

#include <string>
#include <vector>

#include "core/model.h"

namespace roverloop::core {

/// One broken constraint.
struct Violation {
  /// Which constraint: "schedule", "horizon", "temporal[<index>]", "unary '<name>'",
  /// "cumulative '<name>'", "reservoir '<name>'", "makespan" or "model".
  std::string constraint;
  /// The whole sentence, naming the activities and the numbers, e.g.
  /// "unary 'm2': j0.o1 [3, 9) overlaps j4.o2 [5, 11)".
  std::string message;
};

/// The outcome of ValidateSchedule.
struct ValidationReport {
  /// True when `violations` is empty.
  bool valid = true;
  /// The makespan recomputed from the start times (the latest end, 0 without
  /// activities); 0 when the schedule cannot be checked (a "schedule" violation).
  Time makespan = 0;
  /// Every violation found, in the order of the checks above.
  std::vector<Violation> violations;
};

/// Checks every constraint of `model` against `schedule` (see the file comment).
/// Never fails on bad input: everything wrong is a violation in the report.
ValidationReport ValidateSchedule(const Model& model, const Schedule& schedule);

/// The level of a reservoir just after one of its consumptions.
struct ReservoirLevel {
  Time time = 0;
  int64_t level = 0;
  /// The consumption: its name, or "transport <x> -> <y>" for a transition.
  std::string after;
};

/// The level of reservoir `r` of `model` after each of its consumptions under
/// `schedule` (fixed ones and the transitions of its paying unary resource, whose
/// order is that of the starts), by time. Precondition: the model is well formed and
/// the schedule has one start per activity (ValidateSchedule checks both).
std::vector<ReservoirLevel> CalcReservoirLevels(const Model& model, const Reservoir& r,
                                                const Schedule& schedule);

/// A readable name of point `p`: "origin", "<activity>.start" or "<activity>.end"
/// ("activity <id>" when the activity has no name), "point <p>" when it does not exist.
std::string PointName(const Model& model, PointId p);

}  // namespace roverloop::core
